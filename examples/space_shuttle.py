"""Space Shuttle reentry (Betts 2010): maximise the crossrange of a gliding reentry.

A line-by-line translation of the JuDO example (the seed document): six states (altitude h,
latitude theta, longitude phi, speed v, flight path angle gamma, azimuth psi) over a spherical
Earth, the angle of attack alpha and bank angle beta as controls, a free final time
tf <= 2500 s, and the final latitude theta(tf) maximised. Betts (2010) reports
theta(tf) = 34.1412 degrees at tf = 2008.59 s.

Run it with ``python examples/space_shuttle.py [output folder]``: it solves, prints the summary
and writes ``space_shuttle_trajectory.png`` (the 3-D trajectory) and
``space_shuttle_states.png`` (the six states and two controls against time).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import judo
from judo import (
    DynModel,
    cos,
    derivative,
    exp,
    final,
    initial,
    interesso,
    optimize,
    phase_final,
    pi,
    sin,
    warmstart,
)
from judo.interface import OptimizerLike

# Physical constants
m = 203000 / 32.174  # mass (slug)
rho_0, h_r, R_e = 0.002378, 23800.0, 20902900.0  # density (slug/ft^3), scale height, radius (ft)
mu = 0.14076539e17  # gravitational parameter (ft^3/s^2)
a_0, a_1 = -0.20704, 0.029244  # lift coefficient
b_0, b_1, b_2 = 0.07854, -0.61592e-2, 0.621408e-3  # drag coefficient
S = 2690  # reference area (ft^2)


def deg2rad(degrees: float) -> float:
    return degrees * pi / 180


def linear_interpolant(y_a: float, y_b: float) -> Callable[[Any], Any]:
    """The seed's warm start: the straight line from y_a at t = 0 to y_b at t = 2500."""
    return lambda t: y_a + t * (y_b - y_a) / 2500


def build(
    optimizer: OptimizerLike = interesso.Optimizer, *, altitude_parameter: bool = False
) -> tuple[DynModel, dict[str, Any]]:
    """The shuttle reentry model, and its variables by name; with ``altitude_parameter``,
    the initial altitude is a parameter ``"h0"`` (``dop.parameter``, 2.6e5 ft), for
    ``dop.set_value`` and ``dop.dual`` (``examples/shuttle_sensitivity.py``)."""
    dop = DynModel(optimizer)

    # Independent variable (time)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 2500)

    # States
    h = dop.variable("h", defined_on=t, lower=0)  # altitude (ft)
    theta = dop.variable("theta", defined_on=t, lower=deg2rad(-89), upper=deg2rad(89))  # latitude
    phi = dop.variable("phi", defined_on=t)  # longitude (rad)
    v = dop.variable("v", defined_on=t, lower=1e-4)  # velocity (ft/s)
    gamma = dop.variable("gamma", defined_on=t, lower=deg2rad(-89), upper=deg2rad(89))  # path angle
    psi = dop.variable("psi", defined_on=t)  # azimuth (rad)

    # Controls
    alpha = dop.variable("alpha", defined_on=t, lower=deg2rad(-90), upper=deg2rad(90))  # attack
    beta = dop.variable("beta", defined_on=t, lower=deg2rad(-90), upper=deg2rad(1))  # bank

    # Boundary conditions
    h0 = dop.parameter("h0", 2.6e5) if altitude_parameter else 2.6e5
    dop.constraint(initial(h) == h0)
    dop.constraint(final(h) == 0.8e5)  # noqa: E702
    dop.constraint(initial(theta) == 0)
    dop.constraint(initial(phi) == 0)
    dop.constraint(initial(v) == 25600)
    dop.constraint(final(v) == 2500)  # noqa: E702
    dop.constraint(initial(gamma) == deg2rad(-1))
    dop.constraint(final(gamma) == deg2rad(-5))  # noqa: E702
    dop.constraint(initial(psi) == deg2rad(90))

    # Intermediate expressions (aerodynamics)
    r = dop.expression("r", R_e + h)
    g = dop.expression("g", mu / r**2)
    rho = dop.expression("rho", rho_0 * exp(-h / h_r))
    alpha_deg = dop.expression("alpha_deg", (180 / pi) * alpha)
    L = dop.expression("L", 0.5 * S * rho * v**2 * (a_0 + a_1 * alpha_deg))
    D = dop.expression("D", 0.5 * S * rho * v**2 * (b_0 + b_1 * alpha_deg + b_2 * alpha_deg**2))

    # Equations of motion
    dop.constraint(derivative(h) == v * sin(gamma))
    dop.constraint(derivative(theta) == v * cos(gamma) * cos(psi) / r)
    dop.constraint(derivative(phi) == v * cos(gamma) * sin(psi) / (r * cos(theta)))
    dop.constraint(derivative(v) == -D / m - g * sin(gamma))
    dop.constraint(derivative(gamma) == L * cos(beta) / (m * v) + cos(gamma) * (v / r - g / v))
    dop.constraint(derivative(psi) == L * sin(beta) / (m * v * cos(gamma)) +
                   v * cos(gamma) * sin(psi) * sin(theta) / (r * cos(theta)))  # fmt: skip

    # Warm-start with linear guesses
    warmstart(dop, linear_interpolant(2.6e5, 0.8e5), h)
    warmstart(dop, linear_interpolant(0.0, deg2rad(45)), theta)
    warmstart(dop, linear_interpolant(0.0, deg2rad(50)), phi)
    warmstart(dop, linear_interpolant(25600.0, 2500.0), v)
    warmstart(dop, linear_interpolant(deg2rad(-1), deg2rad(-5)), gamma)
    warmstart(dop, linear_interpolant(deg2rad(90), deg2rad(-20)), psi)

    # Maximise crossrange (final latitude)
    dop.objective("max", final(theta))
    variables: dict[str, Any] = {"t": t, "h": h, "theta": theta, "phi": phi, "v": v,
                                 "gamma": gamma, "psi": psi, "alpha": alpha,
                                 "beta": beta}  # fmt: skip
    if altitude_parameter:
        variables["h0"] = h0
    return dop, variables


def plot(dop: DynModel, v: dict[str, Any], output: Path) -> list[Path]:
    """The seed's figures: the 3-D trajectory, and the eight state and control panels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    def kilo(values: np.ndarray) -> np.ndarray:
        kilos: np.ndarray = values / 1000
        return kilos

    labels = ["Longitude (deg)", "Latitude (deg)", "Altitude (kft)"]
    axis = judo.plot_path(dop, v["phi"], v["theta"], v["h"], labels=labels,
                          transforms=[np.rad2deg, np.rad2deg, kilo])  # fmt: skip
    trajectory_path = Path(output) / "space_shuttle_trajectory.png"
    trajectory = axis.figure
    assert isinstance(trajectory, Figure)  # the axis's own figure, not a subfigure
    trajectory.savefig(trajectory_path, dpi=120)
    plt.close(trajectory)

    panels: list[tuple[str, str, Callable[[np.ndarray], np.ndarray]]] = [
        ("h", "Altitude (kft)", kilo),
        ("theta", "Latitude (deg)", np.rad2deg),
        ("phi", "Longitude (deg)", np.rad2deg),
        ("v", "Velocity (kft/s)", kilo),
        ("gamma", "Flight path angle (deg)", np.rad2deg),
        ("psi", "Azimuth (deg)", np.rad2deg),
        ("alpha", "Angle of attack (deg)", np.rad2deg),
        ("beta", "Bank angle (deg)", np.rad2deg),
    ]
    figure = judo.plot(dop, [v[name] for name, _, _ in panels], labels=[p[1] for p in panels],
                       transforms=[p[2] for p in panels], columns=2)  # fmt: skip
    for axis in figure.axes[-2:]:
        axis.set_xlabel("Time (s)")
    states_path = Path(output) / "space_shuttle_states.png"
    figure.savefig(states_path, dpi=120)
    plt.close(figure)
    return [trajectory_path, states_path]


def main(output: Path = Path(".")) -> tuple[DynModel, dict[str, Any]]:
    """Solve, print the summary and the answers against the references, write the figures."""
    dop, v = build()
    optimize(dop)
    print(dop.summary())
    crossrange = np.rad2deg(dop.value(final(v["theta"])))
    print(f"crossrange theta(tf) = {crossrange:.5f} deg  (Betts 2010: 34.1412 deg)")
    print(f"final time tf        = {phase_final(v['t']):.3f} s  (Betts 2010: 2008.59 s)")
    for path in plot(dop, v, output):
        print(f"wrote {path}")
    return dop, v


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
