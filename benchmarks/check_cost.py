"""What the certificate's checks cost: every library problem solved with the defaults, with and
without the check on halved meshes (``Optimizer(check=False)`` also skips the Hamiltonian's),
interleaved in one process, the median of the repeats.

Prints one markdown row per problem (verdicts, NLP iterations and seconds with the checks and
without, their ratio, and the seconds the Hamiltonian's measure took within the solve with the
checks: :func:`judo.interesso.assessment.hamiltonian.deviations`, timed in place) and the
totals; the verdicts are the library's (PASS, FAIL, FALSE CERTIFICATE, ERROR).

    PYTHONPATH=src python benchmarks/check_cost.py [--repeat R] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from judo.problems import PROBLEMS
from judo.problems._runner import _verdict, optimizer_options


class Timed:
    """A function that counts the wall time spent in it (here: the Hamiltonian's measure).

    >>> timed = Timed(abs)
    >>> timed(-2), timed.seconds >= 0.0
    (2, True)
    """

    def __init__(self, function) -> None:  # noqa: ANN001
        self.function = function
        self.seconds = 0.0

    def __call__(self, *arguments):  # noqa: ANN002, ANN204
        start = time.perf_counter()
        try:
            return self.function(*arguments)
        finally:
            self.seconds += time.perf_counter() - start


def solve(problem, check: bool) -> tuple[str, int, float]:
    """The verdict, NLP iterations and wall time of one default solve."""
    from judo import interesso

    options = {**optimizer_options(problem, max_wall_time=60.0), "check": check}
    start = time.perf_counter()
    dop = problem.build(interesso.Optimizer(**options))
    dop.optimize()
    elapsed = time.perf_counter() - start
    summary = dop.summary()
    accuracy = summary.accuracy
    relative = problem.relative_error(float(dop.objective_value()))
    met = None if accuracy is None else accuracy.met
    verdict = _verdict(dop.termination_status().name, met, relative, problem.tolerance)
    return verdict, int(summary.iterations), elapsed


def main(argv: list[str] | None = None) -> int:
    """Run the comparison; 0 unless a false certificate appears with the checks."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1, help="solves of each setting (1)")
    parser.add_argument("--only", nargs="*", default=None, help="problems by name")
    arguments = parser.parse_args(argv)
    problems = [p for p in PROBLEMS if arguments.only is None or p.name in arguments.only]
    from judo.interesso.refinement import check as checks

    hamiltonian = Timed(checks.deviations)
    checks.deviations = hamiltonian
    print("| problem | with checks | it | s | without | it | s | time ratio | H s |")
    print("|---|---|---:|---:|---|---:|---:|---:|---:|")
    totals = {True: [0, 0.0], False: [0, 0.0]}
    false = 0
    spent = 0.0
    for problem in problems:
        runs: dict[bool, list[tuple[str, int, float]]] = {True: [], False: []}
        measured = []
        for _ in range(arguments.repeat):
            for check in (True, False):
                before = hamiltonian.seconds
                runs[check].append(solve(problem, check))
                measured.append(hamiltonian.seconds - before)
        row = []
        for check in (True, False):
            verdict, iterations, _ = runs[check][-1]
            seconds = statistics.median(r[2] for r in runs[check])
            totals[check][0] += iterations
            totals[check][1] += seconds
            false += check and verdict == "FALSE CERTIFICATE"
            row.append((verdict, iterations, seconds))
        (v1, i1, s1), (v0, i0, s0) = row
        inside = statistics.median(measured[::2])
        spent += inside
        print(
            f"| {problem.name} | {v1} | {i1} | {s1:.2f} | {v0} | {i0} | {s0:.2f} | {s1 / s0:.2f} "
            f"| {inside:.3f} |"
        )
        sys.stdout.flush()
    (i1, s1), (i0, s0) = totals[True], totals[False]
    print(f"| all | | {i1} | {s1:.1f} | | {i0} | {s0:.1f} | {s1 / s0:.2f} | {spent:.2f} |")
    return 1 if false else 0


if __name__ == "__main__":
    sys.exit(main())
