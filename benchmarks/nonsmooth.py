"""The library's non-smooth problems, solved by the default ``Optimizer()``, with switches
placed on the mesh (and the chattering remedy) and without (``--before``: the refinement
loop as it was, ph refinement alone).

One row per problem: verdict (PASS: LOCALLY_SOLVED, tolerance met, objective within 1e-6
relative of its verified value), the final mesh's intervals, the refinements, the switches
found on the final solution against the known ones (``judo.problems.nonsmooth.KNOWN_SWITCHES``:
each known switch matched with the nearest found of the same control, and the distance), the
objective's relative error, the assessed accuracy, wall time, and the controls that still
chatter node to node at the end.

    PYTHONPATH=src python benchmarks/nonsmooth.py [--before] [--only NAME ...]

The measured tables, before and with the defaults, are in benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import time

from judo.interesso import Optimizer
from judo.interesso.refinement import meshes as meshes_module
from judo.interesso.refinement import policies as policies_module
from judo.interesso.switching import smoothing as smoothing_module
from judo.interesso.switching.smoothing import chattering_controls
from judo.problems import problem
from judo.problems.nonsmooth import KNOWN_SWITCHES

NAMES = (
    "double_integrator_min_time",
    "double_integrator_irrational_switch",
    "moon_lander",
    "min_fuel_double_integrator",
    "triple_integrator_min_time",
    "singular_arc",
    "singular_arc_exponential",
    "singular_tracking",
    "catalyst_mixing",
    "bryson_denham_ninth",
    "bryson_denham_sixth",
    "speed_limited_transfer",
    "saturated_min_energy",
    "rayleigh_mixed",
    "attitude_slew",
    "singular_second_order",
    "goddard_single_phase",
    "steep_ramp",
)


def _switch_text(found: list, known: tuple) -> str:
    if not known:
        return f"{len(found)} found (none known)"
    parts = []
    for time_known, control in known:
        same = [s for s in found if s.control == control]
        # The control's kink at a state constraint's junction is reported as the arc's entry
        # or exit (of the state, or of the path constraint): marked *.
        arcs = [s for s in found if s.kind in ("arc entry", "arc exit")]
        if not same and not arcs:
            parts.append(f"{time_known:.6g}: missed")
            continue
        nearest = min(same or arcs, key=lambda s: abs(s.time - time_known))
        mark = "" if same else "*"
        parts.append(f"{time_known:.6g}: {abs(nearest.time - time_known):.0e}{mark}")
    extra = len(found) - len(known)
    return "; ".join(parts) + (f"; {extra} more found" if extra > 0 else "")


def solve(name: str) -> dict:
    library = problem(name)
    dop = library.build(Optimizer())
    started = time.perf_counter()
    dop.optimize()
    seconds = time.perf_counter() - started
    solution = dop.solution
    steps = solution.summary.refinement
    error = library.relative_error(solution.objective_value)
    met = bool(solution.accuracy is not None and solution.accuracy.met)
    passed = str(solution.termination_status) == "LOCALLY_SOLVED" and met and error <= 1e-6
    return {
        "name": name,
        "verdict": "PASS" if passed else "FAIL",
        "intervals": steps[-1].intervals if steps else 0,
        "refinements": len(steps) - 1,
        "switches": _switch_text(getattr(solution, "switches", []), KNOWN_SWITCHES.get(name, ())),
        "error": error,
        "accuracy": solution.accuracy.max_error if solution.accuracy else float("nan"),
        "seconds": seconds,
        "chatter": ",".join(chattering_controls(dop.problem, solution)) or "-",
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument(
        "--before",
        action="store_true",
        help="without switch placement, the chattering remedy and the guards of state bounds",
    )
    parser.add_argument("--only", nargs="+", default=NAMES)
    arguments = parser.parse_args()
    if arguments.before:
        meshes_module.switches_of = lambda problem, solution: []  # type: ignore[assignment]
        policies_module.remedied = lambda problem, solution, method, user, shares=(): (  # type: ignore[assignment]
            smoothing_module.Remedy(method, (0.0, 0.0))
        )
        meshes_module.guarded = lambda mesh, *rest: mesh  # type: ignore[assignment]
    header = (
        "problem",
        "verdict",
        "intervals",
        "refinements",
        "objective error",
        "accuracy",
        "time",
        "chatter",
        "switches (known: distance of the nearest found)",
    )
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for name in arguments.only:
        row = solve(name)
        print(
            f"| {row['name']} | {row['verdict']} | {row['intervals']} | {row['refinements']} | "
            f"{row['error']:.1e} | {row['accuracy']:.1e} | {row['seconds']:.2f} s | "
            f"{row['chatter']} | {row['switches']} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
