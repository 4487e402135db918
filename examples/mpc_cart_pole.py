"""Model-predictive control of the cart-pole: swing the pole up and keep it up under a push.

The swing-up of ``cart_pole.py`` becomes a receding-horizon controller: its initial state is
four parameters (``r0``, ``nu0``, ``theta0``, ``omega0``) that each step sets to the measured
state, and every 0.1 s the controller re-solves the 2 s horizon on its fixed mesh of 20
intervals (warm-started from its last plan shifted by one interval, building nothing) and
applies the plan's force until the next sample. The plant is the same dynamics, measured with
a little noise; at t = 2.5 s a push (a torque pulse for 0.1 s) knocks the pole, and the
controller catches it.

Run it with ``python examples/mpc_cart_pole.py``: it prints the steps' statuses and times and
writes ``mpc_cart_pole.png`` (pole angle, cart position and force in closed loop).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

import judo
from judo import DynModel, cos, derivative, final, initial, integral, interesso, pi, sin, warmstart
from judo.interesso import RadauIIA
from judo.mpc import ClosedLoop, Controller, simulate

g = 9.81  # gravitational acceleration (m/s^2)
l = 0.5  # pole half-length (m)  # noqa: E741  (the seed's name)
m_1 = 1.0  # cart mass (kg)
m_2 = 0.3  # pole mass (kg)
horizon = 2.0  # the prediction horizon (s)
u_max = 20.0  # maximum force (N)
r_max = 2.0  # maximum cart displacement (m)


# --8<-- [start:model]
def build(intervals: int = 20, degree: int = 3) -> tuple[DynModel, dict[str, Any]]:
    """The swing-up over one horizon, its initial state four parameters; its variables by
    name."""
    # One solve on a fixed mesh (no refinement): the controller's mesh.
    dop = DynModel(interesso.Optimizer(points=RadauIIA(degree), intervals=intervals,
                                       tolerance=None))  # fmt: skip
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == horizon)

    r = dop.variable("r", defined_on=t, lower=0, upper=r_max)  # cart position (m)
    nu = dop.variable("nu", defined_on=t)  # cart velocity (m/s)
    theta = dop.variable("theta", defined_on=t)  # pole angle (rad)
    omega = dop.variable("omega", defined_on=t)  # pole angular velocity (rad/s)
    u = dop.variable("u", defined_on=t, lower=-u_max, upper=u_max)  # force (N)

    # The measured state: parameters that every step sets.
    measured = {}
    for state in (r, nu, theta, omega):
        measured[state] = dop.parameter(f"{state.name}0", 0.0)
        dop.constraint(initial(state) == measured[state])

    # Upright, at rest, 1 m along, at the horizon's end.
    dop.constraint(final(r) == 1)
    dop.constraint(final(nu) == 0)
    dop.constraint(final(theta) == pi)
    dop.constraint(final(omega) == 0)

    dop.constraint(derivative(r) == nu)
    dop.constraint(derivative(nu) == (l * m_2 * sin(theta) * omega**2 + u
                                      + m_2 * g * cos(theta) * sin(theta))
                                     / (m_1 + m_2 * sin(theta)**2))  # fmt: skip
    dop.constraint(derivative(theta) == omega)
    dop.constraint(derivative(omega) == (-l * m_2 * cos(theta) * sin(theta) * omega**2
                                         - u * cos(theta) - (m_1 + m_2) * g * sin(theta))
                                        / (l * (m_1 + m_2 * sin(theta)**2)))  # fmt: skip
    dop.objective("min", integral(u**2))

    # The first plan starts from the seed's straight lines.
    warmstart(dop, lambda time: time / horizon, r)
    warmstart(dop, lambda time: pi * time / horizon, theta)
    return dop, {"t": t, "r": r, "nu": nu, "theta": theta, "omega": omega, "u": u,
                 "measured": measured}  # fmt: skip


# --8<-- [end:model]


def push(time: float, state: np.ndarray) -> np.ndarray:
    """The disturbance: an angular acceleration of 15 rad/s^2 on the pole for 0.1 s from
    t = 2.5 s (added to the plant's rates, in the order r, nu, theta, omega)."""
    return np.array([0.0, 0.0, 0.0, 15.0 if 2.5 <= time < 2.6 else 0.0])


def run(steps: int = 50, noise: float = 1e-3, seed: int = 1) -> tuple[ClosedLoop, dict]:
    """The closed loop from hanging at rest: ``steps`` samples of 0.1 s."""
    dop, v = build()
    controller = Controller(dop, v["measured"])
    loop = simulate(controller, [0.0, 0.0, 0.0, 0.0], steps, disturbance=push, noise=noise,
                    seed=seed)  # fmt: skip
    return loop, v


def main(output: Path = Path(".")) -> ClosedLoop:
    """Run the closed loop, print what the steps did, and write the figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    loop, v = run()
    seconds = [record.seconds for record in loop.records]
    statuses = {record.status.name for record in loop.records}
    print(f"{len(loop.records)} steps, statuses {sorted(statuses)}, {loop.fallbacks} fallbacks")
    print(f"solve time per step: median {1e3 * np.median(seconds[1:]):.1f} ms "
          f"(first, cold: {1e3 * seconds[0]:.1f} ms)")  # fmt: skip
    print(f"final state: r = {loop.states[-1, 0]:.3f} m, theta = {loop.states[-1, 2]:.4f} rad")
    labels = ["Pole angle θ (rad)", "Cart position r (m)", "Control force u (N)"]
    figure = judo.plot(loop, [v["theta"], v["r"], v["u"]], labels=labels)
    for axis in figure.axes:
        axis.axvspan(2.5, 2.6, color="tab:orange", alpha=0.3, lw=0)  # the push
    figure.axes[-1].set_xlabel("Time (s)")
    path = Path(output) / "mpc_cart_pole.png"
    figure.savefig(path, dpi=120)
    plt.close(figure)
    print(f"wrote {path}")
    return loop


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
