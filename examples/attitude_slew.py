"""A satellite's rest-to-rest attitude slew, with a quaternion vector state of unit norm.

Turn a rigid body with principal inertias J = diag(1, 1.5, 2) by 90 degrees about the axis
(1, 1, 1) / sqrt 3 in 5 s, from rest to rest, with torques |tau_i| <= 0.4, at least energy
(min 1/2 int |tau|^2 dt; the rotational dynamics after Wie 2008, *Space Vehicle Dynamics and
Control*, ch. 7):

    q = (q0, v) a unit quaternion,  v' = 1/2 (q0 w + v x w),
    J w' = tau - w x (J w),  q @ q == 1 along the slew.

The attitude q, the rate w and the torque tau are vector variables: the model is written with
numpy (`np.cross`, `@`) on them. The scalar part q0 is not integrated: the unit-norm path
constraint `q @ q == 1` fixes it (a differential-algebraic model of index 1), so the norm
holds at every node, where integrating all four components would only keep it to the
method's accuracy (and a norm constraint on top would be redundant).

The optimum, J* = 0.27112453709394, comes from an independent hand-written Radau collocation
of the seven-state ODE form in CasADi (`benchmarks/references/attitude_slew.py`, two meshes
agreeing to 1.5e-9).

    python examples/attitude_slew.py [output folder]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from judo import DynModel, derivative, dyn_value, final, initial, integral, interesso
from judo.interface import OptimizerLike

INERTIA = np.diag([1.0, 1.5, 2.0])
TF, TORQUE = 5.0, 0.4
AXIS = np.ones(3) / math.sqrt(3)
ANGLE = math.pi / 2
REFERENCE = 0.27112453709394  # benchmarks/references/attitude_slew.py


def build(
    optimizer: OptimizerLike = interesso.Optimizer,
) -> tuple[DynModel, dict[str, Any]]:
    """The slew; returns the model and its vector variables by name."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == TF)
    # The scalar part stays positive on a turn under 180 degrees: its bound picks the root.
    q = dop.variable("q", 4, defined_on=t, lower=[0, -1, -1, -1])
    w = dop.variable("w", 3, defined_on=t)
    tau = dop.variable("tau", 3, defined_on=t, lower=-TORQUE, upper=TORQUE)
    scalar, vector = q[0], q[1:]

    dop.constraint(derivative(vector) == 0.5 * (scalar * w + np.cross(vector, w)))
    dop.constraint(derivative(w) == np.linalg.inv(INERTIA) @ (tau - np.cross(w, INERTIA @ w)))
    dop.constraint(q @ q == 1, name="unit norm")

    dop.constraint(initial(vector) == 0)
    dop.constraint(initial(w) == 0)
    dop.constraint(final(vector) == math.sin(ANGLE / 2) * AXIS, name="attitude")
    dop.constraint(final(w) == 0, name="at rest")
    dop.objective("min", integral(0.5 * tau @ tau))

    # A rotation about the axis at a uniform rate, as an array of q's shape at each time.
    def turning(time: float) -> np.ndarray:
        half = 0.5 * ANGLE * time / TF
        return np.concatenate([[math.cos(half)], math.sin(half) * AXIS])

    dop.warmstart(q, turning)
    dop.warmstart(w, ANGLE / TF * AXIS)
    return dop, {"t": t, "q": q, "w": w, "tau": tau}


def main(output: Path) -> None:
    dop, v = build()
    dop.optimize()
    print(dop.summary())
    q = dyn_value(dop, v["q"])
    times = np.linspace(0.0, TF, 201)
    q_final = q(TF)
    angle = 2 * math.degrees(math.acos(q_final[0]))
    print(f"J = {dop.objective_value():.11f} (reference {REFERENCE:.11f})")
    drift = np.max(np.abs(np.linalg.norm(q(times), axis=-1) - 1))
    print(f"turned {angle:.6f} deg; |q| - 1 at most {drift:.1e} (between the nodes)")
    print(f"largest torque {np.max(np.abs(dyn_value(dop, v['tau'])(times))):.4f} (bound {TORQUE})")

    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, 3, figsize=(12, 3.5), layout="constrained")
    for quantity, axis, label in (("q", axes[0], "q"), ("w", axes[1], "ω (rad/s)"),
                                  ("tau", axes[2], "τ (N m)")):  # fmt: skip
        values = dyn_value(dop, v[quantity])(times)
        axis.plot(times, values, label=[f"{quantity}[{k}]" for k in range(values.shape[1])])
        axis.set_xlabel("t (s)")
        axis.set_ylabel(label)
        axis.legend(fontsize="small")
    figure.savefig(output / "attitude_slew.png", dpi=120)
    print(f"wrote {output / 'attitude_slew.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
