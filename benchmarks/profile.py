"""Where the default solve's time goes, mesh by mesh: the seeds' ``optimize()`` split into the
NLP builds (transcription and CasADi's solver), the NLP function evaluations (CasADi's own
timers: objective, constraints, gradient, Jacobian, Hessian of the Lagrangian) and the rest
of each IPOPT solve (its own work and MUMPS'), per IPOPT iteration.

    PYTHONPATH=src python benchmarks/profile.py
    PYTHONPATH=src python benchmarks/profile.py --expand    # the NLP expanded to SX

The measured profile is in benchmarks/README.md (issue 19: speed).
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Iterator
from pathlib import Path

from judo import interesso
from judo.interesso import meshsolve
from judo.interesso.nlp import NLPResult

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))

import cart_pole  # noqa: E402
import space_shuttle  # noqa: E402

EVALUATIONS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l")


@contextlib.contextmanager
def recording() -> Iterator[list[tuple[int, NLPResult, dict[str, float]]]]:
    """Within it, every NLP solve appended to the list it gives: the NLP's number of
    variables, the solve's result, and CasADi's wall time in each evaluation (EVALUATIONS)."""
    solves: list[tuple[int, NLPResult, dict[str, float]]] = []
    original = meshsolve.solve_nlp

    def timed(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        result = original(*args, **kwargs)
        stats = result.function.stats() if result.function is not None else {}
        evaluations = {key: float(stats.get(f"t_wall_{key}", 0.0)) for key in EVALUATIONS}
        solves.append((args[0].z.numel(), result, evaluations))
        return result

    meshsolve.solve_nlp = timed
    try:
        yield solves
    finally:
        meshsolve.solve_nlp = original


def profile(name: str, build, **options: object) -> None:  # noqa: ANN001
    """One default solve of ``build``'s model (``Optimizer(**options)``), and a line per NLP
    solve."""
    with recording() as solves:
        started = time.perf_counter()
        dop, _ = build(interesso.Optimizer(**options))
        dop.optimize()
        wall = time.perf_counter() - started
    summary = dop.summary()
    rest = wall - summary.build_time - summary.solve_time
    print(
        f"{name}: optimize() {wall:.3f} s = NLP builds {summary.build_time:.3f} s + NLP solves "
        f"{summary.solve_time:.3f} s + the rest {rest:.3f} s; {summary.iterations} IPOPT "
        "iterations"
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
    options = {"expand": True} if "--expand" in sys.argv[1:] else {}
    profile("space_shuttle", space_shuttle.build, **options)
    profile("cart_pole", cart_pole.build, **options)


if __name__ == "__main__":
    main()
