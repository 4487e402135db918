"""The chattering remedy: collocation with a small penalty on each interval's control steps.

On a singular arc the objective does not determine the control to second order, and
collocation's control nodes are free to chatter from node to node (the dynamics and the
quadrature see only the node values; measured on ``singular_arc``: nodes -0.04, 0.014, -0.011,
0.022 after the junction, the state missing the arc by 5.6e-4 at the junction with the
objective within 1e-7, and the mesh refinement never converging). :func:`chattering_controls`
finds that pattern on a solution; :class:`SmoothedCollocation` then adds to the NLP objective

    weight * sum over intervals k, controls i, nodes j of ((u_i,j+1 - u_i,j) / range_i)^2,

the squared steps between consecutive nodes of the same interval (range_i: the bounds' range,
or 1), a discrete H1 seminorm: a Tikhonov regularisation of the singular arc as in Jacobson,
Gershwin and Lele (1970, "Computation of optimal singular controls", IEEE TAC 15(1)), here
of the control's variation rather than its size, so that a singular control away from zero
is not pulled to it. A jump between intervals (a switch on a mesh boundary) is not penalised.
On a smooth control a step is about u' h / n, so the penalty falls like the intervals' widths
under refinement; its weight is ``1e-6 max(1, |J|)`` (measured on the library's singular
problems: 1e-7 leaves singular_tracking's junction unresolved, 1e-5 biases catalyst_mixing's
objective by 2e-7; 1e-6 meets the tolerance on all four with the objective within 1e-7).
Where the control still chatters on the next mesh (over at least half the share of the phase
it did, or with the error falling less than by half), the optimizer makes the weight ten
times larger, up to ``CEILING max(1, |J|)``: on goddard_single_phase the thrust chattered on its
singular arc at 1e-6 and 1e-5 (the arc's gain from chattering is larger there), and the
solve took 7 refinements to 246 intervals and 3.9 s; escalated, 5 refinements to 98
intervals and 0.9 s, the objective within 4e-8. The weight is held, not driven to zero:
lowered by ten after each solve without chattering, singular_tracking's junction came
unresolved again at 1e-7 (error 2.6e-4) and goddard_single_phase swung back to chattering.
The objective reported is the user's, without the penalty.

>>> from judo.interesso.switching.smoothing import SmoothedCollocation
>>> SmoothedCollocation(weight=1e-6).name
'collocation'
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import casadi
import numpy as np

from judo.interesso.methods.base import Method
from judo.interesso.methods.collocation import Collocation
from judo.interesso.methods.discretisation import (
    AddConstraint,
    CostateNodes,
    Discretisation,
    Imposed,
    PhaseDynamics,
)
from judo.interesso.methods.scheme import Scheme, SolveOnMesh
from judo.interesso.switching.switches import chattering

if TYPE_CHECKING:
    from judo.interesso.assessment.tolerance import Tolerance
    from judo.interesso.transcription.grid import Grid
    from judo.interface.problem import Problem

__all__ = [
    "CEILING",
    "Remedy",
    "Smoothed",
    "SmoothedCollocation",
    "SmoothedScheme",
    "WEIGHT",
    "chattering_controls",
    "chattering_share",
    "remedied",
    "smoothed",
]

WEIGHT = 1e-6  # the penalty's first weight, times max(1, |J|)
CEILING = 1e-3  # its largest, likewise


@dataclass(frozen=True)
class Smoothed(Method):
    """``method`` with ``weight`` times the squared control steps within each interval added
    to the NLP objective (see the module), a wrapper that applies to any method: every solve
    of its scheme (a residual method's collocation step too) is made with the penalty.

    >>> from judo.interesso import IntegratedResiduals, Optimizer
    >>> from judo.interesso.switching.smoothing import Smoothed
    >>> Optimizer(method=Smoothed(IntegratedResiduals("penalty"), 1e-6)).method.describe()
    'integrated residuals (penalty), its control steps penalised (weight 1.0e-06)'
    """

    method: Method
    weight: float = WEIGHT

    @property
    def name(self) -> str:  # type: ignore[override]
        """The wrapped method's name."""
        return self.method.name

    def describe(self) -> str:
        return f"{self.method.describe()}, its control steps penalised (weight {self.weight:.1e})"

    def impose(
        self, phase: PhaseDynamics, add_constraint: AddConstraint, data: object = None
    ) -> Imposed:
        imposed = self.method.impose(phase, add_constraint, data)
        term = _control_steps(phase)
        if term is None or not self.weight > 0:
            return imposed
        penalty = self.weight * term
        if imposed.penalty is not None:
            penalty = penalty + imposed.penalty
        return dataclasses.replace(imposed, penalty=penalty)

    def nlp_objective(
        self, user: casadi.MX, terms: casadi.MX, add_constraint: AddConstraint, data: object = None
    ) -> casadi.MX:
        return self.method.nlp_objective(user, terms, add_constraint, data)

    def objective(self, user: casadi.MX, terms: casadi.MX) -> casadi.MX:
        return self.method.objective(user, terms)

    @property
    def scheme(self) -> Scheme:
        """The wrapped method's scheme, each of its solves made with the penalty."""
        return SmoothedScheme(self.method.scheme, self.weight)

    def check(self, tolerance: Tolerance) -> None:
        self.method.check(tolerance)

    @property
    def moves_knots(self) -> bool:
        return self.method.moves_knots

    @property
    def path_duals_at_nodes(self) -> bool:
        return self.method.path_duals_at_nodes

    @property
    def prices_objective(self) -> bool:
        return self.method.prices_objective

    def costates(
        self, grid: Grid, multipliers: np.ndarray, x_scale: np.ndarray
    ) -> CostateNodes | None:
        return self.method.costates(grid, multipliers, x_scale)

    def quadrature_points(self, degree: int) -> int | None:
        return self.method.quadrature_points(degree)

    def assessment_points(self, degree: int) -> int:
        return self.method.assessment_points(degree)


@dataclass(frozen=True)
class SmoothedScheme(Scheme):
    """A scheme whose every solve is made with the control-step penalty of ``weight``: the
    wrapped ``scheme`` runs with a ``solve`` that wraps each discretisation it is given.

    >>> from judo.interesso.methods.scheme import OneSolve
    >>> from judo.interesso.switching.smoothing import SmoothedScheme
    >>> SmoothedScheme(OneSolve(), 1e-6).weight
    1e-06
    """

    scheme: Scheme
    weight: float

    def solve_on_mesh(
        self, problem: Problem, method: Discretisation, solve: SolveOnMesh, warm: bool = False
    ) -> Any:
        inner = method.method if isinstance(method, Smoothed) else method
        return self.scheme.solve_on_mesh(problem, inner, _SmoothedSolve(solve, self.weight), warm)


@dataclass(frozen=True)
class _SmoothedSolve:
    """A scheme's ``solve`` whose discretisations are all smoothed."""

    solve: SolveOnMesh
    weight: float

    @property
    def tolerance(self) -> Tolerance:
        return self.solve.tolerance

    def __call__(
        self, problem: Problem, method: Discretisation, *, data: object = None, warm: bool = False
    ) -> Any:
        wrapped = method if isinstance(method, Smoothed) else Smoothed(method, self.weight)  # type: ignore[arg-type]
        return self.solve(problem, wrapped, data=data, warm=warm)


def SmoothedCollocation(weight: float = WEIGHT) -> Smoothed:  # noqa: N802 (the former class)
    """Collocation with the penalty of ``weight``: ``Smoothed(Collocation(), weight)``.

    >>> from judo.interesso.switching.smoothing import SmoothedCollocation
    >>> SmoothedCollocation(1e-6).method
    Collocation()
    """
    return Smoothed(Collocation(), weight)


def _control_steps(phase: PhaseDynamics) -> casadi.MX | None:
    """The squared steps between consecutive control nodes of each interval, each control
    divided by its bounds' range (or 1), summed; None without controls."""
    controls = phase.U
    if controls.numel() == 0:
        return None
    scale = np.ones(controls.shape[0])
    if phase.limits is not None:
        lower, upper = (np.asarray(v, dtype=float).reshape(-1) for v in phase.limits.control)
        if lower.size == scale.size:
            span = upper - lower
            scale = np.where(np.isfinite(span) & (span > 0), span, 1.0)
    inverse = casadi.diag(casadi.DM(1.0 / scale))
    term = casadi.MX(0.0)
    for start, stop in phase.grid.collocation_slices:
        if stop - start > 1:
            steps = inverse @ (controls[:, start + 1 : stop] - controls[:, start : stop - 1])
            term += casadi.sumsqr(steps)
    return term


def smoothed(method: Method, weight: float) -> Method:
    """``method`` with the penalty of weight ``weight`` (if positive), else unchanged.

    >>> from judo.interesso.methods.collocation import Collocation
    >>> from judo.interesso.switching.smoothing import smoothed
    >>> smoothed(Collocation(), 0.0), smoothed(Collocation(), 1e-6)
    (Collocation(), Smoothed(method=Collocation(), weight=1e-06))
    """
    if weight > 0:
        inner = method.method if isinstance(method, Smoothed) else method
        return Smoothed(inner, weight)
    return method


def chattering_controls(problem, solution, least: int = 1) -> list[str]:  # noqa: ANN001
    """The controls whose nodes chatter on at least ``least`` pairs of adjacent intervals
    (:func:`~judo.interesso.switching.switches.chattering` on the nodes of both, 4 sign changes of
    the
    node-to-node steps; a smooth arc makes at most two over two intervals).

    Only controls with both bounds finite are looked at: measured, the unbounded control of
    hypersensitive_1000 oscillates on its first coarse meshes (its boundary layers), which
    is no singular arc, and the remedy there changed its tenth digit.

    >>> from judo.interesso import Optimizer
    >>> from judo.problems import problem
    >>> dop = problem("double_integrator_irrational_switch").build(Optimizer(tolerance=None))
    >>> dop.optimize()
    >>> from judo.interesso.switching.smoothing import chattering_controls
    >>> chattering_controls(dop.problem, dop.solution)  # bang-bang: no chattering
    []
    """
    return _chattering_names(_chattering_pairs(problem, solution), least)


def _chattering_pairs(problem, solution) -> dict[str, tuple[int, int]]:  # noqa: ANN001
    """For each bounded control, by name: its pairs of adjacent intervals whose nodes chatter
    (:func:`~judo.interesso.switching.switches.chattering`, 4 sign changes of the node-to-node
    steps),
    and its pairs in all."""
    counts = {}
    for phase in range(len(problem.phases)):
        for index in problem.controls(phase):
            trajectory = solution.trajectories.get(index)
            if trajectory is None or not hasattr(trajectory, "node_values"):
                continue
            variable = problem.variables[index]
            values = [np.asarray(v, dtype=float) for v in trajectory.node_values]
            lower, upper = variable.lower, variable.upper
            if not (math.isfinite(lower) and math.isfinite(upper)):
                continue  # a singular arc's control is bounded (else it would be unbounded)
            pairs = sum(
                chattering(np.concatenate(values[k : k + 2]), lower, upper, 4)
                for k in range(len(values) - 1)
            )
            counts[variable.name] = (pairs, len(values) - 1)
    return counts


def _chattering_names(counts: dict[str, tuple[int, int]], least: int) -> list[str]:
    """The controls of ``counts`` that chatter on at least ``least`` pairs."""
    return [name for name, (pairs, _) in counts.items() if pairs >= least]


def _share(counts: dict[str, tuple[int, int]]) -> float:
    """The largest share of chattering pairs over the controls of ``counts``."""
    return max((pairs / total for pairs, total in counts.values() if total), default=0.0)


def chattering_share(problem, solution) -> float:  # noqa: ANN001
    """The largest share, over the bounded controls, of pairs of adjacent intervals whose
    nodes chatter (see :func:`chattering_controls`): how much of the phase still chatters.

    >>> from judo.interesso import Optimizer
    >>> from judo.problems import problem
    >>> dop = problem("double_integrator_irrational_switch").build(Optimizer(tolerance=None))
    >>> dop.optimize()
    >>> from judo.interesso.switching.smoothing import chattering_share
    >>> chattering_share(dop.problem, dop.solution)
    0.0
    """
    return _share(_chattering_pairs(problem, solution))


class Remedy(NamedTuple):
    """The chattering remedy's decision after a solve: the method of the next solves, this
    solve's chattering share and error, and a note of what changed (None for nothing).

    >>> from judo.interesso.switching.smoothing import Remedy
    >>> Remedy._fields
    ('method', 'share', 'note')
    """

    method: Method
    share: tuple[float, float]
    note: str | None = None


def remedied(
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    method: Method,
    user_method: Method,
    shares: Sequence[tuple[float, float]] = (),
) -> Remedy:
    """The method of the solves after ``solution``: if a bounded control chatters from node to
    node (a singular arc), the method with a small penalty on the control's steps
    (:class:`Smoothed`, weight ``WEIGHT max(1, |J|)``), ten times stronger after each solve on
    which it still chatters over at least half the share of the phase it did on the solve
    before, or the error fell less than by half (to ``CEILING`` times the objective); else
    ``method`` unchanged. ``user_method`` is the optimizer's own; ``shares`` are the earlier
    solves' chattering shares and errors. (A coarse mesh's ringing, which refinement removes,
    falls faster: on robertson_temperature the share went 23 %, 1.6 %, 0.4 % and the error 27,
    3, 0.08, and the stronger penalty had cost its tolerance on Gauss points; the one-phase
    Goddard rocket's singular arc went 16 %, 12 %; catalyst_mixing on Radau(3) x 10 47 %, 20 %
    with its error at 3e-3 both times.)

    >>> from judo.interesso import Optimizer
    >>> from judo.interesso.methods import Collocation
    >>> from judo.interesso.switching.smoothing import remedied
    >>> from judo.problems import problem
    >>> dop = problem("singular_arc").build(Optimizer(tolerance=None)); dop.optimize()
    >>> method = Collocation()
    >>> remedied(dop.problem, dop.solution, method, method).method
    Smoothed(method=Collocation(), weight=1e-06)
    """
    counts = _chattering_pairs(problem, solution)  # once, for both readings
    chatter = _chattering_names(counts, 1)
    error = solution.accuracy.max_error if solution.accuracy is not None else math.inf
    share = (_share(counts), error)
    scale = max(1.0, abs(solution.objective_value))
    if method is not user_method and isinstance(method, Smoothed):
        # Stronger while the control still chatters as much, or the error stalls.
        lasting = False
        if shares:
            (share_before, error_before), (share_now, error_now) = shares[-1], share
            lasting = share_now > 0.5 * share_before or error_now > 0.5 * error_before
        weight = (
            min(method.weight * 10.0, CEILING * scale) if chatter and lasting else method.weight
        )
        if weight != method.weight:
            note = (
                f"{', '.join(chatter)} still chattered: the penalty's weight "
                f"{method.weight:.1e} -> {weight:.1e}"
            )
            return Remedy(Smoothed(method.method, weight), share, note)
        return Remedy(method, share)
    weight = WEIGHT * scale
    if not chatter:
        return Remedy(method, share)
    note = (
        f"{', '.join(chatter)} chattered between the nodes; the later solves penalise "
        f"the control steps (weight {weight:.1e})"
    )
    return Remedy(smoothed(method, weight), share, note)
