"""``verify()`` on SciPy's ``solve_ivp`` with CasADi-compiled dynamics, against the version it
replaced (its own copy of ``solve_ivp``'s loop over generated Python source, issue 29 item 8).

Each fast problem of the conformance library (``python -m judo.problems --fast``) is solved once
with its library options; then the same solved model is re-simulated by both versions, in
alternating order, ``--repeat`` times each. The earlier version is taken from git history
(``--commit``, default the last commit before the change): its five ``model/*verify*`` modules
are extracted into a temporary package and run against today's judo, so both check the very
same solution. Printed per problem: each version's verdict (``conclusive``, ``local`` or
``drift`` inconclusive, or ``failed``), the largest relative drift and local deviation of each,
the largest difference between the two versions' deviations (per state, relative to its scale),
and the median wall time of each.

    python benchmarks/verify_compare.py [--repeat 3] [--only cart_pole dido ...] [--commit REF]
"""

from __future__ import annotations

import argparse
import importlib
import math
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
# The commit before verify() moved to solve_ivp with CasADi-compiled dynamics.
BEFORE = "208dabe"
MODULES = ("verify", "_verify_phase", "_verify_compile", "_verify_series", "_verify_report")
LEGACY = "judo_verify_legacy"


def load_legacy(commit: str, folder: Path) -> Any:
    """The ``resimulate`` of ``commit``, from its own modules renamed into a package."""
    package = folder / LEGACY
    package.mkdir()
    (package / "__init__.py").write_text("")
    for name in MODULES:
        source = subprocess.run(
            ["git", "show", f"{commit}:src/judo/model/{name}.py"],
            cwd=ROOT,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        for module in MODULES:
            source = source.replace(f"judo.model.{module}", f"{LEGACY}.{module}")
        (package / f"{name}.py").write_text(source)
    sys.path.insert(0, str(folder))
    return importlib.import_module(f"{LEGACY}.verify").resimulate


def verdict(check: Any) -> str:
    """``failed``, ``conclusive``, or which check is inconclusive, as the printed conclusion
    says (over all states), else ``a state inconclusive`` (``conclusive`` is per state)."""
    if not check.success:
        return "failed"
    if check.conclusive:
        return "conclusive"
    text = check.conclusion()
    doubtful = [
        label
        for label, words in (("local", "the local check is inconclusive"), ("drift", "drift is"))
        if words in text
    ]
    return "+".join(doubtful) + " inconclusive" if doubtful else "a state inconclusive"


def difference(before: Any, after: Any) -> float:
    """The largest difference between the versions' relative deviations, over every state."""
    largest = 0.0
    for old, new in zip(before.rows, after.rows):
        for field in ("relative_max", "local_relative_max"):
            gap = abs(getattr(old, field) - getattr(new, field))
            largest = max(largest, gap if math.isfinite(gap) else math.inf)
    return largest


def measure(name: str, legacy: Any, repeat: int) -> dict[str, Any]:
    """Solve one library problem and re-simulate it with both versions, alternating."""
    from judo import interesso
    from judo.model.reading import Solved
    from judo.model.verify import resimulate
    from judo.problems import problem
    from judo.problems._runner import optimizer_options

    entry = problem(name)
    started = time.perf_counter()
    dop = entry.build(interesso.Optimizer(**optimizer_options(entry)))
    dop.optimize()
    solve_seconds = time.perf_counter() - started
    solved = Solved(dop.problem, dop.solution, dop)
    times: dict[str, list[float]] = {"before": [], "after": []}
    checks: dict[str, Any] = {}
    for k in range(repeat):
        order = (("before", legacy), ("after", resimulate))
        for label, function in order if k % 2 == 0 else order[::-1]:
            started = time.perf_counter()
            checks[label] = function(solved)
            times[label].append(time.perf_counter() - started)
    before, after = checks["before"], checks["after"]
    return {
        "problem": name,
        "status": dop.termination_status().name,
        "solve": solve_seconds,
        "intervals": after.intervals,
        "verdicts": (verdict(before), verdict(after)),
        "drift": (before.max_relative_deviation, after.max_relative_deviation),
        "local": (before.max_local_deviation, after.max_local_deviation),
        "difference": difference(before, after),
        "seconds": (statistics.median(times["before"]), statistics.median(times["after"])),
    }


def table(rows: list[dict[str, Any]]) -> str:
    """The rows as a Markdown table."""
    lines = [
        "| problem | intervals | verdict before | verdict after | drift before | drift after "
        "| local before | local after | largest difference | s before | s after | after/before |",
        "| --- | ---: | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for row in rows:
        old, new = row["seconds"]
        lines.append(
            f"| {row['problem']} | {row['intervals']} | {row['verdicts'][0]} | "
            f"{row['verdicts'][1]} | {row['drift'][0]:.2e} | {row['drift'][1]:.2e} | "
            f"{row['local'][0]:.2e} | {row['local'][1]:.2e} | {row['difference']:.1e} | "
            f"{old:.3f} | {new:.3f} | {new / old:.2f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", nargs="*", default=None)
    parser.add_argument("--commit", default=BEFORE)
    options = parser.parse_args(argv)
    from judo.problems import PROBLEMS
    from judo.problems._runner import select

    names = [entry.name for entry in select(PROBLEMS, fast=True, only=options.only)]
    warnings.simplefilter("ignore")
    rows = []
    with tempfile.TemporaryDirectory(prefix="judo-verify-") as folder:
        legacy = load_legacy(options.commit, Path(folder))
        for name in names:
            row = measure(name, legacy, options.repeat)
            rows.append(row)
            old, new = row["seconds"]
            print(
                f"{name}: {row['verdicts'][0]} / {row['verdicts'][1]}, drift "
                f"{row['drift'][0]:.2e} / {row['drift'][1]:.2e}, local {row['local'][0]:.2e} "
                f"/ {row['local'][1]:.2e}, difference {row['difference']:.1e}, "
                f"{old:.3f} s / {new:.3f} s",
                flush=True,
            )
    print()
    print(table(rows))
    agree = sum(row["verdicts"][0] == row["verdicts"][1] for row in rows)
    total_old = sum(row["seconds"][0] for row in rows)
    total_new = sum(row["seconds"][1] for row in rows)
    print(
        f"\n{agree} of {len(rows)} verdicts agree; total {total_old:.2f} s before, "
        f"{total_new:.2f} s after ({total_new / total_old:.2f})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
