"""Tests for judo.interesso.points: quadrature rules, barycentric tools and option classes."""

from __future__ import annotations

import dataclasses
import doctest
import warnings

import numpy as np
import pytest
from numpy.polynomial import Legendre
from scipy.special import roots_legendre

import judo.interesso.points as points_module
from judo.interesso.points import (
    Gauss,
    Lobatto,
    Points,
    Radau,
    RadauIIA,
    barycentric_weights,
    differentiation_matrix,
    interpolation_matrix,
    legendre_gauss,
    legendre_gauss_lobatto,
    legendre_gauss_radau,
)
from judo.interface.errors import InvalidOption

# Each rule with its smallest n and the polynomial degree it integrates exactly.
RULES = [
    (legendre_gauss, 1, lambda n: 2 * n - 1),
    (legendre_gauss_radau, 1, lambda n: 2 * n - 2),
    (legendre_gauss_lobatto, 2, lambda n: 2 * n - 3),
]
RULE_IDS = ["gauss", "radau", "lobatto"]
FAMILIES = [Radau, RadauIIA, Lobatto, Gauss]
# Whether a family's intervals share their end state nodes, and their end collocation nodes.
SHARED_ENDS = {
    Radau: (True, False),
    RadauIIA: (True, False),
    Lobatto: (True, True),
    Gauss: (False, False),
}


def exact_monomial_integral(k: int) -> float:
    """Return the integral of x^k over [-1, 1]."""
    return 2.0 / (k + 1) if k % 2 == 0 else 0.0


def random_polynomial(degree: int, seed: int) -> Legendre:
    """Return a random polynomial of the given degree, in the well-conditioned Legendre basis."""
    return Legendre(np.random.default_rng(seed).standard_normal(degree + 1))


def assert_close_relative(actual: np.ndarray, expected: np.ndarray, rtol: float) -> None:
    """Assert that actual matches expected to rtol relative to the largest |expected|."""
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=0, atol=rtol * scale)


# Quadrature rules.


@pytest.mark.parametrize("n", range(1, 41))
def test_legendre_gauss_matches_scipy(n: int) -> None:
    nodes, weights = legendre_gauss(n)
    reference_nodes, reference_weights = roots_legendre(n)
    np.testing.assert_allclose(nodes, reference_nodes, rtol=0, atol=1e-14)
    np.testing.assert_allclose(weights, reference_weights, rtol=0, atol=1e-14)


@pytest.mark.parametrize(("rule", "smallest", "exactness"), RULES, ids=RULE_IDS)
def test_rule_is_exact_up_to_its_degree(rule, smallest, exactness) -> None:
    for n in range(smallest, 41):
        nodes, weights = rule(n)
        for k in range(exactness(n) + 1):
            assert abs(weights @ nodes**k - exact_monomial_integral(k)) < 1e-13, (n, k)


@pytest.mark.parametrize(("rule", "smallest", "exactness"), RULES, ids=RULE_IDS)
def test_rule_is_not_exact_beyond_its_degree(rule, smallest, exactness) -> None:
    # The error for x^(degree+1) shrinks like 4^-n, so only small n are measurable.
    for n in range(smallest, 9):
        nodes, weights = rule(n)
        k = exactness(n) + 1
        assert abs(weights @ nodes**k - exact_monomial_integral(k)) > 1e-8, (n, k)


@pytest.mark.parametrize(("rule", "smallest", "exactness"), RULES, ids=RULE_IDS)
def test_rule_shape_order_and_ends(rule, smallest, exactness) -> None:
    for n in range(smallest, 41):
        nodes, weights = rule(n)
        assert nodes.dtype == np.float64 and weights.dtype == np.float64
        assert nodes.shape == weights.shape == (n,)
        assert np.all(np.diff(nodes) > 0)
        assert np.all(weights > 0)
        assert np.all(np.abs(nodes) <= 1.0)
    assert np.all(np.abs(legendre_gauss(7)[0]) < 1.0)
    assert legendre_gauss_radau(7)[0][0] == -1.0 and legendre_gauss_radau(7)[0][-1] < 1.0
    assert legendre_gauss_lobatto(7)[0][0] == -1.0 and legendre_gauss_lobatto(7)[0][-1] == 1.0


def test_radau_nodes_are_roots_of_sum_of_legendre_polynomials() -> None:
    for n in (2, 5, 17, 40):
        nodes, _ = legendre_gauss_radau(n)
        residual = Legendre.basis(n - 1)(nodes) + Legendre.basis(n)(nodes)
        np.testing.assert_allclose(residual, 0.0, atol=1e-12)


def test_literature_values() -> None:
    root6 = np.sqrt(6.0)
    nodes, weights = legendre_gauss_radau(3)
    np.testing.assert_allclose(nodes, [-1.0, (1 - root6) / 5, (1 + root6) / 5], rtol=0, atol=1e-15)
    expected = [2 / 9, (16 + root6) / 18, (16 - root6) / 18]
    np.testing.assert_allclose(weights, expected, rtol=0, atol=1e-15)
    nodes, weights = legendre_gauss_radau(2)
    np.testing.assert_allclose(nodes, [-1.0, 1 / 3], rtol=0, atol=1e-15)
    np.testing.assert_allclose(weights, [0.5, 1.5], rtol=0, atol=1e-15)
    nodes, weights = legendre_gauss_lobatto(4)
    root5 = 1 / np.sqrt(5.0)
    np.testing.assert_allclose(nodes, [-1.0, -root5, root5, 1.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(weights, [1 / 6, 5 / 6, 5 / 6, 1 / 6], rtol=0, atol=1e-15)
    nodes, weights = legendre_gauss_lobatto(3)
    np.testing.assert_allclose(nodes, [-1.0, 0.0, 1.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(weights, [1 / 3, 4 / 3, 1 / 3], rtol=0, atol=1e-15)
    nodes, weights = legendre_gauss(2)
    np.testing.assert_allclose(nodes, [-1 / np.sqrt(3.0), 1 / np.sqrt(3.0)], rtol=0, atol=1e-15)
    np.testing.assert_allclose(weights, [1.0, 1.0], rtol=0, atol=1e-15)
    assert legendre_gauss_radau(1)[0].tolist() == [-1.0] and legendre_gauss_radau(1)[1][0] == 2.0
    assert legendre_gauss_lobatto(2)[0].tolist() == [-1.0, 1.0]


@pytest.mark.parametrize(
    ("rule", "bad"),
    [
        (legendre_gauss, 0),
        (legendre_gauss, -3),
        (legendre_gauss_radau, 0),
        (legendre_gauss_lobatto, 1),
        (legendre_gauss_lobatto, 0),
        (legendre_gauss, 2.0),
        (legendre_gauss_radau, True),
    ],
)
def test_rule_rejects_invalid_n(rule, bad) -> None:
    with pytest.raises(ValueError, match=rule.__name__):
        rule(bad)


def test_rule_accepts_numpy_integer() -> None:
    np.testing.assert_array_equal(legendre_gauss_radau(np.int64(4))[0], legendre_gauss_radau(4)[0])


# Barycentric tools.

SUPPORTS = {
    "lgr": lambda n: legendre_gauss_radau(n)[0],
    "lgr+1": lambda n: np.append(legendre_gauss_radau(n - 1)[0], 1.0) if n > 1 else np.zeros(1),
    "lgl": lambda n: legendre_gauss_lobatto(n)[0] if n > 1 else np.zeros(1),
}
SIZES = [1, 2, 3, 5, 10, 20, 30]


def test_barycentric_weights_of_chebyshev_points() -> None:
    # For Chebyshev points of the second kind, w_j is (-1)^j, halved at both ends.
    n = 12
    support = -np.cos(np.pi * np.arange(n) / (n - 1))
    expected = (-1.0) ** np.arange(n)
    expected[[0, -1]] /= 2
    weights = barycentric_weights(support)
    np.testing.assert_allclose(weights / weights[1] * expected[1], expected, atol=1e-13)
    assert np.max(np.abs(weights)) == pytest.approx(1.0)


def test_barycentric_weights_do_not_overflow_for_many_points() -> None:
    weights = barycentric_weights(np.linspace(0.0, 1000.0, 400))
    assert np.all(np.isfinite(weights)) and np.max(np.abs(weights)) == pytest.approx(1.0)


@pytest.mark.parametrize(
    "bad", [[0.0, 1.0, 0.0], [], [[0.0, 1.0]]], ids=["duplicate", "empty", "2-D"]
)
def test_barycentric_tools_reject_bad_support(bad) -> None:
    for function in (barycentric_weights, differentiation_matrix):
        with pytest.raises(ValueError):
            function(bad)
    with pytest.raises(ValueError):
        interpolation_matrix(bad, [0.5])


@pytest.mark.parametrize("kind", SUPPORTS)
@pytest.mark.parametrize("n", SIZES)
def test_interpolation_matrix_is_exact_for_polynomials(kind: str, n: int) -> None:
    support = SUPPORTS[kind](n)
    polynomial = random_polynomial(n - 1, seed=n)
    x = np.random.default_rng(100 + n).uniform(-1.0, 1.0, 25)
    matrix = interpolation_matrix(support, x)
    assert matrix.shape == (25, n)
    assert_close_relative(matrix @ polynomial(support), polynomial(x), 1e-12)
    np.testing.assert_allclose(matrix.sum(axis=1), 1.0, atol=1e-13)


@pytest.mark.parametrize("n", [1, 2, 4, 8, 12, 20])
def test_interpolation_matrix_extrapolates(n: int) -> None:
    # Far outside [-1, 1] the Lagrange basis is large, so compare relative to the values.
    support = SUPPORTS["lgl"](n)
    polynomial = random_polynomial(n - 1, seed=7 * n)
    x = np.array([-2.0, -1.3, 1.1, 1.5, 3.0])
    values = interpolation_matrix(support, x) @ polynomial(support)
    assert_close_relative(values, polynomial(x), 1e-12)


def test_interpolation_matrix_has_identity_rows_on_support() -> None:
    support = legendre_gauss_radau(6)[0]
    x = np.array([0.3, support[2], -0.9, support[0], support[5]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        matrix = interpolation_matrix(support, x)
    np.testing.assert_array_equal(interpolation_matrix(support, support), np.eye(6))
    for row, index in ((1, 2), (3, 0), (4, 5)):
        np.testing.assert_array_equal(matrix[row], np.eye(6)[index])
    assert np.all(np.isfinite(matrix))


def test_interpolation_matrix_accepts_scalar() -> None:
    matrix = interpolation_matrix([-1.0, 1.0], 0.5)
    np.testing.assert_allclose(matrix, [[0.25, 0.75]])


@pytest.mark.parametrize("kind", SUPPORTS)
@pytest.mark.parametrize("n", SIZES)
def test_differentiation_matrix_at_support_is_exact(kind: str, n: int) -> None:
    support = SUPPORTS[kind](n)
    polynomial = random_polynomial(n - 1, seed=3 * n)
    matrix = differentiation_matrix(support)
    assert matrix.shape == (n, n)
    assert_close_relative(matrix @ polynomial(support), polynomial.deriv()(support), 1e-12)
    np.testing.assert_allclose(matrix.sum(axis=1), 0.0, atol=1e-12 * max(1, n**2))


@pytest.mark.parametrize("kind", SUPPORTS)
@pytest.mark.parametrize("n", SIZES)
def test_differentiation_matrix_at_arbitrary_points_is_exact(kind: str, n: int) -> None:
    support = SUPPORTS[kind](n)
    polynomial = random_polynomial(n - 1, seed=5 * n)
    # Mix random points with points that coincide with the support.
    x = np.concatenate((np.random.default_rng(n).uniform(-1.0, 1.0, 9), support[::2]))
    matrix = differentiation_matrix(support, x)
    assert matrix.shape == (x.size, n)
    assert_close_relative(matrix @ polynomial(support), polynomial.deriv()(x), 1e-12)
    np.testing.assert_allclose(matrix[9:], differentiation_matrix(support)[::2], atol=1e-12)


def test_differentiation_matrix_known_values() -> None:
    expected = [[-1.5, 2.0, -0.5], [-0.5, 0.0, 0.5], [0.5, -2.0, 1.5]]
    np.testing.assert_allclose(differentiation_matrix([-1.0, 0.0, 1.0]), expected, atol=1e-15)
    np.testing.assert_allclose(differentiation_matrix([2.0, 5.0], [-1.0]), [[-1 / 3, 1 / 3]])


# Option classes.


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("degree", range(2, 12))
def test_option_class_shapes_and_ends(family: type[Points], degree: int) -> None:
    points = family(degree)
    collocation, state = points.collocation_nodes(), points.state_nodes()
    assert collocation.shape == points.quadrature_weights().shape == (degree,)
    # Every family's state polynomial has degree n: n + 1 state nodes.
    assert state.shape == (degree + 1,)
    assert points.differentiation().shape == (degree, degree + 1)
    assert points.quadrature_weights().sum() == pytest.approx(2.0, abs=1e-14)
    np.testing.assert_array_equal(state[points.collocation_positions()], collocation)
    shared = SHARED_ENDS[family]
    assert (points.shares_state_ends, points.shares_control_ends) == shared
    assert state[0] == -1.0 and (state[-1] == 1.0) == shared[0]
    assert np.all(np.diff(state) > 0)


def test_option_class_nodes_come_from_the_right_rule() -> None:
    radau, lobatto, gauss = Radau(4), Lobatto(4), Gauss(4)
    np.testing.assert_array_equal(radau.collocation_nodes(), legendre_gauss_radau(4)[0])
    np.testing.assert_array_equal(radau.state_nodes(), np.append(legendre_gauss_radau(4)[0], 1.0))
    np.testing.assert_array_equal(radau.quadrature_weights(), legendre_gauss_radau(4)[1])
    np.testing.assert_array_equal(lobatto.collocation_nodes(), legendre_gauss_lobatto(4)[0])
    # Lobatto's state nodes add the midpoint of the central gap to the LGL points.
    lgl = legendre_gauss_lobatto(4)[0]
    np.testing.assert_array_equal(lobatto.state_nodes(), np.insert(lgl, 2, (lgl[1] + lgl[2]) / 2))
    np.testing.assert_array_equal(lobatto.collocation_positions(), [0, 1, 3, 4])
    np.testing.assert_array_equal(lobatto.quadrature_weights(), legendre_gauss_lobatto(4)[1])
    np.testing.assert_array_equal(gauss.collocation_nodes(), legendre_gauss(4)[0])
    np.testing.assert_array_equal(gauss.state_nodes(), np.insert(legendre_gauss(4)[0], 0, -1.0))
    np.testing.assert_array_equal(gauss.quadrature_weights(), legendre_gauss(4)[1])


@pytest.mark.parametrize(
    ("family", "degree"),
    [
        (family, degree)
        for family in FAMILIES
        for degree in (1, 2, 3, 5, 9, 15)
        if not (family is Lobatto and degree < 2)
    ],
)
def test_option_class_differentiation_is_exact(family: type[Points], degree: int) -> None:
    points = family(degree)
    state = points.state_nodes()
    # The state polynomial has one degree less than its number of support points.
    polynomial = random_polynomial(state.size - 1, seed=degree)
    derivative = points.differentiation() @ polynomial(state)
    assert_close_relative(derivative, polynomial.deriv()(points.collocation_nodes()), 1e-12)


def test_radau_degree_one_is_the_backward_difference_on_one_interval() -> None:
    points = Radau(1)
    np.testing.assert_array_equal(points.collocation_nodes(), [-1.0])
    np.testing.assert_array_equal(points.state_nodes(), [-1.0, 1.0])
    np.testing.assert_allclose(points.differentiation(), [[-0.5, 0.5]])


@pytest.mark.parametrize(
    ("family", "bad", "minimum"),
    [
        (Radau, 0, 1),
        (Gauss, -1, 1),
        (Lobatto, 1, 2),
        (Radau, 2.0, 1),
        (Gauss, True, 1),
        (Lobatto, "3", 2),
    ],
)
def test_option_class_rejects_invalid_degree(family: type[Points], bad, minimum: int) -> None:
    # A judo error (InvalidOption, a ValueError) that names the call and a valid one.
    message = rf"{family.__name__}\(.*\): the degree must be an integer >= {minimum}"
    with pytest.raises(InvalidOption, match=message):
        family(bad)


def test_option_class_defaults_repr_and_equality() -> None:
    assert Radau().degree == Lobatto().degree == Gauss().degree == 3
    assert repr(Radau(3)) == "Radau(3)" and repr(Lobatto(5)) == "Lobatto(5)"
    assert repr(Gauss(degree=2)) == "Gauss(2)"
    assert Radau(3) == Radau(3) and Radau(3) != Lobatto(3) and Radau(3) != Radau(4)
    assert len({Radau(3), Radau(3), Gauss(3)}) == 2
    assert isinstance(Radau(3), Points)


def test_option_class_is_frozen_and_base_is_abstract() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        Radau(3).degree = 4  # type: ignore[misc]
    with pytest.raises(TypeError):
        Points(3)  # type: ignore[abstract]


@pytest.mark.parametrize("family", FAMILIES)
def test_option_class_arrays_are_cached_and_read_only(family: type[Points]) -> None:
    points = family(4)
    getters = (
        "collocation_nodes",
        "quadrature_weights",
        "state_nodes",
        "collocation_positions",
        "differentiation",
    )
    for name in getters:
        array = getattr(points, name)()
        assert array is getattr(family(4), name)()
        with pytest.raises(ValueError):
            array[0] = 42.0
    assert points.collocation_nodes()[0] != 42.0


def test_public_rules_return_independent_arrays() -> None:
    nodes, _ = legendre_gauss_radau(5)
    nodes[0] = 42.0
    assert legendre_gauss_radau(5)[0][0] == -1.0
    assert Radau(5).collocation_nodes()[0] == -1.0


def test_docstring_examples_run() -> None:
    result = doctest.testmod(points_module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
