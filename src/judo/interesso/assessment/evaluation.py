"""A phase's solution and model functions evaluated at points between the nodes: what the
accuracy assessment and the Hamiltonian's check both read.

The phase function is evaluated on its packed signature (:meth:`PhaseFunctions.mapped
<judo.interesso.compilation.compile.PhaseFunctions.mapped>`: the rows ``x, u, t, p`` stacked
in, the rows ``dynamics, path, integrands`` stacked out, a column per point), the same SX
expressions as the function's own. CasADi converts a NumPy argument element by element, at a
fixed cost per argument: one argument instead of four, and one call for every set of points
a caller needs, cost about half (the brachistochrone's 20 x Radau(4) assessment: the fine
rule and the collocation nodes in two calls of the four-argument function 0.39 ms, in one
call 0.2 ms).

>>> import numpy as np
>>> from judo.interesso.assessment.evaluation import evaluate_at
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.transcription.transcribe import transcribe
>>> from judo.interface import Problem
>>> from judo.interface.sets import EqualTo
>>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
>>> x = problem.add_variable("x", 0); problem.add_dynamics(x, -2.0 * x)
>>> phase = transcribe(problem, [Mesh.uniform(1, 2)])[1].phases[0]
>>> at_two, at_one = evaluate_at(phase, np.zeros(0), [(np.array([[1.0, 3.0]]), np.zeros((0, 2)),
...     np.array([0.1, 0.2])), (np.array([[0.5]]), np.zeros((0, 1)), np.array([0.3]))])
>>> at_two.dynamics.tolist(), at_one.dynamics.tolist()  # dx/dt = -2 x at each point
([[-2.0, -6.0]], [[-1.0]])
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi
import numpy as np

from judo.interesso.transcription.grid import GaussRule
from judo.interesso.transcription.mapping import PhaseMap
from judo.interface.problem import Problem

__all__ = ["CHUNK", "PointValues", "RuleValues", "columns_of", "evaluate_at", "polynomials_at"]

Points = tuple[np.ndarray, np.ndarray, np.ndarray]  # (x, u, times): a column per point


@dataclass(frozen=True)
class PointValues:
    """The phase function's outputs at some points, a column per point (see the module's
    example)."""

    dynamics: np.ndarray  # (states, points)
    path: np.ndarray  # (path constraints, points)
    integrands: np.ndarray  # (the phase's integrals, points)


@dataclass(frozen=True)
class RuleValues:
    """What the assessment evaluated on a Gauss rule for the NLP point ``z``: the times of the
    rule's points, the controls applied there (clipped to their bounds) and the phase
    function's outputs. Read again by the Hamiltonian's check where its rule and point are the
    same (:meth:`matches`).

    >>> import numpy as np
    >>> from judo.interesso.assessment.evaluation import PointValues, RuleValues
    >>> empty = np.zeros((0, 1))
    >>> values = RuleValues(None, np.array([1.0, 2.0]), np.zeros(1), empty,  # type: ignore
    ...                     PointValues(empty, empty, empty))
    >>> values.matches(None, np.array([1.0, 2.0])), values.matches(None, np.array([1.0, 3.0]))
    (True, False)
    """

    rule: GaussRule
    z: np.ndarray  # a copy of the NLP point evaluated at
    times: np.ndarray
    controls: np.ndarray  # the controls applied, clipped to their bounds
    values: PointValues

    def matches(self, rule: GaussRule, z: np.ndarray) -> bool:
        """Whether these are the values on ``rule`` (the same object) at the point ``z``."""
        return self.rule is rule and self.z.shape == z.shape and bool(np.array_equal(self.z, z))


def polynomials_at(
    problem: Problem,
    phase_map: PhaseMap,
    rule: GaussRule,
    states: np.ndarray,
    controls: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The phase's state and control polynomials at ``rule``'s points, from their node values:
    ``(x, u as its polynomial, u clipped to its bounds)``. A control polynomial that leaves
    its bounds between the nodes is applied clipped to them, as an actuator would: its
    overshoot then counts through the dynamics, the integrals and the path constraints, in
    their own units.

    >>> import numpy as np
    >>> from judo.interesso.assessment.evaluation import polynomials_at
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.transcription.transcribe import transcribe
    >>> from judo.interface import Problem
    >>> from judo.interface.sets import EqualTo
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
    >>> x = problem.add_variable("x", 0); problem.add_dynamics(x, 0.0 * x + 1.0)
    >>> phase = transcribe(problem, [Mesh.uniform(1, 2)])[1].phases[0]
    >>> rule = phase.grid.assessment()  # 7 Gauss points
    >>> x_at, _, _ = polynomials_at(problem, phase, rule, phase.grid.state_tau[None, :],
    ...                             np.zeros((0, 2)))
    >>> bool(np.allclose(x_at[0], rule.tau))  # x = tau through its nodes
    True
    """
    count = rule.tau.size
    x = (rule.state @ states.T).T if states.size else np.zeros((0, count))
    u = (rule.control @ controls.T).T if controls.size else np.zeros((0, count))
    return x, u, _clipped(problem, phase_map.controls, u)


def _clipped(problem: Problem, indices: list[int], values: np.ndarray) -> np.ndarray:
    lower = np.array([problem.variables[i].lower for i in indices]).reshape(-1, 1)
    upper = np.array([problem.variables[i].upper for i in indices]).reshape(-1, 1)
    return np.clip(values, lower, upper)


# Columns per evaluation of the phase function's map in :func:`columns_of`.
CHUNK = 128


def columns_of(packed: casadi.Function, stacked: np.ndarray) -> np.ndarray:
    """``packed`` (one column in, one out) at each column of ``stacked``, as a C-ordered
    array (a column per column), through CasADi's buffers on NumPy's memory.

    Called on a NumPy array, a CasADi function converts it element by element, its result
    too, and each new number of columns made a new map: 1.4 of 1.7 ms of the shuttle's 1200
    points, where the buffers take 0.4. The map is of ``CHUNK`` columns, one for every call
    (CasADi keeps it), over the columns ``CHUNK`` at a time, the last ones padded with copies
    of the last column; each column is the same function's evaluation as in any map, to the
    bit. Its buffer is this call's own (a function may be evaluated in several threads). A
    function with a structural zero in or out is called plainly.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.assessment.evaluation import columns_of
    >>> x = casadi.SX.sym("x", 2)
    >>> packed = casadi.Function("f", [x], [casadi.vertcat(x[0] * x[1], x[0] + 1)])
    >>> columns_of(packed, np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])).tolist()
    [[4.0, 10.0, 18.0], [2.0, 3.0, 4.0]]
    """
    rows_in, total = stacked.shape
    rows_out = packed.size1_out(0)
    if total == 0:
        return np.zeros((rows_out, 0))
    if not (packed.sparsity_in(0).is_dense() and packed.sparsity_out(0).is_dense()):
        # A buffer holds the nonzeros only: a structural zero of the output (or an input
        # not read) would shift the others. The plain call, dense.
        return np.asarray(packed.map(total, "serial")(stacked), dtype=float).reshape(-1, total)
    chunks = -(-total // CHUNK)
    padded = np.empty((chunks * CHUNK, rows_in))  # a row per column: each one's memory
    padded[:total] = stacked.T
    padded[total:] = stacked[:, -1]
    out = np.empty((chunks * CHUNK, rows_out))
    buffer, evaluate = packed.map(CHUNK, "serial").buffer()
    # A chunk's columns are a row of these (contiguous). (CasADi's stubs name a size
    # argument that its Python wrapper takes from the view.)
    blocks_in = padded.reshape(chunks, CHUNK * rows_in)
    blocks_out = out.reshape(chunks, CHUNK * rows_out)
    for block_in, block_out in zip(blocks_in, blocks_out):
        buffer.set_arg(0, memoryview(block_in))  # type: ignore[call-arg, arg-type]
        buffer.set_res(0, memoryview(block_out))  # type: ignore[call-arg, arg-type]
        evaluate()
    return np.ascontiguousarray(out[:total].T)


def evaluate_at(
    phase_map: PhaseMap, statics: np.ndarray, points: list[Points]
) -> list[PointValues]:
    """The phase function's outputs at each set of ``points`` (``(x, u, times)``, a column
    per point), with the static variables ``statics``, in one call (see the module's
    example)."""
    functions = phase_map.functions
    assert functions is not None
    counts = [times.size for _, _, times in points]
    total = sum(counts)
    parameters = np.tile(np.asarray(statics, dtype=float).reshape(-1, 1), (1, total))
    stacked = np.vstack(
        [
            np.hstack([x for x, _, _ in points]),
            np.hstack([u for _, u, _ in points]),
            np.concatenate([times for _, _, times in points]).reshape(1, -1),
            parameters,
        ]
    )
    rows = columns_of(functions.packed_function(), stacked)
    sizes = np.cumsum([functions.function.numel_out(k) for k in range(3)])
    found, start = [], 0
    for count in counts:
        columns = rows[:, start : start + count]
        found.append(
            PointValues(columns[: sizes[0]], columns[sizes[0] : sizes[1]], columns[sizes[1] :])
        )
        start += count
    return found
