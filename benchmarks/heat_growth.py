"""Many states with a bounded control: judo's default solve against hand-written collocation.

The problem is ``judo.problems.stiff.heat_bounded_boundary`` with 10, 30 and 100 states (the
boundary temperature the control, 0 <= u <= 1.5, on its upper bound from the start). Each
row runs in a fresh process, IPOPT and MUMPS loaded before the clock:

- ``expert``: Hermite-Simpson written as an expert writes it
  (``references/_heat_expert.py``: one SX Function mapped over the nodes, ``expand``,
  ``detect_simple_bounds``), on meshes graded into both layers, the smallest of
  ``--intervals`` whose objective is within 1e-6 (relative) of the converged value, the faster
  of two mesh families (``ends``: graded towards both ends; ``halved``: equal intervals, the
  end ones halved 12 times); the converged value is the expert's own on the finer of
  ``--converged`` (400 intervals, IPOPT tol 1e-10), of the family whose two ``--converged``
  meshes agree best, printed with their distance; the expert tries tol 1e-8 and 1e-10;
- ``judo``: ``interesso.Optimizer()`` with its defaults (tolerance 1e-6), each NLP solve
  capped at ``--wall`` seconds, the whole solve at ``--timeout``;
- ``fixed``: the per-iteration cost of judo's largest refined mesh solved as a fixed mesh,
  against a uniform RadauIIA(4) mesh with the same number of nodes (so the same variables),
  each solved to IPOPT's convergence, cold (``--iterations N`` caps IPOPT at N iterations; a
  capped solve ends at ITERATION_LIMIT, which the loop's rescue answers with more solves, on
  another point family or a finer mesh, so that a row would then mix meshes: with 8, the
  default until heat4, each row took 40 iterations, five solves of 8).

``--ipopt '{"mumps_scaling": 77}'`` adds IPOPT options to judo's rows (the default: none), to
measure an option's effect against the defaults (77, IPOPT's own choice of MUMPS' scaling:
judo without the row and column scaling it gives a phase of 8 states or more).

Times: ``t`` the wall time of the whole solve (model statements to solution), ``cpu`` the
process's CPU time over the same span (the machine is shared, so the CPU time is the steadier
figure), per iteration both divided by IPOPT's iterations.

    python benchmarks/heat_growth.py                      # 10, 30, 100 states: the table
    python benchmarks/heat_growth.py --states 30 --wall 60
    python benchmarks/heat_growth.py --states 30 --ipopt '{"mumps_scaling": 77}'
    python benchmarks/heat_growth.py --kkt 30 100 4 --ipopt '{"mumps_scaling": 77}'
    python benchmarks/heat_growth.py --barrier
    python benchmarks/heat_growth.py --scaling

``--barrier`` solves the many-state problems of ``references/_many_states.py`` (8 to 16 states,
bounded controls) and the heat problem with 10 and 30 states with judo's defaults and with
IPOPT's monotone barrier (``mu_strategy`` monotone: the defaults before the many-state rule),
one fresh process a row, and prints status, accuracy, iterations and times. ``--scaling``
solves the same with judo's defaults and with IPOPT's objective unscaled
(``obj_scaling_factor`` 1: the defaults before ``MANY_STATES_OBJECTIVE_SCALING``).

``--kkt STATES INTERVALS DEGREE`` solves fixed meshes only, cold, at IPOPT's default tol:
uniform and the expert's ``ends`` grading with the same variables (and both again with
``--ipopt``), each with its iterations, how many of them regularised the Hessian (IPOPT's
inertia correction) and the CPU time per iteration.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "references"))


def expert_row(states: int, intervals: int, mesh: str, tol: float) -> dict:
    """One expert Hermite-Simpson solve on the graded mesh ``mesh`` of ``intervals``, at
    IPOPT's ``tol``."""
    import _heat_expert as expert

    expert.warmup()
    cpu = time.process_time()
    row = expert.solve(states, intervals, mesh, tol=tol)
    row["cpu"] = time.process_time() - cpu
    row["tol"] = tol
    return row


def converged(states: int, meshes: list[int], timeout: float) -> tuple[float, float, str]:
    """The expert's converged value: of its two mesh families, the one whose two finest
    meshes (``meshes``) agree best; that value, their distance and the family."""
    best = None
    for family in ("ends", "halved"):
        coarse, fine = (in_process("expert", [states, n, family, 1e-10], timeout) for n in meshes)
        if coarse is None or fine is None:
            continue
        gap = abs(fine["objective"] - coarse["objective"])
        print(
            f"converged {states} states, {family}: {coarse['objective']:.12f}, "
            f"{fine['objective']:.12f}",
            flush=True,
        )
        if best is None or gap < best[1]:
            best = (fine["objective"], gap, family)
    if best is None:
        raise RuntimeError(f"no converged expert value for {states} states")
    return best


def cheapest(states: int, value: float, candidates: list[int], timeout: float) -> dict | None:
    """The expert's fastest solve (CPU) within 1e-6 of ``value`` over both mesh families and
    IPOPT's tol 1e-8 and 1e-10 (on this stiff problem tol 1e-8 leaves the objective up to
    8e-6 off on any mesh), each on the smallest of ``candidates`` intervals that reaches it."""
    found = []
    for family, tol in (("ends", 1e-8), ("halved", 1e-8), ("ends", 1e-10), ("halved", 1e-10)):
        for intervals in candidates:
            row = in_process("expert", [states, intervals, family, tol], timeout)
            if row is None:
                break
            error = abs(row["objective"] - value) / abs(value)
            print(f"expert {states} states, {family} {intervals}: {row}, error {error:.1e}")
            if row["status"] == "Solve_Succeeded" and error <= 1e-6:
                row["error"] = error
                found.append(row)
                break
    return min(found, key=lambda row: row["cpu"]) if found else None


def _outcome(summary: Any) -> dict:
    """A default solve's status, whether its tolerance is met, its accuracy, objective, NLP
    iterations and meshes, from its ``summary``."""
    accuracy = summary.accuracy
    return {
        "status": summary.status.name,
        "met": bool(accuracy is not None and accuracy.met),
        "accuracy": None if accuracy is None else float(accuracy.max_error),
        "objective": float(summary.objective),
        "iterations": int(summary.iterations),
        "meshes": len(summary.refinement),
    }


def judo_row(states: int, wall: float, ipopt: dict | None = None) -> dict:
    """judo's default solve, each NLP solve capped at ``wall`` seconds (``ipopt``: more IPOPT
    options)."""
    import _heat_expert as expert

    from judo import interesso
    from judo.problems.stiff import heat_bounded_boundary

    expert.warmup()
    start, cpu = time.perf_counter(), time.process_time()
    optimizer = interesso.Optimizer(solver_options={"max_wall_time": wall, **(ipopt or {})})
    dop = heat_bounded_boundary(optimizer, states=states)
    dop.optimize()
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    summary = dop.summary()
    largest = max(summary.refinement, key=lambda step: step.nodes)
    record = largest.meshes["t"]
    return {
        "states": states,
        **_outcome(summary),
        "final": summary.mesh.get("t", ""),
        "t": elapsed,
        "cpu": cpu,
        "largest": {
            "boundaries": [float(b) for b in record.boundaries],
            "degrees": list(record.degrees),
        },
    }


def fixed_row(
    states: int,
    boundaries: list[float],
    degrees: list[int],
    iterations: int,
    ipopt: dict | None = None,
) -> dict:
    """The time per IPOPT iteration on one fixed mesh (``degrees`` on ``boundaries`` in time;
    ``ipopt``: more IPOPT options)."""
    import _heat_expert as expert
    import numpy as np

    from judo import interesso
    from judo.interesso.mesh import Mesh
    from judo.problems.stiff import heat_bounded_boundary

    expert.warmup()
    edges = np.asarray(boundaries) / boundaries[-1]
    edges[0], edges[-1] = 0.0, 1.0
    mesh = Mesh(tuple(edges), tuple(degrees))
    options = {**({"max_iter": iterations} if iterations > 0 else {}), **(ipopt or {})}
    optimizer = interesso.Optimizer(mesh=mesh, tolerance=None, solver_options=options)
    dop = heat_bounded_boundary(optimizer, states=states)
    cpu = time.process_time()
    dop.optimize()
    cpu = time.process_time() - cpu
    summary = dop.summary()
    return {
        "nodes": int(sum(degrees)),
        "intervals": len(degrees),
        "degrees": f"{min(degrees)}-{max(degrees)}",
        "variables": int(summary.variables),
        "iterations": int(summary.iterations),
        "status": summary.status.name,
        "notes": len(summary.notes),
        "solve": float(summary.solve_time),
        "cpu": cpu,
    }


def kkt_row(
    states: int, intervals: int, degree: int, family: str, ipopt: dict | None = None
) -> dict:
    """One cold solve on a fixed mesh of ``intervals`` RadauIIA(``degree``) intervals, equal
    (``family`` "uniform") or the expert's graded ``family`` ("ends", "halved"): IPOPT's
    iterations, how many regularised the Hessian (a wrong inertia: ``lg(rg)`` in IPOPT's
    output, each correction one more factorisation), and the CPU time per iteration."""
    import tempfile

    import _heat_expert as expert

    from judo import interesso
    from judo.interesso.mesh import Mesh
    from judo.problems.stiff import heat_bounded_boundary

    expert.warmup()
    if family == "uniform":
        mesh = Mesh.uniform(intervals, degree)
    else:
        edges = expert.MESHES[family](intervals) / expert.HORIZON
        edges[0], edges[-1] = 0.0, 1.0
        mesh = Mesh(tuple(edges), (degree,) * (len(edges) - 1))
    with tempfile.TemporaryDirectory() as folder:
        log = Path(folder) / "ipopt.txt"
        options = {"output_file": str(log), "file_print_level": 5, **(ipopt or {})}
        optimizer = interesso.Optimizer(mesh=mesh, tolerance=None, solver_options=options)
        dop = heat_bounded_boundary(optimizer, states=states)
        cpu = time.process_time()
        dop.optimize()
        cpu = time.process_time() - cpu
        rows = [line.split() for line in log.read_text().splitlines()]
    iterations = [row for row in rows if len(row) >= 10 and row[0].rstrip("r").isdigit()]
    summary = dop.summary()
    return {
        "family": family,
        "intervals": mesh.intervals,
        "variables": int(summary.variables),
        "ipopt": ipopt or {},
        "iterations": int(summary.iterations),
        "regularised": sum(row[6] != "-" for row in iterations),
        "cpu": cpu,
        "cpu_per_iteration": cpu / max(int(summary.iterations), 1),
        "objective": float(summary.objective),
    }


# The many-state defaults before the adaptive barrier, and before the objective's scaling.
BARRIER_MONOTONE = {"mu_strategy": "monotone"}
UNSCALED = {"obj_scaling_factor": 1.0}


def barrier_row(name: str, size: int, ipopt: dict) -> dict:
    """judo's default solve of a many-state problem (``name``: one of
    ``_many_states.BUILDERS``, or ``"heat"`` with ``size`` states), with more IPOPT options
    ``ipopt``."""
    import _heat_expert as expert
    import _many_states

    from judo import interesso
    from judo.problems.stiff import heat_bounded_boundary

    expert.warmup()
    build = heat_bounded_boundary if name == "heat" else _many_states.BUILDERS[name]
    start, cpu = time.perf_counter(), time.process_time()
    optimizer = interesso.Optimizer(solver_options={"max_wall_time": 60.0, **ipopt})
    dop = build(optimizer, size)
    dop.optimize()
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    return {
        "problem": f"{name} {size}",
        "ipopt": ipopt,
        "states": len(dop.problem.states(0)),
        **_outcome(dop.summary()),
        "t": elapsed,
        "cpu": cpu,
    }


def barrier(timeout: float, other: tuple[str, dict] = ("monotone", BARRIER_MONOTONE)) -> None:
    """The many-state rows, the defaults against ``other`` (a label and IPOPT options: by
    default IPOPT's monotone barrier), interleaved."""
    import _many_states

    print("| problem | states | options | status | accuracy | meshes | it | s (cpu) | J |")
    print("|---|---:|---|---|---|---:|---:|---|---|")
    for name, size in [*_many_states.CASES, ("heat", 10), ("heat", 30)]:
        for label, ipopt in (("default", {}), other):
            row = in_process("barrier", [name, size, ipopt], timeout)
            if row is None:
                print(f"| {name} {size} | | {label} | not finished in {timeout:.0f} s | | | | | |")
                continue
            met = " met" if row["met"] else " NOT met"
            print(
                f"| {row['problem']} | {row['states']} | {label} | {row['status']} | "
                f"{row['accuracy']:.1e}{met} | {row['meshes']} | {row['iterations']} | "
                f"{row['t']:.2f} ({row['cpu']:.2f}) | {row['objective']:.10g} |",
                flush=True,
            )


def in_process(kind: str, arguments: list, timeout: float) -> dict | None:
    """Run one row in a fresh process; None if it did not finish within ``timeout``."""
    command = [sys.executable, __file__, "--one", kind, json.dumps(arguments)]
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    for line in done.stdout.splitlines():
        if line.startswith("ROW "):
            return json.loads(line[4:])
    raise RuntimeError(f"{kind} {arguments} printed no row:\n{done.stderr[-2000:]}")


def per_iteration(row: dict, key: str) -> float:
    return row[key] / max(row["iterations"], 1)


def growth(arguments: argparse.Namespace) -> None:
    """The table: for each number of states, the expert's and judo's solves."""
    lines = [
        "| states | converged J (family; finest two apart) | expert: mesh, it, s/it (cpu), total s "
        "(cpu) | judo: status, accuracy, meshes, it, s/it (cpu), total s (cpu) | judo / expert "
        "(cpu) | largest refined mesh: s/it cpu, against uniform RadauIIA(4) |",
        "|---:|---|---|---|---:|---|",
    ]
    for states in arguments.states:
        value, gap, family = converged(states, arguments.converged, arguments.timeout)
        chosen = cheapest(states, value, arguments.intervals, arguments.timeout)
        judo = in_process("judo", [states, arguments.wall, arguments.ipopt], arguments.timeout)
        print(f"judo {states} states: {judo}", flush=True)
        if judo is None:
            judo_text, ratio, fixed_text = f"not finished in {arguments.timeout:.0f} s", "-", "-"
        else:
            error = abs(judo["objective"] - value) / abs(value)
            judo_text = (
                f"{judo['status']}, {judo['accuracy']:.1e}{' met' if judo['met'] else ''}, "
                f"{judo['meshes']}, {judo['iterations']}, {per_iteration(judo, 't'):.3f} "
                f"({per_iteration(judo, 'cpu'):.3f}), {judo['t']:.1f} ({judo['cpu']:.1f}); "
                f"J off by {error:.1e}"
            )
            ratio = "-" if chosen is None else f"{judo['cpu'] / chosen['cpu']:.1f}"
            largest = judo["largest"]
            refined = in_process(
                "fixed",
                [
                    states,
                    largest["boundaries"],
                    largest["degrees"],
                    arguments.iterations,
                    arguments.ipopt,
                ],
                arguments.timeout,
            )
            nodes = sum(largest["degrees"])
            uniform_edges = [
                largest["boundaries"][-1] * k / round(nodes / 4)
                for k in range(round(nodes / 4) + 1)
            ]
            uniform = in_process(
                "fixed",
                [
                    states,
                    uniform_edges,
                    [4] * round(nodes / 4),
                    arguments.iterations,
                    arguments.ipopt,
                ],
                arguments.timeout,
            )
            print(f"fixed {states} states: refined {refined}, uniform {uniform}", flush=True)
            if refined is None or uniform is None:
                fixed_text = "not finished"
            else:
                fixed_text = (
                    f"{refined['intervals']} intervals, degrees {refined['degrees']}, "
                    f"{refined['variables']} variables: {per_iteration(refined, 'cpu'):.3f} "
                    f"against {per_iteration(uniform, 'cpu'):.3f} "
                    f"({per_iteration(refined, 'cpu') / per_iteration(uniform, 'cpu'):.2f}x)"
                )
        expert_text = (
            "none within 1e-6"
            if chosen is None
            else f"{chosen['mesh']} {chosen['mesh_intervals']} tol {chosen['tol']:.0e}, "
            f"{chosen['iterations']}, "
            f"{per_iteration(chosen, 't'):.3f} ({per_iteration(chosen, 'cpu'):.3f}), "
            f"{chosen['t']:.2f} ({chosen['cpu']:.2f})"
        )
        lines.append(
            f"| {states} | {value:.12f} ({family}, {gap:.1e}) | "
            f"{expert_text} | {judo_text} | {ratio} | {fixed_text} |"
        )
        print("\n".join(lines), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, nargs="+", default=[10, 30, 100])
    parser.add_argument("--intervals", type=int, nargs="+", default=[25, 50, 100, 200])
    parser.add_argument("--converged", type=int, nargs=2, default=[200, 400])
    parser.add_argument("--wall", type=float, default=120.0, help="judo's IPOPT wall limit")
    parser.add_argument("--timeout", type=float, default=900.0, help="per row, seconds")
    parser.add_argument(
        "--iterations", type=int, default=0, help="cap of the fixed-mesh rows (0: none)"
    )
    parser.add_argument(
        "--ipopt", type=json.loads, default={}, help="more IPOPT options for judo (JSON)"
    )
    parser.add_argument(
        "--kkt",
        type=int,
        nargs=3,
        metavar=("STATES", "INTERVALS", "DEGREE"),
        help="fixed meshes only: uniform against graded, IPOPT's regularised iterations",
    )
    parser.add_argument(
        "--barrier",
        action="store_true",
        help="many-state problems: the defaults against IPOPT's monotone barrier",
    )
    parser.add_argument(
        "--scaling",
        action="store_true",
        help="many-state problems: the defaults against IPOPT's objective unscaled",
    )
    parser.add_argument("--one", nargs=2, metavar=("KIND", "ARGUMENTS"), help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.one:
        kind, values = arguments.one[0], json.loads(arguments.one[1])
        kinds = {
            "expert": expert_row,
            "judo": judo_row,
            "fixed": fixed_row,
            "kkt": kkt_row,
            "barrier": barrier_row,
        }
        row = kinds[kind](*values)
        print("ROW " + json.dumps(row), flush=True)
        return
    if arguments.barrier:
        barrier(arguments.timeout)
        return
    if arguments.scaling:
        barrier(arguments.timeout, ("unscaled", UNSCALED))
        return
    if arguments.kkt:
        states, intervals, degree = arguments.kkt
        cases = [("uniform", {}), ("ends", {}), ("uniform", arguments.ipopt)]
        cases += [("ends", arguments.ipopt)]
        for family, ipopt in cases[: 4 if arguments.ipopt else 2]:
            row = in_process("kkt", [states, intervals, degree, family, ipopt], arguments.timeout)
            print(f"kkt: {row}", flush=True)
        return
    growth(arguments)


if __name__ == "__main__":
    main()
