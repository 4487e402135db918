"""Model-predictive control of the cart-pole swing-up: judo's Controller against hand-written
CasADi MPC and rockit's, one closed loop each (benchmarks/peers/mpc_scenario.py), in fresh
processes interleaved.

    python benchmarks/mpc.py [--repeats 5] [--tools judo casadi rockit judo-rti1 judo-rti2]
    python benchmarks/mpc.py --in-process [--repeats 10]   # judo and casadi, loop by loop
    python benchmarks/mpc.py --lockstep [--repeats 10]     # judo and casadi, step by step

Every tool solves the same NLP family: Radau IIA collocation of degree 3 on 20 intervals of
the 2 s horizon, IPOPT with MUMPS, tol 1e-8, the measured state fixed, the swing-up's
terminal state, sample 0.1 s; the same numpy plant (RK4) and the same push at 2.5 s. Per
step, the wall time of the tool's whole step (parameters, shift, solve, control read back;
not the plant), its IPOPT iterations and status. Reported per tool: the median over the warm
steps (2 to 40) of a run, then the median and range over the runs; the first (cold) step;
iterations; the closed-loop cost (the integral of u^2 applied) and the final state.

- judo: ``judo.mpc.Controller`` on examples/mpc_cart_pole.py's model (RadauIIA(3));
  ``judo-unscaled``: the same with ``Optimizer(scaling=False)`` (the NLP in the model's own
  units, as the hand-written peer's is);
  ``judo-rti1``/``judo-rti2``: the same with ``iterations=1``/``2`` (IPOPT stopped early);
  ``judo-sqp``: the same model solved by CasADi's ``sqpmethod`` (exact Hessian, QP solver
  qrqp) to convergence, ``judo-sqp-rti``: one SQP iteration a step (a real-time iteration).
- casadi: benchmarks/peers/mpc_casadi.py, hand-written nlpsol on one SX graph, warm started
  primal and dual (lam_x0, lam_g0) with the same IPOPT options as judo's warm solver;
  ``casadi-buffer``: the same, its warm solver called through CasADi's ``FunctionBuffer`` on
  arrays made once (no conversion to DM and back), as judo calls its solvers.
- rockit: benchmarks/peers/mpc_rockit.py, rockit-meco's ``to_function``, primal warm start,
  in its own environment (``python -m venv /work/venv-rockit && /work/venv-rockit/bin/pip
  install rockit-meco``; ``--rockit-python`` to point elsewhere).

The measured tables are in benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = ROOT / "benchmarks"
ROCKIT_PYTHON = "/work/venv-rockit/bin/python"
TOOLS = ["judo", "casadi", "casadi-buffer", "rockit", "judo-unscaled", "judo-rti1", "judo-rti2",
         "judo-sqp", "judo-sqp-rti"]  # fmt: skip
# CasADi's sqpmethod with its own QP solver qrqp, silent (the real-time iterations' solver).
SQP = {
    "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False},
    "print_header": False,
    "print_iteration": False,
    "print_status": False,
    "print_time": False,
}


def controller(tool: str):  # noqa: ANN201
    """The step function ``(state, time) -> (control, iterations, status)`` of ``tool``, and
    a function giving how many solvers it built (None where it cannot say)."""
    if tool in ("casadi", "casadi-buffer"):
        from peers.mpc_casadi import CasadiMPC

        peer = CasadiMPC(buffered=tool == "casadi-buffer")
        return peer.step, lambda: None
    if tool == "rockit":
        from peers.mpc_rockit import RockitMPC

        peer = RockitMPC()
        return peer.step, lambda: None
    sys.path.insert(0, str(ROOT / "examples"))
    import mpc_cart_pole

    from judo import interesso
    from judo.mpc import Controller

    iterations = {"judo-rti1": 1, "judo-rti2": 2, "judo-sqp-rti": 1}.get(tool)
    dop, v = mpc_cart_pole.build(intervals=20, degree=3)
    if tool == "judo-unscaled":
        dop.optimizer = interesso.Optimizer(
            points=interesso.RadauIIA(3), intervals=20, tolerance=None, scaling=False
        )
    if tool.startswith("judo-sqp"):
        dop.optimizer = interesso.Optimizer(
            points=interesso.RadauIIA(3), intervals=20, tolerance=None, solver="sqpmethod",
            solver_options=SQP,
        )  # fmt: skip
    control = Controller(dop, v["measured"], iterations=iterations)

    def step(state, time):  # noqa: ANN001, ANN202
        u = control.step(state, time)
        record = control.records[-1]
        step.solver_seconds.append(record.seconds)  # type: ignore[attr-defined]
        status = record.status.name + (" (fallback)" if record.fallback else "")
        return float(u[0]), record.iterations, status

    step.solver_seconds = []  # type: ignore[attr-defined]
    return step, lambda: control.builds


def child(tool: str) -> None:
    """One closed loop of ``tool`` in this process; prints its run as one JSON line."""
    from peers import mpc_scenario

    step, builds = controller(tool)
    run = mpc_scenario.run(step)
    run["builds"] = builds()
    print("RUN " + json.dumps(run))


def run_child(tool: str, rockit_python: str) -> dict | None:
    python = rockit_python if tool == "rockit" else sys.executable
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), str(BENCHMARKS)])}
    done = subprocess.run(
        [python, str(Path(__file__)), "--child", tool],
        cwd=BENCHMARKS, env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    lines = [line for line in done.stdout.splitlines() if line.startswith("RUN ")]
    if done.returncode != 0 or not lines:
        print(f"{tool}: failed: {(done.stderr.strip().splitlines() or ['no output'])[-1]}")
        return None
    return json.loads(lines[-1][4:])


def summary(tool: str, runs: list[dict]) -> dict:
    warm = [statistics.median(run["seconds"][1:]) for run in runs]
    first = [run["seconds"][0] for run in runs]
    last = runs[-1]
    iterations = [i for run in runs for i in run["iterations"][1:]]
    statuses = sorted({s for run in runs for s in run["statuses"]})
    return dict(
        tool=tool,
        warm_ms=1e3 * statistics.median(warm),
        warm_range=(1e3 * min(warm), 1e3 * max(warm)),
        first_ms=1e3 * statistics.median(first),
        iterations=statistics.median(iterations),
        max_iterations=max(iterations),
        cost=last["cost"],
        final=last["states"][-1],
        statuses=statuses,
        builds=last["builds"],
        controls=last["controls"],
    )


def in_process(repeats: int) -> None:
    """judo and the hand-written peer alternately in this one process, ``repeats`` loops
    each: per loop the median warm step and the median solver call alone, and the ratios
    of adjacent loops (one process: the same libraries, no start-up between them)."""
    import time

    from peers import mpc_scenario

    rows: dict[str, list[tuple[float, float]]] = {"judo": [], "casadi": []}
    for _ in range(repeats):
        for tool in rows:
            step, _builds = controller(tool)
            calls: list[float] = []
            if tool == "casadi":
                peer = step.__self__  # the CasadiMPC whose warm solver is timed alone
                solver = peer.warm

                def timed(solver=solver, calls=calls, **arguments):  # noqa: ANN001, ANN003, ANN202
                    started = time.perf_counter()
                    result = solver(**arguments)
                    calls.append(time.perf_counter() - started)
                    return result

                timed.stats = solver.stats  # type: ignore[attr-defined]
                peer.warm = timed
            run = mpc_scenario.run(step)
            if tool == "judo":
                calls = step.solver_seconds[1:]  # type: ignore[attr-defined]
            rows[tool].append((statistics.median(run["seconds"][1:]), statistics.median(calls)))
    for tool, found in rows.items():
        steps = " ".join(f"{1e3 * a:.2f}" for a, _ in found)
        solver_calls = " ".join(f"{1e3 * b:.2f}" for _, b in found)
        print(f"{tool}: warm step ms {steps}; solver call ms {solver_calls}")
    ratios = [j[0] / c[0] for j, c in zip(rows["judo"], rows["casadi"])]
    calls = [j[1] / c[1] for j, c in zip(rows["judo"], rows["casadi"])]
    print("judo / casadi, step: " + ", ".join(f"{r:.2f}" for r in ratios)
          + f"; median {statistics.median(ratios):.2f}")  # fmt: skip
    print("judo / casadi, solver call: " + ", ".join(f"{r:.2f}" for r in calls)
          + f"; median {statistics.median(calls):.2f}")  # fmt: skip


def lockstep(
    repeats: int,
    judos: tuple[str, ...] = ("judo", "judo-unscaled"),
    peers: tuple[str, ...] = ("casadi", "casadi-buffer"),
) -> None:
    """judo (scaled and not) and the hand-written peers stepping in turn in one process, each
    on its own plant (the scenario's), ``repeats`` loops: the calls of a sample are adjacent (their
    order rotates from sample to sample), so their ratio cancels the machine's load better
    than loops or processes apart. Each call is timed by the wall clock and by the thread's
    CPU time (``time.thread_time``: what the step computed, without the time it waited for
    a core on a loaded machine). Prints per loop the medians over the warm steps and the
    median of the per-step ratios of each judo variant to each peer, then the median over
    the loops."""
    import time

    import numpy as np
    from peers import mpc_scenario as sc

    tools = (*judos, *peers)
    clocks = {"wall": time.perf_counter, "cpu": time.thread_time}
    pairs = [(j, p) for j in judos for p in peers]
    ratios: dict[tuple[str, str, str], list[float]] = {
        (*pair, c): [] for pair in pairs for c in clocks
    }
    for repeat in range(repeats):
        steps = {tool: controller(tool)[0] for tool in tools}
        states = {tool: np.array(sc.START, dtype=float) for tool in tools}
        seconds: dict[tuple[str, str], list[float]] = {(t, c): [] for t in tools for c in clocks}
        for k in range(sc.STEPS):
            shift = (k + repeat) % len(tools)
            for tool in tools[shift:] + tools[:shift]:
                wall, cpu = time.perf_counter(), time.thread_time()
                u, _, _ = steps[tool](states[tool], k * sc.SAMPLE)
                seconds[tool, "cpu"].append(time.thread_time() - cpu)
                seconds[tool, "wall"].append(time.perf_counter() - wall)
                states[tool] = sc.plant(states[tool], float(u))
                if k + 1 == sc.PUSH_STEP:
                    states[tool][3] += sc.PUSH
        parts = []
        for clock in clocks:
            medians = {tool: statistics.median(seconds[tool, clock][1:]) for tool in tools}
            parts.append(
                clock + ": " + ", ".join(f"{t} {1e3 * m:.2f} ms" for t, m in medians.items())
            )
            for judo, peer in pairs:
                steps_of = zip(seconds[judo, clock][1:], seconds[peer, clock][1:])
                ratios[judo, peer, clock].append(statistics.median(j / q for j, q in steps_of))
        gap = max(float(np.max(np.abs(states[j] - states[p]))) for j, p in pairs)
        print("; ".join(parts) + f"; final states apart {gap:.1e}")
    for (judo, peer, clock), found in ratios.items():
        listed = ", ".join(f"{r:.3f}" for r in found)
        print(
            f"{judo} / {peer}, {clock} time, median per-step ratio of each loop: {listed}; "
            f"median {statistics.median(found):.3f}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--tools", nargs="+", default=TOOLS, choices=TOOLS)
    parser.add_argument("--rockit-python", default=ROCKIT_PYTHON)
    parser.add_argument("--child", choices=TOOLS)
    parser.add_argument("--in-process", action="store_true", help="judo and casadi alternately")
    parser.add_argument("--lockstep", action="store_true", help="judo and casadi step by step")
    arguments = parser.parse_args()
    if arguments.in_process or arguments.lockstep:
        sys.path.insert(0, str(BENCHMARKS))
        (lockstep if arguments.lockstep else in_process)(arguments.repeats)
        return
    if arguments.child:
        child(arguments.child)
        return
    tools = list(arguments.tools)
    if "rockit" in tools and not Path(arguments.rockit_python).exists():
        print(f"rockit: skipped, no interpreter {arguments.rockit_python}")
        tools.remove("rockit")
    runs: dict[str, list[dict]] = {tool: [] for tool in tools}
    for repeat in range(arguments.repeats):  # interleaved: every tool once a round
        for tool in tools:
            run = run_child(tool, arguments.rockit_python)
            if run is not None:
                runs[tool].append(run)
        print(f"round {repeat + 1} of {arguments.repeats} done", flush=True)
    rows = [summary(tool, found) for tool, found in runs.items() if found]
    if "judo" in runs and "casadi" in runs:
        # The two runs of a round are adjacent in time: their ratio cancels the machine's
        # slow drift better than the ratio of the medians.
        paired = [
            statistics.median(j["seconds"][1:]) / statistics.median(c["seconds"][1:])
            for j, c in zip(runs["judo"], runs["casadi"])
        ]
        print("judo / casadi, per round: " + ", ".join(f"{r:.2f}" for r in paired)
              + f"; median {statistics.median(paired):.2f}")  # fmt: skip
    reference = next((row for row in rows if row["tool"] == "casadi"), None)
    print("\n| tool | warm step, median (range) ms | first step ms | iterations, median (max) "
          "| closed-loop cost | final r, theta | statuses | solvers built |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---|---|---:|")
    for row in rows:
        low, high = row["warm_range"]
        r, _, theta, _ = row["final"]
        print(
            f"| {row['tool']} | {row['warm_ms']:.2f} ({low:.2f}-{high:.2f}) | "
            f"{row['first_ms']:.1f} | {row['iterations']:g} ({row['max_iterations']}) | "
            f"{row['cost']:.6f} | {r:.4f}, {theta:.4f} | {', '.join(row['statuses'])} | "
            f"{row['builds'] if row['builds'] is not None else '-'} |"
        )
    if reference is not None:
        print("\nper tool: median warm step / casadi's; largest |u - u_casadi| over the run")
        for row in rows:
            gap = max(abs(a - b) for a, b in zip(row["controls"], reference["controls"]))
            print(f"  {row['tool']}: {row['warm_ms'] / reference['warm_ms']:.2f}, {gap:.2e} N")


if __name__ == "__main__":
    main()
