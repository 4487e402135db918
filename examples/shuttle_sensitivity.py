"""How the Space Shuttle's crossrange moves with its initial altitude: a sensitivity study.

The reentry of ``space_shuttle.py`` (Betts 2010) with the initial altitude a parameter,
``h0 = dop.parameter("h0", 2.6e5)``. One solve gives, at no further solve, the derivative of
the optimal crossrange with respect to it, ``dop.dual(h0)`` (the multiplier of the bounds that
hold the parameter at its value), and, from the KKT system at the solution, how the whole
optimal trajectory moves, ``dop.sensitivity(h, h0)`` (a callable of time, like
``dop.dyn_value``).

The study then re-solves at altitudes from 240,000 to 280,000 ft (``dop.set_value``: the
same NLP, warm-started, nothing built) and draws the crossrange they reach with the tangent
line of the one solve's derivative through the nominal point; a second figure draws the
altitude's and latitude's sensitivities against time beside central differences of two
re-solves 200 ft either side.

Run it with ``python examples/shuttle_sensitivity.py [output folder]``: it prints the
derivative, the re-solved crossranges and the tangent's prediction of each, and writes
``shuttle_sensitivity.png``.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import space_shuttle

from judo import DynModel, final

NOMINAL = 2.6e5  # ft
ALTITUDES = np.linspace(2.4e5, 2.8e5, 9)
STEP = 200.0  # ft, either side, for the central differences


def study() -> dict[str, Any]:
    """Solve at the nominal altitude, read the derivatives, then re-solve at each altitude."""
    dop, v = space_shuttle.build(altitude_parameter=True)
    h0 = v["h0"]
    dop.optimize()
    crossrange = float(np.rad2deg(dop.value(final(v["theta"]))))
    slope = float(np.rad2deg(dop.dual(h0)))  # deg of crossrange per ft of initial altitude
    tf = dop.phase_final(v["t"])
    times = np.linspace(0.0, 0.98 * tf, 120)  # inside the re-solves' spans
    sensitivities = {name: dop.sensitivity(v[name], h0)(times) for name in ("h", "theta")}
    final_time_slope = dop.value_sensitivity(final(v["t"]), h0)
    differences = _central_differences(dop, v, times)
    reached = []
    for altitude in ALTITUDES:
        dop.set_value(h0, altitude)
        dop.optimize()
        reached.append(float(np.rad2deg(dop.value(final(v["theta"])))))
    return {
        "crossrange": crossrange,
        "slope": slope,
        "final_time_slope": final_time_slope,
        "reached": np.array(reached),
        "times": times,
        "sensitivities": sensitivities,
        "differences": differences,
    }


def _central_differences(dop: DynModel, v: dict[str, Any], times: np.ndarray) -> dict:
    """The altitude's and latitude's central differences of two re-solves, STEP either side."""
    solved = []
    for altitude in (NOMINAL - STEP, NOMINAL + STEP):
        dop.set_value(v["h0"], altitude)
        dop.optimize()
        solved.append({name: dop.dyn_value(v[name])(times) for name in ("h", "theta")})
    dop.set_value(v["h0"], NOMINAL)
    return {name: (solved[1][name] - solved[0][name]) / (2 * STEP) for name in ("h", "theta")}


def plot(results: dict[str, Any], output: Path) -> Path:
    """The re-solved crossrange with the tangent line, their gap, and the trajectories'
    sensitivities."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (curve, gap, trajectories) = plt.subplots(1, 3, figsize=(15, 4.2))
    kft = ALTITUDES / 1000
    tangent = results["crossrange"] + results["slope"] * (ALTITUDES - NOMINAL)
    curve.plot(kft, results["reached"], "o", label="re-solved at each altitude")
    curve.plot(kft, tangent, "--", label="tangent: dop.dual(h0) at 260 kft")
    curve.plot([NOMINAL / 1000], [results["crossrange"]], "k*", markersize=12)
    curve.set_xlabel("Initial altitude h0 (kft)")
    curve.set_ylabel("Crossrange theta(tf) (deg)")
    curve.legend()
    # The gap falls as the square of the distance: the tangent touches the curve.
    gap.plot(kft, 1000 * (results["reached"] - tangent), "o-")
    gap.axhline(0.0, color="grey", linewidth=0.8)
    gap.set_xlabel("Initial altitude h0 (kft)")
    gap.set_ylabel("Re-solved minus tangent (millidegrees)")
    times = results["times"]
    latitude = trajectories.twinx()
    for axis, name, label, color, scale in (
        (trajectories, "h", "dh(t)/dh0 (ft per ft)", "C0", 1.0),
        (latitude, "theta", "dtheta(t)/dh0 (deg per kft)", "C1", np.rad2deg(1.0) * 1000),
    ):
        axis.plot(times, scale * results["sensitivities"][name], color=color, label=label)
        axis.plot(times[::8], scale * results["differences"][name][::8], "x", color="k")
        axis.set_ylabel(label, color=color)
    trajectories.plot([], [], "x", color="k", label=f"central differences, {STEP:g} ft")
    trajectories.set_xlabel("Time (s)")
    trajectories.legend(loc="upper center")
    figure.tight_layout()
    path = Path(output) / "shuttle_sensitivity.png"
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def main(output: Path = Path(".")) -> dict[str, Any]:
    """Run the study, print what it found and write the figure."""
    results = study()
    slope = results["slope"]
    print(f"crossrange at h0 = 260000 ft: {results['crossrange']:.6f} deg")
    print(f"d crossrange / d h0 = {slope:.6e} deg/ft (dop.dual(h0), from the one solve)")
    print(f"d tf / d h0         = {results['final_time_slope']:.6e} s/ft (dop.sensitivity)")
    print("h0 (ft)     re-solved (deg)  tangent (deg)  difference (deg)")
    for altitude, reached in zip(ALTITUDES, results["reached"]):
        tangent = results["crossrange"] + slope * (altitude - NOMINAL)
        print(f"{altitude:9.0f}  {reached:15.6f}  {tangent:13.6f}  {reached - tangent:16.2e}")
    for name in ("h", "theta"):
        difference = results["differences"][name]
        gap = np.max(np.abs(results["sensitivities"][name] - difference))
        relative = gap / np.max(np.abs(difference))
        print(f"d{name}(t)/dh0: largest gap to the central differences {relative:.1e} of its "
              "largest value")  # fmt: skip
    print(f"wrote {plot(results, output)}")
    return results


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
