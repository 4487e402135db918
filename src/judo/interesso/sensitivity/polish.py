"""The solver's point polished into the NLP's exact solution, before it is differentiated.

An interior point solve ends at the solution of its barrier problem for a small barrier
parameter ``mu``, not at the NLP's: every bound it does not hold keeps a multiplier
``mu / slack``, and the point is off the NLP's solution by those multipliers divided by the
curvature they meet. Where the objective hardly cares about a variable, that is a large
error, and the derivative taken there inherits it: measured on the shuttle (IPOPT's ``tol``
1e-8, ``mu`` about 5e-10, no bound active), the bank angle at its last interval was 4.7e-5
rad off the NLP's solution, and its derivative by the initial altitude there 3.5 % off
(the azimuth's 5.8e-4, the others' within 6e-5 of their largest); at ``tol`` 1e-12 (``mu``
6e-14) still 5e-6 off.

So the derivative is taken at the exact solution nearest the solver's point: Newton's method
on the first-order conditions with an active set held (the held bounds on their bound, the
others' multipliers zero), started from the solver's point and multipliers, to rounding
(two or three steps); an active-set correction holds a released bound that the solution
leaves its bounds through, and releases a held one whose multiplier takes the wrong sign,
until neither happens. The active set found so is that of the NLP's solution itself, the
same whatever the variables' and rows' scales (each test compares quantities of the same
units), so the weakly active bounds are no longer told apart by thresholds on the solver's
multipliers. Newton's steps reuse the factorisation of the KKT matrix of their active set
(the chord method; a new one only when such a step does not halve the residual), and the last
one serves the derivative's solve too (:attr:`judo.interesso.sensitivity.kkt.KKT.nearby`),
so a polished sensitivity costs one factorisation, as one at the solver's point did.

>>> import casadi
>>> import numpy as np
>>> from judo.interesso.sensitivity.kkt import Point, classify
>>> from judo.interesso.sensitivity.polish import Derivatives, polish
>>> z = casadi.MX.sym("z", 2); f = (z[0] - 2) ** 2 + (z[1] - 1) ** 2  # min f with z0 <= 1
>>> derivatives = Derivatives.of(casadi.Function("f", [z], [f]), casadi.MX(0, 1), z)
>>> point = Point(np.array([1 - 1e-5, 1.001]), np.zeros(0), np.array([1.99, 0.0]),
...               np.array([-9.0, -9.0]), np.array([1.0, 9.0]), *[np.zeros(0)] * 3)
>>> sides = classify(point.z, point.lbz, point.ubz, point.lam_z, 2.0)
>>> exact = polish(point, derivatives, sides, classify(point.g, point.lbg, point.ubg,
...                                                  point.lam_g, 2.0))
>>> exact.point.z.tolist(), exact.point.lam_z.tolist()  # z0 on its bound, multiplier 2
([1.0, 1.0], [2.0, 0.0])
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeAlias

import casadi
import numpy as np
import scipy.sparse

from judo.interesso.sensitivity.kkt import Point, Sides, factorised
from judo.interface.errors import UnsupportedError

__all__ = ["Derivatives", "Polished", "polish"]

STEPS = 12  # the most Newton steps for one active set
FACTORISATIONS = 4  # the most factorisations for one active set (a step that did not halve)
CORRECTIONS = 10  # the most corrections of the active set
# The largest residual of the first-order conditions (NLP units, whose variables are of order
# one) accepted as the solution: IPOPT's point at tol 1e-8 has about 1e-8, two steps 1e-15.
ACCEPTED = 1e-10
# How far outside its bound a released bound, or how far of the wrong sign a held multiplier
# (relative to the largest), is still rounding: a bound touched with a zero multiplier stays
# as it is, for the direction's own choice (judo.interesso.sensitivity.kkt).
ROUNDING = 1e-9

Matrix: TypeAlias = scipy.sparse.csc_matrix


@dataclass(frozen=True)
class Derivatives:
    """What the polish and the KKT system evaluate: the Hessian of the Lagrangian
    ``f + lam_g . g`` (whole), the constraints' Jacobian, and the Lagrangian's gradient with
    the constraints' values, each at ``(z, lam_g)`` or ``z``.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.sensitivity.polish import Derivatives
    >>> z = casadi.MX.sym("z"); d = Derivatives.of(casadi.Function("f", [z], [z**2]), z - 1, z)
    >>> [np.ravel(part).tolist() for part in d.gradient(np.array([3.0]), np.array([2.0]))]
    [[8.0], [2.0]]
    """

    hessian: Callable[[np.ndarray, np.ndarray], Matrix]
    jacobian: Callable[[np.ndarray], Matrix]
    gradient: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]

    @classmethod
    def of(cls, objective: casadi.Function, g: Any, z: Any) -> Derivatives:
        """The derivatives of ``min objective(z) s.t. g(z)``, made with CasADi (for tests and
        small problems; the solves use the functions CasADi's ``nlpsol`` has built)."""
        lam_g = casadi.MX.sym("lam_g", g.numel())
        lagrangian = objective(z) + casadi.dot(lam_g, g)
        hessian = casadi.Function("h", [z, lam_g], [casadi.hessian(lagrangian, z)[0]])
        jacobian = casadi.Function("j", [z], [casadi.jacobian(g, z)])
        gradient = casadi.Function("d", [z, lam_g], [casadi.gradient(lagrangian, z), g])

        def gradient_of(x: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            gradient_value, g_value = gradient(x, lam)
            return np.asarray(gradient_value, float).ravel(), np.asarray(g_value, float).ravel()

        return cls(
            lambda x, lam: Matrix(hessian(x, lam).sparse()),
            lambda x: Matrix(jacobian(x).sparse()),
            gradient_of,
        )


@dataclass(frozen=True)
class Polished:
    """The NLP's solution found by :func:`polish`: the point, its bounds' classification (the
    held ones on their bound; every other finite bound ``weak``, for the direction's
    decisions) and the derivatives evaluated there (see the module's example)."""

    point: Point
    columns: Sides
    rows: Sides
    hessian: Matrix
    jacobian: Matrix
    factor: Any  # the last factorisation of the held set's KKT matrix, a step or more away


@dataclass
class _ActiveSet:
    """Which bounds are held and on which side, for columns and rows."""

    columns: np.ndarray
    column_upper: np.ndarray
    rows: np.ndarray
    row_upper: np.ndarray


def polish(point: Point, derivatives: Derivatives, columns: Sides, rows: Sides) -> Polished | None:
    """The exact solution nearest ``point`` (see the module's docstring), starting from the
    bounds ``columns`` and ``rows`` hold or weakly hold; None if Newton's method does not
    converge or the active set does not settle (the caller keeps the solver's point); see
    the module's example."""
    active = _ActiveSet(
        columns.held | columns.weak, columns.upper.copy(), rows.held | rows.weak, rows.upper.copy()
    )
    for _ in range(CORRECTIONS):
        try:
            solved = _newton(point, derivatives, active)
        except UnsupportedError:  # a singular KKT matrix: no unique solution to polish to
            return None
        if solved is None:
            return None
        if not _corrected(solved[0], active):
            return _polished(*solved, derivatives, active)
    return None


def _newton(point: Point, derivatives: Derivatives, active: _ActiveSet) -> tuple[Point, Any] | None:
    """Newton's method on the first-order conditions with ``active`` held, from ``point``:
    the solution (its ``lam_z`` the held columns' multipliers) and the last factorisation,
    or None if it does not converge. A factorisation serves the following steps too (the
    chord method) while each halves the residual."""
    targets = np.where(active.row_upper, point.ubg, point.lbg)[active.rows]
    z = np.where(active.columns, np.where(active.column_upper, point.ubz, point.lbz), point.z)
    lam_g = np.where(active.rows, point.lam_g, 0.0)
    free = ~active.columns
    factors, made, chord, last = None, 0, False, np.inf
    for _ in range(STEPS):
        gradient, g = derivatives.gradient(z, lam_g)
        residual = np.concatenate([gradient[free], g[active.rows] - targets])
        norm = float(np.max(np.abs(residual), initial=0.0))
        if not np.isfinite(norm):
            return None
        if norm == 0.0 or (norm > last / 2 and norm <= ACCEPTED):
            break  # at rounding
        if norm > last / 2 and chord:  # the factorisation is too far from the point now
            if made >= FACTORISATIONS:
                break
            factors = None
        chord = factors is not None
        if factors is None:
            factors = factorised(
                derivatives.hessian(z, lam_g), derivatives.jacobian(z), active.columns, active.rows
            )
            made += 1
        last = norm
        step = factors[1].solve(-residual)  # a Newton step needs no refinement to rounding
        z, lam_g = z.copy(), lam_g.copy()
        z[free] += step[: int(free.sum())]
        lam_g[active.rows] += step[int(free.sum()) :]
    else:  # out of steps: the last one's residual
        gradient, g = derivatives.gradient(z, lam_g)
        norm = float(np.max(np.abs(gradient[free]), initial=0.0))
        norm = max(norm, float(np.max(np.abs(g[active.rows] - targets), initial=0.0)))
    if not norm <= ACCEPTED:
        return None
    lam_z = np.where(active.columns, -gradient, 0.0)  # stationarity: gradient + lam_z = 0
    solution = Point(z, lam_g, lam_z, point.lbz, point.ubz, point.lbg, point.ubg, g)
    return solution, None if factors is None else factors[1]


def _corrected(solved: Point, active: _ActiveSet) -> bool:
    """Hold the released bounds ``solved`` leaves and release the held ones whose multipliers
    have the wrong sign (in place); whether anything changed."""
    largest = float(np.max(np.abs(np.r_[solved.lam_z, solved.lam_g, 0.0])))
    changed = False
    for values, lower, upper, multipliers, held, on_upper in (
        (solved.z, solved.lbz, solved.ubz, solved.lam_z, active.columns, active.column_upper),
        (solved.g, solved.lbg, solved.ubg, solved.lam_g, active.rows, active.row_upper),
    ):
        with np.errstate(invalid="ignore"):
            above = values > upper + ROUNDING * np.maximum(1.0, np.abs(upper))
            below = values < lower - ROUNDING * np.maximum(1.0, np.abs(lower))
        signed = np.where(on_upper, multipliers, -multipliers)
        wrong = held & (lower != upper) & (signed < -ROUNDING * largest)
        leaves = ~held & (above | below)
        if wrong.any() or leaves.any():
            changed = True
            held[wrong] = False
            held[leaves] = True
            on_upper[leaves] = above[leaves]
    return changed


def _polished(solved: Point, factor: Any, derivatives: Derivatives, active: _ActiveSet) -> Polished:
    """The solution with its sides, its derivatives and the last factorisation."""
    return Polished(
        solved,
        _settled(solved.z, solved.lbz, solved.ubz, active.columns, active.column_upper),
        _settled(solved.g, solved.lbg, solved.ubg, active.rows, active.row_upper),
        derivatives.hessian(solved.z, solved.lam_g),
        derivatives.jacobian(solved.z),
        factor,
    )


def _settled(
    values: np.ndarray, lower: np.ndarray, upper: np.ndarray, held: np.ndarray, on_upper: np.ndarray
) -> Sides:
    """The sides of an exact solution: the held bounds as found, each released one toward
    its nearer bound; every finite bound not fixed is for the direction to decide."""
    with np.errstate(invalid="ignore"):
        side = np.where(held, on_upper, upper - values < values - lower)
        slack = np.where(side, upper - values, values - lower)
    bound = np.where(side, upper, lower)
    weak = np.isfinite(bound) & (lower != upper)
    return Sides(held | (lower == upper), weak, side, np.maximum(slack, 0.0))
