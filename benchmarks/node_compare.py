"""Whether the derivatives from per-node blocks (``node_derivative_options``) equal today's
(``graph_derivative_options``: CasADi's MX Jacobian and ``block_hessian``) on every library problem:
each transcribed on one mesh per phase (three intervals of degrees 3, 5, 4) with Radau, Gauss
and Lobatto points, at the start plus random steps, with random multipliers.

    PYTHONPATH=src python benchmarks/node_compare.py            # all library problems
    PYTHONPATH=src python benchmarks/node_compare.py brachistochrone space_shuttle

For each NLP: whether the per-node path applies (else IPOPT gets today's derivatives), the
largest difference of jac_g (and grad_f) and of hess_lag relative to the matrix's largest
entry, and whether the new pattern contains the old one. Exit status 1 when any difference
exceeds 1e-12 or a pattern misses an entry.
"""

from __future__ import annotations

import sys

import casadi
import numpy as np

MESH = ((0.0, 0.3, 0.55, 1.0), (3, 5, 4))
TOLERANCE = 1e-12


def gap(old: casadi.DM, new: casadi.DM) -> tuple[float, bool]:
    """The largest entry of ``new - old`` relative to old's largest, and whether new's
    pattern contains old's."""
    a, b = old.full(), new.full()
    scale = max(float(np.max(np.abs(a), initial=0.0)), 1e-300)
    rows, columns = old.sparsity().get_triplet()
    contained = set(zip(rows, columns)) <= set(zip(*new.sparsity().get_triplet()))
    return float(np.max(np.abs(a - b), initial=0.0)) / scale, contained


def compare(nlp: object, points: int = 2) -> tuple[bool, float, float, bool]:
    """(applies, Jacobian gap, Hessian gap, patterns contained) for one NLP."""
    from judo.interesso.solvers.functions import graph_derivative_options
    from judo.interesso.solvers.node_derivatives import node_derivative_options

    new = node_derivative_options(nlp)  # type: ignore[arg-type]
    if new is None:
        return False, 0.0, 0.0, True
    old = graph_derivative_options(nlp)  # type: ignore[arg-type]
    rng = np.random.default_rng(1)
    worst_j, worst_h, contained = 0.0, 0.0, True
    gradient = casadi.Function("grad_f", [nlp.z], [casadi.gradient(nlp.f, nlp.z)])  # type: ignore[attr-defined]
    for _ in range(points):
        z = nlp.z0 + rng.normal(scale=0.1, size=nlp.z.numel())  # type: ignore[attr-defined]
        lam_f, lam_g = rng.normal(), rng.normal(size=nlp.g.numel())  # type: ignore[attr-defined]
        g_f = gap(gradient(z), new["grad_f"](z, np.zeros(0))[1])
        worst_j = max(worst_j, g_f[0])
        contained = contained and g_f[1]
        for name, arguments in (
            ("jac_g", (z, np.zeros(0))),
            ("hess_lag", (z, np.zeros(0), lam_f, lam_g)),
        ):
            before = old[name](*arguments)
            after = new[name](*arguments)
            if name == "jac_g":
                g_gap = gap(before[0], after[0])[0]
                j_gap, ok = gap(before[1], after[1])
                worst_j = max(worst_j, j_gap, g_gap)
            else:
                h_gap, ok = gap(before, after)
                worst_h = max(worst_h, h_gap)
            contained = contained and ok
    return True, worst_j, worst_h, contained


def main(names: list[str]) -> int:
    from judo.interesso.mesh import Mesh
    from judo.interesso.points import Gauss, Lobatto, Radau
    from judo.interesso.transcription.transcribe import transcribe
    from judo.interface.testing import MockOptimizer
    from judo.problems import PROBLEMS

    bad, applied, total, worst = 0, 0, 0, 0.0
    for entry in PROBLEMS:
        if names and entry.name not in names:
            continue
        problem = entry.build(MockOptimizer).problem
        for family in (Radau, Gauss, Lobatto):
            meshes = [Mesh(*MESH) for _ in problem.phases]
            nlp, _ = transcribe(problem, meshes, True, family=family)
            applies, j_gap, h_gap, contained = compare(nlp)
            total += 1
            applied += applies
            worst = max(worst, j_gap, h_gap)
            fails = j_gap > TOLERANCE or h_gap > TOLERANCE or not contained
            bad += fails
            if fails or not applies:
                print(
                    f"{entry.name}-{family.__name__}: applies {applies}, jac {j_gap:.1e}, "
                    f"hess {h_gap:.1e}, pattern contained {contained}"
                )
    print(f"{total} NLPs, {applied} by per-node blocks, {bad} differ; the largest gap {worst:.1e}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
