"""The multipliers carried from one mesh's NLP onto another's (transcription/duals.py), and the
certificate's check started from them."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from judo import DynModel, derivative, final, initial, integral
from judo.interesso import Optimizer
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.methods import Collocation
from judo.interesso.points import Gauss, Lobatto, RadauIIA
from judo.interesso.refinement import check
from judo.interesso.refinement.check import halved
from judo.interesso.solving import meshsolve
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
from judo.interesso.transcription.duals import carried_duals, density_weights, start_duals
from judo.interesso.transcription.transcribe import transcribe
from judo.problems import problem as library_problem


def bryson_denham(optimizer: object) -> DynModel:
    """Bryson and Denham's problem with x <= 1/9: a state bound active on an arc, so that the
    bounds' multipliers and the costates both matter; J* = 4 / (9 l) = 4 (Bryson and Ho,
    Applied Optimal Control, section 3.11)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t, upper=1 / 9)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 1, final(x) == 0, final(v) == -1):
        dop.constraint(condition)
    dop.objective("min", integral(0.5 * u**2))
    return dop


def solve_on(problem, mesh: Mesh):  # noqa: ANN001, ANN201
    """One collocation solve on ``mesh`` (RadauIIA, a tight NLP tolerance)."""
    on = MeshSolver(SolverSettings()).on([mesh], Tolerance(1e-8), RadauIIA)
    return on(problem, Collocation())


def test_density_weights_split_zero_to_one_between_the_nodes() -> None:
    weights = density_weights(np.array([0.0, 0.2, 0.2, 1.0]))
    assert math.isclose(weights.sum(), 1.0)
    assert np.allclose(weights, [0.1, 0.25, 0.25, 0.4])


@pytest.mark.parametrize(
    "mesh",
    [
        Mesh((0.0, 0.2, 0.4, 0.6, 0.8, 1.0), (4,) * 5),  # the arc's junctions inside intervals
        Mesh((0.0, 1 / 3, 2 / 3, 1.0), (5,) * 3),  # on boundaries
    ],
)
def test_carried_multipliers_are_near_those_the_halved_mesh_solves_to(mesh: Mesh) -> None:
    # The reference is the halved mesh's own solve from the user's guesses (no carried
    # multipliers): its rows' and bounds' multipliers.
    problem = bryson_denham(Optimizer()).problem
    coarse, fine = solve_on(problem, mesh), solve_on(problem, halved(mesh))
    assert coarse.status.is_success and fine.status.is_success
    lam_z, lam_g = carried_duals(
        coarse.transcription, coarse.lam_g, coarse.lam_z, fine.transcription, fine.size
    )
    assert lam_z.shape == fine.lam_z.shape and lam_g.shape == fine.lam_g.shape
    # The defects' multipliers, carried as costates: observed 9.6e-2 and 1.0e-1 (the
    # costate of x jumps at the junctions, where the coarse mesh smears it).
    rows_error = np.linalg.norm(lam_g - fine.lam_g) / np.linalg.norm(fine.lam_g)
    assert rows_error < 0.15, rows_error
    # The fixed ends' multipliers (the costates there, point values): observed within 2%.
    states = fine.transcription.phases[0].x_slice
    nodes = np.arange(states.start, states.stop).reshape((2, -1), order="F")
    ends = nodes[:, [0, -1]].ravel()
    assert np.allclose(lam_z[ends], fine.lam_z[ends], rtol=0.05), (lam_z[ends], fine.lam_z[ends])


@pytest.mark.parametrize(
    "name", ["space_shuttle", "alp_rider", "cart_pole", "goddard_three_phase", "hang_glider"]
)
def test_multipliers_carried_onto_their_own_transcription_are_the_same(name: str) -> None:
    # Scaled states (the shuttle's altitude in units of its bounds) and a path constraint's
    # row at a phase's initial point (not a RadauIIA collocation node), named as its rows at
    # the collocation nodes. The defects' multipliers had come back divided by the state
    # scales, and the path rows at the nodes carried from that one row.
    problem = library_problem(name).build(Optimizer()).problem
    meshes = [Mesh((0.0, 0.3, 0.6, 1.0), (3, 5, 4)) for _ in problem.phases]
    nlp, transcription = transcribe(problem, meshes)
    assert any(np.any(phase.x_scale != 1.0) for phase in transcription.phases)
    rng = np.random.default_rng(3)
    lam_z, lam_g = rng.normal(size=nlp.z.numel()), rng.normal(size=nlp.g.numel())
    sizes = (nlp.z.numel(), nlp.g.numel())
    lam_z0, lam_g0 = carried_duals(transcription, lam_g, lam_z, transcription, sizes)
    assert np.allclose(lam_g0, lam_g, rtol=1e-12, atol=1e-14)
    assert np.allclose(lam_z0, lam_z, rtol=1e-12, atol=1e-14)


def test_multipliers_without_a_counterpart_start_at_zero() -> None:
    solved = solve_on(bryson_denham(Optimizer()).problem, Mesh.uniform(4, 3))
    other = bryson_denham(Optimizer())
    w = other.variable("w", lower=0.0, upper=2.0)  # a static the first NLP does not have
    other.constraint(w >= 0.5)
    target = solve_on(other.problem, Mesh.uniform(4, 3))
    lam_z, lam_g = carried_duals(
        solved.transcription, solved.lam_g, solved.lam_z, target.transcription, target.size
    )
    assert np.all(lam_z[target.transcription.static_slice] == 0.0)
    assert lam_g.size == target.size[1] > solved.size[1]
    assert lam_g[-1] == 0.0  # the new boundary row (w >= 0.5), the last


def test_warm_solves_start_from_carried_multipliers_and_reach_the_optimum() -> None:
    # The refinement's warm solves and the check's take the carried multipliers with IPOPT's
    # warm-start options; the cold first solve does not. The answer is the known optimum.
    seen = []
    original = meshsolve.solve_nlp

    def recorded(nlp, which, options, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        seen.append((nlp.lam_g0 is not None, dict(options)))
        return original(nlp, which, options, *args, **kwargs)

    meshsolve.solve_nlp = recorded
    try:
        dop = bryson_denham(Optimizer())
        dop.optimize()
    finally:
        meshsolve.solve_nlp = original
    assert math.isclose(dop.objective_value(), 4.0, rel_tol=1e-5)
    assert len(seen) >= 2 and not seen[0][0]  # the first solve is cold
    for given, options in seen:
        assert given == (options.get("warm_start_init_point") == "yes")
        assert given == (options.get("mu_init") == 1e-9)
    assert seen[-1][0]  # the check's
    assert any("checked on" in note for note in dop.summary().notes)


def test_the_checks_first_solve_is_given_the_solves_multipliers(monkeypatch) -> None:
    calls = []
    original = check.Loop.pending  # the check's solves (read back only where it fails)

    def pending(self, state, **kwargs):  # noqa: ANN001, ANN003, ANN202
        calls.append(kwargs)
        return original(self, state, **kwargs)

    monkeypatch.setattr(check.Loop, "pending", pending)
    dop = bryson_denham(Optimizer())
    dop.optimize()
    checks = [call for call in calls if "max_wall_time" in (call.get("options") or {})]
    assert checks and checks[0]["duals"] is not None  # the check's first solve
    assert checks[0]["duals"].solution.objective_value == dop.objective_value()
    assert all(call.get("duals") is None for call in checks[1:])  # its fallbacks: cold


def test_a_warm_start_carries_the_multipliers_of_the_solve_it_comes_from() -> None:
    from judo.interesso.refinement.driver import _start_of

    method, smoothed = object(), object()  # the user's method and a smoothed one
    loop = SimpleNamespace(user_method=method)
    trajectory = object()
    variable = SimpleNamespace(index=0, is_dynamic=True, start=trajectory)
    solution = SimpleNamespace(trajectories={0: trajectory})
    solved = SimpleNamespace(solution=solution, lam_g=np.zeros(1))
    entries = [SimpleNamespace(solved=solved, method=method)]
    start = SimpleNamespace(variables=[variable])
    state = SimpleNamespace(warm=True, start=start, method=method)
    assert _start_of(state, entries, loop) is solved
    other = SimpleNamespace(index=0, is_dynamic=True, start=object())  # another start
    another = SimpleNamespace(warm=True, start=SimpleNamespace(variables=[other]), method=method)
    assert _start_of(another, entries, loop) is None
    assert _start_of(SimpleNamespace(warm=False, start=start, method=method), entries, loop) is None
    # Smoothed by the chattering remedy: the penalised problem's multipliers are not carried.
    smoothed_state = SimpleNamespace(warm=True, start=start, method=smoothed)
    assert _start_of(smoothed_state, entries, loop) is None
    penalised = [SimpleNamespace(solved=solved, method=smoothed)]
    assert _start_of(state, penalised, loop) is None


@pytest.mark.parametrize("family", [RadauIIA, Lobatto, Gauss])
def test_the_defects_multipliers_are_carried_as_the_entry_by_entry_loop(family) -> None:  # noqa: ANN001
    # The vectorised sum of each entry's share against the loop over B's entries it replaced.
    from judo.interesso.transcription import duals
    from judo.interesso.transcription.transcribe import transcribe

    problem = bryson_denham(Optimizer()).problem
    old = transcribe(problem, [Mesh((0.0, 0.3, 0.6, 1.0), (3, 5, 4))], family=family)[1]
    new = transcribe(problem, [Mesh((0.0, 0.2, 0.45, 0.7, 1.0), (4, 3, 6, 3))], family=family)[1]
    before, after = old.phases[0], new.phases[0]
    source = next(b for b in old.rows if b.start == before.defect_rows.start)
    block = next(b for b in new.rows if b.start == after.defect_rows.start)
    rows = before.defect_rows.stop - before.defect_rows.start
    matrix = np.random.default_rng(5).normal(size=(2, rows // 2)).reshape(2, -1)
    found = duals._defects_carried(old, source, matrix, new, block)
    # The loop, as it was.
    _, b_before = before.grid.defects
    costates = -(b_before.T @ matrix.T).T / before.grid.weights[None, :]
    taus = before.grid.collocation_tau
    order = np.argsort(taus, kind="stable")
    at = after.grid.collocation_tau
    interpolated = np.array([np.interp(at, taus[order], row[order]) for row in costates])
    _, b_after = after.grid.defects
    coupling = b_after.tocoo()
    shares = np.bincount(coupling.col, minlength=at.size).astype(float)
    target = -interpolated * after.x_scale[:, None] * after.grid.weights[None, :]
    moved = np.zeros((matrix.shape[0], b_after.shape[0]))
    for row, node, value in zip(coupling.row, coupling.col, coupling.data):
        if value != 0:
            moved[:, row] += target[:, node] / (value * shares[node])
    assert np.array_equal(found, moved / after.x_scale[:, None])


@pytest.mark.parametrize("family", [RadauIIA, Lobatto, Gauss])
def test_the_costates_product_is_scipys_to_the_bit(family) -> None:  # noqa: ANN001
    # _times_coupling replaced SciPy's (B.T @ M.T).T; a Lobatto B shares nodes between
    # intervals (two entries a node: np.add.at), the others have one (one +=).
    from judo.interesso.transcription import duals
    from judo.interesso.transcription.grid import Grid

    _, coupling = Grid(Mesh((0.0, 0.3, 0.6, 1.0), (3, 5, 4)), family).defects
    values = np.random.default_rng(7).normal(size=(3, coupling.shape[0])) * 1e3
    values[0, :4] = [-0.0, 0.0, np.inf, 1e-300]
    expected = (coupling.T @ values.T).T
    found = duals._times_coupling(values, coupling)
    assert found.tobytes() == np.ascontiguousarray(expected).tobytes()


def test_add_at_sums_repeated_indices_as_numpy_does() -> None:
    from judo.interesso.transcription import duals

    rng = np.random.default_rng(3)
    for index in (np.array([2, 0, 2, 1, 2]), np.array([3, 0, 1]), np.array([], dtype=int)):
        values = rng.normal(size=(index.size, 2))
        expected, found = np.zeros((4, 2)), np.zeros((4, 2))
        np.add.at(expected, index, values)
        duals._add_at(found, index, values)
        assert found.tobytes() == expected.tobytes()


def test_the_guards_multipliers_are_carried_onto_the_nodes_of_a_mesh_without_guards() -> None:
    # Bryson-Denham's x <= 1/9 guarded between the nodes on the arc's intervals; the check's
    # meshes (halved) have no guards. The reference is the halved mesh's own solve: the x
    # bound's multipliers at its interior nodes sum to 36.006 (scaled); carried as densities
    # the nodes' alone came to 10.99, without the guards' share.
    problem = bryson_denham(Optimizer()).problem
    edges = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
    coarse = solve_on(problem, Mesh(edges, (4,) * 5, guards=(1, 2, 3)))
    fine = solve_on(problem, Mesh(tuple(np.linspace(0.0, 1.0, 11)), (4,) * 10))
    assert coarse.status.is_success and fine.status.is_success
    nlp = fine.built.nlp
    assert start_duals(
        nlp, fine.transcription, coarse.transcription, coarse.lam_g, coarse.lam_z, True
    )
    states = fine.transcription.phases[0].x_slice
    x_nodes = np.arange(states.start, states.stop).reshape((2, -1), order="F")[0, 1:-1]
    carried, reference = nlp.lam_z0[x_nodes].sum(), fine.lam_z[x_nodes].sum()
    assert carried == pytest.approx(reference, rel=0.01), (carried, reference)
    # node by node (an atom split between the two nodes around it): observed 6.5 off at most,
    # of the largest 15.0; as densities 15.0
    error = np.max(np.abs(nlp.lam_z0[x_nodes] - fine.lam_z[x_nodes]))
    assert error < 0.5 * np.max(np.abs(fine.lam_z[x_nodes])), error
