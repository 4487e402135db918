"""The KKT system of a solved NLP, differentiated along one fixed column: ``dz*/dp``.

At a local optimum ``z*`` with multipliers ``(lam_g, lam_z)`` (CasADi's signs: the
Lagrangian is ``f + lam_g . g + lam_z . z``, a multiplier positive at an upper bound), the
first-order conditions with the active set held are differentiated along the parameter's
column::

    [H_FF  J_AF^T] [dz_F]     [H_FB dz_B]
    [J_AF  0     ] [dl_A] = - [J_AB dz_B]

where ``B`` are the columns held at a bound (``dz_B`` is 1 in the parameter's column, 0
elsewhere), ``F`` the others, ``A`` the rows held at a bound, ``H`` the Hessian of the
Lagrangian and ``J`` the constraints' Jacobian at the solution.

Which bounds are held. The system is built at the NLP's exact solution
(:mod:`judo.interesso.sensitivity.polish`), where each bound is on its value with a
multiplier (held) or off it with none; every finite bound is then decided for the direction
of an increasing parameter, as an active-set method would: a released one that the derivative
would take through its bound within :data:`RANGE` of the parameter's value is held, and a
held one whose multiplier would change sign within it is released, until neither happens.
The derivative is then the right-sided one, where the active set changes at the parameter's
value (a bound touched with a zero multiplier). Each of those tests compares numbers of the
same units (a slack with a motion, a multiplier with its change), so the choice does not
depend on how the NLP scales its variables and rows.

At the solver's own point (:func:`classify`, what the polish starts from, and what the
derivative falls back to where the polish fails) a bound within :data:`NEAR` of its value, or
whose multiplier is larger than its slack, is *strongly* active when its multiplier is at
least :data:`STRONG` times the largest, and *weak* otherwise, in the NLP's units. An interior
point solve ends a bound whose multiplier vanishes at the optimum with slack and multiplier
both of the order of the root of its barrier parameter, so those thresholds do not tell a
weakly active bound from an inactive one beside it, nor the same one at another scaling:
measured, the bang-bang minimum time's controls beside its switch (slacks 2e-6 to 6e-6,
multipliers 4e-4 to 8e-4) must be held, and the cart-pole's cart position at the node after
its start (slack 1e-5, multiplier 1e-4) must not (held, every derivative was 2 % off); and
the bang-bang's final time moved 1.5 % with its position unscaled, because releasing the
controls beside the switch left the KKT matrix singular and the direction that decided them
arbitrary. The exact solution decides both.

With dependent active constraints (the minimum time's control at a bound at every node, whose
two end conditions then fix the one free time twice, consistently) the matrix is singular
while ``dz`` is unique; it is factorised with ``-DELTA`` on the multipliers' diagonal, and a
few steps of iterative refinement on the unregularised matrix recover ``dz``. A system with
no solution (no curvature in a free variable, contradictory constraints) is an
:class:`~judo.interface.errors.UnsupportedError`.

>>> import casadi
>>> import numpy as np
>>> from judo.interesso.sensitivity.kkt import KKT, Point
>>> z = casadi.MX.sym("z", 2)  # min (z0 - 2 z1)^2 with z1 a parameter at 0.5: z0* = 2 z1
>>> hess = casadi.Function("h", [z], [casadi.hessian((z[0] - 2 * z[1]) ** 2, z)[0]])
>>> point = Point(np.array([1.0, 0.5]), np.zeros(0), np.zeros(2), np.array([-9.0, 0.5]),
...               np.array([9.0, 0.5]), np.zeros(0), np.zeros(0), np.zeros(0))
>>> kkt = KKT.at(point, hess(point.z).sparse(), np.zeros((0, 2)))
>>> np.round(kkt.direction(1), 12).tolist()  # dz*/dz1
[2.0, 1.0]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from judo.interface.errors import UnsupportedError

__all__ = ["KKT", "Point", "Sides", "classified", "classify", "factorised", "kkt_matrix", "refined"]

NEAR = 1e-4  # a bound this close to its value (relative to max(1, |bound|)) may be active
STRONG = 1e-3  # of the largest multiplier: a bound with a multiplier this large is held
RANGE = 1e-4  # of max(1, |p|): how far the derivative must hold for the weak bounds' choice
PASSES = 20  # the most choices of the weak bounds before the active set is called unsettled
DELTA = 1e-10  # the regularisation of the multipliers' block
REFINEMENTS = 10  # the most steps of iterative refinement
RESIDUAL = 1e-8  # the largest residual accepted, relative to the system's size
# SuperLU's threshold for preferring the diagonal pivot: its default (1, partial pivoting)
# filled the shuttle's KKT matrix at a tolerance of 1e-8 (9700 rows) with 7.5e6 nonzeros
# (0.56 s); 0.01 keeps the ordering's pivots, 4.5e6 nonzeros (0.23 s), and the iterative
# refinement recovers what the weaker pivoting loses (residual 7e-13 before it).
PIVOTING = 0.01

_SINGULAR = (
    "the solution's KKT matrix is singular, so the solution does not move smoothly with the "
    "parameter: a variable that the objective and active constraints leave undetermined (a "
    "singular arc, a control without cost), or active constraints that contradict each "
    "other. Compare solves at nearby values (model.set_value) instead"
)
_UNSETTLED = (
    "the active set changes at this value of the parameter, and no choice of its weakly "
    "active bounds holds over a step of {range:g}: the solution has no derivative here. "
    "Compare solves at nearby values (model.set_value) instead"
)


@dataclass(frozen=True)
class Point:
    """An NLP's solution with its multipliers, bounds and constraint values (copies: a later
    solve of the same NLP with new parameter values changes the NLP's bounds in place).

    >>> import numpy as np
    >>> from judo.interesso.sensitivity.kkt import Point
    >>> Point(*[np.zeros(1)] * 8).z.size
    1
    """

    z: np.ndarray
    lam_g: np.ndarray
    lam_z: np.ndarray
    lbz: np.ndarray
    ubz: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    g: np.ndarray


@dataclass(frozen=True)
class Sides:
    """Bounds ``lower <= values <= upper`` classified: ``held`` (fixed or strongly active),
    ``weak`` (to be decided per direction), ``upper`` (the side each is nearest to, by its
    multiplier's sign) and ``slack`` (the distance to that side).

    >>> import numpy as np
    >>> from judo.interesso.sensitivity.kkt import classify
    >>> sides = classify(np.array([1.0, 0.5, 0.0, 1e-5]), np.zeros(4), np.ones(4),
    ...                  np.array([0.3, 1e-9, -2.0, -1e-7]), scale=2.0)
    >>> sides.held.tolist(), sides.weak.tolist()
    ([True, False, True, False], [False, False, False, True])
    """

    held: np.ndarray
    weak: np.ndarray
    upper: np.ndarray
    slack: np.ndarray


def classify(
    values: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    multipliers: np.ndarray,
    scale: float,
) -> Sides:
    """The bounds classified (see :class:`Sides`); ``scale``: the largest multiplier."""
    with np.errstate(invalid="ignore"):
        on_upper = np.where(multipliers == 0, upper - values < values - lower, multipliers > 0)
        slack = np.where(on_upper, upper - values, values - lower)
        bound = np.where(on_upper, upper, lower)
        near = slack <= NEAR * np.maximum(1.0, np.abs(bound))
        signal = np.isfinite(bound) & (near | (np.abs(multipliers) > slack))
    fixed = lower == upper
    strong = signal & (np.abs(multipliers) >= STRONG * scale) & (multipliers != 0)
    return Sides(fixed | strong, signal & ~strong & ~fixed, on_upper, slack)


def classified(point: Point) -> tuple[Sides, Sides]:
    """The bounds of ``point``'s columns and rows classified (see :func:`classify`), against
    the largest of its multipliers.

    >>> import numpy as np
    >>> from judo.interesso.sensitivity.kkt import Point, classified
    >>> point = Point(np.array([1.0]), np.zeros(0), np.array([2.0]), np.zeros(1), np.ones(1),
    ...               np.zeros(0), np.zeros(0), np.zeros(0))
    >>> classified(point)[0].held.tolist()  # on its upper bound, with a multiplier
    [True]
    """
    multipliers = np.abs(np.concatenate([point.lam_g, point.lam_z]))
    scale = float(multipliers.max()) if multipliers.size else 0.0
    return (
        classify(point.z, point.lbz, point.ubz, point.lam_z, scale),
        classify(point.g, point.lbg, point.ubg, point.lam_g, scale),
    )


@dataclass
class KKT:
    """The KKT system of a solution: its derivatives and its bounds classified; factorised
    for each active set it is solved with (see the module's example)."""

    hessian: scipy.sparse.csc_matrix  # of the Lagrangian, whole and symmetric
    jacobian: scipy.sparse.csc_matrix  # of the constraints
    point: Point
    columns: Sides
    rows: Sides
    # A factorisation of a nearby matrix for an active set (the polish's, a Newton step
    # away): tried first, with iterative refinement on this system's own matrix.
    nearby: dict[bytes, Any] = field(default_factory=dict, repr=False)
    _factors: dict[bytes, tuple[Any, Any]] = field(default_factory=dict, repr=False)

    @classmethod
    def at(cls, point: Point, hessian: Any, jacobian: Any) -> KKT:
        """The KKT system at ``point``, given its Lagrangian's Hessian and the Jacobian."""
        columns, rows = classified(point)
        return cls(
            scipy.sparse.csc_matrix(hessian),
            scipy.sparse.csc_matrix(jacobian),
            point,
            columns,
            rows,
        )

    def offer(self, held_columns: np.ndarray, held_rows: np.ndarray, factor: Any) -> None:
        """Offer the factorisation of a nearby matrix for an active set (see ``nearby``): the
        polish's (:mod:`judo.interesso.sensitivity.polish`), a Newton step from the solution."""
        self.nearby[_key(held_columns, held_rows)] = factor

    def direction(self, column: int) -> np.ndarray:
        """``dz*/dp`` for the parameter in ``column``, the weak bounds decided for an
        increasing parameter (see the module's docstring)."""
        step = RANGE * max(1.0, abs(float(self.point.z[column])))
        held = (self.columns.held.copy(), self.rows.held.copy())
        seen: set[bytes] = set()
        while len(seen) < PASSES and _key(*held) not in seen:
            seen.add(_key(*held))
            try:
                dz, dlam_g, dlam_z = self.solve(column, *held)
            except UnsupportedError:
                everything = (held[0] | self.columns.weak, held[1] | self.rows.weak)
                if _key(*everything) == _key(*held):
                    raise
                held = everything  # singular with weak bounds released: hold them all
                continue
            moved = (
                _changes(self.columns, held[0], dz, self.point.lam_z, dlam_z, step),
                _changes(self.rows, held[1], self.jacobian @ dz, self.point.lam_g, dlam_g, step),
            )
            if not any(change.any() for pair in moved for change in pair):
                return dz
            held = tuple((h | hold) & ~release for h, (hold, release) in zip(held, moved))
        raise UnsupportedError(_UNSETTLED.format(range=step))

    def solve(
        self, column: int, held_columns: np.ndarray, held_rows: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(dz, dlam_g, dlam_z)`` with the given bounds held (the others' multipliers'
        derivatives are zero)."""
        held = np.zeros(held_columns.size)
        held[column] = 1.0
        free = ~held_columns
        rhs = -np.concatenate(
            [
                self.hessian[free][:, held_columns] @ held[held_columns],
                self.jacobian[held_rows][:, held_columns] @ held[held_columns],
            ]
        )
        try:
            solved = refined(*self._factor(held_columns, held_rows), rhs)
        except UnsupportedError:
            if self.nearby.pop(_key(held_columns, held_rows), None) is None:
                raise
            self._factors = {}  # the nearby factorisation did not serve: make this one's
            solved = refined(*self._factor(held_columns, held_rows), rhs)
        dz = held
        dz[free] = solved[: int(free.sum())]
        dlam_g = np.zeros(held_rows.size)
        dlam_g[held_rows] = solved[int(free.sum()) :]
        # The held columns' bound multipliers from their stationarity rows.
        dlam_z = np.zeros(held_columns.size)
        stationarity = self.hessian @ dz + self.jacobian.T @ dlam_g
        dlam_z[held_columns] = -stationarity[held_columns]
        return dz, dlam_g, dlam_z

    def _factor(self, held_columns: np.ndarray, held_rows: np.ndarray) -> tuple[Any, Any]:
        """The matrix of an active set and its factorisation (see :func:`factorised`), made
        once per active set."""
        key = _key(held_columns, held_rows)
        if key not in self._factors:
            if key in self.nearby:
                matrix = kkt_matrix(self.hessian, self.jacobian, held_columns, held_rows)
                factors = (matrix, self.nearby[key])
            else:
                factors = factorised(self.hessian, self.jacobian, held_columns, held_rows)
            self._factors = {key: factors}  # the last active set's only
        return self._factors[key]


def factorised(
    hessian: scipy.sparse.csc_matrix,
    jacobian: scipy.sparse.csc_matrix,
    held_columns: np.ndarray,
    held_rows: np.ndarray,
) -> tuple[Any, Any]:
    """The matrix ``[H_FF J_AF^T; J_AF 0]`` of an active set and the SuperLU factorisation of
    its regularised form (``-DELTA`` on the multipliers' diagonal), for :func:`refined`.

    >>> import numpy as np, scipy.sparse
    >>> from judo.interesso.sensitivity.kkt import factorised, refined
    >>> hessian = scipy.sparse.csc_matrix(np.diag([2.0, 2.0]))  # min z0^2 + z1^2, z0 + z1 = 1
    >>> jacobian = scipy.sparse.csc_matrix(np.ones((1, 2)))
    >>> matrix, factor = factorised(hessian, jacobian, np.zeros(2, bool), np.ones(1, bool))
    >>> np.round(refined(matrix, factor, np.array([0.0, 0.0, 1.0])), 12).tolist()
    [0.5, 0.5, -1.0]
    """
    matrix = kkt_matrix(hessian, jacobian, held_columns, held_rows)
    count = int(held_rows.sum())
    shift = scipy.sparse.diags(np.r_[np.zeros(matrix.shape[0] - count), np.full(count, DELTA)])
    try:
        factor = scipy.sparse.linalg.splu((matrix - shift).tocsc(), diag_pivot_thresh=PIVOTING)
    except RuntimeError as error:  # "Factor is exactly singular"
        raise UnsupportedError(_SINGULAR) from error
    return matrix, factor


def kkt_matrix(
    hessian: scipy.sparse.csc_matrix,
    jacobian: scipy.sparse.csc_matrix,
    held_columns: np.ndarray,
    held_rows: np.ndarray,
) -> scipy.sparse.csc_matrix:
    """The matrix ``[H_FF J_AF^T; J_AF 0]`` of an active set (``F`` the columns not held,
    ``A`` the rows held).

    >>> import numpy as np, scipy.sparse
    >>> from judo.interesso.sensitivity.kkt import kkt_matrix
    >>> eye = scipy.sparse.csc_matrix(np.eye(2))
    >>> kkt_matrix(eye, eye, np.array([False, True]), np.array([True, False])).toarray()
    array([[1., 1.],
           [1., 0.]])
    """
    free = ~held_columns
    h = hessian[free][:, free]
    j = jacobian[held_rows][:, free]
    zeros = scipy.sparse.csc_matrix((j.shape[0], j.shape[0]))
    return scipy.sparse.bmat([[h, j.T], [j, zeros]], format="csc")


def _key(held_columns: np.ndarray, held_rows: np.ndarray) -> bytes:
    return np.packbits(held_columns).tobytes() + b"|" + np.packbits(held_rows).tobytes()


def _changes(
    sides: Sides,
    held: np.ndarray,
    moves: np.ndarray,
    multipliers: np.ndarray,
    multiplier_moves: np.ndarray,
    step: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Which weak bounds to hold (released, the derivative takes them through their bound
    within ``step``) and which to release (held, their multiplier changes sign within it)."""
    toward = np.where(sides.upper, moves, -moves)  # the motion toward the bound
    crosses = sides.weak & ~held & (toward * step > sides.slack)
    signed = np.where(sides.upper, 1.0, -1.0)
    flips = sides.weak & held & (signed * (multipliers + step * multiplier_moves) < 0)
    return crosses, flips


def refined(matrix: Any, factor: Any, rhs: np.ndarray) -> np.ndarray:
    """A solution of ``matrix x = rhs`` from a factorisation of a regularised matrix, by
    iterative refinement to rounding (raises if its residual is over :data:`RESIDUAL`)."""
    solution = factor.solve(rhs)
    best, least = solution, np.inf
    for _ in range(REFINEMENTS):
        residual = rhs - matrix @ solution
        norm = float(np.linalg.norm(residual))
        if not np.isfinite(norm) or norm >= least:
            break  # no longer improving: at rounding, or diverging
        best, least = solution, norm
        solution = solution + factor.solve(residual)
    scale = float(np.linalg.norm(rhs) + np.linalg.norm(best)) + 1.0
    if not least <= RESIDUAL * scale:
        raise UnsupportedError(_SINGULAR)
    return np.asarray(best)
