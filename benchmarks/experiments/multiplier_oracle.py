"""How much could multipliers carried to the next mesh save? (issue 19, item 3: the lever's
upper bound, measured before it is built)

judo warm-starts each refined mesh's NLP from the previous solution interpolated onto the new
nodes (the primal point only) with IPOPT's barrier at 1e-6. A multiplier warm start would add
the previous mesh's multipliers mapped onto the new rows (costates onto the defects, path and
bound multipliers onto the new nodes). No mapping can do better than the new NLP's own
converged multipliers, so this solves every refined mesh of judo's default solve as judo does,
then again from the same primal start with those multipliers (``warm_start_init_point``, the
warm-start pushes 1e-9) at barriers 1e-6, 1e-8 and 1e-9, and prints the iterations.

    PYTHONPATH=src python benchmarks/experiments/multiplier_oracle.py [problem ...]
"""

from __future__ import annotations

import sys
from pathlib import Path

import casadi

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from problems import PROBLEMS  # noqa: E402

from judo import interesso  # noqa: E402
from judo.interesso.solving import meshsolve  # noqa: E402

PUSHES = ("warm_start_bound_push", "warm_start_mult_bound_push", "warm_start_slack_bound_push")


def main(names: list[str]) -> None:
    original = meshsolve.solve_nlp
    solves = [0]

    def with_oracle(nlp, solver, options, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        solves[0] += 1
        result = original(nlp, solver, options, *args, **kwargs)
        if solves[0] == 1 or solver != "ipopt":
            return result
        for mu in (1e-6, 1e-8, 1e-9):
            ipopt = {**options, "warm_start_init_point": "yes", "mu_init": mu}
            ipopt.update(dict.fromkeys(PUSHES, 1e-9))
            function = casadi.nlpsol(
                "oracle", "ipopt", {"x": nlp.z, "f": casadi.densify(nlp.f), "g": nlp.g},
                {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", **ipopt}},
            )  # fmt: skip
            function(x0=nlp.z0, lbx=nlp.lbz, ubx=nlp.ubz, lbg=nlp.lbg, ubg=nlp.ubg,
                     lam_g0=result.lam_g, lam_x0=result.lam_z)  # fmt: skip
            stats = function.stats()
            print(f"| {solves[0] - 1} | {result.iterations} | {mu:g} | {stats['iter_count']} "
                  f"| {stats['return_status']} |")  # fmt: skip
        return result

    meshsolve.solve_nlp = with_oracle
    try:
        for name in names:
            solves[0] = 0
            print(f"\n{name}\n\n| refinement | judo's iterations | mu_init | iterations with "
                  "its own multipliers | status |\n|---:|---:|---:|---:|---|")  # fmt: skip
            PROBLEMS[name].judo_build(interesso.Optimizer()).optimize()
    finally:
        meshsolve.solve_nlp = original


if __name__ == "__main__":
    main(sys.argv[1:] or ["space_shuttle", "cart_pole", "bryson_denham", "hypersensitive"])
