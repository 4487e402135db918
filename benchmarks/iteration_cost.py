"""What an IPOPT iteration costs in judo's default solve and in the expert's hand-written one,
in CPU time (the figure on a shared machine, where wall time is up to twice it): per NLP solve,
its variables, iterations, the CPU of the solve (judo's: the whole solve_nlp call, creating the
solver included; the expert's: IPOPT's ``t_proc_total``), of the NLP function evaluations
(CasADi's own ``t_proc`` timers) and of the rest (IPOPT and MUMPS, and judo's solver
creation), per iteration; then what is outside the solves (judo's transcriptions, read-backs
and checks; the expert's model and Opti's creation of the solver).

    PYTHONPATH=src python benchmarks/iteration_cost.py                      # shuttle, cart-pole
    PYTHONPATH=src python benchmarks/iteration_cost.py space_shuttle --repeats 5

The expert's solves are the smallest meshes of its side-by-side (Hermite-Simpson: the shuttle
on 33 intervals, the cart-pole on 41). Medians over the repeats, each in this one process
after an untimed solve of each (issue 28, item 1).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from judo import interesso

sys.path.insert(0, str(Path(__file__).resolve().parent))

import profile as timing  # noqa: E402  (benchmarks/profile.py, not the standard library's)

from factorizations import EXPERT  # noqa: E402
from problems import PROBLEMS  # noqa: E402

EVALUATIONS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l", "nlp_grad")
#: The expert's method and intervals per problem (its side_by_side.py's fastest).
EXPERT_MESHES = {"space_shuttle": ("hs", 33), "cart_pole": ("hs", 41)}


def evaluations(stats: dict[str, Any]) -> float:
    """The CPU seconds of the NLP function evaluations in a CasADi solver's ``stats``.

    >>> evaluations({"t_proc_nlp_f": 0.5, "t_proc_nlp_jac_g": 0.25, "t_wall_nlp_f": 9.0})
    0.75
    """
    return sum(float(stats.get(f"t_proc_{key}", 0.0)) for key in EVALUATIONS)


def _solve(nlp: Any, result: Any, cpu: float) -> dict[str, float]:
    """A judo NLP solve as :func:`profile.recording` gives it here: ``variables``,
    ``iterations``, ``cpu`` (the whole solve_nlp call) and ``evaluations``."""
    stats = result.stats or {}  # the solve's own (CasADi's stats after it)
    return dict(
        variables=nlp.z.numel(), iterations=result.iterations, cpu=cpu,
        evaluations=evaluations(stats),
    )  # fmt: skip


def judo_run(name: str) -> tuple[float, list[dict[str, float]]]:
    """One default solve of problem ``name``: its CPU seconds and its NLP solves."""
    with timing.recording(_solve) as solves:
        cpu = time.process_time()
        PROBLEMS[name].judo_build(interesso.Optimizer()).optimize()
        cpu = time.process_time() - cpu
    return cpu, solves


def expert_run(name: str) -> tuple[float, list[dict[str, float]]]:
    """The expert's solve of problem ``name`` (EXPERT_MESHES): its CPU seconds, model and
    solver creation included, and its one NLP solve."""
    spec = importlib.util.spec_from_file_location("expert_peers", EXPERT)
    if spec is None or spec.loader is None:
        raise FileNotFoundError(f"the expert's code is not at {EXPERT}")
    peers = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(peers)
    method, intervals = EXPERT_MESHES[name]
    cpu = time.process_time()
    opti, _, _ = peers.build(name, method, intervals)
    with contextlib.suppress(RuntimeError):  # not converged: the counts still tell
        opti.solve()
    cpu = time.process_time() - cpu
    stats = opti.stats()
    solve = float(stats["t_proc_total"])
    row = dict(variables=opti.nx, iterations=stats["iter_count"], cpu=solve)
    return cpu, [{**row, "evaluations": evaluations(stats)}]


def median_rows(runs: list[tuple[float, list[dict[str, float]]]]) -> tuple[float, list[dict]]:
    """The median total and, solve by solve, the median of each figure (over the runs with
    the first run's number of solves)."""
    same = [solves for _, solves in runs if len(solves) == len(runs[0][1])]
    rows = [
        {key: statistics.median(solves[i][key] for solves in same) for key in same[0][i]}
        for i in range(len(same[0]))
    ]
    return statistics.median(total for total, _ in runs), rows


def report(tool: str, total: float, rows: list[dict]) -> None:
    """The table lines of one tool's solve of a problem."""
    for row in rows:
        rest, its = row["cpu"] - row["evaluations"], max(row["iterations"], 1)
        print(
            f"| {tool} | {row['variables']:.0f} | {row['iterations']:.0f} | {row['cpu']:.4f} "
            f"| {row['evaluations']:.4f} | {rest:.4f} | {1000 * row['evaluations'] / its:.2f} "
            f"| {1000 * rest / its:.2f} |"
        )
    outside = total - sum(row["cpu"] for row in rows)
    print(f"| {tool}: all {total:.3f} s, outside the solves {outside:.3f} s | | | | | | | |")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", default=list(EXPERT_MESHES))
    parser.add_argument("--repeats", type=int, default=3)
    arguments = parser.parse_args(argv)
    for name in arguments.problems:
        judo_run(name), expert_run(name)  # untimed: imports, caches, IPOPT and MUMPS loaded
        judo, expert = [], []
        for _ in range(arguments.repeats):  # interleaved
            judo.append(judo_run(name))
            expert.append(expert_run(name))
        print(f"\n{name} (CPU s, medians of {arguments.repeats})\n")
        print("| tool | variables | iterations | solve | evaluations | IPOPT and MUMPS "
              "| evaluations ms/it | IPOPT and MUMPS ms/it |")  # fmt: skip
        print("|---|---:|---:|---:|---:|---:|---:|---:|")
        report("judo", *median_rows(judo))
        report(f"expert {'-'.join(map(str, EXPERT_MESHES[name]))}", *median_rows(expert))


if __name__ == "__main__":
    main()
