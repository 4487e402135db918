"""First solves that survive what users write (issue 32, item 3): a free time bounded on one
side only never collapses, a phase never ends before it starts, a feasible problem is rescued
from other starts before it is called infeasible, and a collapse names its phase."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from judo import DynModel, TerminationStatus, derivative, final, initial, integral
from judo.interesso import Mesh, Optimizer
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.methods import Collocation
from judo.interesso.points import RadauIIA
from judo.interesso.refinement import PHRefinement
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.rescue import _attempts, _collapsed
from judo.interesso.refinement.state import LoopState
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
from judo.problems.random import draw

# benchmarks/references/pendulum_dae.py: the same problem in the pendulum's angle, by a
# hand-written LGR(5) collocation on 100 and 200 intervals (agreeing to 4e-14).
PENDULUM_OPTIMUM = 38.460514971459


def speed_limited(vmax: float, upper: float, **options: object) -> DynModel:
    """Issue 32's double integrator: rest at x = 0 to rest at x = 1 in least time, |u| <= 1,
    v <= vmax, final(t) <= upper, the final time guessed at 3; T* = vmax + 1 / vmax."""
    dop = DynModel(Optimizer(**options))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= upper)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t, upper=vmax)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for end, value in ((initial(x), 0), (final(x), 1), (initial(v), 0), (final(v), 0)):
        dop.constraint(end == value)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    return dop


@pytest.mark.parametrize(("vmax", "upper"), [(0.6, 15.0), (0.3, 100.0), (0.8, 1000.0)])
def test_a_free_time_bounded_above_only_does_not_collapse(vmax: float, upper: float) -> None:
    # Before the duration's floor, each ended LOCALLY_INFEASIBLE with tf about 1e-5.
    dop = speed_limited(vmax, upper, max_refinements=1)
    dop.optimize()
    solution = dop.solution
    assert solution.termination_status is not TerminationStatus.LOCALLY_INFEASIBLE
    optimum = vmax + 1 / vmax
    assert solution.phase_final[0] > solution.phase_initial[0]
    assert abs(solution.phase_final[0] - optimum) < 1e-3 * optimum


@pytest.mark.parametrize("seed", [239, 869])
def test_bang_bang_from_a_random_state_is_rescued(seed: int) -> None:
    # Both ended LOCALLY_INFEASIBLE after every rescue; 869's guess is below the optimum, so
    # only a feasible point at a longer final time starts it well.
    instance = draw("bang_bang_min_time", seed)
    dop = instance.build(Optimizer)
    dop.optimize()
    solution = dop.solution
    assert solution.termination_status is TerminationStatus.LOCALLY_SOLVED
    assert abs(solution.objective_value - instance.optimum) <= 1e-6 * instance.optimum
    assert "a feasible point at" in " ".join(solution.summary.notes)


def test_a_floor_the_solution_reaches_is_lowered() -> None:
    # x' = u, |u| <= 1 from 0 to 1e-4 in least time: T* = 1e-4, below the first floor 1e-2
    # (1e-3 of the guess 10); the solve must not stop there. (It stops 8e-4 above T*, as it
    # does 2e-3 above from a guess of 1e-2 without any floor: IPOPT's tolerance on an
    # objective of 1e-4, not the floor's.)
    dop = DynModel(Optimizer(max_refinements=2))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 100)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 0)
    dop.constraint(final(x) == 1e-4)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 10.0)
    dop.optimize()
    solution = dop.solution
    assert solution.phase_final[0] == pytest.approx(1e-4, rel=1e-2)
    assert "ended on its floor" in " ".join(solution.summary.notes)


def pendulum(theta_final: float = 3.0, duration: float = 2.5, alpha: float = 10.0) -> DynModel:
    """A unit pendulum in Cartesian coordinates pushed along its path by u, from hanging at rest
    to the angle ``theta_final`` at rest, min int u^2. The rod's tension lam is an algebraic
    variable held by the Baumgarte-stabilised second derivative of x^2 + y^2 = 1 (index 1)."""
    dop = DynModel(Optimizer())
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == duration)
    x, y = dop.variable("x", defined_on=t), dop.variable("y", defined_on=t)
    vx, vy = dop.variable("vx", defined_on=t), dop.variable("vy", defined_on=t)
    u, lam = dop.variable("u", defined_on=t), dop.variable("lam", defined_on=t)
    ax, ay = -lam * x - u * y, -lam * y - 9.81 + u * x
    for state, rate in ((x, vx), (y, vy), (vx, ax), (vy, ay)):
        dop.constraint(derivative(state) == rate)
    rod, rate = x * x + y * y - 1, 2 * (x * vx + y * vy)
    acceleration = 2 * (vx * vx + vy * vy + x * ax + y * ay)
    dop.constraint(acceleration + 2 * alpha * rate + alpha**2 * rod == 0)
    starts = {x: 0.0, y: -1.0, vx: 0.0, vy: 0.0}
    ends = {x: math.sin(theta_final), y: -math.cos(theta_final), vx: 0.0, vy: 0.0}
    for variable in starts:
        dop.constraint(initial(variable) == starts[variable])
        dop.constraint(final(variable) == ends[variable])
    dop.objective("min", integral(u * u))
    return dop


def test_the_pendulum_dae_reaches_its_reference() -> None:
    dop = pendulum()
    dop.optimize()
    solution = dop.solution
    assert solution.termination_status is TerminationStatus.LOCALLY_SOLVED
    assert abs(solution.objective_value - PENDULUM_OPTIMUM) <= 1e-6 * PENDULUM_OPTIMUM


def test_the_rescues_include_a_finer_first_mesh_and_other_times() -> None:
    problem = speed_limited(0.6, 15.0).problem
    loop = Loop(problem, MeshSolver(SolverSettings()), Collocation(), PHRefinement(), 10)
    state = LoopState((Mesh.uniform(20, 5),), Collocation(), RadauIIA, Tolerance(1e-6), problem)
    attempts = {attempt.label: attempt for attempt in _attempts(state, loop)}
    assert attempts["a finer first mesh"].meshes[0].intervals == 40
    fixed = attempts["a feasible point at the guessed times first"].start
    assert fixed.phases[0].final_time.bounds() == (3.0, 3.0)
    other = attempts["a feasible point at other final times inside their bounds first"].start
    assert other.phases[0].final_time.bounds() == pytest.approx((math.sqrt(45), math.sqrt(45)))
    assert list(attempts)[-1] == "a coarser first mesh"


def test_a_collapsed_phase_is_named() -> None:
    problem = speed_limited(0.6, 15.0).problem
    phase = SimpleNamespace(floor=3e-3, times=lambda z: (0.0, float(z[0])))
    failed = SimpleNamespace(transcription=SimpleNamespace(phases=[phase]), z=np.array([3e-3]))
    note = _collapsed(failed, problem)
    assert "phase 't' to 0.003 collapsed" in note
    assert "model.constraint(final(t) >= ...)" in note
    failed.z = np.array([2.27])
    assert _collapsed(failed, problem) == ""
