"""Parametric sensitivities of a solved NLP, read back as the user's trajectories.

A parameter is an NLP column held at its value by equal bounds (see
:meth:`~judo.interesso.transcription.mapping.Transcription.parameter_columns`). Its
``dz*/dp`` comes from the KKT system at the solution (:mod:`judo.interesso.sensitivity.kkt`): the
Hessian of the Lagrangian and the constraints' Jacobian, which CasADi's ``nlpsol`` has built
for the solve, evaluated once at the solution; the matrix factorised once per active set, one
solve per parameter. :func:`solution_derivative` maps ``dz`` back through the transcription:
the statics, the phase times, each state's and control's values at the nodes (at a fixed
fraction of the phase) and, with the phase times' motion, at a fixed time.

>>> from judo import DynModel, derivative, final, initial, integral
>>> from judo.interesso import Optimizer
>>> model = DynModel(Optimizer()); t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
>>> p = model.parameter("p", 2.0); _ = model.constraint(initial(x) == p)
>>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
>>> model.objective("min", integral(u**2)); model.optimize()
>>> derivative = model.solution.sensitivities.derivative(p.index)  # x* = p (1 - t)
>>> round(derivative.trajectories[x.index](0.5), 9), round(derivative.initial[x.index], 9)
(0.5, 1.0)
"""

from __future__ import annotations

from typing import Any

import casadi
import numpy as np
import scipy.sparse

from judo.interesso.points import barycentric_weights
from judo.interesso.sensitivity.kkt import KKT, Point, classified
from judo.interesso.sensitivity.polish import Derivatives, polish
from judo.interesso.solvers.functions import nlp_functions
from judo.interesso.transcription.mapping import NLP, PhaseMap, Transcription
from judo.interesso.transcription.solution import PiecewisePolynomial
from judo.interface.errors import UnsupportedError
from judo.interface.sensitivity import Sensitivities, SolutionDerivative

__all__ = ["KKTSensitivities", "attach", "objective_is_users", "solution_derivative"]


def lagrangian_derivatives(nlp: NLP, function: Any) -> Derivatives:
    """The Hessian of the Lagrangian (whole), the constraints' Jacobian and the Lagrangian's
    gradient with the constraints' values, from the solver ``function`` when it is CasADi's
    ``nlpsol`` (which has them built: IPOPT's solver has the objective's gradient and no
    Lagrangian's, ``CasadiNlpsol.oracle_options``), else made from the NLP."""
    try:
        hess = function.get_function("nlp_hess_l")
        jac = function.get_function("nlp_jac_g")
        names = function.get_function()
        grad = function.get_function("nlp_grad" if "nlp_grad" in names else "nlp_grad_f")
    except (AttributeError, RuntimeError):
        functions = nlp_functions(nlp)

        def gradient_of(z: np.ndarray, lam_g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return functions.grad_f(z) + functions.jac_g(z).T @ lam_g, functions.g(z)

        return Derivatives(
            lambda z, lam_g: scipy.sparse.csc_matrix(functions.hess_lag(z, 1.0, lam_g)),
            lambda z: scipy.sparse.csc_matrix(functions.jac_g(z)),
            gradient_of,
        )
    empty = np.zeros(0)

    def hessian(z: np.ndarray, lam_g: np.ndarray) -> scipy.sparse.csc_matrix:
        upper = scipy.sparse.csc_matrix(hess(z, empty, 1.0, lam_g).sparse())
        return upper + upper.T - scipy.sparse.diags(upper.diagonal())

    def jacobian(z: np.ndarray) -> scipy.sparse.csc_matrix:
        return scipy.sparse.csc_matrix(jac(z, empty)[1].sparse())

    def gradient(z: np.ndarray, lam_g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if grad.name() == "nlp_grad_f":  # grad f + jac_g^T lam_g
            g, jac_g = jac(z, empty)
            lagrangian = np.asarray(grad(z, empty)[1], dtype=float).ravel()
            lagrangian = lagrangian + jac_g.sparse().T @ np.asarray(lam_g, dtype=float).ravel()
        else:
            _, g, lagrangian, _ = grad(z, empty, 1.0, lam_g)
        return np.asarray(lagrangian, dtype=float).ravel(), np.asarray(g, dtype=float).ravel()

    return Derivatives(hessian, jacobian, gradient)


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
        """The KKT system at the NLP's exact solution nearest the solver's point
        (:mod:`judo.interesso.sensitivity.polish`), or at the solver's point where that
        polish fails; built and factorised on first use."""
        if self._kkt is None:
            derivatives = lagrangian_derivatives(self.nlp, self.function)
            point = self.point
            columns, rows = classified(point)
            exact = polish(point, derivatives, columns, rows)
            if exact is None:
                hessian, jacobian = (
                    derivatives.hessian(point.z, point.lam_g),
                    derivatives.jacobian(point.z),
                )
                self._kkt = KKT(hessian, jacobian, point, columns, rows)
            else:
                self._kkt = KKT(
                    exact.hessian, exact.jacobian, exact.point, exact.columns, exact.rows
                )
                if exact.factor is not None:
                    self._kkt.offer(exact.columns.held, exact.rows.held, exact.factor)
        return self._kkt

    def derivative(self, parameter: int) -> SolutionDerivative:
        """The solution's derivative with respect to the parameter of index ``parameter``."""
        if parameter not in self.columns:
            raise UnsupportedError(f"variable {parameter} is not a parameter of this solve")
        if parameter not in self._derivatives:
            kkt = self.kkt()
            dz = kkt.direction(self.columns[parameter])
            self._derivatives[parameter] = solution_derivative(
                self.transcription, kkt.point.z, dz, parameter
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
    edges = _edge_moves(phase_map, dz, (t0, tf), (dt0, dtf))
    parts = (
        (phase_map.states, phase_map.state_values, PiecewisePolynomial.for_state),
        (phase_map.controls, phase_map.control_values, PiecewisePolynomial.for_control),
    )
    for indices, values, make in parts:
        nominal, moved = values(z), values(dz)
        for row, index in enumerate(indices):
            at_nodes = make(grid, moved[row], t0, tf)  # d/dp of each node's value
            derivative.initial[index] = float(at_nodes(t0))
            derivative.final[index] = float(at_nodes(tf))
            trajectory = make(grid, nominal[row], t0, tf)
            derivative.trajectories[index] = _at_fixed_time(trajectory, at_nodes, edges)


def _edge_moves(
    phase_map: PhaseMap,
    dz: np.ndarray,
    span: tuple[float, float],
    moves: tuple[float, float],
) -> np.ndarray:
    """d/dp of each mesh boundary's physical time: the phase's ends move it, and so does the
    NLP where the boundary is free (a switch placed on the mesh, its fraction of the phase
    an NLP variable)."""
    (t0, tf), (dt0, dtf) = span, moves
    mesh = phase_map.grid.mesh
    fractions = np.asarray(mesh.boundaries, dtype=float)
    fraction_moves = np.zeros(fractions.size)
    if phase_map.knots.stop > phase_map.knots.start:
        fraction_moves[list(mesh.free)] = dz[phase_map.knots]
    return dt0 + fractions * (dtf - dt0) + (tf - t0) * fraction_moves


def _at_fixed_time(
    trajectory: PiecewisePolynomial, at_nodes: PiecewisePolynomial, edge_moves: np.ndarray
) -> PiecewisePolynomial:
    """``dx(t)/dp`` at a fixed time from the derivatives of the node values, whose times
    move with the mesh's boundaries: ``dx(t_j)/dp = dX_j/dp - x'(t_j) dt_j/dp``, with
    ``dt_j/dp`` linear between the moves of its interval's edges. On each interval the
    product has the polynomial's own degree, so its values at the same nodes represent it
    exactly."""
    if not np.any(edge_moves):
        return at_nodes
    values = []
    edges = trajectory.edges
    for k, (supports, nodal, moved) in enumerate(
        zip(trajectory.supports, trajectory.node_values, at_nodes.node_values)
    ):
        rates = _differentiation_matrix(supports) @ nodal
        local = (supports - edges[k]) / (edges[k + 1] - edges[k])
        node_moves = edge_moves[k] * (1 - local) + edge_moves[k + 1] * local
        values.append(moved - rates * node_moves)
    return PiecewisePolynomial(trajectory.edges, trajectory.supports, values)


def _differentiation_matrix(nodes: np.ndarray) -> np.ndarray:
    """The derivative at ``nodes`` of the polynomial through values at ``nodes``.

    >>> import numpy as np
    >>> from judo.interesso.sensitivity.trajectories import _differentiation_matrix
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
    g = result.g
    if g is None:
        g = casadi.Function("g", [nlp.z], [nlp.g])(result.z)
    point = Point(
        np.array(result.z, dtype=float),
        np.array(result.lam_g, dtype=float),
        np.array(result.lam_z, dtype=float),
        np.array(nlp.lbz, dtype=float),
        np.array(nlp.ubz, dtype=float),
        np.array(nlp.lbg, dtype=float),
        np.array(nlp.ubg, dtype=float),
        np.array(g, dtype=float).ravel(),
    )
    return KKTSensitivities(nlp, transcription, point, columns, result.function)


def objective_is_users(nlp: NLP) -> bool:
    """Whether the NLP minimises the user's objective itself (no method terms, no
    penalties), so that its multipliers price the user's objective.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.sensitivity.trajectories import objective_is_users
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); ones = np.ones(1)
    >>> nlp = NLP(z, -1.0 * z**2, casadi.MX(0, 1), -ones, ones, ones[:0], ones[:0], z0=ones)
    >>> nlp.user_objective = -1.0 * z**2; objective_is_users(nlp)
    True
    """
    if nlp.user_objective is None:
        return True
    return bool(casadi.is_equal(nlp.f, nlp.user_objective, 4))
