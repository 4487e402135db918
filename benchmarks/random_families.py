"""Solve N instances of judo.problems.random's families and write the totals as markdown.

The instances are ``judo.problems.random.draw_many(N, seed)`` (spread over the families in
turn; the same seed gives the same instances), each solved with interesso's defaults and
judged with the library's verdicts (PASS, FAIL, FALSE CERTIFICATE, ERROR). One progress line
per instance goes to stderr; stdout gets the markdown: the totals by family (met, honest
failures by cause, false certificates, errors, seconds), then each false certificate and
error with its instance's parameters. With ``--units``, each instance is solved again with
its time and states in units 10^k, k in -3..3 (six more solves each).

    PYTHONPATH=src python benchmarks/random_families.py [N] [SEED] [--units] [--max-wall-time S]

N = 100 took 11 s on a shared 2-core machine (so N = 1000 about 2 minutes), seven times that
with --units.
"""

from __future__ import annotations

import argparse
import sys
import time

from judo.problems.random import draw_many
from judo.problems.random._runner import format_totals, run


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; 0 when there is no false certificate and no error, else 1."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("count", type=int, nargs="?", default=1000, help="instances (1000)")
    parser.add_argument("seed", type=int, nargs="?", default=0, help="the seed (0)")
    parser.add_argument("--units", action="store_true", help="also in units 10^k, k = -3..3")
    parser.add_argument("--max-wall-time", type=float, default=60.0, help="per NLP solve (60 s)")
    arguments = parser.parse_args(argv)

    start = time.perf_counter()
    outcomes = run(
        draw_many(arguments.count, arguments.seed),
        arguments.max_wall_time,
        arguments.units,
        progress=True,
    )
    elapsed = time.perf_counter() - start
    print(f"## {arguments.count} random instances, seed {arguments.seed}\n")
    print(format_totals(outcomes))
    print(f"\n{elapsed:.0f} s of wall time in all.\n")
    bad = [
        (o, k, row)
        for o in outcomes
        for k, row in [(0, o.row), *o.scaled.items()]
        if row.verdict in ("FALSE CERTIFICATE", "ERROR")
    ]
    if bad:
        print("| instance | units | verdict | optimum | objective | rel.error | parameters |")
        print("|---|---|---|---|---|---|---|")
    for outcome, k, row in bad:
        detail = row.message or f"{row.error:.1e}"
        print(
            f"| {outcome.instance.name} | 10^{k} | {row.verdict} | {row.optimum:.10g} | "
            f"{row.objective:.10g} | {detail} | {outcome.instance.describe()} |"
        )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
