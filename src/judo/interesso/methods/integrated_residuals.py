"""Integrated residuals: the squared dynamics residual, integrated, minimised or bounded.

The residual ``r(t) = x'(t) - f(x(t), u(t), t)`` of the polynomial trajectories is evaluated at
a Gauss-Legendre rule of more points than the polynomial degree in every interval; with
``s_i`` the scale of state i and ``h_k`` the length of interval k, the method works with

    E_ki = h_k * integral over interval k of (r_i(t) / s_i)^2 dt

the square of the error measure of :mod:`judo.interesso.assessment.accuracy` (with s_i for 1 +
max|x_i|).

Each mode is a class of its own, with the solves it makes on a mesh
(:meth:`~judo.interesso.methods.Method.solve_on_mesh`): :class:`Feasibility`,
:class:`Penalty`, :class:`Bounded` and :class:`Alternating`; ``IntegratedResiduals(mode)``
makes the mode's class.

>>> from judo.interesso.methods import Bounded, IntegratedResiduals
>>> method = IntegratedResiduals("bounded", residual_points=2)
>>> method
IntegratedResiduals(mode='bounded', residual_points=2, weight=1000000.0, residual_scale=1e-12)
>>> method == Bounded(residual_points=2)
True
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple, cast

import casadi
import numpy as np
import scipy.sparse as sparse

from judo.interesso import _checks
from judo.interesso.methods.base import (
    AddConstraint,
    CostateNodes,
    Imposed,
    Method,
    PhaseDynamics,
)
from judo.interesso.methods.collocation import Collocation
from judo.interesso.methods.scheme import OneSolve, Scheme
from judo.interesso.transcription.grid import GaussRule, Grid
from judo.interesso.transcription.rows import Label
from judo.interesso.transcription.starts import warm_started
from judo.interface.errors import InvalidOption
from judo.interface.status import ResultStatus, TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.assessment.tolerance import Tolerance
    from judo.interesso.methods.discretisation import Discretisation
    from judo.interesso.methods.scheme import SolveOnMesh
    from judo.interesso.solving.meshsolve import MeshSolve
    from judo.interface.problem import Problem

__all__ = ["FromCollocation", "IntegratedResiduals", "MODES", "ResidualData", "ResidualPoints"]

MODES = ("alternating", "feasibility", "bounded", "penalty")

# The class of each mode, filled in as the classes are defined (IntegratedResiduals(mode)).
_MODE_CLASSES: dict[str, type[IntegratedResiduals]] = {}


class ResidualData(NamedTuple):
    """What a residual method's scheme hands its solve (opaque to the transcription): the
    residual bounds of each phase (states x intervals) of a bounded step, and the bound on the
    objective (in the sense minimised) of the alternating method's residual step.

    >>> from judo.interesso.methods.integrated_residuals import ResidualData
    >>> ResidualData(objective_bound=2.0).bounds is None
    True
    """

    bounds: list[np.ndarray] | None = None
    objective_bound: float | None = None


@dataclass(frozen=True, repr=False)
class FromCollocation(Scheme):
    """A collocation solve, then the method's own solve started from it (with a small initial
    barrier) if it found a point, else from the user's guesses; the method's
    :meth:`IntegratedResiduals.after_collocation` makes the solves after the first.

    >>> from judo.interesso.methods.integrated_residuals import FromCollocation
    >>> FromCollocation()
    FromCollocation()
    """

    def solve_on_mesh(
        self, problem: Problem, method: Discretisation, solve: SolveOnMesh, warm: bool = False
    ) -> MeshSolve:
        first = OneSolve().solve_on_mesh(problem, Collocation(), solve, warm)
        if first.status is TerminationStatus.INTERRUPTED:
            return first
        return self.after_collocation(problem, method, first, solve)

    def after_collocation(
        self, problem: Problem, method: Discretisation, first: MeshSolve, solve: SolveOnMesh
    ) -> MeshSolve:
        """The method's solve after the collocation solve ``first``: from it if it found a
        point, with the method's residual bounds (:meth:`IntegratedResiduals.bounds`)."""
        feasible = first.solution.primal_status in (
            ResultStatus.FEASIBLE_POINT,
            ResultStatus.NEARLY_FEASIBLE_POINT,
        )
        start = warm_started(problem, first.solution) if feasible else problem
        data = ResidualData(cast(IntegratedResiduals, method).bounds(first, solve.tolerance))
        return solve(start, method, data=data, warm=feasible)


class ResidualPoints(NamedTuple):
    """A phase at the residual's Gauss points: the rule, the state and control polynomials
    and path functions there, and the integrals by that rule.

    >>> from judo.interesso.methods.integrated_residuals import ResidualPoints
    >>> ResidualPoints._fields
    ('rule', 'X', 'U', 'path', 'integrals')
    """

    rule: GaussRule
    X: casadi.MX
    U: casadi.MX
    path: casadi.MX
    integrals: casadi.MX


@dataclass(frozen=True, repr=False)
class IntegratedResiduals(Method):
    """The integrated residual family of Nie and Kerrigan.

    The weighted residuals ``q_ij`` (see :meth:`weighted_residuals`) are lifted into NLP
    variables, so that the squares are taken of variables: the feasibility and penalty modes
    are then least-squares problems and the bounds quadratic constraints, which IPOPT handles
    far better than squares of the model's functions. The objective's integrals use the
    residual's Gauss rule too.

    Measured (``benchmarks/methods.py``): on one mesh, the residual step reaches a smaller
    assessed error than collocation (about 40x on the hypersensitive problem), but the
    objective step spends the residual budget on the objective, which lands below the optimum
    by about the tolerance (cart-pole 5e-5 relative at tolerance 1e-6, where collocation is
    within 4e-8), and costs three solves per mesh. Collocation is the default. The budget is
    held on every interval, so the objective drifts further as the mesh is refined (on the LQR
    it moves by 3.4e-6 to 1.4e-5 when the mesh is halved, and more on the next halving): the
    optimizer's check on halved meshes (``Optimizer(check=True)``, the default) does not
    certify such a solve, which ends OTHER_LIMIT; ``check=False`` accepts the residual's own
    measure.

    On every mesh the optimizer first solves by collocation and starts each mode from that
    solution (with a small initial barrier), as starting from the user's guesses alone was
    measured slow or failing on the shuttle.

    Args:
        mode: ``"feasibility"`` minimises the sum of E_ki subject to the other constraints
            (it ignores the objective: the objective reported is that of the feasible
            trajectory found);
            ``"bounded"`` minimises the objective subject to E_ki <= tolerance^2 for every
            interval and state (infeasible on a mesh too coarse for the tolerance);
            ``"penalty"`` minimises objective + weight * sum of E_ki;
            ``"alternating"``, on every mesh of the refinement: a collocation solve; then
            the least sum of E_ki with the objective at most collocation's (plus the
            tolerance, relatively); then the least objective with each E_ki at most the
            larger of tolerance^2 and twice what the second solve reached (after Nie and
            Kerrigan, and ICLOCS2).
        residual_points: Gauss points per interval beyond the polynomial degree n (n + this;
            2 by default), or None for 2n + 1 points. With fewer points than an interval's
            degrees of freedom (n per state and control), the residual can vanish at the points
            and not between them, which the assessment (2n + 3 points) then reports; 2n + 1
            points avoid that, but measured on the cart-pole they made the alternating solve
            80x slower, hence the default.
        weight: the penalty weight.
        residual_scale: the size of E_ki taken as order one in the NLP (its residual variables
            are divided by its square root), 1e-12 by default; the alternating driver sets it
            from the collocation solve it starts from.

    >>> from judo.interesso.methods.integrated_residuals import IntegratedResiduals
    >>> IntegratedResiduals().mode
    'alternating'
    """

    mode: str = "alternating"
    residual_points: int | None = 2
    weight: float = 1e6
    residual_scale: float = 1e-12

    name = "integrated residuals"
    MODE: ClassVar[str] = ""

    def __new__(cls, mode: str = "alternating", *args: Any, **kwargs: Any) -> IntegratedResiduals:  # noqa: ARG004
        if cls is IntegratedResiduals:
            if mode not in _MODE_CLASSES:
                raise InvalidOption(f"IntegratedResiduals(mode={mode!r}): expected one of {MODES}")
            cls = _MODE_CLASSES[mode]
        return super().__new__(cls)

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        _MODE_CLASSES[cls.MODE] = cls

    def __post_init__(self) -> None:
        if self.mode != self.MODE:
            raise InvalidOption(
                f"{type(self).__name__}(mode={self.mode!r}): this class is the mode "
                f"{self.MODE!r}; for another, write IntegratedResiduals({self.mode!r})"
            )
        if self.residual_points is not None:
            _checks.positive_int(
                "IntegratedResiduals(residual_points=...) (the points beyond "
                "the polynomial degree)",
                self.residual_points,
            )
        _checks.positive_number("IntegratedResiduals(residual_scale=...)", self.residual_scale)
        _checks.positive_number("IntegratedResiduals(weight=...)", self.weight)

    def __repr__(self) -> str:
        values = ", ".join(f"{f.name}={getattr(self, f.name)!r}" for f in fields(self))
        return f"IntegratedResiduals({values})"

    def describe(self) -> str:
        """The method and its mode, as the solve summary names them.

        >>> from judo.interesso.methods.integrated_residuals import IntegratedResiduals
        >>> IntegratedResiduals("penalty").describe()
        'integrated residuals (penalty)'
        """
        return f"{self.name} ({self.mode})"

    @property
    def scheme(self) -> Scheme:
        """A collocation solve, then this mode's (:class:`FromCollocation`)."""
        return FromCollocation()

    def bounds(self, first: MeshSolve, tolerance: Tolerance) -> list[np.ndarray] | None:
        """The residual bounds (per phase, states x intervals) of this mode's solve, or None."""
        return None

    def weighted_residuals(
        self, phase: PhaseDynamics
    ) -> tuple[casadi.MX, sparse.csr_matrix, ResidualPoints]:
        """``q`` (states x points) with ``E_ki`` the sum of ``q_ij^2`` over interval k's points.

        ``q_ij = sqrt(h_k w_j) r_i(t_j) / s_i`` with ``w_j`` the Gauss weight (in time) of
        point j. Also returns the (points x intervals) 0/1 matrix of which point is in which
        interval, and the phase's trajectories, path functions and integrals at the points.
        """
        grid = phase.grid
        rule = grid.gauss_rule(self.points)
        points = rule.tau.size
        X = casadi.mtimes(phase.X, casadi.DM(rule.state.T))
        if phase.U.size1():
            U = casadi.mtimes(phase.U, casadi.DM(rule.control.T))
        else:
            U = casadi.MX(0, points)
        T = phase.t0 + phase.duration * casadi.DM(rule.tau).T
        mapped = phase.functions.function.map(points, "serial")
        f, path, integrands = mapped(X, U, T, casadi.repmat(phase.statics, 1, points))
        integrals = phase.duration * casadi.mtimes(integrands, casadi.DM(rule.weights))
        at_points = ResidualPoints(rule, X, U, path, integrals)
        inverse = casadi.diag(casadi.DM(1.0 / phase.x_scale))
        # With dt = duration dtau: h_k w_j = duration^2 (width_k * weight_j on tau), and
        # r / s = (dx/dtau / duration - f) / s, so q = (dZx/dtau - duration f / s) * sqrt(...).
        widths = grid.mesh.widths()[rule.interval]
        root = casadi.DM(np.sqrt(widths * rule.weights)).T
        slope = casadi.mtimes(phase.Zx, casadi.DM(rule.derivative.T))
        q = (slope - phase.duration * casadi.mtimes(inverse, f)) * casadi.repmat(
            root, phase.X.size1(), 1
        )
        owner = sparse.csr_matrix(
            (np.ones(points), (np.arange(points), rule.interval)),
            shape=(points, grid.mesh.intervals),
        )
        return q, owner, at_points

    def impose(
        self, phase: PhaseDynamics, add_constraint: AddConstraint, data: object = None
    ) -> Imposed:
        # The weighted residuals are lifted into NLP variables rho (rho = q, rows like the
        # defects of collocation), so that the squares are taken of variables: a least-squares
        # objective, or quadratic bounds, whose derivatives are those of a sum of squares and
        # not products of the model's Jacobians with tiny residuals.
        every = data.bounds if isinstance(data, ResidualData) else None
        bounds = None if every is None else every[phase.phase]
        q, owner, at_points = self.weighted_residuals(phase)
        self._limit_between_nodes(phase, add_constraint, at_points)
        # With bounds b_ki, the lifted variables are rho = q / sqrt(b), so that the bound is
        # sum of rho^2 <= 1 over each interval: order one whatever the bound.
        if bounds is None:
            root = casadi.DM.ones(q.size1(), q.size2()) * np.sqrt(self.residual_scale)
        else:
            interval = owner.indices  # the interval of each point (one nonzero per row)
            root = casadi.DM(np.sqrt(np.asarray(bounds)[:, interval]))
        rows = None
        if phase.add_variable is None:
            rho = q / root
        else:
            rho = casadi.reshape(phase.add_variable("rho", q.numel()), q.size1(), q.size2())
            names = tuple(f"the residual of {name}" for name in phase.state_names)
            label = Label(names, phase.grid.gauss_rule(self.points).tau, phase.phase, True)
            zeros = np.zeros(q.numel())
            rows = add_constraint(q - root * rho, zeros, zeros, label)
        E = casadi.mtimes(rho**2, casadi.DM(owner))
        if bounds is not None:
            count = E.numel()
            names = tuple(f"the integrated residual bound of {name}" for name in phase.state_names)
            starts = np.asarray(phase.grid.mesh.boundaries[:-1])
            label = Label(names, starts, phase.phase, True)
            add_constraint(casadi.vec(E), np.full(count, -np.inf), np.ones(count), label)
            term = casadi.MX(0.0)
        else:
            term = casadi.sum1(casadi.sum2(E))  # the sum of E_ki / residual_scale
        # The objective's integrals use the residual's Gauss rule: on the collocation nodes
        # alone, controls free between them would be seen by the residual but not by the cost.
        return Imposed(term, rows, at_points.integrals, at_points.rule.tau)

    def nlp_objective(
        self, user: casadi.MX, terms: casadi.MX, add_constraint: AddConstraint, data: object = None
    ) -> casadi.MX:
        """The objective of :meth:`objective`; with an objective bound in ``data`` (the
        alternating method's residual step), the row that the user's objective (in the sense
        minimised) is at most the bound."""
        bound = data.objective_bound if isinstance(data, ResidualData) else None
        if bound is not None:
            scale = max(1.0, abs(bound))
            label = Label(("the objective bound of the residual step",))
            add_constraint((user - bound) / scale, np.full(1, -np.inf), np.zeros(1), label)
        return self.objective(user, terms)

    def costates(
        self, grid: Grid, multipliers: np.ndarray, x_scale: np.ndarray
    ) -> CostateNodes | None:
        """The costates at the residual's Gauss points, from the multipliers ``nu`` of the
        lifted residuals (``q - root rho = 0``, see :meth:`weighted_residuals`).

        f enters row ij as ``-duration sqrt(width_k W_j) f_i(t_j) / s_i`` and the integrand as
        ``duration W_j g(t_j)`` (W_j the point's weight on normalised time), so stationarity in
        the controls at point j gives ``lambda_i(t_j) = -nu_ij sqrt(width_k / W_j) / s_i``, the
        costate of ``H = g + lambda^T f`` as for collocation. The feasibility mode has no
        objective, hence no costates.
        """
        if not self.prices_objective:
            return None
        rule = grid.gauss_rule(self.points)
        root = np.sqrt(grid.mesh.widths()[rule.interval] / rule.weights)
        values = -multipliers * root[None, :] / x_scale[:, None]
        ends = np.searchsorted(rule.interval, np.arange(grid.mesh.intervals + 1))
        return CostateNodes(rule.tau, list(zip(ends[:-1], ends[1:])), values)

    def reached(self, grid: Grid, states: int, values: np.ndarray) -> np.ndarray:
        """E_ki (states x intervals) from the values of this method's variables in a
        feasibility or penalty solve (the lifted residuals, divided by sqrt(residual_scale)).

        >>> import numpy as np
        >>> from judo.interesso.methods.integrated_residuals import IntegratedResiduals
        >>> from judo.interesso.transcription.grid import Grid; from judo.interesso.mesh import Mesh
        >>> method = IntegratedResiduals(residual_points=1, residual_scale=1.0)
        >>> method.reached(Grid(Mesh.uniform(2, 1)), 1, np.array([1.0, 2.0, 3.0, 4.0]))
        array([[ 5., 25.]])
        """
        interval = grid.gauss_rule(self.points).interval
        rho = np.asarray(values).reshape((states, interval.size), order="F")
        owner = np.zeros((interval.size, grid.mesh.intervals))
        owner[np.arange(interval.size), interval] = 1.0
        return self.residual_scale * (rho**2) @ owner

    @staticmethod
    def _limit_between_nodes(
        phase: PhaseDynamics, add_constraint: AddConstraint, at_points: ResidualPoints
    ) -> None:
        """Impose the bounds of states and controls and the path constraints at the residual's
        points too: the residual sees the trajectories between the nodes, and without this the
        controls there could leave their bounds to lower the residual or the objective."""
        if phase.limits is None:
            return
        rule, X, U, path = at_points.rule, at_points.X, at_points.U, at_points.path
        count = X.size2()
        for values, (lower, upper), scale, names in (
            (X, phase.limits.state, phase.x_scale, phase.state_names),
            (U, phase.limits.control, phase.u_scale, phase.control_names),
            (path, phase.limits.path, None, phase.limits.path_names),
        ):
            rows = [i for i in range(lower.size) if np.isfinite(lower[i]) or np.isfinite(upper[i])]
            if not rows:
                continue
            size = np.ones(lower.size) if scale is None else np.asarray(scale)
            scaled = values[rows, :] / casadi.repmat(casadi.DM(size[rows]), 1, count)
            low = np.repeat((lower[rows] / size[rows])[:, None], count, axis=1)
            high = np.repeat((upper[rows] / size[rows])[:, None], count, axis=1)
            what = tuple(
                (f"the bounds of {names[i]}" if scale is not None else names[i])
                if i < len(names)
                else "a bound"
                for i in rows
            )
            label = Label(what, rule.tau, phase.phase, scale is not None)
            add_constraint(scaled, low.ravel(order="F"), high.ravel(order="F"), label)

    def quadrature_points(self, degree: int) -> int | None:
        return self.points(degree)

    def assessment_points(self, degree: int) -> int:
        return max(2 * degree + 3, self.points(degree) + 3)

    def points(self, degree: int) -> int:
        """The number of Gauss points of the residual in an interval of a degree.

        >>> from judo.interesso.methods.integrated_residuals import IntegratedResiduals
        >>> IntegratedResiduals().points(4), IntegratedResiduals(residual_points=None).points(4)
        (6, 9)
        """
        return 2 * degree + 1 if self.residual_points is None else degree + self.residual_points
