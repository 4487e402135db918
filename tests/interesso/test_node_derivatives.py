"""The derivatives from per-node blocks (judo.interesso.solvers.node_derivatives) equal those
of the whole MX graph (graph_derivative_options) to rounding, on every kind of variable and
row the transcription makes, and apply only where the node inputs are affine in z."""

import casadi
import numpy as np
import pytest

from judo import DynModel, derivative, final, initial, integral
from judo.interesso.mesh import Mesh
from judo.interesso.points import Gauss, Lobatto, Radau, RadauIIA
from judo.interesso.solvers.functions import derivative_options, graph_derivative_options
from judo.interesso.solvers.node_derivatives import (
    _hessian,
    _input_jacobian,
    _lift,
    node_blocks,
    node_derivative_options,
)
from judo.interesso.transcription.node_inputs import NodeCall
from judo.interesso.transcription.transcribe import transcribe
from judo.interface.testing import MockOptimizer
from judo.problems import PROBLEMS

from .test_derivatives import model

MESH = Mesh((0.0, 0.2, 0.5, 0.7, 1.0), (3, 4, 5, 3))


def gaps(old: dict, new: dict, nlp, seed: int = 3) -> float:  # noqa: ANN001
    """The largest difference of jac_g, hess_lag and grad_f at random points and multipliers,
    relative to each matrix's largest entry; asserts new's patterns contain old's."""
    rng = np.random.default_rng(seed)
    gradient = casadi.Function("grad", [nlp.z], [casadi.gradient(nlp.f, nlp.z)])
    worst = 0.0
    for _ in range(3):
        z = nlp.z0 + rng.normal(scale=0.3, size=nlp.z.numel())
        lam_f, lam_g = rng.normal(), rng.normal(size=nlp.g.numel())
        pairs = [
            (old["jac_g"](z, np.zeros(0))[1], new["jac_g"](z, np.zeros(0))[1]),
            (old["jac_g"](z, np.zeros(0))[0], new["jac_g"](z, np.zeros(0))[0]),
            (
                old["hess_lag"](z, np.zeros(0), lam_f, lam_g),
                new["hess_lag"](z, np.zeros(0), lam_f, lam_g),
            ),
            (gradient(z), new["grad_f"](z, np.zeros(0))[1]),
        ]
        for before, after in pairs:
            entries = set(zip(*before.sparsity().get_triplet()))
            assert entries <= set(zip(*after.sparsity().get_triplet()))
            a, b = before.full(), after.full()
            scale = max(float(np.abs(a).max(initial=0.0)), 1e-300)
            worst = max(worst, float(np.abs(a - b).max(initial=0.0)) / scale)
    return worst


@pytest.mark.parametrize("family", [RadauIIA, Radau, Lobatto, Gauss])
def test_per_node_blocks_equal_the_graphs_derivatives(family) -> None:  # noqa: ANN001
    nlp, _ = transcribe(model(), [MESH], scaling=True, family=family)
    new = node_derivative_options(nlp)
    assert new is not None  # a free final time, a static: both chained through Vz
    assert gaps(graph_derivative_options(nlp), new, nlp) < 1e-12


@pytest.mark.parametrize(
    "name", ["brachistochrone_two_phase", "parameter_fit", "goddard_three_phase", "space_shuttle"]
)
@pytest.mark.parametrize("family", [Radau, Lobatto, Gauss])
def test_library_problems_with_phases_statics_and_free_times(name, family) -> None:  # noqa: ANN001
    problem = next(entry for entry in PROBLEMS if entry.name == name).build(MockOptimizer).problem
    nlp, _ = transcribe(problem, [MESH for _ in problem.phases], True, family=family)
    new = node_derivative_options(nlp)
    assert new is not None and len(nlp.node_calls) == len(problem.phases)
    assert gaps(graph_derivative_options(nlp), new, nlp) < 1e-12


@pytest.mark.parametrize("family", [RadauIIA, Radau, Lobatto, Gauss])
@pytest.mark.parametrize("scaling", [True, False])
def test_written_input_jacobian_is_casadis(family, scaling) -> None:  # noqa: ANN001
    nlp, _ = transcribe(model(), [MESH], scaling=scaling, family=family)
    for call in nlp.node_calls:
        generic = NodeCall(call.inputs, call.outputs, call.function)
        ours, casadis = _input_jacobian(call, nlp.z), _input_jacobian(generic, nlp.z)
        assert ours.sparsity() == casadis.sparsity()
        assert np.array_equal(ours.full(), casadis.full())


def test_free_mesh_boundaries_with_a_free_time_fall_back_to_the_graph() -> None:
    mesh = Mesh((0.0, 0.2, 0.5, 0.7, 1.0), (3, 4, 5, 3), free=(2,))
    nlp, _ = transcribe(model(), [mesh], scaling=True, family=RadauIIA)
    assert nlp.node_calls == []  # t0 + (tf - t0) tau(b), tf free: bilinear, not affine
    assert node_derivative_options(nlp) is None
    assert "grad_f" not in derivative_options(nlp)


FREE = Mesh((0.0, 0.2, 0.5, 0.7, 1.0), (3, 4, 5, 3), free=(1, 2))


@pytest.mark.parametrize(
    "name", ["heat_bounded_boundary", "alp_rider", "cart_pole", "attitude_slew", "rayleigh"]
)
@pytest.mark.parametrize("family", [RadauIIA, Radau, Gauss])
def test_free_mesh_boundaries_with_fixed_times_are_chained(name, family) -> None:  # noqa: ANN001
    # Both ends fixed: the node times are affine in the free boundaries, their slopes
    # written down (knot_slopes); the per-node derivatives equal the whole graph's.
    problem = next(entry for entry in PROBLEMS if entry.name == name).build(MockOptimizer).problem
    nlp, _ = transcribe(problem, [FREE], True, family=family)
    (call,) = nlp.node_calls
    assert call.sources.knots is not None and call.sources.knots[0].size
    ours = _input_jacobian(call, nlp.z)
    casadis = _input_jacobian(NodeCall(call.inputs, call.outputs, call.function), nlp.z)
    assert ours.sparsity() == casadis.sparsity()
    assert np.abs(ours.full() - casadis.full()).max() <= 1e-15 * np.abs(casadis.full()).max()
    new = node_derivative_options(nlp)
    assert new is not None
    assert gaps(graph_derivative_options(nlp), new, nlp) < 1e-12


def test_inputs_not_affine_in_z_are_refused() -> None:
    v = casadi.SX.sym("v")
    function = casadi.Function("F", [v], [v**2])
    z = casadi.MX.sym("z", 2)
    inputs = (z * z).T
    call = NodeCall(inputs, function.map(2)(inputs), function)
    assert _input_jacobian(call, z) is None


def test_node_blocks_are_built_once_per_function() -> None:
    v = casadi.SX.sym("v", 2)
    function = casadi.Function("F", [v], [casadi.vertcat(v[0] * v[1], casadi.exp(v[1]))])
    blocks = node_blocks(function)
    assert node_blocks(function) is blocks
    hessian = np.array(blocks.hessian([1.0, 0.5], [2.0, 3.0]))
    expected = np.array([[0.0, 2.0], [2.0, 3.0 * np.exp(0.5)]])
    assert np.allclose(hessian, expected, rtol=1e-14, atol=0)


def test_a_hessian_nonlinear_in_the_node_outputs_is_evaluated_at_them() -> None:
    # The objective is the square of an integral: the Lagrangian's Hessian in the node
    # outputs Y is not zero and depends on Y, which is put back as the calls' outputs.
    dop = DynModel(MockOptimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 2)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-2, upper=2)
    dop.constraint(derivative(x) == u - x * x)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral(u**2 + x) ** 2)
    nlp, _ = transcribe(dop.problem, [MESH], scaling=True, family=Radau)
    new = node_derivative_options(nlp, ("hess_lag",))
    assert new is not None
    lifted = _lift(nlp)
    lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
    hessian = _hessian(lifted, lam_f * lifted.f + casadi.dot(lam_g, lifted.rest))
    assert casadi.depends_on(hessian, casadi.vertcat(*lifted.symbols))
    assert not new["hess_lag"].has_free()
    old = graph_derivative_options(nlp)
    rng = np.random.default_rng(5)
    z = nlp.z0 + rng.normal(scale=0.3, size=nlp.z.numel())
    lam = rng.normal(size=nlp.g.numel())
    before = old["hess_lag"](z, np.zeros(0), 0.8, lam).full()
    after = new["hess_lag"](z, np.zeros(0), 0.8, lam).full()
    assert np.abs(after - before).max() <= 1e-12 * np.abs(before).max()


def test_a_free_initial_time_is_chained_through_its_slopes() -> None:
    # Both ends free: each node time t0 + (tf - t0) tau has the slopes (1 - tau) and tau.
    dop = DynModel(MockOptimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) >= -1)
    dop.constraint(initial(t) <= 0)
    dop.constraint(final(t) <= 3)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-2, upper=2)
    dop.constraint(derivative(x) == u * x + t)
    dop.constraint(initial(x) == 1)
    dop.constraint(final(x) == 2)
    dop.objective("min", integral(u**2 * t) + final(t))
    nlp, _ = transcribe(dop.problem, [MESH], scaling=True, family=Gauss)
    call = nlp.node_calls[0]
    assert call.sources.t0[0] is not None and call.sources.tf[0] is not None
    ours = _input_jacobian(call, nlp.z)
    casadis = _input_jacobian(NodeCall(call.inputs, call.outputs, call.function), nlp.z)
    assert np.abs(ours.full() - casadis.full()).max() <= 1e-15
    new = node_derivative_options(nlp)
    assert new is not None
    assert gaps(graph_derivative_options(nlp), new, nlp) < 1e-12


def test_the_check_for_symbols_left_takes_no_vec_of_a_large_matrix() -> None:
    # A Hessian of 58271 variables vectorised has 3.4e9 rows: CasADi's veccat of it raised
    # std::bad_alloc (the library's heat_boundary_control on Radau(3) x 10).
    nlp, _ = transcribe(model(), [MESH], scaling=True, family=Radau)
    lifted = _lift(nlp)
    large = casadi.MX(casadi.Sparsity.diag(70000), 1.0)
    function = lifted.function("large", [nlp.z], [large], ["x"], ["o"])
    assert function.sparsity_out(0).nnz() == 70000


def test_the_per_node_hessian_only_for_a_heavy_model(monkeypatch) -> None:  # noqa: ANN001
    import judo.interesso.solvers.functions as functions
    import judo.interesso.solvers.node_derivatives as node_derivatives

    nlp, _ = transcribe(model(), [MESH], scaling=True, family=RadauIIA)
    used = []
    real = node_derivatives.node_derivative_options
    monkeypatch.setattr(
        node_derivatives,
        "node_derivative_options",
        lambda nlp, parts: used.append(parts) or real(nlp, parts),
    )
    monkeypatch.setattr(functions, "NODE_HESSIAN_MIN_INSTRUCTIONS", 10**6)
    light = functions.derivative_options(nlp)
    assert used == [] and set(light) == {"jac_g", "hess_lag"}
    monkeypatch.setattr(functions, "NODE_HESSIAN_MIN_INSTRUCTIONS", 1)
    heavy = functions.derivative_options(nlp)
    assert used == [("hess_lag",)]
    z = nlp.z0
    lam = np.ones(nlp.g.numel())
    a = light["hess_lag"](z, np.zeros(0), 1.0, lam).full()
    b = heavy["hess_lag"](z, np.zeros(0), 1.0, lam).full()
    assert np.abs(a - b).max() <= 1e-12 * max(np.abs(a).max(), 1.0)
