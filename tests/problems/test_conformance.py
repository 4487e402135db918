"""No silent wrong answer: across the conformance library's fast problems, on every point
family, two degrees and two first meshes, no solve may report LOCALLY_SOLVED with its
tolerance met while its objective is off the verified optimum by more than 10 x the tolerance
(relative to max(1, |J*|)). A solve that cannot meet the tolerance must say so.

The whole library, on first meshes of 10, 20 and 50 intervals, is swept by
``benchmarks/library.py`` (its table is in benchmarks/README.md).
"""

from __future__ import annotations

import pytest

from judo.problems import PROBLEMS
from judo.problems._runner import solve_row

FAST = [problem for problem in PROBLEMS if problem.fast]
SETTINGS = [
    pytest.param(None, None, None, id="default"),
    pytest.param("radau", 3, 10, id="radau3-10"),
    pytest.param("lobatto", 3, 10, id="lobatto3-10"),
    pytest.param("gauss", 4, 10, id="gauss4-10"),
]


@pytest.mark.parametrize("points, degree, intervals", SETTINGS)
@pytest.mark.parametrize("problem", FAST, ids=[problem.name for problem in FAST])
def test_no_false_certificate(problem, points, degree, intervals) -> None:  # noqa: ANN001
    # Each NLP solve is limited to 5 s of wall time (a TIME_LIMIT is an honest failure), so that
    # a stiff problem on points that are not L-stable cannot hold CI for minutes.
    row = solve_row(problem, points, degree, intervals, max_wall_time=5.0)
    assert row.verdict != "FALSE CERTIFICATE", row
    assert row.verdict != "ERROR", row
