"""The CPU time of the default solve split by what it does, per problem: the transcriptions,
the derivative functions judo gives IPOPT (``derivative_options``), CasADi's ``nlpsol``
creation, IPOPT's solves, the read-back and accuracy assessment, and the rest (refinement
decisions, the model build). Medians of repeated solves in one process, after one untimed
solve of each problem (imports and caches).

    PYTHONPATH=src python benchmarks/build_cost.py                        # the five problems
    PYTHONPATH=src python benchmarks/build_cost.py brachistochrone cart_pole --repeats 9
    PYTHONPATH=src python benchmarks/build_cost.py --check      # the certificate's check alone

With ``--check`` the parts are those of the check on halved meshes alone (the time within
``Check.after``, its ``total``), beside the whole solve's CPU (``solve ms``).

CPU times (``time.process_time()``), the steadier figure on a shared machine; to compare two
checkouts, run them one after the other, in turns. The measured figures are in
benchmarks/README.md (issue 28, "per-mesh fixed costs").
"""

from __future__ import annotations

import argparse
import collections
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from judo import interesso
from judo.interesso.refinement import check as checks
from judo.interesso.solvers import ipopt, nlpsol
from judo.interesso.solving import _readout, meshsolve

sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import PROBLEMS, chosen  # noqa: E402

PARTS = ("transcribe", "derivatives", "nlpsol create", "IPOPT", "read and assess", "rest")


def _timed(
    spent: collections.Counter, key: str, function: Callable[..., Any], gate: list[bool]
) -> Any:
    """``function`` adding its CPU time to ``spent[key]`` while ``gate[0]`` holds."""

    def timed(*args: Any, **kwargs: Any) -> Any:
        if not gate[0]:
            return function(*args, **kwargs)
        started = time.process_time()
        try:
            return function(*args, **kwargs)
        finally:
            spent[key] += time.process_time() - started

    return timed


def _within(spent: collections.Counter, after: Callable[..., Any], gate: list[bool]) -> Any:
    """The check's ``after``, its CPU time added to ``spent["check"]``, the ``gate`` open in it."""

    def timed(*args: Any, **kwargs: Any) -> Any:
        gate[0], started = True, time.process_time()
        try:
            return after(*args, **kwargs)
        finally:
            gate[0] = False
            spent["check"] += time.process_time() - started

    return timed


def split(name: str, repeats: int, check: bool = False) -> dict[str, float]:
    """The median CPU milliseconds of each of :data:`PARTS` over ``repeats`` default solves of
    the harness problem ``name``, and of the whole (``"total"``); with ``check``, of the parts
    within the certificate's check alone (``"total"`` its own, ``"solve"`` the whole's)."""
    spent: collections.Counter = collections.Counter()
    gate = [not check]  # timing on: always, or within the check
    patched = [
        (meshsolve, "transcribe", "transcribe"),
        (ipopt, "derivative_options", "derivatives"),
        (_readout, "_read", "read and assess"),
        (meshsolve, "solve_nlp", "solve_nlp"),
        (nlpsol.CasadiNlpsol, "create", "nlpsol create"),
    ]
    originals = [(owner, attribute, getattr(owner, attribute)) for owner, attribute, _ in patched]
    for owner, attribute, key in patched:
        setattr(owner, attribute, _timed(spent, key, getattr(owner, attribute), gate))
    if check:
        originals.append((checks.Check, "after", checks.Check.after))
        checks.Check.after = _within(spent, checks.Check.after, gate)  # type: ignore[method-assign]
    rows: dict[str, list[float]] = {part: [] for part in (*PARTS, "total", "solve")}
    try:
        for _ in range(repeats):
            spent.clear()
            started = time.process_time()
            PROBLEMS[name].judo_build(interesso.Optimizer()).optimize()
            solve = time.process_time() - started
            total = spent["check"] if check else solve
            parts = {key: spent[key] for key in ("transcribe", "derivatives", "nlpsol create")}
            parts["IPOPT"] = spent["solve_nlp"] - parts["derivatives"] - parts["nlpsol create"]
            parts["read and assess"] = spent["read and assess"]
            parts["rest"] = total - sum(parts.values())
            for part, value in {**parts, "total": total, "solve": solve}.items():
                rows[part].append(1000 * value)
    finally:
        for owner, attribute, original in originals:
            setattr(owner, attribute, original)
    return {part: statistics.median(values) for part, values in rows.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", help=f"of {', '.join(PROBLEMS)} (the five)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--check", action="store_true", help="the check on halved meshes alone")
    arguments = parser.parse_args()
    names = chosen(parser, arguments.problems)
    for name in names:  # untimed: imports and the compile caches
        PROBLEMS[name].judo_build(interesso.Optimizer()).optimize()
    first = "solve ms | check ms" if arguments.check else "total ms"
    print(f"| problem | {first} | " + " | ".join(PARTS) + " |")
    print("|---|---:|" + "---:|" * (len(PARTS) + arguments.check))
    for name in names:
        medians = split(name, arguments.repeats, arguments.check)
        cells = " | ".join(f"{medians[part]:.1f}" for part in PARTS)
        solve = f"{medians['solve']:.1f} | " if arguments.check else ""
        print(f"| {name} | {solve}{medians['total']:.1f} | {cells} |")


if __name__ == "__main__":
    main()
