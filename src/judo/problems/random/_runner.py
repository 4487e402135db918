"""Solve random instances with interesso and judge each against its known optimum.

The verdicts are the library's (:mod:`judo.problems._runner`): PASS, FAIL (an honest
failure: not LOCALLY_SOLVED, or the tolerance not met), FALSE CERTIFICATE (LOCALLY_SOLVED,
the tolerance met, the objective off by more than 10 tolerances relative to
``max(1, |J*|)``) and ERROR (an exception).

>>> from judo.problems.random import draw
>>> from judo.problems.random._runner import solve_instance
>>> solve_instance(draw("min_energy", 0)).verdict
'PASS'
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from judo.problems._runner import VERDICTS, Row, solve_row
from judo.problems.random import FAMILIES, RandomInstance, draw_many

__all__ = [
    "Outcome",
    "solve_instance",
    "run",
    "cause",
    "format_rows",
    "format_totals",
    "main",
    "UNIT_EXPONENTS",
]

UNIT_EXPONENTS = (-3, -2, -1, 1, 2, 3)  # the units of the --units run (0 is the instance)


@dataclass(frozen=True)
class Outcome:
    """An instance, its row, and the rows of the same instance in other units.

    >>> from judo.problems.random import draw
    >>> from judo.problems.random._runner import Outcome, solve_instance
    >>> instance = draw("scalar_lq", 0)
    >>> Outcome(instance, solve_instance(instance)).verdict_changes
    []
    """

    instance: RandomInstance
    row: Row
    scaled: dict[int, Row] = field(default_factory=dict)

    @property
    def verdict_changes(self) -> list[str]:
        """``"10^k: VERDICT (cause)"`` for each unit whose verdict differs from the instance's.

        >>> from judo.problems.random import draw
        >>> from judo.problems.random._runner import Outcome, solve_instance
        >>> Outcome(draw("min_energy", 0), solve_instance(draw("min_energy", 0))).verdict_changes
        []
        """
        return [
            f"10^{k}: {row.verdict}" + (f" ({cause(row)})" if row.verdict == "FAIL" else "")
            for k, row in self.scaled.items()
            if row.verdict != self.row.verdict
        ]


def solve_instance(instance: RandomInstance, max_wall_time: float | None = None) -> Row:
    """Build, solve and judge one instance with the library's :func:`solve_row`.

    >>> from judo.problems.random import draw
    >>> from judo.problems.random._runner import solve_instance
    >>> solve_instance(draw("scalar_lq", 1), max_wall_time=10.0).status
    'LOCALLY_SOLVED'
    """
    return solve_row(instance.problem(), max_wall_time=max_wall_time)


def cause(row: Row) -> str:
    """Why a row did not pass: its verdict, with the termination status or the unmet tolerance.

    >>> from judo.problems._runner import Row
    >>> from judo.problems.random._runner import cause
    >>> cause(Row("p", 1.0, 1.1, 0.1, 1e-6, 1e-3, False, "LOCALLY_SOLVED", 0.1, "FAIL"))
    'tolerance not met'
    """
    if row.verdict != "FAIL":
        return row.verdict
    if row.status != "LOCALLY_SOLVED":
        return row.status
    return "tolerance not met" if row.met is False else "accuracy not assessed"


def run(
    instances: Sequence[RandomInstance],
    max_wall_time: float | None = None,
    units: bool = False,
    progress: bool = False,
) -> list[Outcome]:
    """Solve every instance (and with ``units`` each again with its time and states in units
    10^k, k in :data:`UNIT_EXPONENTS`); with ``progress``, a line per instance on stderr.

    >>> from judo.problems.random import draw
    >>> from judo.problems.random._runner import run
    >>> [outcome.row.verdict for outcome in run([draw("min_energy", 0)], units=True)]
    ['PASS']
    """
    outcomes = []
    for instance in instances:
        row = solve_instance(instance, max_wall_time)
        scaled = (
            {k: solve_instance(instance.scaled(k), max_wall_time) for k in UNIT_EXPONENTS}
            if units
            else {}
        )
        outcomes.append(Outcome(instance, row, scaled))
        if progress:
            changes = outcomes[-1].verdict_changes
            print(
                f"{instance.name}: {row.verdict}, {row.status}, error {row.error:.1e}, "
                f"{row.seconds:.1f} s" + (f"; units: {', '.join(changes)}" if changes else ""),
                file=sys.stderr,
                flush=True,
            )
    return outcomes


def _number(value: float, spec: str) -> str:
    return "-" if value != value else format(value, spec)  # nan is the only value != itself


def format_rows(outcomes: Sequence[Outcome]) -> str:
    """One line per instance: family, parameters, optimum, objective, error, accuracy,
    status, verdict, seconds (and the unit runs whose verdict changed).

    >>> from judo.problems.random import draw
    >>> from judo.problems.random._runner import format_rows, run
    >>> print(format_rows(run([draw("min_energy", 0)])))  # doctest: +ELLIPSIS
    family      instance ...  verdict  time
    min_energy  x0=... PASS ...
    """
    header = (
        "family", "instance", "optimum", "objective", "rel.error", "accuracy", "status",
        "verdict", "time",
    )  # fmt: skip
    lines = [header]
    for outcome in outcomes:
        row = outcome.row
        verdict = row.verdict + (f" ({row.message})" if row.message else "")
        changes = outcome.verdict_changes
        if outcome.scaled:
            verdict += f"; units: {', '.join(changes)}" if changes else "; units: same"
        lines.append(
            (
                outcome.instance.family,
                outcome.instance.describe(),
                _number(row.optimum, ".10g"),
                _number(row.objective, ".10g"),
                _number(row.error, ".1e"),
                _number(row.accuracy, ".1e"),
                row.status,
                verdict,
                f"{row.seconds:.1f}s",
            )
        )
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    return "\n".join(
        "  ".join(cell.ljust(width) for cell, width in zip(line, widths)).rstrip() for line in lines
    )


def _failures(rows: Sequence[Row]) -> str:
    causes: dict[str, int] = {}
    for row in rows:
        if row.verdict == "FAIL":
            causes[cause(row)] = causes.get(cause(row), 0) + 1
    return ", ".join(f"{count} {name}" for name, count in sorted(causes.items())) or "-"


def format_totals(outcomes: Sequence[Outcome]) -> str:
    """The totals by family as a markdown table: instances, met (PASS), honest failures by
    cause, false certificates, errors, seconds; with unit runs, how many changed verdict.

    >>> from judo.problems.random import draw
    >>> from judo.problems.random._runner import format_totals, run
    >>> print(format_totals(run([draw("min_energy", 0)])))  # doctest: +ELLIPSIS
    | family | instances | met | honest failures (cause) | false certificates | errors | s |
    |---|---|---|---|---|---|---|
    | min_energy | 1 | 1 | - | 0 | 0 | ... |
    | all | 1 | 1 | - | 0 | 0 | ... |
    """
    units = any(outcome.scaled for outcome in outcomes)
    header = (
        "| family | instances | met | honest failures (cause) | false certificates | errors | s |"
    )
    rule = "|---|---|---|---|---|---|---|"
    if units:
        header += " units: verdict changed | units: false certificates |"
        rule += "---|---|"
    lines = [header, rule]
    groups = [name for name in FAMILIES if any(o.instance.family == name for o in outcomes)]
    for name in [*groups, "all"]:
        chosen = [o for o in outcomes if name == "all" or o.instance.family == name]
        rows = [o.row for o in chosen]
        count = {verdict: sum(row.verdict == verdict for row in rows) for verdict in VERDICTS}
        line = (
            f"| {name} | {len(rows)} | {count['PASS']} | {_failures(rows)} | "
            f"{count['FALSE CERTIFICATE']} | {count['ERROR']} | "
            f"{sum(row.seconds for row in rows):.1f} |"
        )
        if units:
            changed = sum(bool(o.verdict_changes) for o in chosen)
            false = sum(
                row.verdict == "FALSE CERTIFICATE" for o in chosen for row in o.scaled.values()
            )
            line += f" {changed} | {false} |"
        lines.append(line)
    return "\n".join(lines)


def main(count: int, seed: int = 0, units: bool = False, max_wall_time: float | None = None) -> int:
    """``python -m judo.problems --random N --seed S [--units]``: the rows, the totals and
    the false certificates; 0 when there is no false certificate and no error, else 1.

    >>> from judo.problems.random._runner import main
    >>> main(1, seed=0)  # doctest: +ELLIPSIS
    family ...
    speed_limited_min_time ...
    | all | 1 | ...
    """
    start = time.perf_counter()
    outcomes = run(draw_many(count, seed), max_wall_time, units, progress=True)
    print(format_rows(outcomes))
    print()
    print(format_totals(outcomes))
    print(f"\n{count} instances from seed {seed} in {time.perf_counter() - start:.1f} s")
    bad = [
        (row.verdict, o.instance.name + ("" if k is None else f" in units 10^{k}"), o.instance)
        for o in outcomes
        for k, row in [(None, o.row), *o.scaled.items()]
        if row.verdict in ("FALSE CERTIFICATE", "ERROR")
    ]
    for verdict, name, instance in bad:
        print(f"{verdict}: {name}: {instance.describe()}")
    return 1 if bad else 0
