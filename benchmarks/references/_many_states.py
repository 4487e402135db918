"""Many-state problems with bounded controls, beside the heat equation: what
``benchmarks/heat_growth.py --barrier`` solves with judo's defaults and with IPOPT's monotone
barrier, to measure the many-state rule of ``solvers/ipopt.py`` (``MANY_STATES_BARRIER``).

- ``chain``: ``states`` first-order lags x_i' = u - (i + 1) x_i driven by one control
  ``|u| <= 1``, the first from rest to 0.5 at t = 1, min int u^2 (as ``tests/interesso/
  test_solvers.py``'s chain);
- ``springs``: ``masses`` on cubic springs (force d + d^3 / 2, damping 0.1), the first pushed
  by ``|f| <= 1``, from rest to rest with the last at 0.5, in free time: min tf + int f^2 / 10;
- ``oscillators``: ``count`` van der Pol oscillators coupled to their neighbours (0.3), each
  with a control ``|u_i| <= 0.75``, over [0, 5]: min int sum (x_i^2 + y_i^2 + u_i^2).
"""

from __future__ import annotations

from typing import Any

from judo import DynModel, derivative, final, initial, integral


def chain(optimizer: Any, states: int) -> DynModel:
    """The lags (see the module)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    x = [dop.variable(f"x{i}", defined_on=t) for i in range(states)]
    for i in range(states):
        dop.constraint(derivative(x[i]) == u - (i + 1) * x[i])
        dop.constraint(initial(x[i]) == 0)
    dop.constraint(final(x[0]) == 0.5)
    dop.objective("min", integral(u**2))
    return dop


def springs(optimizer: Any, masses: int) -> DynModel:
    """The masses on springs (see the module)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 20)
    dop.constraint(final(t) >= 1)
    q = [dop.variable(f"q{i}", defined_on=t) for i in range(masses)]
    v = [dop.variable(f"v{i}", defined_on=t) for i in range(masses)]
    f = dop.variable("f", defined_on=t, lower=-1, upper=1)

    def spring(d: Any) -> Any:
        return d + 0.5 * d**3

    for i in range(masses):
        left = q[i - 1] if i else 0
        force = -spring(q[i] - left) + (spring(q[i + 1] - q[i]) if i + 1 < masses else 0)
        if i == 0:
            force = force + f
        dop.constraint(derivative(q[i]) == v[i])
        dop.constraint(derivative(v[i]) == force - 0.1 * v[i])
        dop.constraint(initial(q[i]) == 0)
        dop.constraint(initial(v[i]) == 0)
        dop.constraint(final(v[i]) == 0)
        dop.warmstart(q[i], lambda time: 0.05 * time)
    dop.constraint(final(q[masses - 1]) == 0.5)
    dop.objective("min", final(t) + integral(0.1 * f**2))
    return dop


def oscillators(optimizer: Any, count: int) -> DynModel:
    """The coupled oscillators (see the module)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 5)
    x = [dop.variable(f"x{i}", defined_on=t) for i in range(count)]
    y = [dop.variable(f"y{i}", defined_on=t) for i in range(count)]
    u = [dop.variable(f"u{i}", defined_on=t, lower=-0.75, upper=0.75) for i in range(count)]
    cost = 0
    for i in range(count):
        coupling = 0.3 * ((x[i - 1] if i else 0) - 2 * x[i] + (x[i + 1] if i + 1 < count else 0))
        dop.constraint(derivative(x[i]) == y[i])
        dop.constraint(derivative(y[i]) == -x[i] + (1 - x[i] ** 2) * y[i] + coupling + u[i])
        dop.constraint(initial(x[i]) == 1 - 0.1 * i)
        dop.constraint(initial(y[i]) == 0)
        cost = cost + x[i] ** 2 + y[i] ** 2 + u[i] ** 2
    dop.objective("min", integral(cost))
    return dop


BUILDERS = {"chain": chain, "springs": springs, "oscillators": oscillators}
# The rows of heat_growth.py --barrier: (builder, size), 8 to 16 states each.
CASES = [
    ("chain", 8),
    ("chain", 16),
    ("springs", 4),
    ("springs", 6),
    ("oscillators", 4),
    ("oscillators", 6),
]
