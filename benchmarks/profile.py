"""Where the default solve's time goes, mesh by mesh: ``optimize()`` of the harness's problems
(``problems.py``: the seeds and the three literature problems) split into the NLP builds
(judo's transcription and CasADi's solver), the NLP function evaluations (CasADi's own
timers: objective, constraints, gradient, Jacobian, Hessian of the Lagrangian), the rest of
each IPOPT solve (its own work and MUMPS'), per IPOPT iteration, and what is neither (the
read-back, the accuracy assessment and the refinement's decisions: "the rest").

    PYTHONPATH=src python benchmarks/profile.py                       # the five problems
    PYTHONPATH=src python benchmarks/profile.py space_shuttle cart_pole
    PYTHONPATH=src python benchmarks/profile.py --expand              # the NLP expanded to SX

Wall times, and the process's CPU time of the whole ``optimize()`` (the figure on a shared
machine). The measured profile is in benchmarks/README.md (issues 19 and 28: speed).
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from judo import interesso
from judo.interesso.solvers.nlp import NLPResult
from judo.interesso.solving import meshsolve

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import cart_pole  # noqa: E402
import space_shuttle  # noqa: E402, F401  (growth.py reads it here)
from problems import PROBLEMS, chosen  # noqa: E402

EVALUATIONS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l")


def _wall_times(nlp: object, result: NLPResult, cpu: float) -> tuple[int, NLPResult, dict]:
    """A solve as :func:`recording` keeps it by default: the NLP's number of variables, the
    solve's result, and CasADi's wall time in each evaluation (EVALUATIONS)."""
    stats = result.stats or {}  # the solve's own (CasADi's stats after it)
    evaluations = {key: float(stats.get(f"t_wall_{key}", 0.0)) for key in EVALUATIONS}
    return nlp.z.numel(), result, evaluations  # type: ignore[attr-defined]


@contextlib.contextmanager
def recording(record: Callable[[Any, NLPResult, float], Any] = _wall_times) -> Iterator[list]:
    """Within it, every NLP solve appended to the list it gives, as ``record(nlp, result,
    cpu)`` makes it (``cpu`` the process's CPU seconds of the whole solve_nlp call); by
    default :func:`_wall_times`."""
    solves: list = []
    original = meshsolve.solve_nlp

    def timed(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        cpu = time.process_time()
        result = original(*args, **kwargs)
        solves.append(record(args[0], result, time.process_time() - cpu))
        return result

    meshsolve.solve_nlp = timed
    try:
        yield solves
    finally:
        meshsolve.solve_nlp = original


def profile(name: str, build, **options: object) -> None:  # noqa: ANN001
    """One default solve of ``build``'s model (``build(Optimizer(**options))``, the model
    unsolved), and a line per NLP solve."""
    with recording() as solves:
        started, cpu = time.perf_counter(), time.process_time()
        dop = build(interesso.Optimizer(**options))
        dop.optimize()
        wall, cpu = time.perf_counter() - started, time.process_time() - cpu
    summary = dop.summary()
    rest = wall - summary.build_time - summary.solve_time
    solver = sum(result.build_time for _, result, _ in solves)
    print(
        f"\n{name}: optimize() {wall:.3f} s ({cpu:.3f} s CPU) = NLP builds "
        f"{summary.build_time:.3f} s (transcriptions {summary.build_time - solver:.3f} s) + NLP "
        f"solves {summary.solve_time:.3f} s + the rest {rest:.3f} s; {len(solves)} NLP solves, "
        f"{summary.iterations} IPOPT iterations; {summary.mesh}\n"
    )
    print("| NLP variables | iterations | solver built s | solve s | evaluations s "
          "(Jacobian, Hessian) | IPOPT and MUMPS s | ms per iteration |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for size, result, evaluations in solves:
        spent = sum(evaluations.values())
        print(
            f"| {size} | {result.iterations} | {result.build_time:.3f} | {result.solve_time:.3f} "
            f"| {spent:.3f} ({evaluations['nlp_jac_g']:.3f}, {evaluations['nlp_hess_l']:.3f}) "
            f"| {result.solve_time - spent:.3f} "
            f"| {1000 * result.solve_time / max(result.iterations, 1):.1f} |"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", help=f"of {', '.join(PROBLEMS)} (all)")
    parser.add_argument("--expand", action="store_true", help="the NLP expanded to SX")
    arguments = parser.parse_args()
    options = {"expand": True} if arguments.expand else {}
    names = chosen(parser, arguments.problems)
    profile("(untimed: imports and caches)", lambda o: cart_pole.build(o)[0])
    for name in names:
        profile(name, PROBLEMS[name].judo_build, **options)


if __name__ == "__main__":
    main()
