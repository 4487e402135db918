"""Collocation points, quadrature weights and barycentric Lagrange tools.

Everything here lives on the reference interval [-1, 1]; the solver maps each
mesh interval onto it. The module uses only numpy and scipy.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import ClassVar, NamedTuple

import numpy as np
from scipy.special import roots_jacobi, roots_legendre

from judo.interface.errors import InvalidOption

__all__ = [
    "Gauss",
    "Lobatto",
    "Points",
    "Radau",
    "RadauIIA",
    "barycentric_weights",
    "differentiation_matrix",
    "interpolation_matrix",
    "legendre_gauss",
    "legendre_gauss_lobatto",
    "legendre_gauss_radau",
    "flipped_legendre_gauss_radau",
]

_Residual = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


def _is_count(n: object, minimum: int) -> bool:
    """Return whether n is an integer (a bool does not count) of at least minimum."""
    return not isinstance(n, bool) and isinstance(n, (int, np.integer)) and bool(n >= minimum)


def _check_count(n: object, minimum: int, name: str) -> int:
    """Return n as an int, or raise InvalidOption (a ValueError) if it is not an integer >=
    minimum."""
    if not _is_count(n, minimum):
        raise InvalidOption(f"{name} needs an integer number of points n >= {minimum}, got {n!r}")
    return int(n)  # type: ignore[call-overload]  # _is_count checked it is an integer


def _legendre(n: int, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return P_n(x), P_n'(x) and P_n''(x) by the three-term recurrences."""
    x = np.asarray(x, dtype=np.float64)
    value, previous = x.copy(), np.ones_like(x)
    first, first_previous = np.ones_like(x), np.zeros_like(x)
    second, second_previous = np.zeros_like(x), np.zeros_like(x)
    if n == 0:
        return previous, first_previous, second_previous
    for k in range(1, n):
        # P'_{k+1} = P'_{k-1} + (2k+1) P_k avoids the 1/(1-x^2) of the usual formula.
        value, previous = ((2 * k + 1) * x * value - k * previous) / (k + 1), value
        first, first_previous = first_previous + (2 * k + 1) * previous, first
        second, second_previous = second_previous + (2 * k + 1) * first_previous, second
    return value, first, second


def _newton(residual: _Residual, x: np.ndarray, steps: int = 2) -> np.ndarray:
    """Polish approximate roots x of a residual returning (value, derivative)."""
    for _ in range(steps):
        value, slope = residual(x)
        x = x - value / slope
    return x


def legendre_gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the n Legendre-Gauss nodes and weights, exact for degree 2n - 1.

    Args:
        n: number of nodes, at least 1; all nodes lie strictly inside (-1, 1).

    >>> import numpy as np
    >>> from judo.interesso.points import legendre_gauss
    >>> nodes, weights = legendre_gauss(2)
    >>> print(np.round(nodes, 6), weights)
    [-0.57735  0.57735] [1. 1.]
    """
    n = _check_count(n, 1, "legendre_gauss")
    nodes, weights = roots_legendre(n)
    return np.asarray(nodes, dtype=np.float64), np.asarray(weights, dtype=np.float64)


def legendre_gauss_radau(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the n Legendre-Gauss-Radau nodes (with -1, without +1) and weights.

    The nodes are the roots of P_{n-1} + P_n, and the rule is exact for degree 2n - 2.

    Args:
        n: number of nodes, at least 1.

    >>> import numpy as np
    >>> from judo.interesso.points import legendre_gauss_radau
    >>> nodes, weights = legendre_gauss_radau(2)
    >>> print(np.round(nodes, 12), np.round(weights, 12))
    [-1.          0.33333333] [0.5 1.5]
    """
    n = _check_count(n, 1, "legendre_gauss_radau")
    # The interior nodes are the Gauss-Jacobi nodes for the weight (1 + x).
    guess = roots_jacobi(n - 1, 0.0, 1.0)[0] if n > 1 else np.empty(0)

    def residual(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        low, high = _legendre(n - 1, x), _legendre(n, x)
        return low[0] + high[0], low[1] + high[1]

    # Newton steps on the defining polynomial remove rounding left by the eigenvalue solver.
    interior = _newton(residual, guess)
    # The textbook (1 - x) / (n^2 P_{n-1}(x)^2) divides by a small P_{n-1} near +1; the
    # equal form 1 / ((1 - x) P'_{n-1}(x)^2) is better conditioned there.
    interior_weights = 1.0 / ((1.0 - interior) * _legendre(n - 1, interior)[1] ** 2)
    nodes = np.concatenate(([-1.0], interior))
    return nodes, np.concatenate(([2.0 / n**2], interior_weights))


def legendre_gauss_lobatto(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the n Legendre-Gauss-Lobatto nodes (with both ends) and weights.

    The interior nodes are the roots of P'_{n-1}, and the rule is exact for degree 2n - 3.

    Args:
        n: number of nodes, at least 2.

    >>> import numpy as np
    >>> from judo.interesso.points import legendre_gauss_lobatto
    >>> nodes, weights = legendre_gauss_lobatto(3)
    >>> print(np.round(nodes, 12), np.round(weights, 12))
    [-1.  0.  1.] [0.33333333 1.33333333 0.33333333]
    """
    n = _check_count(n, 2, "legendre_gauss_lobatto")
    # The interior nodes are the Gauss-Jacobi nodes for the weight (1 - x^2).
    guess = roots_jacobi(n - 2, 1.0, 1.0)[0] if n > 2 else np.empty(0)
    interior = _newton(lambda x: _legendre(n - 1, x)[1:], guess)
    nodes = np.concatenate(([-1.0], interior, [1.0]))
    # At the ends P_{n-1} = +-1, so the formula gives the end weights 2 / (n (n - 1)).
    weights = 2.0 / (n * (n - 1) * _legendre(n - 1, nodes)[0] ** 2)
    return nodes, weights


def _as_support(support: np.ndarray) -> np.ndarray:
    """Return support as a 1-D float array, checking that its points are distinct."""
    support = np.asarray(support, dtype=np.float64)
    if support.ndim != 1 or support.size == 0:
        raise ValueError("support must be a non-empty 1-D array of points")
    if len(set(support.tolist())) != support.size:  # (a set: np.unique is slow on few points)
        raise ValueError("support points must be distinct")
    return support


def _scaled_weights(support: np.ndarray) -> tuple[np.ndarray, float]:
    """Return 1 / prod_{k != j} s (x_j - x_k) and the scale s = 4 / span of the support."""
    span = np.ptp(support)
    # Scaling the differences by 4 / span keeps the products near 1 and avoids overflow.
    scale = 4.0 / span if span > 0 else 1.0
    differences = (support[:, None] - support[None, :]) * scale
    np.fill_diagonal(differences, 1.0)
    return 1.0 / np.prod(differences, axis=1), scale


def barycentric_weights(support: np.ndarray) -> np.ndarray:
    """Return the barycentric weights 1 / prod_{k != j} (x_j - x_k), scaled to max |w| = 1.

    Args:
        support: distinct interpolation points.

    >>> from judo.interesso.points import barycentric_weights
    >>> print(barycentric_weights([-1.0, 0.0, 1.0]))
    [ 0.5 -1.   0.5]
    """
    weights, _ = _scaled_weights(_as_support(support))
    return weights / np.max(np.abs(weights))


def interpolation_matrix(support: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Return M with M[i, j] = l_j(x[i]), the Lagrange basis of support evaluated at x.

    Args:
        support: distinct interpolation points (n of them).
        x: evaluation points, inside or outside the support range.

    >>> from judo.interesso.points import interpolation_matrix
    >>> print(interpolation_matrix([-1.0, 1.0], [0.0, 1.0, 3.0]))
    [[ 0.5  0.5]
     [ 0.   1. ]
     [-1.   2. ]]
    """
    support = _as_support(support)
    x = np.atleast_1d(np.asarray(x, dtype=np.float64))
    weights, scale = _scaled_weights(support)
    differences = x[:, None] - support[None, :]
    hits = differences == 0.0
    # Points on the support would divide by zero; their rows are overwritten below.
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = weights / differences
        matrix = terms / terms.sum(axis=1, keepdims=True)
    on_support = hits.any(axis=1)
    matrix[on_support] = hits[on_support].astype(np.float64)
    # Outside the support range the denominator of the second (true) formula cancels
    # badly, so there the first (modified) formula l_j = prod(x - x_k) w_j / (x - x_j) is used.
    outside = (x < support.min()) | (x > support.max())
    node_polynomial = np.prod(differences[outside] * scale, axis=1, keepdims=True)
    matrix[outside] = node_polynomial * terms[outside] / scale
    return matrix


def differentiation_matrix(support: np.ndarray, x: np.ndarray | None = None) -> np.ndarray:
    """Return D with D[i, j] = l_j'(x[i]); with x = None, x is the support itself.

    Args:
        support: distinct interpolation points (n of them).
        x: evaluation points, or None for the n x n matrix at the support points.

    >>> from judo.interesso.points import differentiation_matrix
    >>> print(differentiation_matrix([-1.0, 1.0, 3.0], [0.0, 1.0]))
    [[-0.5   0.5   0.  ]
     [-0.25  0.    0.25]]
    """
    support = _as_support(support)
    weights = barycentric_weights(support)
    differences = support[:, None] - support[None, :]
    np.fill_diagonal(differences, 1.0)
    matrix = (weights[None, :] / weights[:, None]) / differences
    np.fill_diagonal(matrix, 0.0)
    # The negative-sum diagonal makes each row differentiate constants to exactly zero.
    np.fill_diagonal(matrix, -matrix.sum(axis=1))
    if x is None:
        return matrix
    # The derivative has degree n - 2, so interpolating its support values is exact.
    return interpolation_matrix(support, x) @ matrix


def _read_only(array: np.ndarray) -> np.ndarray:
    """Return a read-only copy of array, safe to hand out from a cache."""
    array = np.array(array)
    array.flags.writeable = False
    return array


class _Arrays(NamedTuple):
    """The cached read-only arrays of one Points instance."""

    collocation: np.ndarray
    weights: np.ndarray
    state: np.ndarray
    positions: np.ndarray
    differentiation: np.ndarray


@cache
def _arrays(points: Points) -> _Arrays:
    """Compute once, and cache, all arrays of a (hashable, immutable) Points instance."""
    collocation, weights = points._rule(points.degree)
    state, positions = points._layout(collocation)
    differentiation = differentiation_matrix(state, state[positions])
    arrays = (collocation, weights, state, positions, differentiation)
    return _Arrays(*(_read_only(a) for a in arrays))


@dataclass(frozen=True, repr=False)
class Points(ABC):
    """Abstract family of collocation points on [-1, 1] with `degree` nodes per interval.

    A family owns the layout of one interval: the n collocation nodes with their quadrature
    weights, and the n + 1 state nodes through which the state is a polynomial of degree n.
    Every state node set starts at -1, and the collocation nodes are among the state nodes.

    Args:
        degree: number of collocation nodes per interval.

    >>> from judo.interesso import Radau
    >>> points = Radau(3)
    >>> points.collocation_nodes().size, points.state_nodes().size
    (3, 4)
    """

    degree: int = 3
    # The smallest degree the family's rule allows.
    minimum_degree: ClassVar[int] = 1
    # Whether the state nodes add -1 and +1 to the collocation nodes.
    _added_ends: ClassVar[tuple[bool, bool]] = (False, False)

    def __post_init__(self) -> None:
        """Check that degree is an integer within the family's allowed range."""
        if not _is_count(self.degree, self.minimum_degree):
            name, minimum = type(self).__name__, self.minimum_degree
            raise InvalidOption(
                f"{name}({self.degree!r}): the degree must be an integer >= {minimum}, "
                f"e.g. {name}({max(minimum, 3)})"
            )

    def __repr__(self) -> str:
        """Return a short form such as ``Radau(3)``."""
        return f"{type(self).__name__}({self.degree})"

    @staticmethod
    @abstractmethod
    def _rule(n: int) -> tuple[np.ndarray, np.ndarray]:
        """Return the n collocation nodes and their quadrature weights."""

    def _layout(self, collocation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return the state nodes and the positions among them of the collocation nodes.

        This default adds the ends named by ``_added_ends`` to the collocation nodes.
        """
        left, right = self._added_ends
        state = np.concatenate(([-1.0] * left, collocation, [1.0] * right))
        return state, np.arange(left, left + collocation.size)

    def collocation_nodes(self) -> np.ndarray:
        """Return the nodes where the dynamics are imposed (read-only).

        >>> import numpy as np
        >>> from judo.interesso import Radau
        >>> print(np.round(Radau(2).collocation_nodes(), 12))
        [-1.          0.33333333]
        """
        return _arrays(self).collocation

    def quadrature_weights(self) -> np.ndarray:
        """Return the quadrature weights at the collocation nodes, summing to 2 (read-only).

        >>> from judo.interesso import Gauss
        >>> round(float(Gauss(3).quadrature_weights().sum()), 12)
        2.0
        """
        return _arrays(self).weights

    def state_nodes(self) -> np.ndarray:
        """Return the n + 1 support points of the state polynomial in one interval (read-only).

        >>> import numpy as np
        >>> from judo.interesso import Gauss
        >>> print(np.round(Gauss(2).state_nodes(), 6))
        [-1.      -0.57735  0.57735]
        """
        return _arrays(self).state

    def collocation_positions(self) -> np.ndarray:
        """Return the index in :meth:`state_nodes` of each collocation node (read-only).

        >>> from judo.interesso import Gauss, Radau
        >>> Radau(3).collocation_positions(), Gauss(3).collocation_positions()
        (array([0, 1, 2]), array([1, 2, 3]))
        """
        return _arrays(self).positions

    def differentiation(self) -> np.ndarray:
        """Return the derivative of the state polynomial at the collocation nodes (read-only).

        Row i holds the weights of the state node values in d/dx at collocation node i, so
        the shape is (len(collocation_nodes()), len(state_nodes())).

        >>> import numpy as np
        >>> from judo.interesso import Radau
        >>> D, nodes = Radau(3).differentiation(), Radau(3).state_nodes()
        >>> D.shape, bool(np.allclose(D @ nodes, 1.0))  # d/dx of x is 1
        ((3, 4), True)
        """
        return _arrays(self).differentiation

    @property
    def shares_state_ends(self) -> bool:
        """Whether the state nodes hold both ends, -1 and +1.

        On a mesh an interval's last state node is then the next interval's first; otherwise
        (``Gauss``) the intervals are joined by continuity rows.

        >>> from judo.interesso import Gauss, Radau
        >>> Radau(3).shares_state_ends, Gauss(3).shares_state_ends
        (True, False)
        """
        state = self.state_nodes()
        return bool(state[0] == -1.0 and state[-1] == 1.0)

    @property
    def shares_control_ends(self) -> bool:
        """Whether the collocation nodes hold both ends, so neighbouring intervals share one.

        The shared node then carries one control value for both intervals (``Lobatto``).

        >>> from judo.interesso import Lobatto, Radau
        >>> Lobatto(3).shares_control_ends, Radau(3).shares_control_ends
        (True, False)
        """
        nodes = self.collocation_nodes()
        return bool(nodes[0] == -1.0 and nodes[-1] == 1.0)


@dataclass(frozen=True, repr=False)
class Radau(Points):
    """Collocation at the n Legendre-Gauss-Radau points, which include the interval's left end;
    the state nodes add the right end, +1.

    >>> from judo.interesso import Radau
    >>> Radau(3).state_nodes().size, float(Radau(3).state_nodes()[-1])
    (4, 1.0)
    """

    _rule = staticmethod(legendre_gauss_radau)
    _added_ends = (False, True)


def flipped_legendre_gauss_radau(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the n flipped Legendre-Gauss-Radau nodes (with +1, without -1) and weights.

    They are the LGR nodes reflected, ``-x``, in increasing order: the nodes of Radau IIA.

    >>> import numpy as np
    >>> from judo.interesso.points import flipped_legendre_gauss_radau
    >>> nodes, weights = flipped_legendre_gauss_radau(2)
    >>> print(np.round(nodes, 12), np.round(weights, 12))
    [-0.33333333  1.        ] [1.5 0.5]
    """
    nodes, weights = legendre_gauss_radau(n)
    return -nodes[::-1], weights[::-1].copy()


@dataclass(frozen=True, repr=False)
class RadauIIA(Points):
    """Collocation at the n flipped Legendre-Gauss-Radau points, which include the interval's
    right end (the Radau IIA methods); the state nodes add the left end, -1.

    Collocating at the end of each interval makes the scheme L-stable: an interval's growth
    factor for ``x' = lambda x`` tends to zero as ``h lambda -> -infinity``, where ``Radau``'s
    (which collocates at the left end) grows without bound (at degree 4: 18.4 at
    ``h lambda = -100``, against -0.029 for Radau IIA). Stiff dynamics need it.

    >>> from judo.interesso import RadauIIA
    >>> RadauIIA(3).state_nodes().size, float(RadauIIA(3).state_nodes()[0])
    (4, -1.0)
    >>> float(RadauIIA(3).collocation_nodes()[-1])
    1.0
    """

    _rule = staticmethod(flipped_legendre_gauss_radau)
    _added_ends = (True, False)


@dataclass(frozen=True, repr=False)
class Lobatto(Points):
    """Collocation at the n Legendre-Gauss-Lobatto points, which include both ends; the state
    nodes add one interior node.

    The added node makes the state polynomial one degree higher than the LGL points alone
    allow, degree n as in Lobatto IIIA (the trapezoidal rule for ``Lobatto(2)``,
    Hermite-Simpson for ``Lobatto(3)``). It sits in the middle of a central gap between the
    LGL points.

    >>> from judo.interesso import Lobatto
    >>> Lobatto(3).state_nodes(), Lobatto(3).collocation_positions()
    (array([-1. ,  0. ,  0.5,  1. ]), array([0, 1, 3]))
    """

    _rule = staticmethod(legendre_gauss_lobatto)
    minimum_degree = 2

    def _layout(self, collocation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return the LGL points with a node added in a central gap, and where the LGL are."""
        # The central gap; when 0 is a node, the right one of the two next to it.
        gap = (self.degree - 1) // 2
        extra = (collocation[gap] + collocation[gap + 1]) / 2.0
        state = np.insert(collocation, gap + 1, extra)
        return state, np.delete(np.arange(self.degree + 1), gap + 1)


@dataclass(frozen=True, repr=False)
class Gauss(Points):
    """Collocation at the n Legendre-Gauss points, all inside the interval; the state nodes add
    the left end, -1, but not the right.

    >>> from judo.interesso import Gauss
    >>> float(Gauss(2).state_nodes()[0]), Gauss(2).shares_state_ends
    (-1.0, False)
    """

    _rule = staticmethod(legendre_gauss)
    _added_ends = (True, False)
