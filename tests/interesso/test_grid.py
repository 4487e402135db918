"""Tests of the grids: node layout, differentiation, quadrature and control end rows."""

import numpy as np
import pytest

from judo.interesso.mesh import Mesh
from judo.interesso.points import Gauss, Lobatto, Radau, RadauIIA
from judo.interesso.transcription.grid import FAMILIES, Grid
from judo.interface.errors import InvalidOption


@pytest.fixture
def grid() -> Grid:
    # Unequal intervals and degrees, as an hp mesh has.
    return Grid(Mesh((0.0, 0.2, 0.7, 1.0), (2, 4, 3)))


def test_layout_shares_interval_ends(grid: Grid) -> None:
    assert grid.collocation_count == 9
    assert grid.state_count == 10
    assert grid.state_slices == [(0, 3), (2, 7), (6, 10)]
    assert grid.state_tau[0] == 0.0 and grid.state_tau[-1] == 1.0
    assert np.isclose(grid.state_tau[2], 0.2) and np.isclose(grid.state_tau[6], 0.7)
    assert np.all(np.diff(grid.state_tau) > 0)


def test_differentiation_is_exact_for_polynomials_of_each_interval(grid: Grid) -> None:
    # A polynomial of degree 2 (the lowest interval degree) is exact on every interval.
    values = 3 * grid.state_tau**2 - grid.state_tau + 0.5
    derivative = grid.differentiation @ values
    assert np.allclose(derivative, 6 * grid.collocation_tau - 1, atol=1e-11)


def test_differentiation_uses_each_interval_degree(grid: Grid) -> None:
    # tau**4 is exact only on the degree-4 interval [0.2, 0.7].
    derivative = grid.differentiation @ grid.state_tau**4
    exact = 4 * grid.collocation_tau**3
    middle = slice(*grid.collocation_slices[1])
    assert np.allclose(derivative[middle], exact[middle], atol=1e-11)
    assert not np.allclose(derivative[:2], exact[:2], atol=1e-6)


def test_weights_integrate_to_the_radau_exactness(grid: Grid) -> None:
    # Degree 2 intervals integrate polynomials of degree 2 * 2 - 2 = 2 exactly.
    assert np.isclose(grid.weights.sum(), 1.0)
    assert np.isclose(grid.weights @ grid.collocation_tau**2, 1 / 3)


def test_control_end_rows_interpolate_the_end_intervals(grid: Grid) -> None:
    first, last = grid.control_end_rows()
    control = 2.0 + grid.collocation_tau**2  # degree 2 = last interval's control degree
    assert np.isclose(first @ control, 2.0)
    assert np.isclose(last @ control, 3.0)


@pytest.mark.parametrize("family", FAMILIES)
def test_every_family_differentiates_polynomials_of_the_interval_degree(family: type) -> None:
    grid = Grid(Mesh((0.0, 0.2, 0.7, 1.0), (2, 4, 3)), family)
    assert grid.state_tau[0] == 0.0 and grid.state_tau[-1] == 1.0
    assert np.all(np.diff(grid.state_tau) > 0)
    # The state polynomial of an interval of degree n has degree n: tau^2 is exact everywhere.
    derivative = grid.differentiation @ grid.state_tau**2
    rows = np.concatenate([grid.collocation_tau[slice(*s)] for s in grid.collocation_slices])
    assert np.allclose(derivative, 2 * rows, atol=1e-11)
    # The collocation nodes are state nodes.
    assert np.allclose(grid.state_tau[grid.collocation_index], grid.collocation_tau)


@pytest.mark.parametrize(
    "family, states, collocation",
    [(Radau, 3 + 2 + 4 + 1, 9), (Lobatto, 3 + 2 + 4 + 1, 2 + 4 + 3 - 2), (Gauss, 3 + 5 + 4 + 1, 9)],
)
def test_node_counts_of_each_family(family: type, states: int, collocation: int) -> None:
    grid = Grid(Mesh((0.0, 0.2, 0.7, 1.0), (2, 4, 3)), family)
    assert (grid.state_count, grid.collocation_count) == (states, collocation)


@pytest.mark.parametrize("family", FAMILIES)
def test_quadrature_weights_integrate_each_family_exactly(family: type) -> None:
    grid = Grid(Mesh((0.0, 0.2, 0.7, 1.0), (2, 4, 3)), family)
    # Degree 2 intervals: LGL with 2 nodes is exact for degree 1, LGR for 2, LG for 3.
    exact = {Radau: 2, RadauIIA: 2, Lobatto: 1, Gauss: 3}[family]
    tau = grid.collocation_tau
    assert np.isclose(grid.weights @ tau**exact, 1 / (exact + 1))


@pytest.mark.parametrize("family", FAMILIES)
def test_defects_vanish_on_the_exact_solution_of_a_polynomial_ode(family: type) -> None:
    # x = tau^2 solves x' = 2 tau on a span of duration 1: every row of A x - B f vanishes,
    # including the Gauss continuity rows.
    grid = Grid(Mesh((0.0, 0.2, 0.7, 1.0), (2, 4, 3)), family)
    A, B = grid.defects
    residual = A @ grid.state_tau**2 - B @ (2 * grid.collocation_tau)
    assert np.allclose(residual, 0.0, atol=1e-12)
    assert A.shape[0] == sum(grid.mesh.degrees) + (grid.mesh.intervals if family is Gauss else 0)


def test_gauss_continuity_rows_join_the_intervals() -> None:
    grid = Grid(Mesh.uniform(2, 2), Gauss)
    A, B = grid.defects
    # A discontinuous x (a jump at the interval boundary) breaks exactly one continuity row.
    x = grid.state_tau.copy()
    x[3:] += 1.0  # the second interval's nodes and the final node
    residual = A @ x - B @ np.ones(grid.collocation_count)
    assert np.count_nonzero(np.abs(residual) > 1e-12) == 1


def test_lobatto_of_two_nodes_is_the_trapezoidal_rule() -> None:
    grid = Grid(Mesh.uniform(1, 2), Lobatto)
    assert np.allclose(grid.weights, [0.5, 0.5])
    assert np.allclose(grid.collocation_tau, [0.0, 1.0])


def test_the_family_and_degrees_are_checked() -> None:
    with pytest.raises(InvalidOption, match="Lobatto needs degrees >= 2"):
        Grid(Mesh.uniform(2, 1), Lobatto)
    with pytest.raises(InvalidOption, match="family"):
        Grid(Mesh.uniform(2, 1), object)  # type: ignore[arg-type]


@pytest.mark.parametrize("family", FAMILIES)
def test_control_end_rows_of_every_family(family: type) -> None:
    grid = Grid(Mesh((0.0, 0.2, 0.7, 1.0), (2, 4, 3)), family)
    first, last = grid.control_end_rows()
    control = 2.0 + grid.collocation_tau  # degree 1: exact on every interval's control
    assert np.isclose(first @ control, 2.0) and np.isclose(last @ control, 3.0)


@pytest.mark.parametrize("family", [Radau, RadauIIA, Lobatto, Gauss])
def test_the_gauss_rule_is_the_per_interval_rule(family: type) -> None:
    """Each interval's points and matrices are those of its degree's reference rule, mapped
    onto it: the rule built one degree at a time is the rule built interval by interval."""
    from judo.interesso.points import differentiation_matrix, interpolation_matrix, legendre_gauss

    mesh = Mesh((0.0, 0.1, 0.35, 0.5, 0.9, 1.0), (3, 5, 4, 3, 5))
    grid = Grid(mesh, family)
    rule = grid.gauss_rule(lambda degree: degree + 2)
    widths, row = mesh.widths(), 0
    for k, degree in enumerate(mesh.degrees):
        points = family(degree)
        nodes, weights = legendre_gauss(degree + 2)
        rows = slice(row, row + nodes.size)
        tau = mesh.boundaries[k] + widths[k] * (nodes + 1.0) / 2.0
        np.testing.assert_array_equal(rule.tau[rows], tau)
        np.testing.assert_array_equal(rule.weights[rows], weights * widths[k] / 2.0)
        assert (rule.interval[rows] == k).all()
        support = points.state_nodes()
        first, last = grid.state_slices[k]
        state = rule.state[rows].toarray()
        np.testing.assert_array_equal(state[:, first:last], interpolation_matrix(support, nodes))
        derivative = rule.derivative[rows].toarray()[:, first:last]
        expected = differentiation_matrix(support, nodes) * (2.0 / widths[k])
        np.testing.assert_array_equal(derivative, expected)
        assert not np.delete(state, np.s_[first:last], axis=1).any()
        row += nodes.size
    assert row == rule.tau.size
    assert grid.assessment() is grid.assessment()  # made once per grid


@pytest.mark.parametrize("family", FAMILIES)
def test_the_defects_are_each_intervals_blocks_placed(family: type) -> None:
    # The defect matrices built interval by interval from the family's own arrays, against
    # the grid's (which places the intervals of one degree at once): the same entries.
    degrees = tuple(max(family.minimum_degree, d) for d in (2, 5, 3, 5, 4, 2))
    mesh = Mesh((0.0, 0.1, 0.25, 0.5, 0.6, 0.8, 1.0), degrees)
    grid = Grid(mesh, family)
    A, B = grid.defects
    expected_a, expected_b = np.zeros(A.shape), np.zeros(B.shape)
    row = 0
    for k, points in enumerate(grid.intervals):
        derivative = points.differentiation()
        count = derivative.shape[0]
        first = grid.state_slices[k][0]
        expected_a[row : row + count, first : first + derivative.shape[1]] += derivative
        columns = slice(*grid.collocation_slices[k])
        expected_b[row : row + count, columns] += np.eye(count) * mesh.widths()[k] / 2.0
        row += count
        if not points.shares_state_ends:
            support = points.state_nodes()
            end = np.array(
                [np.prod([(1.0 - s) / (n - s) for s in support if s != n]) for n in support]
            )
            expected_a[row, first : first + support.size] -= end
            expected_a[row, grid.state_slices[k][1]] += 1.0
            row += 1
    assert row == A.shape[0]
    assert np.allclose(A.toarray(), expected_a, rtol=1e-13, atol=1e-13)
    assert np.array_equal(B.toarray(), expected_b)
    assert np.all(A.data != 0.0) and np.all(B.data != 0.0)  # no stored zeros (CasADi's pattern)


def test_the_gauss_rule_is_made_once_per_grid_and_counts() -> None:
    grid = Grid(Mesh((0.0, 0.5, 1.0), (3, 4)))
    first = grid.gauss_rule(lambda degree: 2 * degree + 3)
    assert grid.gauss_rule(lambda n: n * 2 + 3) is first  # the same counts per degree
    assert grid.assessment() is first
    assert grid.gauss_rule(lambda degree: degree + 2) is not first
    with pytest.raises(ValueError):
        first.tau[0] = 0.5  # shared: read-only


@pytest.mark.parametrize("family", [Radau, RadauIIA, Lobatto, Gauss])
def test_the_nodes_are_those_of_a_loop_over_the_intervals(family) -> None:  # noqa: ANN001
    # The intervals' nodes are placed at once; here one interval at a time, as they were.
    rng = np.random.default_rng(4)
    for _ in range(20):
        count = int(rng.integers(1, 12))
        edges = [0.0, *np.sort(rng.random(count - 1)).tolist(), 1.0]
        degrees = [int(d) for d in rng.integers(family.minimum_degree, 8, count)]
        grid = Grid(Mesh(edges, degrees), family)
        state, collocation, index, defect, slices = [], [], [], [], ([], [])
        state_start = control_start = 0
        for k, degree in enumerate(degrees):
            points = family(degree)
            support, positions = points.state_nodes(), points.collocation_positions()
            tau = edges[k] + (edges[k + 1] - edges[k]) * (support + 1.0) / 2.0
            slices[0].append((state_start, state_start + support.size))
            slices[1].append((control_start, control_start + positions.size))
            shared_state = points.shares_state_ends and k > 0
            shared_control = points.shares_control_ends and k > 0
            state.append(tau[1:] if shared_state else tau)
            collocation.append(tau[positions[1:] if shared_control else positions])
            index.append(state_start + (positions[1:] if shared_control else positions))
            defect.append(
                tau[positions] if points.shares_state_ends else [*tau[positions], edges[k + 1]]
            )
            state_start += support.size - points.shares_state_ends
            control_start += positions.size - points.shares_control_ends
        if not family(degrees[0]).shares_state_ends:
            state.append(np.array([1.0]))
        assert grid.state_tau.tobytes() == np.concatenate(state).tobytes()
        assert grid.collocation_tau.tobytes() == np.concatenate(collocation).tobytes()
        assert np.array_equal(grid.collocation_index, np.concatenate(index))
        assert grid.defect_tau.tobytes() == np.concatenate(defect).tobytes()
        assert (grid.state_slices, grid.collocation_slices) == slices


def _scipy_assembled(parts, shape):  # noqa: ANN001, ANN202
    """The matrix of the blocks by SciPy's conversion of their triplets (duplicates summed,
    zeros dropped): what :func:`_block_rows` must give to the bit."""
    from scipy import sparse

    data, row, col = [], [], []
    for values, rows, first in parts:
        full = (rows.shape[0], *values.shape[-2:])
        data.append(np.broadcast_to(values, full).ravel())
        row.append(np.broadcast_to(rows[:, :, None], full).ravel())
        col.append(np.broadcast_to(first[:, None, None] + np.arange(full[2]), full).ravel())
    triplets = (np.concatenate(data), (np.concatenate(row), np.concatenate(col)))
    matrix = sparse.csr_matrix(triplets, shape=shape)
    matrix.eliminate_zeros()
    return matrix


def _same_csr(a, b) -> bool:  # noqa: ANN001
    b.sort_indices()  # (SciPy's own conversion sorts them)
    return (
        a.shape == b.shape
        and a.indices.dtype == b.indices.dtype
        and np.array_equal(a.indptr, b.indptr)
        and np.array_equal(a.indices, b.indices)
        and np.array_equal(a.data, b.data)
    )


@pytest.mark.parametrize("seed", range(30))
def test_block_rows_match_scipy(seed: int) -> None:
    # Blocks of a few widths on rows of their own, in any order, some rows empty, some zeros.
    from judo.interesso.transcription.grid import _block_rows

    rng = np.random.default_rng(seed)
    rows = rng.permutation(int(rng.integers(2, 40)))
    cols = 30
    parts, start = [], 0
    while start < rows.size - 1:
        count, height = int(rng.integers(1, 4)), int(rng.integers(1, 3))
        block_rows = rows[start : start + count * height]
        if block_rows.size < count * height:
            break
        values = rng.normal(size=(count, height, int(rng.integers(1, 6))))
        values[rng.uniform(size=values.shape) < 0.2] = 0.0
        first = rng.integers(0, cols - values.shape[2], size=count)
        parts.append((values, block_rows.reshape(count, height), first))
        start += count * height
    matrix = _block_rows(parts, (rows.size, cols))
    assert _same_csr(matrix, _scipy_assembled(parts, (rows.size, cols)))
    assert matrix.has_sorted_indices


@pytest.mark.parametrize("family", [Radau, Lobatto, Gauss])
def test_mixed_degree_matrices_match_scipy(family) -> None:  # noqa: ANN001
    # The grid's matrices on a mesh of several degrees (blocks one degree after another).
    from judo.interesso.transcription import grid as grids

    mesh = Mesh([0.0, 0.1, 0.35, 0.4, 0.7, 1.0], [3, 5, 2, 5, 4])
    built = Grid(mesh, family)
    original = grids._block_rows
    grids._block_rows = _scipy_assembled
    try:
        reference = Grid(mesh, family)
        expected = [*reference.defects, reference.differentiation]
        expected += _rule_matrices(reference.assessment())
    finally:
        grids._block_rows = original
    found = [*built.defects, built.differentiation, *_rule_matrices(built.assessment())]
    assert all(_same_csr(a, b) for a, b in zip(found, expected))


def _rule_matrices(rule):  # noqa: ANN001, ANN202
    return [rule.state, rule.derivative, rule.control]


def _looped_weights(grid: Grid) -> np.ndarray:
    """The quadrature weights interval by interval (the loop the grid's arrays replaced)."""
    widths = grid.mesh.widths()
    weights = np.zeros(grid.collocation_count)
    for k, points in enumerate(grid.intervals):
        weights[slice(*grid.collocation_slices[k])] += points.quadrature_weights() * widths[k] / 2.0
    return weights


def _looped_differentiation(grid: Grid) -> np.ndarray:
    widths = grid.mesh.widths()
    rows = []
    for k, points in enumerate(grid.intervals):
        block = np.zeros((points.differentiation().shape[0], grid.state_count))
        first = grid.state_slices[k][0]
        derivative = points.differentiation() * (2.0 / widths[k])
        block[:, first : first + derivative.shape[1]] = derivative
        rows.append(block)
    return np.vstack(rows)


@pytest.mark.parametrize("family", [Radau, RadauIIA, Lobatto, Gauss])
def test_weights_and_differentiation_as_interval_by_interval(family) -> None:  # noqa: ANN001
    rng = np.random.default_rng(7)
    for _ in range(50):
        count = int(rng.integers(1, 20))
        edges = np.concatenate(([0.0], np.sort(rng.uniform(0, 1, count - 1)), [1.0]))
        degrees = [int(d) for d in rng.integers(family.minimum_degree, 9, count)]
        grid = Grid(Mesh(list(edges), degrees), family)
        assert np.array_equal(grid.weights, _looped_weights(grid))  # to the bit
        assert np.array_equal(grid.differentiation.toarray(), _looped_differentiation(grid))
