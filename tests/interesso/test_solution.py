"""Tests of piecewise polynomial trajectories."""

import numpy as np
import pytest

from judo.interesso.mesh import Mesh
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.solution import PiecewisePolynomial


def test_state_trajectory_is_exact_for_polynomials_of_the_interval_degree() -> None:
    grid = Grid(Mesh((0.0, 0.4, 1.0), (3, 3)))
    values = 1 - 2 * grid.state_tau + grid.state_tau**3
    trajectory = PiecewisePolynomial.for_state(grid, values, 10.0, 12.0)
    times = np.linspace(10.0, 12.0, 41)
    tau = (times - 10.0) / 2.0
    assert np.allclose(trajectory(times), 1 - 2 * tau + tau**3, atol=1e-13)
    assert trajectory.t_initial == 10.0 and trajectory.t_final == 12.0


def test_control_trajectory_extrapolates_to_the_interval_end() -> None:
    grid = Grid(Mesh.uniform(2, 3))
    values = grid.collocation_tau**2  # degree 2 = the control degree of Radau(3)
    trajectory = PiecewisePolynomial.for_control(grid, values, 0.0, 1.0)
    assert np.isclose(trajectory(1.0), 1.0)
    assert np.isclose(trajectory(0.75), 0.5625)


def test_nodes_and_values_outside_the_span() -> None:
    trajectory = PiecewisePolynomial(
        [0.0, 1.0, 2.0],
        [np.array([0.0, 1.0]), np.array([1.0, 2.0])],
        [np.array([0.0, 1.0]), np.array([1.0, 3.0])],
    )
    assert np.array_equal(trajectory.nodes, [0.0, 1.0, 2.0])
    assert np.isnan(trajectory(2.5)) and np.isnan(trajectory(-0.1))
    assert isinstance(trajectory(0.5), float)
    assert trajectory(np.ones((2, 2))).shape == (2, 2)


def test_trajectories_on_one_grid_share_their_nodes_and_evaluate_as_unshared_ones() -> None:
    from judo.interesso.transcription.solution import PiecewisePolynomial

    grid = Grid(Mesh((0.0, 0.2, 0.6, 1.0), (3, 5, 4)))
    rng = np.random.default_rng(7)
    first, second = rng.normal(size=grid.state_count), rng.normal(size=grid.state_count)
    a = PiecewisePolynomial.for_state(grid, first, 1.0, 3.0)
    b = PiecewisePolynomial.for_state(grid, second, 1.0, 3.0)
    assert all(s is t for s, t in zip(a.supports, b.supports)) and a.edges is b.edges
    times = np.linspace(1.0, 3.0, 41)
    for trajectory, values in ((a, first), (b, second)):
        alone = PiecewisePolynomial(
            1.0 + 2.0 * np.asarray(grid.mesh.boundaries),
            [1.0 + 2.0 * grid.state_tau[i:j] for i, j in grid.state_slices],
            [values[i:j] for i, j in grid.state_slices],
        )
        np.testing.assert_array_equal(trajectory(times), alone(times))
    other = PiecewisePolynomial.for_state(grid, first, 0.0, 3.0)  # another span: its own
    assert other.edges is not a.edges and other(0.0) == first[0]


def test_barycentric_weights_rows_equal_the_weights_of_each_row_to_the_bit() -> None:
    from judo.interesso.points import barycentric_weights
    from judo.interesso.transcription.solution import barycentric_weights_rows

    rng = np.random.default_rng(3)
    for count in range(2, 14):
        shift = rng.uniform(-5, 5, (6, 1))
        supports = np.sort(rng.random((6, count)), axis=1) * 10 ** rng.uniform(-3, 3, (6, 1))
        supports = supports + shift
        rows = barycentric_weights_rows(supports)
        for row, support in zip(rows, supports):
            assert np.array_equal(row, barycentric_weights(support))
    with pytest.raises(ValueError, match="distinct"):
        barycentric_weights_rows(np.array([[0.0, 1.0, 1.0]]))


def test_trajectories_of_one_degree_and_of_mixed_degrees_equal_unshared_ones_to_the_bit() -> None:
    # on_nodes slices one float array and indexes its groups' values at once; the constructor
    # converts interval by interval: the same values, node values and supports.
    rng = np.random.default_rng(11)
    for degrees in ((3,) * 7, (2, 6, 6, 3, 1), (4,)):
        edges = np.concatenate(([0.0], np.sort(rng.random(len(degrees) - 1)), [1.0]))
        grid = Grid(Mesh(tuple(edges.tolist()), degrees))
        values = rng.normal(size=grid.collocation_count)
        shared = PiecewisePolynomial.for_control(grid, values, -1.0, 4.0)
        times = 5.0 * grid.collocation_tau - 1.0
        alone = PiecewisePolynomial(
            -1.0 + 5.0 * np.asarray(grid.mesh.boundaries),
            [times[i:j] for i, j in grid.collocation_slices],
            [values[i:j].tolist() for i, j in grid.collocation_slices],
        )
        at = np.concatenate([np.linspace(-1.5, 4.5, 301), times, [np.nan]])
        np.testing.assert_array_equal(shared(at), alone(at))
        assert shared(1.25) == alone(1.25) and np.isnan(shared(4.5))
        for mine, theirs in zip(shared.node_values, alone.node_values):
            np.testing.assert_array_equal(mine, theirs)
            assert mine.dtype == theirs.dtype == np.float64
        assert [s.tolist() for s in shared.supports] == [s.tolist() for s in alone.supports]


def test_trajectories_of_one_layout_share_their_plans_and_equal_unshared_ones() -> None:
    # The second trajectory at the same times reuses the first one's plan (its barycentric
    # terms), and gives the unshared trajectory's values to the bit; new times make new plans.
    from judo.interesso.transcription import solution

    rng = np.random.default_rng(5)
    grid = Grid(Mesh((0.0, 0.1, 0.5, 0.55, 1.0), (3, 1, 6, 2)))
    values = rng.normal(size=(4, grid.collocation_count))
    shared = [PiecewisePolynomial.for_control(grid, row, 0.0, 2.0) for row in values]
    node_times = 2.0 * grid.collocation_tau
    alone = [
        PiecewisePolynomial(
            2.0 * np.asarray(grid.mesh.boundaries),
            [node_times[i:j] for i, j in grid.collocation_slices],
            [row[i:j] for i, j in grid.collocation_slices],
        )
        for row in values
    ]
    layout = shared[0]._layout
    for count in range(3 * solution._PLANS_KEPT):
        times = np.sort(np.concatenate([rng.uniform(0.0, 2.0, 50 + count), node_times[::3]]))
        for mine, theirs in zip(shared, alone):
            np.testing.assert_array_equal(mine(times), theirs(times))
        assert 1 <= len(layout._plans) <= solution._PLANS_KEPT
    plan = layout.plan(times)
    assert layout.plan(times.copy()) is plan  # kept by the times' bytes
