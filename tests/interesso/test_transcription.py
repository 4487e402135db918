"""Tests of the transcription: NLP sizes, bounds from boundary conditions, scaling, inverse."""

import numpy as np
import pytest

from judo import DynModel, derivative, final, initial, integral
from judo.interesso.mesh import Mesh
from judo.interesso.transcription.transcribe import transcribe
from judo.interface.testing import MockOptimizer


def model():
    dop = DynModel(MockOptimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t, lower=-100, upper=100)
    u = dop.variable("u", defined_on=t, lower=-2, upper=2)
    p = dop.variable("p", lower=0, upper=4, start=1.0)
    dop.constraint(derivative(x) == p * u)
    dop.constraint(initial(x) == 3)
    dop.constraint(final(x) == 0)
    dop.constraint(u**2 <= 1)
    dop.constraint(final(t) + p >= 1)
    dop.objective("min", integral(u**2) + final(t))
    return dop.problem


def test_sizes_of_variables_and_constraints() -> None:
    nlp, inverse = transcribe(model(), [Mesh.uniform(4, 3)], scaling=False)
    # x on 13 nodes, u on 12, tf, p; defects 12, path 12 (of u only, so not also at the
    # final time), boundary 1 (the duration's floor is a bound of tf, as t0 is fixed).
    assert nlp.z.numel() == 13 + 12 + 1 + 1
    assert nlp.g.numel() == 12 + 12 + 1
    assert inverse.phases[0].grid.state_count == 13


def test_a_free_final_time_is_bounded_by_the_duration_floor() -> None:
    # final(t) <= 10 from t0 = 0, no guess: guessed at 9, so at least 1e-3 of that.
    nlp, inverse = transcribe(model(), [Mesh.uniform(4, 3)], scaling=False)
    column = int(inverse.phases[0].tf)
    assert float(nlp.lbz[column]) == pytest.approx(9e-3)
    assert float(nlp.ubz[column]) == 10.0
    assert inverse.phases[0].floor == pytest.approx(9e-3)


def test_boundary_conditions_of_states_become_bounds_of_end_nodes() -> None:
    nlp, inverse = transcribe(model(), [Mesh.uniform(4, 3)], scaling=False)
    x_block = inverse.phases[0].x_slice
    lower, upper = nlp.lbz[x_block], nlp.ubz[x_block]
    assert lower[0] == upper[0] == 3.0 and lower[-1] == upper[-1] == 0.0
    assert np.all(lower[1:-1] == -100) and np.all(upper[1:-1] == 100)


def test_scaling_divides_bounds_and_the_inverse_restores_values() -> None:
    nlp, inverse = transcribe(model(), [Mesh.uniform(4, 3)], scaling=True)
    phase = inverse.phases[0]
    # x has no guess: its scale is that of the line from 3 to 0 the NLP starts from (its
    # bounds of 100 are far from it, see starts.NEAR); u's is its bound's.
    assert phase.x_scale[0] == 3.0 and phase.u_scale[0] == 2.0
    assert np.isclose(nlp.lbz[phase.x_slice][0], 1.0)
    values = phase.state_values(nlp.lbz)
    assert np.isclose(values[0, 0], 3.0) and values.shape == (1, 13)
    t0, tf = phase.times(nlp.z0)
    assert t0 == 0.0 and tf == 9.0  # inside final(t) <= 10 (judo.interface.guesses)
    assert inverse.static_values(nlp.z0) == {2: 1.0}


def test_a_state_without_a_guess_is_scaled_by_its_boundary_values() -> None:
    # The same state in a unit 1000 times smaller: the same scaled NLP (issue 32).
    scales = []
    for unit in (1.0, 1e-3):
        dop = DynModel(MockOptimizer)
        t = dop.phase("t")
        dop.constraint(initial(t) == 0)
        dop.constraint(final(t) == 1)
        y = dop.variable("y", defined_on=t)
        dop.constraint(derivative(y) == 3.62 / unit)
        dop.constraint(initial(y) == 0)
        dop.constraint(final(y) == 3.62 / unit)
        nlp, inverse = transcribe(dop.problem, [Mesh.uniform(2, 2)])
        scales.append(inverse.phases[0].x_scale[0] * unit)
        assert np.allclose(np.asarray(nlp.z0).ravel()[inverse.phases[0].x_slice][[0, -1]], [0, 1])
    assert scales == pytest.approx([3.62, 3.62])


def test_guesses_are_the_straight_line_between_fixed_ends() -> None:
    nlp, inverse = transcribe(model(), [Mesh.uniform(2, 2)], scaling=False)
    phase = inverse.phases[0]
    guess = phase.state_values(nlp.z0)[0]
    assert np.allclose(guess, 3.0 * (1 - phase.grid.state_tau))


def test_the_rows_of_each_user_constraint_are_given_by_its_key() -> None:
    problem = model()
    nlp, inverse = transcribe(problem, [Mesh.uniform(4, 3)], scaling=False)
    by_name = {c.name: c for c in problem.constraints}
    path, boundary = by_name["c6"], by_name["c7"]  # u**2 <= 1; final(t) + p >= 1
    # The bounds of initial(x) == 3 and final(x) == 0 are those of x's end nodes: no rows.
    assert set(inverse.constraint_rows) == {path.key, boundary.key}
    rows = inverse.constraint_rows[path.key]
    assert rows.block.taus is not None and rows.block.taus.size == 12
    assert np.all(nlp.ubg[rows.indices()] == 1.0) and np.all(np.isinf(nlp.lbg[rows.indices()]))
    row = inverse.constraint_rows[boundary.key].indices().start
    assert nlp.lbg[row] == 1.0 and np.isinf(nlp.ubg[row])


def test_sparse_dm_keeps_the_pattern_and_values_of_casadis_own_conversion() -> None:
    import casadi
    import scipy.sparse

    from judo.interesso.transcription.matrices import sparse_dm

    rng = np.random.default_rng(5)
    matrix = scipy.sparse.random(30, 40, density=0.1, format="csr", random_state=rng)
    ours, theirs = sparse_dm(matrix), casadi.DM(matrix)
    assert ours.sparsity() == theirs.sparsity()
    np.testing.assert_array_equal(ours.full(), theirs.full())
    # Duplicates are summed, as SciPy's own conversions do.
    repeated = scipy.sparse.coo_matrix(([1.0, 2.0, 3.0], ([0, 0, 1], [1, 1, 0])), shape=(2, 2))
    assert sparse_dm(repeated).full().tolist() == [[0.0, 3.0], [3.0, 0.0]]


def test_sparse_dm_of_a_csr_matrix_is_that_of_its_compressed_columns() -> None:
    # The CSR path (the transpose's compressed columns, transposed by CasADi) against the
    # conversion through SciPy's CSC it skips: the same pattern, stored zeros and values.
    import casadi
    import scipy.sparse

    from judo.interesso.points import Lobatto
    from judo.interesso.transcription.grid import Grid
    from judo.interesso.transcription.matrices import sparse_dm

    def through_columns(matrix: scipy.sparse.spmatrix) -> casadi.DM:
        columns = scipy.sparse.csc_matrix(matrix, dtype=float, copy=True)
        columns.sum_duplicates()
        pattern = casadi.Sparsity(*columns.shape, columns.indptr.tolist(), columns.indices.tolist())
        return casadi.DM(pattern, columns.data.tolist())

    stored_zero = scipy.sparse.csr_matrix(
        (np.array([0.0, 2.0, -1.5]), np.array([2, 0, 1]), np.array([0, 1, 1, 3])), shape=(3, 3)
    )
    unsorted = scipy.sparse.csr_matrix(
        (np.array([1.0, 2.0]), np.array([2, 0]), np.array([0, 2, 2])), shape=(2, 3)
    )
    defects = Grid(Mesh((0.0, 0.3, 0.6, 1.0), (3, 5, 4)), Lobatto).defects
    for matrix in (stored_zero, unsorted, *defects):
        ours, theirs = sparse_dm(matrix), through_columns(matrix)
        assert ours.sparsity() == theirs.sparsity()
        assert ours.nonzeros() == theirs.nonzeros()
    assert sparse_dm(stored_zero).nnz() == 3


def test_the_objective_with_other_integrals_is_the_functions_own_value() -> None:
    # Read through CasADi's buffers: the plain call's value to the bit, at several points.
    nlp, inverse = transcribe(model(), [Mesh.uniform(4, 3)])
    rng = np.random.default_rng(2)
    for _ in range(5):
        z = rng.normal(size=nlp.z.numel())
        integral_value = float(rng.normal())
        values = {id(node): integral_value for node in inverse.integrals}
        parts = [z[block.start : block.stop] for block in inverse.columns]
        plain = float(inverse.objective_of_integrals(*parts, np.array([integral_value])))
        assert inverse.objective_with(z, values) == plain
    assert inverse.objective_with(z, {}) is None  # an integral not given


def test_a_scalar_of_a_structural_zero_is_called_plainly() -> None:
    import casadi

    from judo.interesso.transcription.mapping import _scalar_of

    x = casadi.MX.sym("x", 2)
    zero = casadi.Function("zero", [x], [casadi.MX(1, 1)])
    assert _scalar_of(zero, [np.ones(2)]) == 0.0


def test_the_arithmetic_helpers_build_the_operators_nodes() -> None:
    # MX.binary without SWIG's overload dispatch: the same nodes as x + y, x - y, x * y, x / y
    # with MX, float and DM operands, to the byte.
    import casadi

    from judo.interesso.transcription._mx import column, divide, minus, plus, times

    x, y = casadi.MX.sym("x", 2, 3), casadi.MX.sym("y")
    d = casadi.DM([[1.0], [2.0]])

    def same(ours, theirs) -> bool:
        made = (casadi.Function("f", [x, y], [e]).serialize() for e in (ours, theirs))
        return next(made) == next(made)

    assert same(plus(x, y), x + y) and same(minus(y, 2.0), y - 2.0)
    assert same(times(2.0, x), 2.0 * x) and same(divide(x, d), x / d)
    assert same(column(x), casadi.vec(x)) and column(y) is y


def test_the_objective_of_free_integrals_is_made_when_first_read() -> None:
    nlp, inverse = transcribe(model(), [Mesh.uniform(4, 3)])
    assert inverse._objective is None and inverse._objective_maker is not None
    made = inverse.objective_of_integrals
    assert made is not None and inverse.objective_of_integrals is made  # made once
