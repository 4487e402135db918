"""Interesso with mesh refinement on problems that are hard for a fixed mesh, against optima
known independently of judo.

Each reference below is either closed form, from the literature, or computed here by SciPy's
``solve_bvp`` on Pontryagin's necessary conditions (never by judo). The problems:

* bang-bang: the minimum-time double integrator, with the switch on and off the mesh;
* a state-constraint arc: the Bryson-Denham problem;
* a singular arc: x' = u, |u| <= 1, min int x^2, and the same problem with nonlinear dynamics;
* boundary layers: the hyper-sensitive problem of Rao and Mease.

What the assessed accuracy measures (README, "Accuracy, measured and refined") is the dynamics
residual of the solution's polynomials, not the distance to the optimum. On a smooth problem
(the hyper-sensitive one) the objective error tracks the assessed error and ends far below
it; where the optimal control is not smooth (a switch, a junction with a constrained arc) the
objective error can be one to two orders of magnitude above it, because a polynomial control
cannot switch or kink inside an interval and the state constraint is imposed only at the
nodes (the control polynomial also leaves its bounds between nodes: max |u| = 1.35 in the
double integrator with an irrational switch). The tolerances asserted below are the observed
errors with a margin of about 3 to 10, and each comment gives the observed numbers (on
CasADi 3.8 / IPOPT with MUMPS, which are deterministic).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from judo import (
    DynModel,
    TerminationStatus,
    derivative,
    dyn_value,
    final,
    initial,
    integral,
    log,
    phase_final,
)
from judo.interesso import Optimizer, Radau

SOLVED = TerminationStatus.LOCALLY_SOLVED


def refined_and_met(dop: DynModel) -> None:
    """The solve ended LOCALLY_SOLVED with the assessed accuracy meeting the tolerance."""
    summary = dop.summary()
    assert dop.termination_status() is SOLVED, str(summary)
    assert summary.accuracy.met is True, str(summary)
    assert summary.accuracy.max_error <= summary.accuracy.tolerance


def honest(dop: DynModel, exact: float) -> bool:
    """No false certificate: either LOCALLY_SOLVED with the tolerance met and the objective
    within 10 x the tolerance of the exact one (relative to max(1, |J*|)), or OTHER_LIMIT with
    the tolerance honestly not met. Returns whether the tolerance was met."""
    summary = dop.summary()
    tolerance = summary.accuracy.tolerance
    error = abs(dop.objective_value() - exact) / max(1.0, abs(exact))
    if dop.termination_status() is SOLVED:
        assert summary.accuracy.met is True, str(summary)
        assert error <= 10 * tolerance, str(summary)
        return True
    assert dop.termination_status() is TerminationStatus.OTHER_LIMIT, str(summary)
    assert summary.accuracy.met is False
    return False


def first_sign_change(dop: DynModel, u: object, t0: float, tf: float) -> float:
    """The first time the control trajectory becomes negative: on a grid of step 1e-6 tf,
    then by bisection between the grid points around it (a switch on a mesh boundary a
    little off the grid would otherwise be read one grid step late)."""
    trajectory = dyn_value(dop, u)
    times = np.linspace(t0, tf, 1_000_001)
    index = int(np.argmax(trajectory(times) < 0))
    if index == 0:
        return float(times[0])
    lo, hi = float(times[index - 1]), float(times[index])
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if trajectory(mid) >= 0 else (lo, mid)
    return hi


# ---- 1. Bang-bang: the minimum-time double integrator ---------------------------------------


def double_integrator_times(v0: float) -> tuple[float, float]:
    """Switch time and final time of x'' = u, |u| <= 1, from (x, v) = (0, v0) to (1, 0).

    For 0 <= v0 < sqrt(2) the start lies below the switching curve x = 1 - v^2 / 2 (u = -1 into
    the target), so u = +1 up to the switch, then -1. On the first arc v = v0 + t and
    x = v0 t + t^2 / 2; meeting the curve, (v^2 - v0^2) / 2 = 1 - v^2 / 2, so the switch speed
    is v_s = sqrt(1 + v0^2 / 2), the switch time t_s = v_s - v0 and the final time
    t_f = t_s + v_s = 2 v_s - v0. Rest to rest (v0 = 0): t_s = 1, t_f = 2.
    """
    speed = math.sqrt(1 + v0**2 / 2)
    return speed - v0, 2 * speed - v0


def double_integrator(optimizer: Optimizer, v0: float = 0.0):  # noqa: ANN201
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == v0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    dop.optimize()
    return dop, t, u


@pytest.mark.parametrize("intervals", [20, 5])
def test_min_time_double_integrator_rest_to_rest(intervals: int) -> None:
    # tf = 2, switch at t = 1 (closed form above). On the default 20 intervals the switch, at
    # half the phase, is a mesh boundary and the first solve is already accurate: tf within
    # 1.9e-7, error 6.3e-9, no refinement. From 5 intervals it is inside the middle interval:
    # tf is 2.9e-3 off at first; the switch found there (1.0014) is put on a mesh boundary,
    # and two refinements (6 intervals, degree 5) get the switch within 1.1e-8 and tf within
    # 2e-8 (judo.interesso.switching.switches).
    dop, t, u = double_integrator(Optimizer(intervals=intervals))
    refined_and_met(dop)
    switch, tf = double_integrator_times(0.0)
    assert abs(phase_final(t) - tf) < 1e-6
    assert abs(dop.objective_value() - tf) < 1e-6
    assert abs(first_sign_change(dop, u, 0.0, phase_final(t)) - switch) < 1e-6
    steps = len(dop.summary().refinement)
    assert (steps == 1) if intervals == 20 else (steps >= 2)


@pytest.mark.parametrize(
    "tolerance, tf_error",
    [
        # Before the switch was put on the mesh: tf 1.22e-5 above the optimum at 1e-6 (the
        # control could not switch inside the interval holding t_s), 3.1e-8 at 1e-8.
        (1e-6, 1e-6),
        (1e-8, 1e-7),
    ],
)
def test_min_time_double_integrator_with_an_irrational_switch(
    tolerance: float, tf_error: float
) -> None:
    # From (0, v0 = 1): t_s = sqrt(3/2) - 1 = 0.22474..., t_f = 2 sqrt(3/2) - 1 = 1.44948...;
    # t_s / t_f is irrational, so no mesh of equal or bisected intervals has a boundary there.
    switch, tf = double_integrator_times(1.0)
    dop, t, u = double_integrator(Optimizer(tolerance=tolerance), v0=1.0)
    # The switch is found and put on a mesh boundary (judo.interesso.switching.switches), where ph
    # refinement alone left it inside an interval (issue 15): measured after 2 refinements at
    # 1e-6, tf 7.6e-8 off and the switch 4.1e-8; at 1e-8, tf 5.6e-9 and the switch 2.0e-9.
    met = honest(dop, tf)
    assert met
    assert len(dop.summary().refinement) >= 2
    assert abs(phase_final(t) - tf) < tf_error
    edges = dyn_value(dop, u).edges
    assert np.min(np.abs(edges - switch)) < 1e-6
    assert abs(first_sign_change(dop, u, 0.0, phase_final(t)) - switch) < 1e-6
    # Off the switch the control is bang-bang at its bounds.
    times = np.linspace(0, phase_final(t), 2001)
    control = dyn_value(dop, u)(times)
    away = np.abs(times - switch) > 1e-6
    assert np.max(np.abs(np.abs(control[away]) - 1)) < 1e-2


def test_double_integrator_fixed_coarse_mesh_is_wrong_and_refinement_fixes_it() -> None:
    switch, tf = double_integrator_times(0.0)
    # (a) One solve on 5 equal intervals, the switch mid-interval: LOCALLY_SOLVED with
    # tf = 2.00288 (2.9e-3 long) and the switch at 0.99583 (4.2e-3 early).
    coarse, t, u = double_integrator(Optimizer(tolerance=None, intervals=5))
    assert coarse.termination_status() is SOLVED
    assert phase_final(t) - tf > 1e-3
    assert abs(first_sign_change(coarse, u, 0.0, phase_final(t)) - switch) > 1e-3
    # (b) The default refinement from that same mesh: within 1e-6 (observed 9.4e-8).
    refined, t, u = double_integrator(Optimizer(intervals=5))
    refined_and_met(refined)
    assert abs(phase_final(t) - tf) < 1e-6


# ---- 2. State-constraint arc: Bryson-Denham ----------------------------------------------------


def bryson_denham_exact(times: np.ndarray, l: float) -> tuple[np.ndarray, np.ndarray]:
    """x and u of the optimum for l <= 1/6 (Bryson & Ho, Applied Optimal Control, 1975, 3.11).

    On [0, 3l]: x = l (1 - (1 - t / 3l)^3), u = -2 / (3l) (1 - t / 3l); on [3l, 1 - 3l] the
    constraint is active, x = l, u = 0; the last arc mirrors the first. J = 4 / (9 l).
    """
    s = np.minimum(times, 1 - times)
    a = np.clip(1 - s / (3 * l), 0, None)
    return l * (1 - a**3), -2 / (3 * l) * a


def bryson_denham(optimizer: Optimizer, l: float):  # noqa: ANN201
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t, upper=l)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 1, final(x) == 0, final(v) == -1):
        dop.constraint(condition)
    dop.objective("min", integral(0.5 * u**2))
    dop.optimize()
    return dop, x, u


@pytest.mark.parametrize(
    "l, rel_objective, x_error",
    [
        # l = 1/9: J* = 4 (Bryson & Ho). The junctions t = 1/3, 2/3 fall inside intervals of
        # the 20-interval mesh. Observed: J 1.1e-5 low (2.8e-6 relative, about 4x the assessed
        # error 7.6e-7), 2 solves, 20 intervals of degrees 4-5; x above l by 1.1e-6 between
        # nodes, x within 1.4e-5 of the exact trajectory.
        (1 / 9, 1e-5, 5e-5),
        # l = 0.1: J* = 4 / 0.9 = 4.444... The junctions 0.3 and 0.7 are mesh boundaries, so the
        # piecewise cubic optimum is representable: J within 1.8e-9 relative, one solve.
        (0.1, 1e-7, 2e-5),
    ],
)
def test_bryson_denham_reaches_4_over_9_l(l: float, rel_objective: float, x_error: float) -> None:
    dop, x, u = bryson_denham(Optimizer(), l)
    refined_and_met(dop)
    exact = 4 / (9 * l)
    # The discrete solutions lie slightly below J*: x <= l holds only at the nodes.
    assert abs(dop.objective_value() - exact) < rel_objective * exact
    times = np.linspace(0, 1, 4001)
    x_exact, u_exact = bryson_denham_exact(times, l)
    xs = dyn_value(dop, x)(times)
    assert np.max(np.abs(xs - x_exact)) < x_error
    assert np.max(xs) - l < 1e-5
    # On the constrained arc [3l, 1 - 3l], away from the junctions, x = l and u = 0. (The
    # cost does not depend on x there, so IPOPT's barrier leaves it up to 1.0e-5 below l.)
    arc = (times > 3 * l + 0.05) & (times < 1 - 3 * l - 0.05)
    assert np.max(np.abs(xs[arc] - l)) < 3e-5
    assert np.max(np.abs(dyn_value(dop, u)(times[arc]))) < 1e-2


def test_bryson_denham_tighter_tolerance_tightens_the_objective() -> None:
    # The assessment counts the state's overshoot of its bound between the nodes as error, so
    # refinement splits the junction intervals until x <= l holds there to the tolerance.
    # Observed at tolerance 1e-8: J 1.4e-7 low (3.4e-8 relative; 2.7e-7 before the overshoot
    # was assessed), x above l by 8.1e-9 between nodes, 26 intervals, 7 solves.
    dop, x, _ = bryson_denham(Optimizer(tolerance=1e-8), 1 / 9)
    met = honest(dop, 4.0)
    assert abs(dop.objective_value() - 4) < 4 * (1e-7 if met else 1e-6)
    xs = dyn_value(dop, x)(np.linspace(0, 1, 20001))
    # The overshoot is assessed at 2n + 3 Gauss points per interval; sampled 20001 times it is
    # observed at 8e-8 near a junction.
    assert np.max(xs) - 1 / 9 < 1e-7 * (1 + np.max(np.abs(xs)))


def test_bryson_denham_fixed_coarse_mesh_is_wrong_and_refinement_fixes_it() -> None:
    # (a) One solve on 5 equal intervals: LOCALLY_SOLVED at J = 3.99738, 2.6e-3 below 4
    # (6.5e-4 relative), with x above l by 3.0e-4 between the nodes.
    coarse, x, _ = bryson_denham(Optimizer(tolerance=None, intervals=5), 1 / 9)
    assert coarse.termination_status() is SOLVED
    assert 4 - coarse.objective_value() > 1e-3
    # (b) The default refinement (from 20 intervals): within 1.1e-5 (4e-5 asserted).
    refined, _, _ = bryson_denham(Optimizer(), 1 / 9)
    refined_and_met(refined)
    assert abs(refined.objective_value() - 4) < 4e-5


# Refining from 5 intervals once raised the degree of the two intervals holding the junctions
# t = 1/3, 2/3 up to 9 and 10 and stopped at J 3.6e-5 relative off with the accuracy "met"
# (a strict xfail recorded it). The ph refinement now splits an interval whose raised degree
# did not deliver the predicted accuracy; observed: 5 refinements, 9 intervals, J - 4 = -1.1e-5.
def test_bryson_denham_refined_from_a_coarse_mesh_meets_ten_times_the_tolerance() -> None:
    dop, _, _ = bryson_denham(Optimizer(intervals=5), 1 / 9)
    refined_and_met(dop)
    assert abs(dop.objective_value() - 4) < 10 * 1e-6 * 4


# ---- 3. Singular arc -------------------------------------------------------------------------


def singular_arc(optimizer: Optimizer, nonlinear: bool = False):  # noqa: ANN201
    """min int_0^2 x^2, x' = u, |u| <= 1, x(0) = 1: u = -1 on [0, 1], then singular u = 0.

    J* = int_0^1 (1 - t)^2 dt = 1/3 exactly. With ``nonlinear`` the state is y = exp(x):
    y' = y u, y(0) = e, min int (log y)^2 -- the same problem (same J* = 1/3, same switch at
    t = 1 where y reaches 1), whose Hamiltonian is still linear in u (a singular arc) but whose
    dynamics are nonlinear, so that the collocation residual is not identically zero.
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 2)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    if nonlinear:
        x = dop.variable("y", defined_on=t, lower=0.1)
        dop.constraint(derivative(x) == x * u)
        dop.constraint(initial(x) == math.e)
        dop.objective("min", integral(log(x) ** 2))
    else:
        x = dop.variable("x", defined_on=t)
        dop.constraint(derivative(x) == u)
        dop.constraint(initial(x) == 1)
        dop.objective("min", integral(x**2))
    dop.optimize()
    return dop, x, u


@pytest.mark.parametrize(
    "intervals, objective_error, state_error",
    [
        # The switch t = 1 is a mesh boundary: x = max(1 - t, 0) is representable; observed
        # J - 1/3 = 3.3e-8 (IPOPT's tolerance), x within 1.8e-5 (at t = 1), u on the singular
        # arc below 1e-8.
        (20, 3e-7, 1e-4),
        # The switch is inside an interval (h = 0.095): observed J - 1/3 = -1.3e-7, x 5.8e-3
        # off at t = 1 (a quartic cannot follow the kink).
        (21, 1e-6, 2e-2),
        # h = 0.29: observed J - 1/3 = -6.5e-6 and x 1.75e-2 off at t = 1, yet the assessed
        # error is 4e-16 (tolerance met, no refinement). This is what can be had on this mesh;
        # only a finer first mesh helps.
        (7, 3e-5, 5e-2),
    ],
)
def test_singular_arc_objective_is_one_third_to_what_the_mesh_allows(
    intervals: int, objective_error: float, state_error: float
) -> None:
    # With x' = u the collocation polynomials satisfy the dynamics exactly, so the assessed
    # error is zero to rounding on any mesh and refinement never starts (README). The
    # objective's accuracy is then that of the first mesh, not of the tolerance. The objective
    # is far more accurate than the state near the switch, where x ~ 0 and J depends on the
    # error only to second order.
    dop, x, u = singular_arc(Optimizer(points=Radau(4), intervals=intervals))
    # The dynamics residual of x' = u is zero on any mesh, but the quadrature of int x^2 on the
    # collocation nodes is not exact on degree-4 polynomials: the finer rule sees it, and so
    # does the objective's change between meshes, so refinement runs.
    honest(dop, 1 / 3)
    assert abs(dop.objective_value() - 1 / 3) < objective_error
    times = np.linspace(0, 2, 801)
    exact = np.maximum(1 - times, 0)
    assert np.max(np.abs(dyn_value(dop, x)(times) - exact)) < state_error
    if intervals == 20:
        # u = -1 up to the switch, singular u = 0 after it (observed 1.5e-5 and 7.9e-6).
        control = dyn_value(dop, u)(times)
        assert np.max(np.abs(control[times < 0.9] + 1)) < 1e-4
        assert np.max(np.abs(control[times > 1.1])) < 1e-4


@pytest.mark.parametrize(
    "intervals, objective_error",
    [
        # Observed: J - 1/3 = 3.3e-8, error 5.7e-8, one solve (t = 1 is a mesh boundary).
        (20, 3e-7),
        # Observed: from 7 intervals (error 5.3e-4) two refinements split the interval holding
        # the switch: 10 intervals of degrees 3-6, error 3.7e-7, J - 1/3 = 4.2e-8.
        (7, 3e-7),
    ],
)
def test_singular_arc_with_nonlinear_dynamics_is_refined_to_one_third(
    intervals: int, objective_error: float
) -> None:
    dop, y, u = singular_arc(Optimizer(points=Radau(4), intervals=intervals), nonlinear=True)
    refined_and_met(dop)
    assert abs(dop.objective_value() - 1 / 3) < objective_error
    if intervals == 7:
        assert len(dop.summary().refinement) >= 2
    # y = e^(1 - t) up to the switch, then 1 on the singular arc.
    times = np.linspace(0, 2, 801)
    exact = np.exp(np.maximum(1 - times, 0))
    assert np.max(np.abs(dyn_value(dop, y)(times) - exact)) < 1e-3
    # u = -1 before the switch (observed within 1.5e-5). On the singular arc the control is
    # only weakly determined (the cost is flat in u to first order there) and rings: nodes
    # up to 5e-3, 1.1e-2 at t = 2 (extrapolated), 3.3e-2 on the refined 7-interval mesh,
    # while y stays within 7e-5 of 1. The singular control is bounded, not accurate.
    control = dyn_value(dop, u)(times)
    assert np.max(np.abs(control[times < 0.9] + 1)) < 1e-4
    assert np.max(np.abs(control[times > 1.1])) < 0.1


# ---- 4. Boundary layers: the hyper-sensitive problem --------------------------------------------


def layer_costs(x0: float, xf: float) -> float:
    """The tf -> infinity limit of the hyper-sensitive optimum: the cost of the two layers.

    Derived here from the Hamilton-Jacobi-Bellman equation (independent of judo and of the
    BVP): leaving x0 for the origin costs V(x0), with 0 = 1/2 x^2 - 1/2 V'^2 - x^3 V', so
    V' = x (sqrt(x^4 + 1) - x^2); arriving at xf from the origin costs W(xf), in reversed time
    W' = x (sqrt(x^4 + 1) + x^2). With w = x^2, int x sqrt(x^4 + 1) = (w sqrt(w^2 + 1) +
    asinh w) / 4, so V, W = (x^2 sqrt(x^4 + 1) + asinh x^2) / 4 -/+ x^4 / 4. For x0 = 1,
    xf = 1.5: 3.36205690494...; the finite-horizon correction is O(exp(-tf)).
    """

    def common(x: float) -> float:
        return (x * x * math.sqrt(x**4 + 1) + math.asinh(x * x)) / 4

    return (common(x0) - x0**4 / 4) + (common(xf) + xf**4 / 4)


def hypersensitive_bvp(tf: float, tol: float):  # noqa: ANN201
    """Pontryagin's conditions of min 1/2 int (x^2 + u^2), x' = -x^3 + u, x(0) = 1, x(tf) = 1.5.

    H = 1/2 (x^2 + u^2) + lambda (-x^3 + u): u = -lambda, x' = -x^3 - lambda,
    lambda' = -dH/dx = -x + 3 x^2 lambda. A third component c' = 1/2 (x^2 + lambda^2),
    c(0) = 0 carries the cost. Solved by scipy.integrate.solve_bvp from the linearised layers.
    """

    def rhs(_t: np.ndarray, y: np.ndarray) -> np.ndarray:
        x, lam, _ = y
        return np.vstack([-(x**3) - lam, -x + 3 * x**2 * lam, 0.5 * (x**2 + lam**2)])

    def boundary(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.array([a[0] - 1.0, b[0] - 1.5, a[2]])

    times = np.linspace(0, tf, 2001)
    start, end = np.exp(-times), 1.5 * np.exp(times - tf)
    guess = np.vstack([start + end, start - end, np.zeros_like(times)])
    return solve_bvp(rhs, boundary, times, guess, tol=tol, max_nodes=100_000, bc_tol=1e-12)


def quadrature_cost(solution) -> float:  # noqa: ANN001
    """1/2 int (x^2 + u^2) of the BVP's interpolant, by 5-point Gauss on each of its intervals."""
    nodes, weights = np.polynomial.legendre.leggauss(5)
    a, b = solution.x[:-1, None], solution.x[1:, None]
    times = ((a + b) / 2 + (b - a) / 2 * nodes).ravel()
    x, lam, _ = solution.sol(times)
    values = (0.5 * (x**2 + lam**2)).reshape(a.shape[0], -1)
    return float(np.sum((b - a)[:, 0] / 2 * (values @ weights)))


@pytest.fixture(scope="module")
def hypersensitive_reference() -> dict[float, float]:
    """The optimal cost for tf = 20 and 50, from solve_bvp; checked converged and stable."""
    costs = {}
    for tf in (20.0, 50.0):
        loose, tight = hypersensitive_bvp(tf, 1e-8), hypersensitive_bvp(tf, 1e-10)
        assert loose.status == 0 and tight.status == 0, (loose.message, tight.message)
        # The cost by the carried component and by quadrature of the interpolant agree, and
        # tightening the BVP's tolerance 100x moves it by less than 1e-10 (observed 4e-12 at
        # tf = 20, 1.2e-11 at tf = 50).
        assert abs(tight.y[2, -1] - quadrature_cost(tight)) < 1e-10
        assert abs(tight.y[2, -1] - loose.y[2, -1]) < 1e-10
        costs[tf] = float(tight.y[2, -1])
    return costs


def test_hypersensitive_reference_is_independent_and_agrees_with_the_literature(
    hypersensitive_reference: dict[float, float],
) -> None:
    # tf = 50: the BVP cost equals the closed-form layer costs (observed difference 3e-14).
    assert abs(hypersensitive_reference[50.0] - layer_costs(1.0, 1.5)) < 1e-10
    # tf = 20: 3.3620569006655, 4.3e-9 below the tf -> infinity limit (the O(e^-tf) term).
    assert 0 < layer_costs(1.0, 1.5) - hypersensitive_reference[20.0] < 1e-8
    # tf = 10: Rao & Mease (2000)'s example as solved in TOMLAB PROPT's example collection
    # ("Hyper Sensitive Optimal Control", cost int (x^2 + u^2) without the 1/2):
    # f_k = 6.7239253914 with constraint violation 2.4e-9. The BVP gives 6.7239253889.
    ten = hypersensitive_bvp(10.0, 1e-10)
    assert ten.status == 0
    assert abs(2 * ten.y[2, -1] - 6.723925391388357) < 1e-8


def hypersensitive(optimizer: Optimizer, tf: float):  # noqa: ANN201
    """Rao & Mease (2000): min 1/2 int_0^tf (x^2 + u^2), x' = -x^3 + u, x(0) = 1, x(tf) = 1.5."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == tf)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == -(x**3) + u)
    dop.constraint(initial(x) == 1)
    dop.constraint(final(x) == 1.5)
    dop.objective("min", integral(0.5 * (x**2 + u**2)))
    dop.optimize()
    return dop, x, u


@pytest.mark.parametrize(
    "tf, tolerance, objective_error",
    [
        # Observed: 4 solves, 30 intervals of degrees 4-9, error 4.4e-7, J - J* = -2.7e-9.
        (20.0, 1e-6, 3e-8),
        # Observed: 4 solves, 35 intervals of degrees 4-10, error 8.6e-7, J - J* = -2.5e-9.
        (50.0, 1e-6, 3e-8),
        # Observed: 4 solves, 59 intervals, error 3.2e-9, J - J* = -7e-12.
        (20.0, 1e-8, 1e-10),
    ],
)
def test_hypersensitive_boundary_layers_are_refined_to_the_bvp_optimum(
    hypersensitive_reference: dict[float, float],
    tf: float,
    tolerance: float,
    objective_error: float,
) -> None:
    dop, x, _ = hypersensitive(Optimizer(tolerance=tolerance), tf)
    refined_and_met(dop)
    assert abs(dop.objective_value() - hypersensitive_reference[tf]) < objective_error
    # Here, with a smooth solution, each solve's objective error stays within a small multiple
    # of its assessed error, and refinement drives both down: observed ratios 1.3, 0.9, 0.17,
    # 0.006 (tf = 20), 1.8, 1.8, 0.41, 0.003 (tf = 50), largest 2.4 (tf = 50 from 10 intervals).
    steps = dop.summary().refinement
    assert len(steps) >= 3
    for step in steps:
        assert abs(step.objective - hypersensitive_reference[tf]) < 3 * step.max_error, steps
    # Away from the layers the state rests at the origin.
    middle = np.linspace(8, tf - 8, 50)
    assert np.max(np.abs(dyn_value(dop, x)(middle))) < 1e-3


@pytest.mark.parametrize(
    "tf, intervals, coarse_objective",
    [
        # Observed: J = 2.94251 (0.42 below J* = 3.36206), assessed error 0.24.
        (20.0, 10, 2.94251),
        # The default first mesh, unrefined: J = 2.77198 (0.59 below), error 0.33.
        (50.0, 20, 2.77198),
    ],
)
def test_hypersensitive_fixed_coarse_mesh_is_wrong_and_refinement_fixes_it(
    hypersensitive_reference: dict[float, float],
    tf: float,
    intervals: int,
    coarse_objective: float,
) -> None:
    reference = hypersensitive_reference[tf]
    # (a) One solve on the coarse mesh "succeeds" at an answer more than 10% off: the layers
    # of width ~1 are under-resolved by intervals of width 2 or 2.5.
    coarse, _, _ = hypersensitive(
        Optimizer(points=Radau(4), tolerance=None, intervals=intervals), tf
    )
    assert coarse.termination_status() is SOLVED
    assert reference - coarse.objective_value() > 0.1 * reference
    assert abs(coarse.objective_value() - coarse_objective) < 1e-4
    # (b) The default refinement from the same mesh: within 1e-6 (observed 5.1e-9 at tf = 20
    # from 10 intervals, 2.5e-9 at tf = 50 from 20).
    refined, _, _ = hypersensitive(Optimizer(intervals=intervals), tf)
    refined_and_met(refined)
    assert abs(refined.objective_value() - reference) < 1e-6
