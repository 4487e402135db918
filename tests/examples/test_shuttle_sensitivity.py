"""The shuttle sensitivity study: the tangent of one solve's dual touches the re-solved curve."""

import sys
from pathlib import Path

import numpy as np
import pytest

from tests.examples.gallery import run_example
from tests.examples.test_seed_examples import EXAMPLES, load


@pytest.mark.slow
def test_the_tangent_touches_the_re_solved_crossrange(tmp_path: Path, capsys) -> None:
    sys.path.insert(0, str(EXAMPLES))  # the study imports space_shuttle, as a script would
    try:
        run = run_example(load("shuttle_sensitivity"), tmp_path)
        results = run.result
    finally:
        sys.path.remove(str(EXAMPLES))
    altitudes = load("shuttle_sensitivity").ALTITUDES
    assert results["crossrange"] == pytest.approx(34.1412, abs=1e-4)  # Betts (2010)
    tangent = results["crossrange"] + results["slope"] * (altitudes - 2.6e5)
    gap = np.abs(results["reached"] - tangent)
    # Second order: 5 kft away the gap is under 1e-4 deg (measured 4.4e-5 and 4.9e-5), and
    # four times as far it is more than four times larger (measured 5.3e-4 and 8.7e-4).
    assert gap[3] < 1e-4 and gap[5] < 1e-4
    assert gap[0] > 4 * gap[3] and gap[-1] > 4 * gap[5]
    for name in ("h", "theta"):
        difference = results["differences"][name]
        assert results["sensitivities"][name] == pytest.approx(
            difference, abs=2e-5 * np.max(np.abs(difference))
        )
    assert "dop.dual(h0)" in capsys.readouterr().out
    assert (tmp_path / "shuttle_sensitivity.png").stat().st_size > 10_000
    run.keep()  # for the docs gallery (tests/examples/gallery.py)
