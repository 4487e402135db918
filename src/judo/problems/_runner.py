"""Solve library problems with interesso and judge each answer against its verified optimum.

A row is PASS when the solve ended LOCALLY_SOLVED, its assessed accuracy met the problem's
tolerance, and the objective is within 10 times that tolerance of the optimum (relative to
``max(1, |optimum|)``). A solve that claims all of that yet misses the optimum is the worst
defect a solver can have and is flagged as a FALSE CERTIFICATE; any other miss is a FAIL, and
an exception while building or solving is an ERROR (the run goes on).

>>> from judo.problems._runner import solve_row
>>> from judo.problems import problem
>>> row = solve_row(problem("lqr_scalar"))
>>> row.verdict, row.status
('PASS', 'LOCALLY_SOLVED')
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from judo.problems._library import LibraryProblem

__all__ = ["Row", "solve_row", "select", "optimizer_options", "format_table", "main", "VERDICTS"]

VERDICTS = ("PASS", "FAIL", "FALSE CERTIFICATE", "ERROR")
POINTS = ("radauiia", "radau", "lobatto", "gauss")


@dataclass(frozen=True)
class Row:
    """The outcome of one problem's solve.

    Attributes:
        name: the problem's name.
        optimum: its verified optimum.
        objective: judo's objective (nan when there is none).
        error: ``|objective - optimum| / max(1, |optimum|)`` (nan without an objective).
        tolerance: the problem's tolerance.
        accuracy: the solver's assessed accuracy (``summary().accuracy.max_error``; nan if none).
        met: whether that accuracy met the tolerance (None when not assessed).
        status: the termination status's name (``"ERROR"`` after an exception).
        seconds: the wall time of build and solve.
        verdict: one of :data:`VERDICTS`.
        message: the exception's last line for an ERROR, else empty.
        iterations: the IPOPT iterations of all the solves.

    >>> from judo.problems._runner import Row
    >>> Row("p", 1.0, 1.0, 0.0, 1e-6, 1e-8, True, "LOCALLY_SOLVED", 0.1, "PASS").passed
    True
    """

    name: str
    optimum: float
    objective: float
    error: float
    tolerance: float
    accuracy: float
    met: bool | None
    status: str
    seconds: float
    verdict: str
    message: str = ""
    iterations: int = 0  # IPOPT iterations over every solve of the refinement

    @property
    def passed(self) -> bool:
        """Whether the verdict is PASS.

        >>> from judo.problems._runner import Row
        >>> Row("p", 1.0, 2.0, 1.0, 1e-6, 1e-8, True, "LOCALLY_SOLVED", 0.1,
        ...     "FALSE CERTIFICATE").passed
        False
        """
        return self.verdict == "PASS"


def _verdict(status: str, met: bool | None, error: float, tolerance: float) -> str:
    certified = status == "LOCALLY_SOLVED" and met is True
    if not certified:
        return "FAIL"
    # A nan error (no objective) under a certificate is as false as a wrong one.
    return "PASS" if error <= 10 * tolerance else "FALSE CERTIFICATE"


def optimizer_options(
    problem: LibraryProblem,
    points: str | None = None,
    degree: int | None = None,
    intervals: int | None = None,
    scaling: bool | None = None,
    max_wall_time: float | None = None,
) -> dict[str, Any]:
    """The ``interesso.Optimizer`` options of a run: the problem's tolerance and options, then
    the points (the solver's own family, RadauIIA, and degree 4 by default), degree, first
    mesh, scaling and a wall-time limit per NLP solve asked for.

    >>> from judo.problems._runner import optimizer_options
    >>> from judo.problems import problem
    >>> optimizer_options(problem("lqr_scalar"), "gauss", 3, 10)
    {'tolerance': 1e-06, 'points': Gauss(3), 'intervals': 10}
    >>> optimizer_options(problem("lqr_scalar"), degree=3, scaling=False)
    {'tolerance': 1e-06, 'points': RadauIIA(3), 'scaling': False}
    """
    from judo import interesso

    options: dict[str, Any] = {"tolerance": problem.tolerance, **problem.options}
    if points is not None or degree is not None:
        family: Callable[[int], interesso.Points] = {
            "radauiia": interesso.RadauIIA,
            "radau": interesso.Radau,
            "lobatto": interesso.Lobatto,
            "gauss": interesso.Gauss,
        }[points or "radauiia"]
        options["points"] = family(4 if degree is None else degree)
    if intervals is not None:
        options["intervals"] = intervals
    if scaling is not None:
        options["scaling"] = scaling
    if max_wall_time is not None:
        options["solver_options"] = {
            **options.get("solver_options", {}),
            "max_wall_time": float(max_wall_time),
        }
    return options


def solve_row(
    problem: LibraryProblem,
    points: str | None = None,
    degree: int | None = None,
    intervals: int | None = None,
    scaling: bool | None = None,
    max_wall_time: float | None = None,
) -> Row:
    """Build a fresh model of ``problem``, solve it with ``interesso.Optimizer`` and judge it.

    Never raises for the problem's sake: an exception gives an ERROR row.

    >>> from judo.problems._runner import solve_row
    >>> from judo.problems import problem
    >>> row = solve_row(problem("min_energy_double_integrator"), "lobatto", 3, 10)
    >>> row.verdict, round(row.objective, 6)
    ('PASS', 12.0)
    """
    from judo import interesso

    start = time.perf_counter()
    try:
        options = optimizer_options(problem, points, degree, intervals, scaling, max_wall_time)
        dop = problem.build(interesso.Optimizer(**options))
        dop.optimize()
        status = dop.termination_status().name
        summary = dop.summary()
        try:
            objective = float(dop.objective_value())
        except Exception:  # no primal solution: judge it as a missing objective
            objective = math.nan
        accuracy = summary.accuracy
        max_error = math.nan if accuracy is None else float(accuracy.max_error)
        met = None if accuracy is None else accuracy.met
        iterations = int(summary.iterations)
    except Exception as error:  # noqa: BLE001  (one problem's failure must not stop the run)
        text = f"{type(error).__name__}: {error}".splitlines()[0][:200]
        return Row(
            problem.name,
            problem.optimum,
            math.nan,
            math.nan,
            problem.tolerance,
            math.nan,
            None,
            "ERROR",
            time.perf_counter() - start,
            "ERROR",
            text,
        )
    relative = problem.relative_error(objective) if math.isfinite(objective) else math.nan
    return Row(
        problem.name,
        problem.optimum,
        objective,
        relative,
        problem.tolerance,
        max_error,
        met,
        status,
        time.perf_counter() - start,
        _verdict(status, met, relative, problem.tolerance),
        iterations=iterations,
    )


def select(
    problems: Iterable[LibraryProblem],
    fast: bool = False,
    held_out: bool = False,
    tuning: bool = False,
    only: Sequence[str] | None = None,
) -> list[LibraryProblem]:
    """The problems of a run: ``fast`` ones only, the ``held_out`` or the ``tuning`` set (the
    others), or the named ones (``only``, in their library order; an unknown name is an error).

    >>> from judo.problems._runner import select
    >>> from judo.problems import PROBLEMS
    >>> [p.name for p in select(PROBLEMS, only=["dido", "lqr_scalar"])]
    ['lqr_scalar', 'dido']
    >>> all(p.held_out for p in select(PROBLEMS, held_out=True))
    True
    """
    problems = list(problems)
    if only:
        unknown = set(only) - {p.name for p in problems}
        if unknown:
            raise KeyError(f"no library problem {sorted(unknown)}")
        problems = [p for p in problems if p.name in set(only)]
    if fast:
        problems = [p for p in problems if p.fast]
    if held_out:
        problems = [p for p in problems if p.held_out]
    if tuning:
        problems = [p for p in problems if not p.held_out]
    return problems


def _number(value: float, spec: str) -> str:
    return (
        "-"
        if value is None or (isinstance(value, float) and math.isnan(value))
        else format(value, spec)
    )


def format_table(rows: Sequence[Row]) -> str:
    """One line per row, then the totals.

    >>> from judo.problems._runner import Row, format_table
    >>> print(format_table([Row("p", 1.0, 1.0, 0.0, 1e-6, 1e-8, True, "LOCALLY_SOLVED", 0.1,
    ...                         "PASS")]))  # doctest: +NORMALIZE_WHITESPACE
    problem  optimum  objective  rel.error  accuracy  met  status  NLP it  time  verdict
    p  1  1  0.0e+00  1.0e-08  yes  LOCALLY_SOLVED  0  0.1s  PASS
    1 problems: 1 PASS, 0 FAIL, 0 FALSE CERTIFICATE, 0 ERROR in 0.1 s
    """
    header = (
        "problem",
        "optimum",
        "objective",
        "rel.error",
        "accuracy",
        "met",
        "status",
        "NLP it",
        "time",
        "verdict",
    )
    lines = [header]
    for row in rows:
        met = {True: "yes", False: "no", None: "-"}[row.met]
        verdict = row.verdict + (f" ({row.message})" if row.message else "")
        lines.append(
            (
                row.name,
                _number(row.optimum, ".10g"),
                _number(row.objective, ".10g"),
                _number(row.error, ".1e"),
                _number(row.accuracy, ".1e"),
                met,
                row.status,
                str(row.iterations),
                f"{row.seconds:.1f}s",
                verdict,
            )
        )
    widths = [max(len(line[i]) for line in lines) for i in range(len(header) - 1)]
    text = [
        "  ".join(cell.ljust(width) for cell, width in zip(line, widths)) + "  " + line[-1]
        for line in lines
    ]
    counts = ", ".join(f"{sum(r.verdict == v for r in rows)} {v}" for v in VERDICTS)
    total = sum(row.seconds for row in rows)
    text.append(f"{len(rows)} problems: {counts} in {total:.1f} s")
    return "\n".join(line.rstrip() for line in text)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m judo.problems",
        description="Solve the conformance library with interesso and judge each answer.",
    )
    parser.add_argument("--fast", action="store_true", help="only the problems marked fast")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--held-out", action="store_true", help="only the held-out problems")
    group.add_argument("--tuning", action="store_true", help="only the not held-out problems")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="only these problems")
    parser.add_argument(
        "--points", choices=POINTS, help="collocation points (default radauiia, the solver's)"
    )
    parser.add_argument("--unscaled", action="store_true", help="solve with scaling=False")
    parser.add_argument(
        "--max-wall-time",
        type=float,
        metavar="SECONDS",
        help="IPOPT's wall-time limit per NLP solve",
    )
    parser.add_argument("--degree", type=int, help="the points' degree (default 4)")
    parser.add_argument("--intervals", type=int, help="intervals of the first mesh")
    parser.add_argument(
        "--random",
        type=int,
        metavar="N",
        help="instead of the library, N instances of judo.problems.random's families",
    )
    parser.add_argument("--seed", type=int, default=0, help="the seed of --random (default 0)")
    parser.add_argument(
        "--units",
        action="store_true",
        help="with --random, solve each instance again in units 10^k, k = -3..3",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the library from the command line; 0 when every row passes, else 1.

    With ``--random N`` it solves N random instances instead
    (:func:`judo.problems.random._runner.main`).

    >>> from judo.problems._runner import main
    >>> main(["--only", "lqr_scalar"])  # doctest: +ELLIPSIS
    problem ...
    lqr_scalar ... PASS
    1 problems: 1 PASS, 0 FAIL, 0 FALSE CERTIFICATE, 0 ERROR in ...
    0
    """
    from judo.problems import PROBLEMS

    arguments = _parser().parse_args(argv)
    if arguments.random is not None:
        from judo.problems.random import _runner as random_runner

        return random_runner.main(
            arguments.random, arguments.seed, arguments.units, arguments.max_wall_time
        )
    problems = select(
        PROBLEMS, arguments.fast, arguments.held_out, arguments.tuning, arguments.only
    )
    rows = []
    for problem in problems:
        rows.append(
            solve_row(
                problem,
                arguments.points,
                arguments.degree,
                arguments.intervals,
                False if arguments.unscaled else None,
                arguments.max_wall_time,
            )
        )
        row = rows[-1]
        # One progress line per problem on stderr: a full run takes minutes.
        print(
            f"{row.name}: {row.verdict}, {row.status}, error {row.error:.1e}, "
            f"{row.iterations} iterations, {row.seconds:.1f} s",
            file=sys.stderr,
            flush=True,
        )
    print(format_table(rows))
    false = [row.name for row in rows if row.verdict == "FALSE CERTIFICATE"]
    if false:
        print(f"FALSE CERTIFICATE (solved, tolerance met, objective wrong): {', '.join(false)}")
    return 0 if all(row.passed for row in rows) else 1
