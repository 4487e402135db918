"""The NLP's scaling, measured: judo's rule against no scaling, the old rule and hand-written
CasADi collocation on the same mesh and point family.

For each problem, one solve on a fixed mesh (``tolerance=None``) of

- ``judo``: the default ``interesso.Optimizer`` (the scaling rule of
judo.interesso.transcription.starts);
- ``judo unscaled``: ``Optimizer(scaling=False)``;
- ``judo old rule``: the rule before this benchmark was written (a variable scaled by its
  largest bound whenever both are finite, a free time by its largest finite bound, an
  unguessed free final time started on its upper bound), patched in below;
- ``hand LGR``: plain CasADi written here (no judo): the same Legendre-Gauss-Radau collocation
  as judo's ``Radau`` (collocation at each interval's left end and interior LGR points, the
  state also at the right end), same mesh, same guesses, ``expand=True``,
  ``detect_simple_bounds=True``, variables scaled by hand nominals where the problem gives
  them;
- for the stiff problems also ``hand Radau IIA`` (the flipped points, collocation at the right
  end: CasADi's ``collocation_points(d, 'radau')``) and ``judo Gauss``.

The seeds (cart-pole, shuttle) are built by ``examples/`` and solved on 50 Radau(3) intervals
against the hand-written Opti peer (benchmarks/peers/opti.py), and with the default mesh
refinement (judo variants only).

    python benchmarks/scaling.py                 # every problem (about 5 minutes)
    python benchmarks/scaling.py heat reactor    # some
    python benchmarks/scaling.py --diagnose      # why the stiff ones are slow (3 minutes)
    python benchmarks/scaling.py --near          # the rule's factor NEAR, swept (1 minute)

Every solve is capped at ``max_wall_time`` (60 s); iterations are the comparison that does
not depend on the machine.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.polynomial import legendre

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

CAP = {"max_wall_time": 60.0}


# ---- Problem statements: one definition read by judo and by the hand-written code ---------


@dataclass(frozen=True)
class Var:
    """A state or control: bounds, fixed ends (states), a guess (a function of t, or a
    number), a hand nominal for the hand-written transcription."""

    name: str
    lower: float = -math.inf
    upper: float = math.inf
    initial: float | None = None
    final: float | None = None
    guess: Callable | float | None = None
    nominal: float = 1.0


@dataclass(frozen=True)
class Spec:
    """A one-phase problem on [0, tf]: ``tf`` a number, or ``(lower, upper, guess)`` free;
    ``dynamics(x, u, ops)``, ``lagrange(x, u, ops)``, ``mayer(xf, tf, ops)``, minimised;
    ``mesh`` the normalised interval boundaries and ``degree`` the collocation points."""

    name: str
    states: tuple[Var, ...]
    controls: tuple[Var, ...]
    dynamics: Callable
    tf: float | tuple[float, float, float | None]
    lagrange: Callable | None = None
    mayer: Callable | None = None
    mesh: tuple[float, ...] = tuple(np.linspace(0, 1, 21))
    degree: int = 4
    stiff: bool = False
    note: str = ""
    tags: tuple[str, ...] = field(default=())


def judo_model(spec: Spec, optimizer: object):  # noqa: ANN201
    """The judo model of a statement, as judo's documentation writes one."""
    import judo
    from judo import DynModel, derivative, final, initial, integral

    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    if isinstance(spec.tf, tuple):
        lower, upper, guess = spec.tf
        if lower > 0:
            dop.constraint(final(t) >= lower)
        dop.constraint(final(t) <= upper)
        if guess is not None:
            dop.warmstart(final(t), guess)
    else:
        dop.constraint(final(t) == spec.tf)
    x = []
    for s in spec.states:
        bounds = {k: v for k, v in (("lower", s.lower), ("upper", s.upper)) if math.isfinite(v)}
        v = dop.variable(s.name, defined_on=t, start=s.guess, **bounds)
        if s.initial is not None:
            dop.constraint(initial(v) == s.initial)
        if s.final is not None:
            dop.constraint(final(v) == s.final)
        x.append(v)
    u = []
    for c in spec.controls:
        bounds = {k: v for k, v in (("lower", c.lower), ("upper", c.upper)) if math.isfinite(v)}
        u.append(dop.variable(c.name, defined_on=t, start=c.guess, **bounds))
    for v, rate in zip(x, spec.dynamics(x, u, judo)):
        dop.constraint(derivative(v) == rate)
    objective = 0
    if spec.lagrange is not None:
        objective = objective + integral(spec.lagrange(x, u, judo))
    if spec.mayer is not None:
        objective = objective + spec.mayer([final(v) for v in x], final(t), judo)
    dop.objective("min", objective)
    judo_model.variables = {v.name: v for v in x + u} | {"t": t}  # the last model's, by name
    return dop


# ---- Hand-written collocation (plain CasADi and NumPy) -----------------------------------


def lgr(n: int) -> np.ndarray:
    """The n Legendre-Gauss-Radau points on [-1, 1) with -1: the roots of P_{n-1} + P_n."""
    coefficients = np.zeros(n + 1)
    coefficients[n - 1:] = 1.0
    return np.sort(np.real(legendre.legroots(coefficients)))


def differentiation(support: np.ndarray) -> np.ndarray:
    """The Lagrange differentiation matrix on ``support`` (barycentric formula)."""
    m = support.size
    w = np.array([1.0 / np.prod([support[j] - support[k] for k in range(m) if k != j])
                  for j in range(m)])  # fmt: skip
    D = np.zeros((m, m))
    for i in range(m):
        for j in range(m):
            if i != j:
                D[i, j] = w[j] / w[i] / (support[i] - support[j])
        D[i, i] = -D[i].sum()
    return D


def quadrature(points: np.ndarray) -> np.ndarray:
    """Interpolatory quadrature weights on [-1, 1] for ``points``."""
    m = points.size
    V = np.vander(points, m, increasing=True).T
    moments = np.array([(1 - (-1) ** (k + 1)) / (k + 1) for k in range(m)])
    return np.linalg.solve(V, moments)


def hand(spec: Spec, family: str = "lgr", options: dict | None = None, row_divisor: float = 1.0,
         objective_factor: float = 1.0, singular_values: bool = False) -> dict:
    """One solve of ``spec`` by hand-written collocation: ``family`` "lgr" (judo's Radau:
    collocation at the left end and the interior LGR points) or "radau-iia" (at the interior
    points and the right end). For the diagnosis: every defect divided by ``row_divisor``, the
    objective multiplied by ``objective_factor``, and with ``singular_values`` the largest and
    smallest singular values of the defects' Jacobian in the free variables at the guess."""
    started = time.perf_counter()
    d, edges = spec.degree, np.asarray(spec.mesh)
    K = edges.size - 1
    if family == "lgr":
        colloc = lgr(d)
        support = np.append(colloc, 1.0)
        rows = differentiation(support)[:d]
        collocation_columns = list(range(d))
    else:
        colloc = np.sort(-lgr(d))
        support = np.append(-1.0, colloc)
        rows = differentiation(support)[1:]
        collocation_columns = list(range(1, d + 1))
    weights = quadrature(colloc)
    nx, nu = len(spec.states), len(spec.controls)
    x_nom = np.array([s.nominal for s in spec.states])
    u_nom = np.array([c.nominal for c in spec.controls])
    free = isinstance(spec.tf, tuple)
    X = ca.MX.sym("X", nx, K * d + 1)
    U = ca.MX.sym("U", nu, K * d)
    T = ca.MX.sym("T") if free else None
    tf = T * (spec.tf[2] or 1.0) if free else spec.tf
    xs, us = ca.MX.sym("x", nx), ca.MX.sym("u", nu)
    xp = [xs[i] * x_nom[i] for i in range(nx)]  # lists of scalars, as judo's side gets
    up = [us[i] * u_nom[i] for i in range(nu)]
    integrand = spec.lagrange(xp, up, ca) if spec.lagrange is not None else 0
    F = ca.Function("F", [xs, us], [ca.vertcat(*spec.dynamics(xp, up, ca)) / x_nom, integrand])
    # Node k*d + j: the state at interval k's support point j; controls at collocation points.
    state_cols = [k * d + j for k in range(K) for j in collocation_columns]
    fx, fl = F.map(K * d)(X[:, state_cols], U)
    widths = np.diff(edges)
    defects, J = [], 0
    for k in range(K):
        h = tf * widths[k]
        block = X[:, k * d:(k + 1) * d + 1]
        rates = fx[:, k * d:(k + 1) * d]
        defects.append(ca.vec(block @ ca.DM(rows).T - h / 2 * rates) / row_divisor)
        J = J + h / 2 * ca.mtimes(fl[:, k * d:(k + 1) * d], ca.DM(weights))
    if spec.mayer is not None:
        J = J + spec.mayer([X[i, -1] * x_nom[i] for i in range(nx)], tf, ca)
    # Bounds, fixed ends and guesses (judo's rule: the user's guess, else the line between
    # fixed ends, else the fixed value, else zero, clipped into the bounds).
    span = spec.tf[2] if free and spec.tf[2] is not None else (
        spec.tf[1] if free else spec.tf)  # fmt: skip
    tau = np.concatenate([edges[k] + (support[:-1] + 1) / 2 * widths[k] for k in range(K)] + [[1]])
    if family != "lgr":
        tau = np.concatenate([[0.0]] + [edges[k] + (support[1:] + 1) / 2 * widths[k]
                                        for k in range(K)])  # fmt: skip
    control_tau = tau[state_cols]
    lbx, ubx, x0 = (np.zeros((nx, K * d + 1)) for _ in range(3))
    for i, s in enumerate(spec.states):
        lbx[i], ubx[i] = s.lower, s.upper
        if s.initial is not None:
            lbx[i, 0] = ubx[i, 0] = s.initial
        if s.final is not None:
            lbx[i, -1] = ubx[i, -1] = s.final
        x0[i] = _guess(s, tau * span)
    lbu, ubu, u0 = (np.zeros((nu, K * d)) for _ in range(3))
    for i, c in enumerate(spec.controls):
        lbu[i], ubu[i] = c.lower, c.upper
        u0[i] = _guess(c, control_tau * span)
    z = [ca.vec(X), ca.vec(U)]
    lbz = [(lbx / x_nom[:, None]).ravel("F"), (lbu / u_nom[:, None]).ravel("F")]
    ubz = [(ubx / x_nom[:, None]).ravel("F"), (ubu / u_nom[:, None]).ravel("F")]
    z0 = [(x0 / x_nom[:, None]).ravel("F"), (u0 / u_nom[:, None]).ravel("F")]
    if free:
        nominal = spec.tf[2] or 1.0
        z.append(T)
        lbz.append([spec.tf[0] / nominal])
        ubz.append([spec.tf[1] / nominal])
        z0.append([span / nominal])
    nlp = {"x": ca.vertcat(*z), "f": objective_factor * J, "g": ca.vertcat(*defects)}
    if singular_values:
        jacobian = ca.Function("jacobian", [nlp["x"]], [ca.jacobian(nlp["g"], nlp["x"])])
        lower, upper = np.concatenate(lbz), np.concatenate(ubz)
        matrix = np.array(jacobian(np.concatenate(z0)).full())[:, lower < upper]
        values = np.linalg.svd(matrix, compute_uv=False)
        return {"largest": values[0], "smallest": values[-1]}
    plugin = {"expand": True, "detect_simple_bounds": True, "print_time": False,
              "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-8, **CAP, **(options or {})}}
    solver = ca.nlpsol("hand", "ipopt", nlp, plugin)
    result = solver(x0=np.concatenate(z0), lbx=np.concatenate(lbz), ubx=np.concatenate(ubz),
                    lbg=0, ubg=0)  # fmt: skip
    stats = solver.stats()
    return {"iterations": stats["iter_count"], "status": stats["return_status"],
            "objective": float(result["f"]), "time": time.perf_counter() - started}


def _guess(variable: Var, times: np.ndarray) -> np.ndarray:
    if callable(variable.guess):
        values = np.array([float(variable.guess(t)) for t in times])
    elif variable.guess is not None:
        values = np.full(times.shape, float(variable.guess))
    elif variable.initial is not None and variable.final is not None:
        values = variable.initial + (variable.final - variable.initial) * times / times[-1]
    else:
        fixed = variable.initial if variable.initial is not None else variable.final
        values = np.full(times.shape, 0.0 if fixed is None else fixed)
    return np.clip(values, variable.lower, variable.upper)


# ---- The old rule, patched in for comparison ----------------------------------------------


def old_variable_scale(variable, times, span):  # noqa: ANN001, ANN201
    """The rule before: both bounds finite -> the largest bound, else the guess or bound."""
    from judo.interesso.transcription.starts import evaluate_guess

    bounds = [b for b in (variable.lower, variable.upper) if math.isfinite(b)]
    candidates = [abs(b) for b in bounds]
    guess = None
    if len(bounds) < 2:
        guess = evaluate_guess(variable, times) if times is not None else None
        if guess is None and times is None and variable.start is not None:
            guess = np.array([float(variable.start)])
        if guess is not None:
            candidates.append(float(np.max(np.abs(guess))))
    scale = max(candidates, default=0.0)
    if len(bounds) < 2 and guess is None:
        scale = max(scale, 1.0)
    return max(scale, 1e-20) if scale > 0 else 1.0


def old_time_scale(guess, bounds, span):  # noqa: ANN001, ANN201
    finite = [abs(v) for v in (*bounds, guess) if math.isfinite(v) and v != 0]
    return max(finite) if finite else 1.0


def old_phase_time_guess(phase):  # noqa: ANN001, ANN201
    def pick(start, bounds):  # noqa: ANN001, ANN202
        lower, upper = bounds
        if lower == upper:
            return lower
        if start is not None:
            return start
        return upper if math.isfinite(upper) else lower

    return (float(pick(phase.initial_start, phase.initial_time.bounds())),
            float(pick(phase.final_start, phase.final_time.bounds())))  # fmt: skip


@contextlib.contextmanager
def old_rule() -> Iterator[None]:
    from judo.interesso.transcription import collocation

    names = ("variable_scale", "time_scale", "phase_time_guess")
    saved = {name: getattr(collocation, name) for name in names}
    collocation.variable_scale = old_variable_scale
    collocation.time_scale = old_time_scale
    collocation.phase_time_guess = old_phase_time_guess
    try:
        yield
    finally:
        for name, value in saved.items():
            setattr(collocation, name, value)


# ---- The problems --------------------------------------------------------------------------

HEAT_N = 30
DZ = 1.0 / (HEAT_N + 1)


def heat(n: int = HEAT_N) -> Spec:
    """The heat equation u_t = u_zz on (0, 1) by the method of lines: ``n`` interior nodes
    (the states, from zero), the left end's value the control, the right end held at zero;
    tracking 0.5 sin(pi z) with a small control cost, over [0, 1]."""
    dz = 1.0 / (n + 1)
    target = [0.5 * math.sin(math.pi * (i + 1) * dz) for i in range(n)]

    def dynamics(x, u, ops):  # noqa: ANN001, ANN202
        """x_i' = (x_{i-1} - 2 x_i + x_{i+1}) / dz^2, x_0 = u (boundary control), x_{n+1} = 0."""
        rates = []
        for i in range(n):
            left = u[0] if i == 0 else x[i - 1]
            right = 0 if i == n - 1 else x[i + 1]
            rates.append((left - 2 * x[i] + right) / dz**2)
        return rates

    def cost(x, u, ops):  # noqa: ANN001, ANN202
        return sum((x[i] - target[i]) ** 2 for i in range(n)) * dz + 1e-3 * u[0] ** 2

    return Spec(
        f"heat equation, {n} states", tuple(Var(f"x{i}", initial=0.0) for i in range(n)),
        (Var("u"),), dynamics, 1.0, lagrange=cost, stiff=True,
        note=f"eigenvalues to -{4 / dz**2:.0f}; h = 0.05",
    )  # fmt: skip


def reactor_dynamics(x, u, ops):  # noqa: ANN001, ANN201
    """A batch reactor A -> B -> C (Ray's example) with a fast equilibrium A <-> D: Arrhenius
    rates from ~0.1 to ~5000 1/h over the temperature range (eigenvalues to about -8000)."""
    a, b, d = x
    T = u[0]
    k1 = 4e3 * ops.exp(-2500 / T)
    k2 = 6.2e5 * ops.exp(-5000 / T)
    k3 = 1e6 * ops.exp(-2000 / T)
    k4 = 5e5 * ops.exp(-2000 / T)
    return [-k1 * a - k3 * a + k4 * d, k1 * a - k2 * b, k3 * a - k4 * d]


def zermelo(upper: float) -> Spec:
    """A boat at unit speed crosses a river (y from 0 to 1) whose current 2 y (1 - y) pushes
    it along x, to land opposite its start, in least time; heading unbounded and unguessed."""
    return Spec(
        f"zermelo tf<={upper:g}",
        (Var("x", initial=0.0, final=0.0), Var("y", initial=0.0, final=1.0)),
        (Var("theta"),),
        lambda x, u, ops: [ops.cos(u[0]) + 2 * x[1] * (1 - x[1]), ops.sin(u[0])],
        (0.1, upper, 5.0),
        mayer=lambda xf, tf, ops: tf,
        tags=("loose",),
    )


def double_integrator(upper: float) -> Spec:
    return Spec(
        f"min-time double integrator tf<={upper:g}",
        (Var("x", initial=0.0, final=1.0), Var("v", initial=0.0, final=0.0)),
        (Var("u", lower=-1.0, upper=1.0),),
        lambda x, u, ops: [x[1], u[0]],
        (0.0, upper, 3.0),
        mayer=lambda xf, tf, ops: tf,
        tags=("loose", "literature"),
    )


def bryson_denham(bound: float, guess: float | None = None) -> Spec:
    name = f"Bryson-Denham |u|<={bound:g}" if math.isfinite(bound) else "Bryson-Denham"
    return Spec(
        name + ("" if guess is None else f", u guess {guess:g}"),
        (Var("x", upper=1 / 9, initial=0.0, final=0.0), Var("v", initial=1.0, final=-1.0)),
        (Var("u", lower=-bound, upper=bound, guess=guess),),
        lambda x, u, ops: [x[1], u[0]],
        1.0,
        lagrange=lambda x, u, ops: 0.5 * u[0] ** 2,
        tags=("loose", "literature"),
    )


def hypersensitive(tf: float, mesh: tuple[float, ...]) -> Spec:
    return Spec(
        f"hypersensitive tf={tf:g}",
        (Var("x", initial=1.0, final=1.5),),
        (Var("u"),),
        lambda x, u, ops: [-(x[0] ** 3) + u[0]],
        tf,
        lagrange=lambda x, u, ops: 0.5 * (x[0] ** 2 + u[0] ** 2),
        mesh=mesh,
        tags=("stiff", "literature"),
    )


def graded(tf: float, layer: float = 0.25, count: int = 14) -> tuple[float, ...]:
    """Intervals growing geometrically (x1.6) away from both ends, from ``layer`` wide at the
    boundary layers, and equal ones in the middle: 2 count + 4 intervals."""
    widths = layer * 1.6 ** np.arange(count)
    left = np.concatenate([[0.0], np.cumsum(widths)])
    middle = np.linspace(left[-1], tf - left[-1], 5)[1:-1]
    edges = np.concatenate([left, middle, tf - left[::-1]]) / tf
    return tuple(edges)


PROBLEMS: dict[str, Spec] = {
    "heat": heat(),
    "reactor": Spec(
        "batch reactor, fast A<->D",
        (Var("a", lower=0.0, initial=1.0), Var("b", lower=0.0, initial=0.0),
         Var("d", lower=0.0, initial=0.0)),
        (Var("T", lower=298.0, upper=398.0, guess=350.0, nominal=100.0),),
        reactor_dynamics, 1.0, mayer=lambda xf, tf, ops: -xf[1], stiff=True,
        note="max b(1); rates 0.1 to 5000 / h",
    ),  # fmt: skip
    "hyper10000": dataclasses.replace(hypersensitive(10000.0, graded(10000.0)),
                                      tags=("stiff", "literature", "refine")),
    "hyper20": hypersensitive(20.0, tuple(np.linspace(0, 1, 21))),
    "zermelo": zermelo(50.0),
    "zermelo-loose": zermelo(1e6),
    "dint": double_integrator(10.0),
    "dint-loose": double_integrator(1e6),
    "bryson": bryson_denham(math.inf),
    "bryson-tight": bryson_denham(10.0),
    "bryson-loose": bryson_denham(1e3),
    "bryson-guess-tight": bryson_denham(10.0, 2.0),
    "bryson-guess-loose": bryson_denham(1e3, 2.0),
    "singular": Spec(
        "singular arc", (Var("x", initial=1.0),), (Var("u", lower=-1.0, upper=1.0),),
        lambda x, u, ops: [u[0]], 2.0, lagrange=lambda x, u, ops: x[0] ** 2,
        tags=("literature",),
    ),
}


# ---- Running --------------------------------------------------------------------------------


def judo_run(build: Callable, optimizer_options: dict, old: bool = False) -> dict:
    from judo.interesso import Optimizer

    started = time.perf_counter()
    with old_rule() if old else contextlib.nullcontext():
        dop = build(Optimizer(solver_options=dict(CAP), **optimizer_options))
        dop.optimize()
        summary = dop.summary()
    try:
        objective = dop.objective_value()
    except Exception:  # noqa: BLE001  (no solution to read)
        objective = math.nan
    return {"iterations": summary.iterations, "status": dop.termination_status().name,
            "objective": objective, "time": time.perf_counter() - started, "model": dop}


def spec_rows(spec: Spec) -> list[tuple[str, dict]]:
    from judo.interesso import Mesh
    from judo.interesso.points import Gauss, Radau

    mesh = Mesh(spec.mesh, (spec.degree,) * (len(spec.mesh) - 1))
    fixed = {"tolerance": None, "mesh": mesh, "points": Radau(spec.degree)}

    def build(optimizer: object):  # noqa: ANN202
        return judo_model(spec, optimizer)

    rows = [
        ("judo", judo_run(build, fixed)),
        ("judo unscaled", judo_run(build, {**fixed, "scaling": False})),
        ("judo old rule", judo_run(build, fixed, old=True)),
        ("hand LGR", hand(spec, "lgr")),
    ]
    if "refine" in spec.tags:  # the default refinement from the default first mesh
        rows.append(("judo refined", judo_run(build, {})))
        rows.append(("judo unscaled refined", judo_run(build, {"scaling": False})))
        rows.append(("judo old rule refined", judo_run(build, {}, old=True)))
    if spec.stiff:
        rows.append(("hand Radau IIA", hand(spec, "radau-iia")))
        rows.append(("judo Gauss", judo_run(build, {**fixed, "points": Gauss(spec.degree)})))
    return rows


def seed_rows(name: str) -> list[tuple[str, dict]]:
    import cart_pole
    import space_shuttle
    from peers import opti
    from problems import PROBLEMS as PEERS

    from judo.interesso.points import Radau

    module = {"cart_pole": cart_pole, "space_shuttle": space_shuttle}[name]
    fixed = {"tolerance": None, "intervals": 50, "points": Radau(3)}
    rows = []
    for label, options in (("50 x Radau(3)", fixed), ("refined", {})):
        for variant, extra, old in (("judo", {}, False), ("judo unscaled", {"scaling": False},
                                    False), ("judo old rule", {}, True)):  # fmt: skip
            def build(optimizer: object):  # noqa: ANN202
                dop, variables = module.build(optimizer)
                build.t = variables["t"]
                return dop

            row = judo_run(build, {**options, **extra}, old=old)
            if name == "space_shuttle":
                from judo import phase_final

                row["objective"] *= 180 / math.pi  # crossrange in degrees
                row["status"] += f", tf {phase_final(build.t):.2f}"
            rows.append((f"{variant} {label}", row))
        if label != "refined":
            run = opti.solve(PEERS[name], 50, degree=3, cap=60.0)
            objective = run.objective
            status = f"{run.status}, tf {run.tf:.2f}"
            rows.append((f"hand Opti {label}", {"iterations": run.iterations, "status": status,
                                                "time": run.time, "objective": objective}))
    return rows


def sweep_near(factors: tuple[float, ...] = (1.5, 3.0, 10.0, 30.0, 100.0)) -> None:
    """Iterations of judo's default solve for each factor ``NEAR`` (how close a bound must be
    to the guess to set the scale): the problems with tight and loose bounds, and the seeds."""
    import cart_pole
    import space_shuttle

    from judo.interesso import Mesh
    from judo.interesso.points import Radau
    from judo.interesso.transcription import starts

    keys = ["zermelo", "zermelo-loose", "dint", "dint-loose", "bryson-guess-tight",
            "bryson-guess-loose", "bryson-tight"]  # fmt: skip
    print("| NEAR | " + " | ".join(keys) + " | shuttle 50 x Radau(3) | shuttle refined | "
          "cart-pole refined |")
    print("| ---: " * (len(keys) + 4) + "|")
    saved = starts.NEAR
    try:
        for factor in factors:
            starts.NEAR = factor
            row = []
            for key in keys:
                spec = PROBLEMS[key]
                mesh = Mesh(spec.mesh, (spec.degree,) * (len(spec.mesh) - 1))
                options = {"tolerance": None, "mesh": mesh}
                row.append(judo_run(lambda o, s=spec: judo_model(s, o), options)["iterations"])
            fixed = {"tolerance": None, "intervals": 50, "points": Radau(3)}
            row.append(judo_run(lambda o: space_shuttle.build(o)[0], fixed)["iterations"])
            row.append(judo_run(lambda o: space_shuttle.build(o)[0], {})["iterations"])
            row.append(judo_run(lambda o: cart_pole.build(o)[0], {})["iterations"])
            print(f"| {factor:g} | " + " | ".join(map(str, row)) + " |", flush=True)
    finally:
        starts.NEAR = saved


def diagnose() -> None:
    """Why the stiff problems are slow on judo's Radau points: the measurements."""
    spec = PROBLEMS["heat"]
    h, rate = 1.0 / 20, 4.0 / DZ**2  # interval length and the largest |eigenvalue|
    print(f"heat equation: h = {h}, largest |eigenvalue| {rate:.0f}, h |lambda| = {h * rate:.0f}")
    for family in ("lgr", "radau-iia"):
        values = hand(spec, family, singular_values=True)
        print(f"  {family:<10} defect Jacobian: largest singular value {values['largest']:.3g}, "
              f"smallest {values['smallest']:.3g}")
    for z in (-10.0, -100.0, -h * rate):
        print(f"  stability function at h lambda = {z:g}: LGR {stability('lgr', 4, z):+.3g}, "
              f"Radau IIA {stability('radau-iia', 4, z):+.3g}")
    print("  hand LGR variants (max_iter 200):")
    variants = {
        "as is": {},
        "defects / (1 + h/2 |lambda|)": {"row_divisor": 1 + h / 2 * rate},
        "objective x 1000": {"objective_factor": 1e3},
        "nlp_scaling_method none": {"options": {"nlp_scaling_method": "none"}},
        "mu_strategy adaptive": {"options": {"mu_strategy": "adaptive"}},
    }
    for label, keywords in variants.items():
        options = {"max_iter": 200, **keywords.pop("options", {})}
        row = hand(spec, "lgr", options=options, **keywords)
        print(f"    {label:<32} {row['iterations']:>4} iterations, {row['status']}, "
              f"objective {row['objective']:.6g}", flush=True)


def stability(family: str, degree: int, z: float) -> float:
    """R(z): the collocation step's growth of x' = lambda x over one interval, z = h lambda."""
    if family == "lgr":
        support = np.append(lgr(degree), 1.0)
        rows, known = differentiation(support)[:degree], 0
        rows = rows - z / 2 * np.eye(degree, degree + 1)
    else:
        support = np.append(-1.0, np.sort(-lgr(degree)))
        rows, known = differentiation(support)[1:], 0
        rows = rows - z / 2 * np.eye(degree, degree + 1, 1)
    values = np.linalg.solve(rows[:, 1:], -rows[:, known])
    return float(values[-1])


def main(names: list[str]) -> None:
    header = "| problem | variant | iterations | time s | status | objective |"
    print(header)
    print("| --- | --- | ---: | ---: | --- | ---: |")
    for name in names:
        rows = seed_rows(name) if name in ("cart_pole", "space_shuttle") else spec_rows(
            PROBLEMS[name])
        title = name if name in ("cart_pole", "space_shuttle") else PROBLEMS[name].name
        for label, row in rows:
            print(f"| {title} | {label} | {row['iterations']} | {row['time']:.2f} | "
                  f"{row['status']} | {row['objective']:.10g} |", flush=True)


if __name__ == "__main__":
    if sys.argv[1:] == ["--diagnose"]:
        diagnose()
    elif sys.argv[1:] == ["--near"]:
        sweep_near()
    else:
        main(sys.argv[1:] or [*PROBLEMS, "cart_pole", "space_shuttle"])
