"""A peer that cannot share judo's environment (yapss pins an older CasADi, mpopt needs Python
3.12) runs in its own virtual environment, one child process per solve.

The parent calls ``solve_in(venv, module, problem, intervals, cap, **options)``. The child,
``python -m peers._venv <module> <json>`` in ``venv``, imports ``peers.<module>``, solves the
problem named in the JSON with that module's ``solve_here`` and prints the ``Run`` as one JSON
line (the child needs numpy, scipy and CasADi, for ``problems.py`` and the judo checkout it
imports). The time is taken inside the child, from the first model statement to the solution, as
for every other tool: the interpreter's start and the imports are not counted.

The environments live in ``benchmarks/.venvs/<name>`` (ignored by git); each peer module says
how to make its own.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import subprocess
import sys
from pathlib import Path

from ._run import Run

BENCHMARKS = Path(__file__).resolve().parents[1]
VENVS = BENCHMARKS / ".venvs"


def python_of(venv: str) -> Path:
    """The interpreter of the environment ``benchmarks/.venvs/<venv>``."""
    return VENVS / venv / "bin" / "python"


def missing(venv: str, how: str) -> str | None:
    """None if the environment exists, else why the peer cannot run and how to make it."""
    if python_of(venv).exists():
        return None
    return f"no environment benchmarks/.venvs/{venv} ({how})"


def solve_in(venv: str, module: str, problem, intervals: int | None, cap: float,  # noqa: ANN001
             **options: object) -> Run:  # fmt: skip
    """Solve ``problem`` by ``peers.<module>.solve_here`` in the environment ``venv``."""
    request = {"problem": problem.name, "intervals": intervals, "cap": cap, "options": options}
    try:
        done = subprocess.run(
            [str(python_of(venv)), "-m", "peers._venv", module, json.dumps(request)],
            cwd=BENCHMARKS, capture_output=True, text=True, timeout=cap + 120,
        )  # fmt: skip
    except subprocess.TimeoutExpired:
        return Run(success=False, status="time cap (child killed)")
    lines = done.stdout.strip().splitlines()
    if done.returncode != 0 or not lines:
        reason = (done.stderr.strip().splitlines() or ["no output"])[-1]
        return Run(success=False, status=f"child failed: {reason[:60]}")
    return Run(**json.loads(lines[-1]))


def _child(module: str, request: str) -> None:
    """In the peer's environment: solve one problem and print its ``Run`` as JSON."""
    sys.path[:0] = [str(BENCHMARKS), str(BENCHMARKS.parent / "src")]  # problems.py reads examples/
    from problems import PROBLEMS

    asked = json.loads(request)
    solve = importlib.import_module(f"peers.{module}").solve_here
    run = solve(PROBLEMS[asked["problem"]], asked["intervals"], cap=asked["cap"],
                **asked["options"])  # fmt: skip
    print(json.dumps(dataclasses.asdict(run)))


if __name__ == "__main__":
    _child(sys.argv[1], sys.argv[2])
