"""The Hamiltonian of a solve along its phases, from the costates judo estimates: the
first-order conditions of free times.

On a phase whose functions do not depend on time (an autonomous phase), the Hamiltonian

    H(t) = sum_k w_k g_k(x, u, p) + lambda(t)^T f(x, u, p)

is constant, where ``g_k`` are the phase's integrands, weighted by the slope of the boundary
Lagrangian (the objective as minimised, plus each boundary constraint times its dual) in
their integral, ``f`` the dynamics and ``lambda`` the costates. The NLP's own stationarity in a
free time holds only H's quadrature mean to its value (``-dPhi/dt_f``, or the value on the
other side of a free interior time); H's constancy makes it hold at the time itself. So on
every autonomous phase with a free initial or final time, the solve's H is measured at the
assessment's Gauss points against its mean, relative to the size of its terms,

    e_k = max over the points of interval k of |H(t) - mean H| / max_t (sum |w g| + sum |lambda f|)

divided by ``MARGIN`` (100) and multiplied by ``min(1, |J|)`` (the objective's own measure is
relative to ``max(1, |J|)``, and H off by e of its terms moves J by about e |J|), and a solve
whose e_k exceeds the tolerance is not met. The margin
is the costate estimates' own error: they are the NLP's multipliers divided by the quadrature
weights, so that the NLP solver's error in its duals grows as the mesh is refined (on the Space
Shuttle at a tolerance of 1e-8, H varied by 4.0e-8 of its terms on 78 intervals and 8.8e-8 on
165: measured at the tolerance itself, refinement went on without end). Measured so, a free
interior time that stopped where the objective only has an inflection (issue 32: dJ/dsplit 6e-5
at a split certified LOCALLY_SOLVED, 8 % above the optimum) is seen where its H jumps by more
than 100 tolerances; no discretisation check can see it.
Phases that depend on time explicitly, phases where a state or control touches a bound or that
have path constraints (collocation's costate estimates there are not accurate to 1e-6: 3e-3 on a
bang-bang minimum time, not converging as its mesh is refined), and solves without costates or
duals are not measured. (Measured again with the kinks, junctions and guards placed, issue 32: H
varied by 1e-11 to 3e-10 of its terms on the final meshes of bang-bang, speed-limited,
brachistochrone and Zermelo instances, but on a bang-bang instance whose switch the switch point
refinement could not place (bang_bang_min_time#241) by 4e-4 to 9e-3 on every mesh to 316
intervals, its objective right to 6e-9: measured there, a right answer became a failure.)

>>> import numpy as np
>>> from judo.interesso.assessment.hamiltonian import per_interval
>>> per_interval(np.array([0.1, 0.3, 0.2]), np.array([0, 0, 1]), 2).tolist()
[0.3, 0.2]
"""

from __future__ import annotations

import numpy as np

from judo.interesso.assessment.accuracy import PhaseAccuracy, _evaluate, polynomials_at
from judo.interesso.solving.meshsolve import MeshSolve
from judo.interesso.transcription.mapping import PhaseMap, Transcription
from judo.interface.problem import Problem

__all__ = ["deviations", "per_interval", "with_hamiltonian"]

KIND = "hamiltonian"
# The deviation of H that counts as an error of 1 (see the module).
MARGIN = 100.0


def per_interval(values: np.ndarray, interval: np.ndarray, count: int) -> np.ndarray:
    """The largest of ``values`` in each of ``count`` intervals (see the module's example)."""
    out = np.zeros(count)
    np.maximum.at(out, interval, values)
    return out


def deviations(problem: Problem, solved: MeshSolve) -> dict[int, np.ndarray]:
    """Each measured phase's deviation of H from its mean, per interval (relative to its
    terms, over ``MARGIN``, times ``min(1, |J|)``), by the phase's position in
    ``solved.accuracy`` (see the module); empty where nothing is measured."""
    solution = solved.solution
    transcription = solved.transcription
    if not solution.costates or transcription.integral_slopes is None:
        return {}
    weights = _integral_weights(problem, solved)
    if weights is None:
        return {}
    statics = np.array(list(transcription.static_values(solved.z).values()))
    # In the objective's own measure (relative to max(1, |J|)): a deviation of H by e of its
    # terms can move J by about e |J|. Without it, a brachistochrone in a time unit of 1e3
    # (J = 5e-6, its costates held by IPOPT's absolute dual tolerance to 1 % of themselves)
    # was refined 14 times for an H that varied by 1e-2, its objective right to 1e-10.
    objective = abs(float(solution.objective_value))
    size = min(1.0, objective) if np.isfinite(objective) else 1.0
    found = {}
    for position, phase_map in enumerate(transcription.phases):
        if not _measured(phase_map, solution.costates) or _at_bounds(problem, phase_map, solved):
            continue
        deviation = _phase_deviation(problem, solved, phase_map, weights, statics)
        if deviation is not None:
            found[position] = size * deviation
    return found


def with_hamiltonian(phase: PhaseAccuracy, deviation: np.ndarray) -> PhaseAccuracy:
    """``phase`` with the Hamiltonian's deviation per interval as one more measured column.

    >>> import numpy as np
    >>> from judo.interesso.assessment.accuracy import PhaseAccuracy
    >>> from judo.interesso.assessment.hamiltonian import with_hamiltonian
    >>> phase = PhaseAccuracy("t", ("x",), np.array([0.0, 1.0]), np.array([[1e-9]]))
    >>> with_hamiltonian(phase, np.array([3e-6])).by_kind()
    {'dynamics': 1e-09, 'hamiltonian': 3e-06}
    """
    others = phase.other_errors
    column = deviation.reshape(-1, 1)
    table = column if others is None or others.size == 0 else np.hstack([others, column])
    return PhaseAccuracy(
        phase.phase,
        phase.states,
        phase.edges,
        phase.errors,
        phase.scale,
        (*phase.others, "the Hamiltonian's constancy"),
        table,
        (*phase.kinds, KIND),
        phase.integrals,
        phase.overshoot,
    )


def _measured(phase_map: PhaseMap, costates: dict) -> bool:
    """Whether the phase has a free time, states with costates and no explicit time."""
    functions = phase_map.functions
    if functions is None or not phase_map.states or not (phase_map.t0_free or phase_map.tf_free):
        return False
    if any(index not in costates for index in phase_map.states):
        return False
    function = functions.function
    return not any(function.which_depends(function.name_in(2), function.name_out(), 1, False))


def _at_bounds(problem: Problem, phase_map: PhaseMap, solved: MeshSolve) -> bool:
    """Whether a state or control of the phase touches one of its bounds at a node, or a path
    constraint is active: there the costate estimates of collocation are not accurate to the
    tolerance (on a bang-bang minimum time, 3e-3 on 20 intervals, and not converging as the
    mesh is refined), so that H's constancy is not a certificate."""
    z = solved.z
    blocks = (
        (phase_map.states, phase_map.state_values(z)),
        (phase_map.controls, phase_map.control_values(z)),
    )
    for indices, values in blocks:
        for row, index in enumerate(indices):
            variable = problem.variables[index]
            for bound in (variable.lower, variable.upper):
                if bound is None or not np.isfinite(bound):
                    continue
                if np.any(np.abs(values[row] - bound) <= 1e-6 * (1.0 + abs(bound))):
                    return True
    return bool(phase_map.functions is not None and phase_map.functions.path)


def _integral_weights(problem: Problem, solved: MeshSolve) -> np.ndarray | None:
    """The slope of the boundary Lagrangian in each integral (in the NLP's order), or None
    where a boundary constraint on an integral has no dual."""
    transcription: Transcription = solved.transcription
    values = {key: value for phase in solved.accuracy for key, value in phase.integrals.items()}
    integrals = np.array([values.get(id(node), 0.0) for node in transcription.integrals])
    parts = [np.asarray(solved.z[b.start : b.stop], dtype=float) for b in transcription.columns]
    objective, constraints = transcription.integral_slopes(*parts, integrals)  # type: ignore[misc]
    weights = np.asarray(objective, dtype=float).reshape(-1)
    positions = transcription.boundary_positions
    slopes = np.asarray(constraints, dtype=float).reshape(len(positions), weights.size)
    for row, position in enumerate(positions):
        if not np.any(slopes[row]):
            continue
        dual = solved.solution.duals.get(problem.constraints[position].key)
        if not isinstance(dual, float):
            return None
        weights = weights + dual * slopes[row]
    return weights


def _phase_deviation(
    problem: Problem,
    solved: MeshSolve,
    phase_map: PhaseMap,
    weights: np.ndarray,
    statics: np.ndarray,
) -> np.ndarray | None:
    """H's deviation from its mean on the phase's assessment points, per interval."""
    grid, z = phase_map.grid, solved.z
    t0, tf = phase_map.times(z)
    rule = grid.assessment()
    states, controls = phase_map.state_values(z), phase_map.control_values(z)
    x, _, u = polynomials_at(problem, phase_map, rule, states, controls)
    times = t0 + (tf - t0) * rule.tau
    dynamics, _, integrands = _evaluate(phase_map, x, u, times, statics)
    costates = np.array([solved.solution.costates[i](times) for i in phase_map.states])
    order = {id(node): k for k, node in enumerate(solved.transcription.integrals)}
    own = np.array([weights[order[id(node)]] for node in phase_map.functions.integrals])  # type: ignore[union-attr]
    running = own @ integrands if own.size else np.zeros(times.size)
    hamiltonian = running + np.sum(costates * dynamics, axis=0)
    sizes = (np.abs(own) @ np.abs(integrands) if own.size else 0.0) + np.sum(
        np.abs(costates * dynamics), axis=0
    )
    scale = float(np.max(sizes)) if sizes.size else 0.0
    if not np.isfinite(scale) or scale == 0.0:
        return None
    mean = float(np.sum(hamiltonian * rule.weights) / np.sum(rule.weights))
    deviation = np.abs(hamiltonian - mean) / (MARGIN * scale)
    return per_interval(deviation, rule.interval, grid.mesh.intervals)
