"""Whether two checkouts transcribe the same NLPs: dump each library problem's NLP (bounds,
start, objective, constraints, and the Jacobian and Lagrangian Hessian judo gives IPOPT,
with their patterns, at random points) with one checkout, then compare two dumps.

    PYTHONPATH=src python benchmarks/nlp_compare.py dump after.npz
    PYTHONPATH=../base/src python benchmarks/nlp_compare.py dump before.npz
    python benchmarks/nlp_compare.py compare before.npz after.npz       # 0 when the same

Each problem is transcribed on one mesh per phase (three intervals of degrees 3, 5, 4) with
Radau, Gauss and Lobatto points; the points are the start plus a fixed random step. A change
meant to keep the NLP (speed only) should show no difference beyond rounding.
"""

from __future__ import annotations

import argparse
import sys

import casadi
import numpy as np

MESH = ((0.0, 0.3, 0.55, 1.0), (3, 5, 4))


def dump(path: str) -> None:
    """Write the dumps of every library problem that transcribes to ``path`` (an .npz)."""
    from judo.interesso.mesh import Mesh
    from judo.interesso.points import Gauss, Lobatto, Radau
    from judo.interesso.solvers.functions import derivative_options
    from judo.interesso.transcription.transcribe import transcribe
    from judo.interface.testing import MockOptimizer
    from judo.problems import PROBLEMS

    arrays: dict[str, np.ndarray] = {}
    for entry in PROBLEMS:
        problem = entry.build(MockOptimizer).problem
        for family in (Radau, Gauss, Lobatto):
            meshes = [Mesh(*MESH) for _ in problem.phases]
            nlp, _ = transcribe(problem, meshes, True, family=family)
            key = f"{entry.name}-{family.__name__}"
            for name in ("z0", "lbz", "ubz", "lbg", "ubg"):
                arrays[f"{key}/{name}"] = np.asarray(getattr(nlp, name), dtype=float)
            values = casadi.Function("values", [nlp.z], [nlp.f, nlp.g])
            options = derivative_options(nlp)
            rng = np.random.default_rng(1)
            for k in range(2):
                z = nlp.z0 + rng.normal(scale=0.1, size=nlp.z.numel())
                lam_f, lam_g = rng.normal(), rng.normal(size=nlp.g.numel())
                f, g = values(z)
                arrays[f"{key}/f{k}"] = np.array(float(f))
                arrays[f"{key}/g{k}"] = np.asarray(g).ravel()
                if options:
                    jacobian = options["jac_g"](z, np.zeros(0))[1]
                    hessian = options["hess_lag"](z, np.zeros(0), lam_f, lam_g)
                    for name, matrix in (("J", jacobian), ("H", hessian)):
                        arrays[f"{key}/{name}{k}"] = matrix.full()
                        pattern = np.array(matrix.sparsity().get_triplet(), dtype=float)
                        arrays[f"{key}/{name}pattern{k}"] = pattern
    np.savez(path, **arrays)
    print(f"{len(arrays)} arrays of {len(PROBLEMS)} problems in {path}")


def compare(before: str, after: str, tolerance: float = 1e-12) -> int:
    """The number of arrays that differ between two dumps (patterns exactly, values by more
    than ``tolerance`` relative to 1 + |value|); each difference printed."""
    first, second = np.load(before), np.load(after)
    differ = sorted(set(first.files) ^ set(second.files))
    for name in differ:
        print(f"{name}: in one dump only")
    worst = 0.0
    for name in sorted(set(first.files) & set(second.files)):
        a, b = first[name], second[name]
        if a.shape != b.shape or not np.array_equal(np.isfinite(a), np.isfinite(b)):
            print(f"{name}: shapes or non-finite entries differ")
            differ.append(name)
            continue
        if "pattern" in name:
            if not np.array_equal(a, b):
                print(f"{name}: the patterns differ")
                differ.append(name)
            continue
        finite = np.isfinite(a)
        gap = float(np.max(np.abs(a[finite] - b[finite]) / (1.0 + np.abs(a[finite])), initial=0))
        worst = max(worst, gap)
        if gap > tolerance or not np.array_equal(a[~finite], b[~finite]):
            print(f"{name}: differs by {gap:.1e}")
            differ.append(name)
    print(f"{len(set(first.files) | set(second.files))} arrays, {len(differ)} differ; the "
          f"largest relative difference {worst:.1e}")  # fmt: skip
    return len(differ)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("dump").add_argument("path")
    both = commands.add_parser("compare")
    both.add_argument("before")
    both.add_argument("after")
    arguments = parser.parse_args()
    if arguments.command == "dump":
        dump(arguments.path)
    else:
        sys.exit(1 if compare(arguments.before, arguments.after) else 0)


if __name__ == "__main__":
    main()
