"""Parametric sensitivities of a solved NLP from its KKT system, without solving again.

A parameter is an NLP column held at its value by equal bounds (see
:meth:`~judo.interesso.transcription.mapping.Transcription.parameter_columns`). At a local
optimum ``z*`` with multipliers ``(lam_g, lam_z)`` (CasADi's signs: the Lagrangian is
``f + lam_g . g + lam_z . z``), the constraints and variable bounds that hold with a
multiplier larger than their slack are taken as active (an interior point solve leaves the
inactive ones with multipliers of the order of the barrier over their slack). Holding that
active set, the first-order conditions are differentiated along the parameter's column::

    [H_FF  J_AF^T] [dz_F]     [H_FB dz_B]
    [J_AF  0     ] [dl_A] = - [J_AB dz_B]

where ``B`` are the columns at an active bound (``dz_B`` is 1 in the parameter's column,
0 elsewhere), ``F`` the others, ``A`` the active rows, ``H`` the Hessian of the Lagrangian
and ``J`` the constraints' Jacobian, all at the solution. The matrix is factorised once
(SuperLU) and each parameter is one solve with it. Where the active set changes with the
parameter (a bound that is active with a zero multiplier), this is the derivative with the
solution's active set held: a one-sided derivative, on the side where that set persists.

>>> import casadi
>>> import numpy as np
>>> from judo.interesso.sensitivity import KKT, Point, kkt_direction
>>> z = casadi.MX.sym("z", 2)  # min (z0 - 2 z1)^2, z1 a parameter at 0.5: z0* = 2 z1
>>> hess = casadi.Function("h", [z], [casadi.hessian((z[0] - 2 * z[1]) ** 2, z)[0]])
>>> point = Point(np.array([1.0, 0.5]), np.zeros(0), np.zeros(2), np.array([-9.0, 0.5]),
...               np.array([9.0, 0.5]), np.zeros(0), np.zeros(0))
>>> kkt = KKT.at(point, hess(point.z).sparse(), np.zeros((0, 2)))
>>> np.round(kkt_direction(kkt, 1), 12).tolist()  # dz*/dz1
[2.0, 1.0]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import casadi
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from judo.interesso.points import barycentric_weights
from judo.interesso.solution import PiecewisePolynomial
from judo.interesso.solvers.functions import nlp_functions
from judo.interesso.transcription.mapping import NLP, PhaseMap, Transcription
from judo.interface.errors import UnsupportedError
from judo.interface.sensitivity import Sensitivities, SolutionDerivative

__all__ = ["KKT", "KKTSensitivities", "Point", "kkt_direction"]


@dataclass(frozen=True)
class Point:
    """An NLP's solution with its multipliers and bounds (copies: a later solve of the same
    NLP with new parameter values changes the NLP's bounds in place).

    >>> import numpy as np
    >>> from judo.interesso.sensitivity import Point
    >>> Point(*[np.zeros(1)] * 7).z.size
    1
    """

    z: np.ndarray
    lam_g: np.ndarray
    lam_z: np.ndarray
    lbz: np.ndarray
    ubz: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    g: np.ndarray | None = None


# A bound within this much of its value (relative to max(1, |bound|), in the NLP's scaled
# units) is held active whatever its multiplier: an interior point solve ends a weakly active
# bound (multiplier zero in the limit) with slack and multiplier both of the order of the
# root of its barrier parameter, 1e-5 on the bang-bang minimum time of the tests, where the
# multiplier test alone released the control at the switch and the KKT matrix, with no
# curvature in that control, was nearly singular (derivatives of 1e5).
NEAR = 1e-4


def active(
    values: np.ndarray, lower: np.ndarray, upper: np.ndarray, multipliers: np.ndarray
) -> np.ndarray:
    """Which of the bounds ``lower <= values <= upper`` are active: fixed ones, those whose
    multiplier (positive at an upper bound) is larger than the slack to that bound, and those
    within :data:`NEAR` of it (with a multiplier of its side).

    >>> import numpy as np
    >>> from judo.interesso.sensitivity import active
    >>> v, lo, hi = np.array([1.0, 0.5, 0.0, 1e-5]), np.zeros(4), np.ones(4)
    >>> active(v, lo, hi, np.array([0.3, 1e-9, -2.0, -1e-7])).tolist()
    [True, False, True, True]
    """
    with np.errstate(invalid="ignore"):
        upper_slack, lower_slack = upper - values, values - lower
        upper_near = upper_slack <= NEAR * np.maximum(1.0, np.abs(upper))
        lower_near = lower_slack <= NEAR * np.maximum(1.0, np.abs(lower))
        upper_active = (multipliers > 0) & ((upper_slack < multipliers) | upper_near)
        lower_active = (multipliers < 0) & ((lower_slack < -multipliers) | lower_near)
    return (lower == upper) | upper_active | lower_active


# The regularisation of the multipliers' block: with active constraints that are not
# independent (the bang-bang minimum time of the tests holds every control node at a bound,
# and its two end conditions then fix the one free time twice, consistently), the KKT matrix
# is singular while the derivative of the solution is still unique; [H J'; J -delta I] is
# not, and a few steps of iterative refinement on the unregularised matrix recover it.
DELTA = 1e-10
REFINEMENTS = 10
RESIDUAL = 1e-8  # the largest residual accepted, relative to the system's size


@dataclass
class KKT:
    """The KKT matrix of a solution with its active set held, factorised once.

    ``bound`` marks the columns at an active bound (held in a derivative); ``rows`` the
    active constraint rows. See the module's example.
    """

    hessian: scipy.sparse.csc_matrix  # of the Lagrangian, whole and symmetric
    jacobian: scipy.sparse.csc_matrix  # of the constraints
    bound: np.ndarray
    rows: np.ndarray
    _matrix: Any = field(default=None, repr=False)
    _factor: Any = field(default=None, repr=False)

    @classmethod
    def at(cls, point: Point, hessian: Any, jacobian: Any) -> KKT:
        """The KKT system at ``point``, given its Lagrangian's Hessian and the Jacobian."""
        g = point.g if point.g is not None else np.zeros(point.lam_g.size)
        return cls(
            scipy.sparse.csc_matrix(hessian),
            scipy.sparse.csc_matrix(jacobian),
            active(point.z, point.lbz, point.ubz, point.lam_z),
            active(g, point.lbg, point.ubg, point.lam_g),
        )

    def factor(self) -> tuple[Any, Any]:
        """The matrix ``[H_FF J_AF^T; J_AF 0]`` and its regularised factorisation (SuperLU of
        the matrix with ``-DELTA`` on the multipliers' diagonal), made on first use."""
        if self._factor is None:
            free = ~self.bound
            h = self.hessian[free][:, free]
            j = self.jacobian[self.rows][:, free]
            zeros = scipy.sparse.csc_matrix((j.shape[0], j.shape[0]))
            self._matrix = scipy.sparse.bmat([[h, j.T], [j, zeros]], format="csc")
            shift = scipy.sparse.diags(np.r_[np.zeros(h.shape[0]), np.full(j.shape[0], DELTA)])
            try:
                self._factor = scipy.sparse.linalg.splu((self._matrix - shift).tocsc())
            except RuntimeError as error:  # "Factor is exactly singular"
                raise UnsupportedError(_SINGULAR) from error
        return self._matrix, self._factor

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """A solution of the unregularised system, by iterative refinement to rounding
        (raises if its residual is over :data:`RESIDUAL`)."""
        matrix, factor = self.factor()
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


_SINGULAR = (
    "the solution's KKT matrix is singular, so the solution does not move smoothly with the "
    "parameter: a variable that the objective and active constraints leave undetermined (a "
    "singular arc, a control without cost), or active constraints that contradict each "
    "other. Compare solves at nearby values (model.set_value) instead"
)


def kkt_direction(kkt: KKT, column: int) -> np.ndarray:
    """``dz*/dp`` for the parameter in ``column`` (see the module's example)."""
    held = np.zeros(kkt.bound.size)
    held[column] = 1.0
    free = ~kkt.bound
    rhs = -np.concatenate(
        [
            kkt.hessian[free][:, kkt.bound] @ held[kkt.bound],
            kkt.jacobian[kkt.rows][:, kkt.bound] @ held[kkt.bound],
        ]
    )
    solved = kkt.solve(rhs)
    direction = held
    direction[free] = solved[: int(free.sum())]
    return direction


def lagrangian_derivatives(nlp: NLP, function: Any) -> tuple[Any, Any]:
    """The Hessian of the Lagrangian ``(z, lam_g) -> H`` (whole) and the Jacobian
    ``z -> J``, from the solver ``function`` when it is CasADi's ``nlpsol`` (which has them
    built), else made from the NLP."""
    try:
        hess = function.get_function("nlp_hess_l")
        jac = function.get_function("nlp_jac_g")
    except (AttributeError, RuntimeError):
        functions = nlp_functions(nlp)
        return (lambda z, lam_g: functions.hess_lag(z, 1.0, lam_g)), functions.jac_g
    empty = np.zeros(0)

    def hessian(z: np.ndarray, lam_g: np.ndarray) -> scipy.sparse.csc_matrix:
        upper = scipy.sparse.csc_matrix(hess(z, empty, 1.0, lam_g).sparse())
        return upper + upper.T - scipy.sparse.diags(upper.diagonal())

    def jacobian(z: np.ndarray) -> scipy.sparse.csc_matrix:
        return scipy.sparse.csc_matrix(jac(z, empty)[1].sparse())

    return hessian, jacobian


class KKTSensitivities(Sensitivities):
    """The sensitivities of one solved NLP, computed when asked (one factorisation, then
    one solve per parameter).

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer()); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
    >>> p = model.parameter("p", 2.0); _ = model.constraint(initial(x) == p)
    >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
    >>> model.objective("min", integral(u**2)); model.optimize()
    >>> round(model.solution.sensitivities.derivative(p.index).trajectories[x.index](0.5), 9)
    0.5
    """

    def __init__(
        self,
        nlp: NLP,
        transcription: Transcription,
        point: Point,
        columns: dict[int, int],
        function: Any = None,
    ) -> None:
        self.nlp = nlp
        self.transcription = transcription
        self.point = point
        self.columns = columns  # each parameter's NLP column, by variable index
        self.function = function
        self._kkt: KKT | None = None
        self._derivatives: dict[int, SolutionDerivative] = {}

    def kkt(self) -> KKT:
        """The KKT system at the solution, built and factorised on first use."""
        if self._kkt is None:
            hessian, jacobian = lagrangian_derivatives(self.nlp, self.function)
            point = self.point
            self._kkt = KKT.at(point, hessian(point.z, point.lam_g), jacobian(point.z))
        return self._kkt

    def derivative(self, parameter: int) -> SolutionDerivative:
        """The solution's derivative with respect to the parameter of index ``parameter``."""
        if parameter not in self.columns:
            raise UnsupportedError(f"variable {parameter} is not a parameter of this solve")
        for phase in self.transcription.phases:
            if phase.knots.stop > phase.knots.start:
                raise UnsupportedError(
                    "this solve moved its mesh boundaries (free knots), so its nodes move with "
                    "the parameter; solve with check=True (the default), whose final solve "
                    "holds the mesh"
                )
        if parameter not in self._derivatives:
            dz = kkt_direction(self.kkt(), self.columns[parameter])
            self._derivatives[parameter] = solution_derivative(
                self.transcription, self.point.z, dz, parameter
            )
        return self._derivatives[parameter]


def solution_derivative(
    transcription: Transcription, z: np.ndarray, dz: np.ndarray, parameter: int
) -> SolutionDerivative:
    """The user's view of an NLP direction ``dz = dz*/dp`` at the point ``z``."""
    derivative = SolutionDerivative(parameter)
    statics = dz[transcription.static_slice] * transcription.static_scale
    derivative.static_values = {i: float(v) for i, v in zip(transcription.statics, statics)}
    for phase_map in transcription.phases:
        _add_phase(derivative, phase_map, z, dz)
    return derivative


def _time_derivatives(phase_map: PhaseMap, dz: np.ndarray) -> tuple[float, float]:
    dt0 = dz[int(phase_map.t0)] * phase_map.t_scale[0] if phase_map.t0_free else 0.0
    dtf = dz[int(phase_map.tf)] * phase_map.t_scale[1] if phase_map.tf_free else 0.0
    return float(dt0), float(dtf)


def _add_phase(
    derivative: SolutionDerivative, phase_map: PhaseMap, z: np.ndarray, dz: np.ndarray
) -> None:
    """Add one phase's times, trajectories and end values to ``derivative``."""
    t0, tf = phase_map.times(z)
    dt0, dtf = _time_derivatives(phase_map, dz)
    derivative.phase_initial.append(dt0)
    derivative.phase_final.append(dtf)
    grid = phase_map.grid
    parts = (
        (phase_map.states, phase_map.state_values, PiecewisePolynomial.for_state),
        (phase_map.controls, phase_map.control_values, PiecewisePolynomial.for_control),
    )
    for indices, values, make in parts:
        nominal, moved = values(z), values(dz)
        for row, index in enumerate(indices):
            at_tau = make(grid, moved[row], t0, tf)  # d/dp at a fixed fraction of the phase
            derivative.initial[index] = float(at_tau(t0))
            derivative.final[index] = float(at_tau(tf))
            trajectory = make(grid, nominal[row], t0, tf)
            derivative.trajectories[index] = _at_fixed_time(
                trajectory, at_tau, (t0, tf), (dt0, dtf)
            )


def _at_fixed_time(
    trajectory: PiecewisePolynomial,
    at_tau: PiecewisePolynomial,
    span: tuple[float, float],
    moves: tuple[float, float],
) -> PiecewisePolynomial:
    """``dx(t)/dp`` at a fixed time from ``dx/dp`` at a fixed fraction ``tau`` of the phase:
    ``dx(t)/dp = dx/dp|_tau - x'(t) (dt0 + tau (dtf - dt0))``. On each interval the product
    has the polynomial's own degree, so its values at the same nodes represent it exactly."""
    (t0, tf), (dt0, dtf) = span, moves
    if dt0 == 0.0 and dtf == 0.0:
        return at_tau
    values = []
    for supports, nodal, moved in zip(
        trajectory.supports, trajectory.node_values, at_tau.node_values
    ):
        rates = _differentiation_matrix(supports) @ nodal
        tau = (supports - t0) / (tf - t0)
        values.append(moved - rates * (dt0 + tau * (dtf - dt0)))
    return PiecewisePolynomial(trajectory.edges, trajectory.supports, values)


def _differentiation_matrix(nodes: np.ndarray) -> np.ndarray:
    """The derivative at ``nodes`` of the polynomial through values at ``nodes``.

    >>> import numpy as np
    >>> from judo.interesso.sensitivity import _differentiation_matrix
    >>> nodes = np.array([0.0, 0.5, 2.0])
    >>> np.round(_differentiation_matrix(nodes) @ nodes**2, 12).tolist()  # 2 t
    [0.0, 1.0, 4.0]
    """
    if nodes.size < 2:
        return np.zeros((nodes.size, nodes.size))
    weights = barycentric_weights(nodes)
    difference = nodes[:, None] - nodes[None, :]
    np.fill_diagonal(difference, 1.0)
    matrix = (weights[None, :] / weights[:, None]) / difference
    np.fill_diagonal(matrix, 0.0)
    np.fill_diagonal(matrix, -matrix.sum(axis=1))
    return matrix


def attach(
    nlp: NLP, transcription: Transcription, result: Any, columns: dict[int, int]
) -> KKTSensitivities | None:
    """The sensitivities of a solve that has parameters (None without): nothing computed."""
    if not columns:
        return None
    point = Point(
        np.array(result.z, dtype=float),
        np.array(result.lam_g, dtype=float),
        np.array(result.lam_z, dtype=float),
        np.array(nlp.lbz, dtype=float),
        np.array(nlp.ubz, dtype=float),
        np.array(nlp.lbg, dtype=float),
        np.array(nlp.ubg, dtype=float),
        None if result.g is None else np.array(result.g, dtype=float),
    )
    return KKTSensitivities(nlp, transcription, point, columns, result.function)


def objective_is_users(nlp: NLP) -> bool:
    """Whether the NLP minimises the user's objective itself (no method terms, no
    penalties), so that its multipliers price the user's objective.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.sensitivity import objective_is_users
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); ones = np.ones(1)
    >>> nlp = NLP(z, -1.0 * z**2, casadi.MX(0, 1), -ones, ones, ones[:0], ones[:0], z0=ones)
    >>> nlp.user_objective = -1.0 * z**2; objective_is_users(nlp)
    True
    """
    if nlp.user_objective is None:
        return True
    return bool(casadi.is_equal(nlp.f, nlp.user_objective, 4))
