"""Measured accuracy: the dynamics residual of the solution, integrated on a finer Gauss rule.

The residual of state i is ``r_i(t) = x_i'(t) - f_i(x(t), u(t), t, p)``, evaluated on the
solution's own polynomials (states and controls) at ``2 n + 3`` Gauss points of every interval of
degree n, more than any rule used to solve. The error of interval k and state i is

    e_ki = sqrt(h_k * integral over interval k of r_i(t)^2 dt) / (f_i + max_t |x_i(t)|)

where h_k is the interval's length in time. ``sqrt(h_k * integral r^2)`` bounds, by
Cauchy-Schwarz, ``integral |r_i| dt``: the drift of state i that the residual of interval k can
cause, so that e_ki is that drift relative to the state's scale (its largest magnitude plus a
floor f_i: 1, or the smallest nonzero value the problem bounds, starts or ends the state at if
that is smaller; :func:`state_floors`), the same in every unit the user measures it in.
A state that leaves its bounds between the nodes (where the NLP does not hold them) raises
e_ki to that overshoot on the same scale, if it is larger.

The dynamics residual is blind to errors that the NLP makes elsewhere, so three more kinds of
error are measured on the same points, each per interval, named in the summary and in
``plot_accuracy``:

- ``integral``: every integral of the problem (objective terms and integral constraints),
  re-evaluated on the finer rule on the solution's own polynomials, against the NLP's
  quadrature of it. Interval k's error is ``|I_k(fine) - I_k(NLP)| / (w_k max(1, |I|))``, with
  w_k the interval's share of the phase, so that the error of the whole integral, relative to
  ``max(1, |I|)``, is at most the largest interval error. (Controls that oscillate between
  the nodes, unseen by the dynamics of ``x' = u``, are seen here: the quadrature of the
  curve's length under-measures it.)
- controls leave their bounds between the nodes (a polynomial through nodes at a bound
  overshoots it): they are applied clipped to their bounds, so that an overshoot counts through
  the dynamics residual, the integrals and the path constraints; the largest overshoot of each
  control, relative to ``1 + max |u|``, is reported beside them (``overshoot``).
- ``path``: how far a path constraint is violated between the nodes, relative to
  the bound's size (1 for a bound 0).

>>> import numpy as np
>>> from judo.interesso.assessment.accuracy import assess_phase
>>> from judo.interface.sets import EqualTo
>>> from judo.interface.problem import Problem
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.transcription.transcribe import transcribe
>>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
>>> x = problem.add_variable("x", 0); problem.add_dynamics(x, 0.0 * x + 1.0)
>>> nlp, inverse = transcribe(problem, [Mesh.uniform(2, 2)])
>>> phase = inverse.phases[0]
>>> z = phase.grid.state_tau / phase.x_scale[0]  # x = t solves x' = 1 exactly
>>> float(assess_phase(problem, phase, z, np.zeros(0)).max_error) < 1e-14
True
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from judo.interesso.assessment.evaluation import (
    PointValues,
    RuleValues,
    evaluate_at,
    polynomials_at,
)
from judo.interesso.assessment.scales import state_floors
from judo.interesso.transcription.grid import GaussRule
from judo.interesso.transcription.phase_rows import TINY
from judo.interesso.transcription.transcribe import PhaseMap
from judo.interface.problem import Problem
from judo.interface.records import Accuracy
from judo.interface.solution import Solution

__all__ = [
    "PhaseAccuracy",
    "advice",
    "assess_phase",
    "spurious",
    "summarise",
    "with_error",
    "with_objective_change",
]


@dataclass(frozen=True)
class PhaseAccuracy:
    """The assessed error of one phase, per interval: of each state's dynamics, and of each
    other measured quantity (an integral, a control's bounds, a path constraint).

    >>> import numpy as np
    >>> from judo.interesso.assessment.accuracy import PhaseAccuracy
    >>> accuracy = PhaseAccuracy("t", ("x",), np.array([0.0, 1.0, 2.0]), np.array([[1e-9], [3e-7]]))
    >>> accuracy.max_error, accuracy.worst()
    (3e-07, ('x', 1, (1.0, 2.0)))
    >>> more = PhaseAccuracy("t", ("x",), np.array([0.0, 1.0]), np.array([[1e-9]]),
    ...                      others=("integral(u ** 2)",), other_errors=np.array([[2e-5]]),
    ...                      kinds=("integral",))
    >>> more.names, more.max_error, more.by_kind()
    (('x', 'integral(u ** 2)'), 2e-05, {'dynamics': 1e-09, 'integral': 2e-05})
    """

    phase: str
    states: tuple[str, ...]
    edges: np.ndarray  # interval boundaries in time
    errors: np.ndarray  # (intervals, states): the dynamics residual (and state bounds)
    scale: np.ndarray | None = None  # 1 + max |x_i| of each state
    others: tuple[str, ...] = ()  # the other measured quantities, by name
    other_errors: np.ndarray | None = None  # (intervals, others)
    kinds: tuple[str, ...] = ()  # each other quantity's kind: "integral" or "path"
    integrals: dict = field(default_factory=dict)  # id(Integral) -> its value on the fine rule
    overshoot: dict = field(default_factory=dict)  # control name -> largest relative overshoot
    # What was evaluated on the assessment's rule, for the Hamiltonian's check to read again.
    evaluated: RuleValues | None = field(default=None, repr=False, compare=False)

    @property
    def names(self) -> tuple[str, ...]:
        """The names of every column of :attr:`table`: the states, then the others."""
        return self.states + self.others

    @property
    def table(self) -> np.ndarray:
        """Every error of the phase, intervals x (states, then the other quantities)."""
        if self.other_errors is None or self.other_errors.size == 0:
            return self.errors
        return np.hstack([self.errors, self.other_errors])

    @property
    def interval_errors(self) -> np.ndarray:
        """The largest error of each interval over everything measured."""
        table = self.table
        if table.size == 0:
            return np.zeros(len(self.edges) - 1)
        return table.max(axis=1)

    @property
    def max_error(self) -> float:
        """The largest error over intervals and everything measured."""
        table = self.table
        return float(table.max()) if table.size else 0.0

    def by_kind(self) -> dict[str, float]:
        """The largest error of each kind: ``dynamics`` and the kinds of the others."""
        found = {"dynamics": float(self.errors.max()) if self.errors.size else 0.0}
        if self.other_errors is not None:
            for column, kind in enumerate(self.kinds):
                value = float(self.other_errors[:, column].max()) if self.other_errors.size else 0.0
                found[kind] = max(found.get(kind, 0.0), value)
        return found

    def worst(self) -> tuple[str, int, tuple[float, float]] | None:
        """The quantity, interval index and time span of the largest error (None if none)."""
        table = self.table
        if table.size == 0:
            return None
        interval, column = np.unravel_index(np.argmax(table), table.shape)
        span = (float(self.edges[interval]), float(self.edges[interval + 1]))
        return self.names[column], int(interval), span


def assess_phase(
    problem: Problem,
    phase_map: PhaseMap,
    z: np.ndarray,
    statics: np.ndarray,
    points: Callable[[int], int] | None = None,
    quadrature: Callable[[int], int] | None = None,
) -> PhaseAccuracy:
    """Assess the errors of one phase of the NLP point ``z``.

    ``points(n)`` is the number of Gauss points in an interval of degree n (2n + 3 by default);
    it must exceed those of any rule used to solve. ``quadrature(n)`` is the number of Gauss
    points of the NLP's own quadrature of the integrals (None: the collocation nodes).
    """
    grid = phase_map.grid
    t0, tf = phase_map.times(z)
    duration = tf - t0
    edges = t0 + duration * np.asarray(grid.mesh.boundaries)
    names = tuple(problem.variables[i].name for i in phase_map.states)
    phase_name = _phase_name(problem, phase_map)
    if phase_map.functions is None:
        return PhaseAccuracy(phase_name, names, edges, np.zeros((grid.mesh.intervals, 0)))
    rule = grid.assessment() if points is None else grid.gauss_rule(points)
    states = phase_map.state_values(z)
    controls = phase_map.control_values(z)
    x, u_polynomial, u = polynomials_at(problem, phase_map, rule, states, controls)
    times = t0 + duration * rule.tau
    nodal = quadrature is None and bool(phase_map.functions.integrals)
    node_times = t0 + duration * grid.collocation_tau if nodal else None
    values, at_nodes = _evaluated(phase_map, (x, u, times), states, controls, node_times, statics)
    errors, scale = np.zeros((grid.mesh.intervals, len(names))), None
    if names:
        errors, scale = _dynamics_errors(
            problem, phase_map, rule, states, x, values.dynamics, duration
        )
    integrands = (values.integrands, at_nodes)
    fine, nlp = _integral_errors(
        phase_map, states, controls, integrands, rule, t0, duration, statics, quadrature
    )
    columns, others, integral_values = _integral_columns(phase_map, fine, nlp)
    kinds = ["integral"] * len(others)
    overshoot = _control_overshoot(problem, phase_map, controls, u_polynomial, rule)
    for row, position in enumerate(phase_map.functions.path):
        constraint = problem.constraints[position]
        columns.append(
            _path_violation(constraint.set.bounds(), values.path[row], rule, grid.mesh.intervals)
        )
        others.append(f"constraint {constraint.name} between nodes")
        kinds.append("path")
    other_errors = np.column_stack(columns) if columns else np.zeros((grid.mesh.intervals, 0))
    other_errors = np.where(np.isnan(other_errors), np.inf, other_errors)
    return PhaseAccuracy(
        phase_name,
        names,
        edges,
        errors,
        scale,
        tuple(others),
        other_errors,
        tuple(kinds),
        integral_values,
        overshoot,
        RuleValues(rule, np.array(z, dtype=float), times, u, values),
    )


def _evaluated(
    phase_map: PhaseMap,
    at: tuple[np.ndarray, np.ndarray, np.ndarray],
    states: np.ndarray,
    controls: np.ndarray,
    node_times: np.ndarray | None,
    statics: np.ndarray,
) -> tuple[PointValues, np.ndarray | None]:
    """The phase function at ``at`` (x, u, times), its integrands at the nodes' ``node_times``."""
    grid = phase_map.grid
    sets = [at]
    if node_times is not None:
        nodes = grid.collocation_count
        grid_x = states[:, grid.collocation_index] if states.size else np.zeros((0, nodes))
        sets.append((grid_x, controls, node_times))
    evaluated = evaluate_at(phase_map, statics, sets)
    return evaluated[0], evaluated[1].integrands if node_times is not None else None


def _integral_columns(
    phase_map: PhaseMap, fine: np.ndarray, nlp: np.ndarray
) -> tuple[list[np.ndarray], list[str], dict[int, float]]:
    """Each integral's error per interval, its name, and its fine value by the node's id."""
    share = np.maximum(phase_map.grid.mesh.widths(), 1e-300)
    columns, names, values = [], [], {}
    for k, node in enumerate(phase_map.functions.integrals):  # type: ignore[union-attr]
        total = abs(float(fine[:, k].sum()))
        columns.append(np.abs(fine[:, k] - nlp[:, k]) / (share * max(1.0, total)))
        names.append(f"integral({node.argument})")
        values[id(node)] = float(fine[:, k].sum())
    return columns, names, values


def _dynamics_errors(
    problem: Problem,
    phase_map: PhaseMap,
    rule: GaussRule,
    states: np.ndarray,
    x: np.ndarray,
    dynamics: np.ndarray,
    duration: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Each interval's integrated dynamics residual per state, relative to the state's scale
    (with the state's overshoot of its bounds), and those scales."""
    grid = phase_map.grid
    slope = (rule.derivative @ states.T).T / duration
    residual = slope - dynamics
    squared = np.zeros((grid.mesh.intervals, states.shape[0]))
    np.add.at(squared, rule.interval, (residual**2 * (duration * rule.weights)).T)
    lengths = duration * grid.mesh.widths()
    scale = state_floors(problem, phase_map.states) + np.max(np.abs(states), axis=1)
    with np.errstate(invalid="ignore"):
        errors = np.sqrt(lengths[:, None] * squared) / scale[None, :]
    errors = np.where(np.isfinite(errors), errors, np.inf)
    errors = np.maximum(
        errors,
        _bound_violations(problem, phase_map.states, x, rule, scale, grid.mesh.intervals),
    )
    return errors, scale


def _control_overshoot(
    problem: Problem,
    phase_map: PhaseMap,
    controls: np.ndarray,
    u_polynomial: np.ndarray,
    rule: GaussRule,
) -> dict[str, float]:
    """How far each control's polynomial leaves its bounds between the nodes, by name,
    relative to its scale."""
    if not controls.size:
        return {}
    control_scale = 1.0 + np.max(np.abs(controls), axis=1)
    excess = _bound_violations(
        problem,
        phase_map.controls,
        u_polynomial,
        rule,
        control_scale,
        phase_map.grid.mesh.intervals,
    )
    return {
        problem.variables[index].name: float(excess[:, row].max())
        for row, index in enumerate(phase_map.controls)
    }


def _phase_name(problem: Problem, phase_map: PhaseMap) -> str:
    for index in (*phase_map.states, *phase_map.controls):
        return problem.phases[problem.variables[index].phase].name  # type: ignore[index]
    return ""


def _integral_errors(
    phase_map: PhaseMap,
    states: np.ndarray,
    controls: np.ndarray,
    integrands: tuple[np.ndarray, np.ndarray | None],
    rule: GaussRule,
    t0: float,
    duration: float,
    statics: np.ndarray,
    quadrature: Callable[[int], int] | None,
) -> tuple[np.ndarray, np.ndarray]:
    """Each integral per interval (intervals x integrals): on the fine rule, and by the NLP's
    own quadrature (at the collocation nodes, or ``quadrature(n)`` Gauss points).
    ``integrands``: their values on the fine rule, and at the collocation nodes (None with a
    ``quadrature``)."""
    fine_values, values = integrands
    grid = phase_map.grid
    count = len(phase_map.functions.integrals)  # type: ignore[union-attr]
    fine = np.zeros((grid.mesh.intervals, count))
    nlp = np.zeros((grid.mesh.intervals, count))
    if not count:
        return fine, nlp
    np.add.at(fine, rule.interval, (fine_values * (duration * rule.weights)).T)
    if quadrature is not None:
        coarse = grid.gauss_rule(quadrature)
        x = (coarse.state @ states.T).T if states.size else np.zeros((0, coarse.tau.size))
        u = (coarse.control @ controls.T).T if controls.size else np.zeros((0, coarse.tau.size))
        at_points = evaluate_at(phase_map, statics, [(x, u, t0 + duration * coarse.tau)])
        np.add.at(nlp, coarse.interval, (at_points[0].integrands * (duration * coarse.weights)).T)
        return fine, nlp
    assert values is not None
    widths = grid.mesh.widths()
    for k, points in enumerate(grid.intervals):
        columns = slice(*grid.collocation_slices[k])
        nlp[k] = values[:, columns] @ (points.quadrature_weights() * widths[k] / 2.0) * duration
    return fine, nlp


def _bound_violations(
    problem: Problem,
    indices: list[int],
    values: np.ndarray,
    rule: GaussRule,
    scale: np.ndarray,
    intervals: int,
) -> np.ndarray:
    """How far each variable leaves its bounds between the nodes (intervals x variables),
    relative to ``scale``: the NLP holds the bounds at the nodes only, and a polynomial that
    overshoots between them is as inaccurate as its residual says it is not."""
    lower = np.array([problem.variables[i].lower for i in indices])[:, None]
    upper = np.array([problem.variables[i].upper for i in indices])[:, None]
    with np.errstate(invalid="ignore"):
        excess = np.maximum(np.maximum(values - upper, lower - values), 0.0) / scale[:, None]
    violations = np.zeros((intervals, len(indices)))
    np.maximum.at(violations, rule.interval, np.nan_to_num(excess, nan=np.inf).T)
    return violations


def _path_violation(
    bounds: tuple[float, float], values: np.ndarray, rule: GaussRule, intervals: int
) -> np.ndarray:
    """How far a path constraint ``lower <= c <= upper`` is violated in each interval, relative
    to the size of the bound it crosses (1 for a bound 0).

    A bound's own size, not ``max(1, |bound|)``: measured against 1, a speed limit of 5e-4 (a
    speed in a unit 100 times larger) was an absolute measure, 2000 times more lenient than the
    same limit of 0.05 (issue 32)."""
    lower, upper = bounds
    with np.errstate(invalid="ignore"):
        above = (values - upper) / _size(upper) if math.isfinite(upper) else 0 * values
        below = (lower - values) / _size(lower) if math.isfinite(lower) else 0 * values
        excess = np.maximum(np.maximum(above, below), 0.0)
    violations = np.zeros(intervals)
    np.maximum.at(violations, rule.interval, np.nan_to_num(excess, nan=np.inf))
    return violations


def _size(bound: float) -> float:
    """A bound's magnitude, 1 for a bound 0 (below :data:`TINY`, as the rows' scales)."""
    return abs(bound) if abs(bound) > TINY else 1.0


def summarise(
    phases: list[PhaseAccuracy], tolerance: float | None, estimate: float | None = None
) -> Accuracy:
    """The solve's accuracy: its largest error of every kind over the phases, and where."""
    worst_phase = max(phases, key=lambda p: p.max_error, default=None)
    where = ""
    if worst_phase is not None and worst_phase.worst() is not None:
        item, interval, (start, end) = worst_phase.worst()  # type: ignore[misc]
        prefix = f"phase {worst_phase.phase}, " if len(phases) > 1 else ""
        where = f"{prefix}{item}, interval {interval} [{start:.6g}, {end:.6g}]"
    error = worst_phase.max_error if worst_phase is not None else 0.0
    errors: dict[str, float] = {}
    for phase in phases:
        for kind, value in phase.by_kind().items():
            errors[kind] = max(errors.get(kind, 0.0), value)
    overshoot = {
        name: value for phase in phases for name, value in phase.overshoot.items() if value > 0.0
    }
    return Accuracy(
        max_error=error,
        tolerance=tolerance,
        worst=where,
        errors=errors,
        objective_estimate=estimate,
        overshoot=overshoot,
    )


def with_error(accuracy: Accuracy, kind: str, value: float, where: str) -> Accuracy:
    """``accuracy`` with one more measured error of ``kind``, counted in its largest error
    (``where`` names it as the worst where it is the largest).

    >>> from judo.interesso.assessment.accuracy import with_error
    >>> from judo.interface.records import Accuracy
    >>> more = with_error(Accuracy(1e-8, 1e-6), "check", 3e-6, "the check")
    >>> more.max_error, more.errors, more.worst, more.met
    (3e-06, {'check': 3e-06}, 'the check', False)
    """
    return dataclasses.replace(
        accuracy,
        max_error=max(accuracy.max_error, value),
        errors={**accuracy.errors, kind: value},
        worst=accuracy.worst if value <= accuracy.max_error else where,
    )


def with_objective_change(solution: Solution, previous: float | None) -> Accuracy:
    """The solution's accuracy with the objective's relative change since the previous mesh
    (an estimate of the objective's own error, part of what must meet the tolerance)."""
    accuracy = solution.accuracy
    assert accuracy is not None
    objective = solution.objective_value
    if previous is None or not (math.isfinite(previous) and math.isfinite(objective)):
        return accuracy
    change = abs(objective - previous) / max(1.0, abs(objective))
    where = "the objective's change since the previous mesh"
    return dataclasses.replace(
        with_error(accuracy, "objective", change, where), objective_change=change
    )


def advice(accuracy: Accuracy) -> str:
    """What to do about the errors that are over the tolerance.

    >>> from judo.interesso.assessment.accuracy import advice
    >>> from judo.interface.records import Accuracy
    >>> advice(Accuracy(1e-3, 1e-6, errors={"path": 1e-3})).startswith("a path constraint")
    True
    """
    over = accuracy.over
    if set(over) <= {"path"}:
        return (
            "a path constraint is violated between the nodes, as where a constraint "
            "becomes active inside an interval: raise max_refinements, or start from a "
            "finer mesh"
        )
    if "integral" in over:
        return (
            "the NLP's quadrature of an integral disagrees with a finer rule (controls that "
            "oscillate between the nodes): try points=Gauss(n), a finer first mesh, or "
            "raise max_refinements"
        )
    return "raise max_refinements or the refinement's max_degree, or loosen the tolerance"


def spurious(phases: list[PhaseAccuracy]) -> bool:
    """Whether a solve's integrals are far off a finer rule while its dynamics are not: the
    signature of controls that oscillate between the nodes to game the NLP's quadrature.

    >>> import numpy as np
    >>> from judo.interesso.assessment.accuracy import PhaseAccuracy, spurious
    >>> chain = PhaseAccuracy("t", ("x",), np.array([0.0, 1.0]), np.array([[1e-15]]),
    ...                       others=("integral(u)",), other_errors=np.array([[5.4]]),
    ...                       kinds=("integral",))
    >>> spurious([chain])
    True
    """
    kinds = [phase.by_kind() for phase in phases]
    integral = max((k.get("integral", 0.0) for k in kinds), default=0.0)
    dynamics = max((k.get("dynamics", 0.0) for k in kinds), default=0.0)
    return integral > 1e-2 and integral > 100.0 * dynamics
