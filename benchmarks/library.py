"""Sweep the conformance library over interesso's points, degrees and first meshes.

Every problem of ``judo.problems`` (or those named) is solved with RadauIIA, Radau, Lobatto and
Gauss points of degrees 3 and 4 on first meshes of 10, 20 and 50 intervals (24 solves each; the
problem's tolerance and options as in ``python -m judo.problems``, each NLP solve limited to 60 s
of wall time). One line is printed per
solve as it ends, then two tables: the FALSE CERTIFICATES (LOCALLY_SOLVED, tolerance met, the
objective more than 10 tolerances off: the solver's worst defect) and the honest failures
(FAIL or ERROR: the solver says it did not make it), and the totals per configuration.

    PYTHONPATH=src python benchmarks/library.py [--only NAME ...] [--fast] [--held-out]

It takes long on the whole library (hours on 2 cores); ``--only`` runs a part.
"""

from __future__ import annotations

import argparse
import itertools
import sys
from collections import Counter

from judo.problems import PROBLEMS
from judo.problems._runner import Row, format_table, select, solve_row

POINTS = ("radauiia", "radau", "lobatto", "gauss")
DEGREES = (3, 4)
INTERVALS = (10, 20, 50)


def sweep(problems: list, progress: bool = True) -> list[tuple[str, Row]]:
    """Every (configuration, row) of the problems over the sweep, in order."""
    results = []
    for problem, (points, degree, intervals) in itertools.product(
        problems, itertools.product(POINTS, DEGREES, INTERVALS)
    ):
        config = f"{points}({degree}) x {intervals}"
        row = solve_row(problem, points, degree, intervals, max_wall_time=60.0)
        results.append((config, row))
        if progress:
            print(f"{row.name:28s} {config:16s} {row.verdict:18s} err {row.error:.1e} "
                  f"acc {row.accuracy:.1e} {row.status} {row.seconds:.1f}s", flush=True)
    return results


def report(results: list[tuple[str, Row]]) -> str:
    """The false certificates, the honest failures and the totals per configuration."""
    lines = []
    for title, verdicts in (("FALSE CERTIFICATES", {"FALSE CERTIFICATE"}),
                            ("honest failures", {"FAIL", "ERROR"})):  # fmt: skip
        chosen = [(config, row) for config, row in results if row.verdict in verdicts]
        lines.append(f"\n{title}: {len(chosen)} of {len(results)} solves")
        for config, row in chosen:
            lines.append(f"  {config:16s} " + format_table([row]).splitlines()[1])
    lines.append("\nPASS per configuration:")
    passes, totals = Counter(), Counter()
    for config, row in results:
        totals[config] += 1
        passes[config] += row.passed
    for config in totals:
        lines.append(f"  {config:16s} {passes[config]} / {totals[config]}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", metavar="NAME")
    parser.add_argument("--fast", action="store_true")
    parser.add_argument("--held-out", action="store_true")
    arguments = parser.parse_args(argv)
    problems = select(PROBLEMS, fast=arguments.fast, held_out=arguments.held_out,
                      only=arguments.only)  # fmt: skip
    results = sweep(problems)
    print(report(results))
    return 0 if all(row.passed for _, row in results) else 1


if __name__ == "__main__":
    sys.exit(main())
