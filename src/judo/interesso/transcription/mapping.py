"""The transcribed NLP and its inverse: where each phase lives in the NLP vector, and how
NLP vectors map back to trajectories, statics and the objective (all unscaled).

>>> from judo.interesso.transcription.mapping import NLP
>>> from judo.interface.problem import Problem
>>> from judo.interface.sets import EqualTo
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.transcription.transcribe import transcribe
>>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0), EqualTo(2))
>>> x = problem.add_variable("x", 0); problem.add_dynamics(x, -x)
>>> nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
>>> isinstance(nlp, NLP), inverse.phases[0].x_slice
(True, slice(0, 7, None))
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import casadi
import numpy as np

from judo.interesso.compilation.compile import PhaseFunctions
from judo.interesso.mesh import Mesh
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.rows import ConstraintRows, RowBlock
from judo.interface.problem import ObjectiveSense

if TYPE_CHECKING:
    from judo.interesso.transcription.node_inputs import NodeCall

__all__ = ["NLP", "PhaseMap", "Transcription"]


@dataclass
class NLP:
    """A nonlinear program ``min f(z) s.t. lbg <= g(z) <= ubg, lbz <= z <= ubz`` in CasADi MX.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z", 2); bounds = -np.ones(2), np.ones(2), np.zeros(1), np.zeros(1)
    >>> nlp = NLP(z, casadi.sumsqr(z), z[0] - z[1], *bounds, z0=np.zeros(2))
    >>> nlp.z.numel(), nlp.g.numel()
    (2, 1)
    """

    z: casadi.MX
    f: casadi.MX
    g: casadi.MX
    lbz: np.ndarray
    ubz: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    z0: np.ndarray
    user_objective: casadi.MX | None = None  # the user's objective (signed), when f differs
    sense_sign: float = 1.0  # -1 for a maximisation: user_objective is the negated objective
    # g split as (L, N) with g = L + N and L linear in z: the Jacobian of g is then that of
    # N plus the constant one of L, which is cheaper (fewer colours) than CasADi's of g.
    linear: tuple[casadi.MX, casadi.MX] | None = None
    # z's symbols in order, each with whether it is local (node or interval values, coupled
    # to their neighbours only) or global (the free times, statics and mesh boundaries, which
    # can couple every node): the Hessian is taken in blocks, so that a global variable's
    # dense row does not make its colouring quadratic.
    blocks: list[tuple[casadi.MX, bool]] | None = None
    # Multipliers to start from (a dual warm start), of z's bounds and of g, or None.
    lam_z0: np.ndarray | None = None
    lam_g0: np.ndarray | None = None
    # The linear rows (linear[0], the same object) with their constant Jacobian, when the
    # transcription wrote it down (judo.interesso.transcription.linear); else CasADi's.
    linear_jacobian: tuple[casadi.MX, casadi.DM] | None = None
    # The model functions' calls over the nodes, for derivatives from per-node blocks
    # (judo.interesso.solvers.node_derivatives); None where not recorded.
    node_calls: list[NodeCall] | None = None


@dataclass
class _Bounds:
    """Lower bounds, upper bounds and guesses of a block of the NLP vector, being filled in."""

    lower: list[np.ndarray] = field(default_factory=list)
    upper: list[np.ndarray] = field(default_factory=list)
    start: list[np.ndarray] = field(default_factory=list)

    def add(self, lower: np.ndarray, upper: np.ndarray, start: np.ndarray | None = None) -> None:
        self.lower.append(np.ravel(lower, order="F"))
        self.upper.append(np.ravel(upper, order="F"))
        if start is not None:
            self.start.append(np.ravel(start, order="F"))

    def arrays(self) -> tuple[np.ndarray, ...]:
        parts = [self.lower, self.upper] + ([self.start] if self.start else [])
        return tuple(np.concatenate(p) if p else np.zeros(0) for p in parts)


@dataclass
class PhaseMap:
    """Where one phase lives in the NLP vector, and how to read it back (all unscaled).

    >>> from judo.interface.sets import EqualTo
    >>> from judo.interesso.transcription.transcribe import Mesh, Problem, transcribe
    >>> problem = Problem()
    >>> _ = problem.add_phase("t", EqualTo(0), EqualTo(2)); x = problem.add_variable("x", 0)
    >>> problem.add_dynamics(x, -x); nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
    >>> inverse.phases[0].states, inverse.phases[0].x_slice
    ([0], slice(0, 7, None))
    """

    grid: Grid
    states: list[int]
    controls: list[int]
    x_slice: slice
    u_slice: slice
    x_scale: np.ndarray
    u_scale: np.ndarray
    t0: float | int  # a value when fixed, else the NLP index of the (scaled) variable
    tf: float | int
    t0_free: bool
    tf_free: bool
    t_scale: tuple[float, float]
    functions: PhaseFunctions | None = None
    defect_rows: slice = field(default_factory=lambda: slice(0, 0))
    method_variables: slice = field(default_factory=lambda: slice(0, 0))  # e.g. residuals
    knots: slice = field(default_factory=lambda: slice(0, 0))  # the mesh's free boundaries
    floor: float = 0.0  # the least duration beyond the time bounds' own (see duration_floor)

    def solved_mesh(self, z: np.ndarray) -> Mesh:
        """The phase's mesh with its free boundaries where the NLP point ``z`` put them."""
        mesh = self.grid.mesh
        if self.knots.stop == self.knots.start:
            return mesh
        return mesh.moved(dict(zip(mesh.free, np.asarray(z[self.knots], dtype=float))))

    def times(self, z: np.ndarray) -> tuple[float, float]:
        """The phase's initial and final times at the NLP point ``z``.

        >>> from judo.interface.sets import EqualTo, LessThan
        >>> from judo.interesso.transcription.transcribe import Mesh, Problem, transcribe
        >>> problem = Problem()
        >>> _ = problem.add_phase("t", EqualTo(0), LessThan(5)); x = problem.add_variable("x", 0)
        >>> problem.add_dynamics(x, -x); nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
        >>> inverse.phases[0].times(nlp.z0)  # the free final time starts inside its bound
        (0.0, 4.5)
        """
        t0 = z[int(self.t0)] * self.t_scale[0] if self.t0_free else float(self.t0)
        tf = z[int(self.tf)] * self.t_scale[1] if self.tf_free else float(self.tf)
        return float(t0), float(tf)

    def state_values(self, z: np.ndarray) -> np.ndarray:
        """The state node values (states x nodes) at ``z``.

        >>> from judo.interface.sets import EqualTo
        >>> from judo.interesso.transcription.transcribe import Mesh, Problem, transcribe
        >>> problem = Problem()
        >>> _ = problem.add_phase("t", EqualTo(0), EqualTo(2)); x = problem.add_variable("x", 0)
        >>> problem.add_dynamics(x, -x); nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
        >>> inverse.phases[0].state_values(nlp.z0).shape  # one state on 7 nodes
        (1, 7)
        """
        nodes = self.grid.state_count
        return z[self.x_slice].reshape((len(self.states), nodes), order="F") * self.x_scale[:, None]

    def control_values(self, z: np.ndarray) -> np.ndarray:
        """The control node values (controls x collocation nodes) at ``z``.

        >>> from judo.interface.sets import EqualTo
        >>> from judo.interesso.transcription.transcribe import Mesh, Problem, transcribe
        >>> problem = Problem()
        >>> _ = problem.add_phase("t", EqualTo(0), EqualTo(2)); _ = problem.add_variable("u", 0)
        >>> nlp, inverse = transcribe(problem, [Mesh.uniform(2, 3)])
        >>> inverse.phases[0].control_values(nlp.z0).shape  # one control on 6 collocation nodes
        (1, 6)
        """
        nodes = self.grid.collocation_count
        return (
            z[self.u_slice].reshape((len(self.controls), nodes), order="F") * self.u_scale[:, None]
        )


@dataclass
class Transcription:
    """The inverse of the transcription: how NLP vectors map back to the problem.

    >>> import numpy as np
    >>> from judo.interesso.transcription.mapping import Transcription
    >>> from judo.interface import ObjectiveSense
    >>> inverse = Transcription([], [4], slice(0, 1), np.array([10.0]), ObjectiveSense.MAX)
    >>> inverse.static_values(np.array([0.5])), inverse.objective(-2.0)
    ({4: 5.0}, 2.0)
    """

    phases: list[PhaseMap]
    statics: list[int]
    static_slice: slice
    static_scale: np.ndarray
    sense: ObjectiveSense
    rows: list[RowBlock] = field(default_factory=list)  # what each constraint row is
    columns: list[RowBlock] = field(default_factory=list)  # what each variable is
    # The rows each user constraint's dual is read from, by Constraint.key (a boundary
    # constraint's row; a path constraint's rows at the collocation nodes; none for a bound
    # of a state's end node, which is a variable bound).
    constraint_rows: dict[int, ConstraintRows] = field(default_factory=dict)
    integrals: list = field(default_factory=list)  # the problem's Integral nodes, in NLP order
    boundary_positions: list[int] = field(default_factory=list)
    # What makes integral_slopes when it is first read, and what it made.
    _slopes_maker: Callable[[], casadi.Function] | None = field(default=None, repr=False)
    _slopes: casadi.Function | None = field(default=None, repr=False)
    # What makes objective_of_integrals when it is first read, and what it made.
    _objective_maker: Callable[[], casadi.Function] | None = field(default=None, repr=False)
    _objective: casadi.Function | None = field(default=None, repr=False)

    @property
    def objective_of_integrals(self) -> casadi.Function | None:
        """``(each column block, I) ->`` the user's objective with the integrals I given;
        made when first read (None if unknown).

        >>> import casadi
        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense
        >>> inverse = Transcription([], [], slice(0, 0), np.ones(0), ObjectiveSense.MIN)
        >>> I = casadi.MX.sym("I"); inverse.make_objective_of_integrals(
        ...     lambda: casadi.Function("o", [I], [2 * I]))
        >>> float(inverse.objective_of_integrals(1.5))
        3.0
        """
        if self._objective is None and self._objective_maker is not None:
            self._objective, self._objective_maker = self._objective_maker(), None
        return self._objective

    def make_objective_of_integrals(self, maker: Callable[[], casadi.Function]) -> None:
        """Give what makes :attr:`objective_of_integrals` when it is first read (see its
        example)."""
        self._objective_maker, self._objective = maker, None

    @property
    def integral_slopes(self) -> casadi.Function | None:
        """``(each column block, I) ->`` the slopes in the integrals I of the objective as
        minimised and of each boundary constraint (of ``problem.constraints`` at
        ``boundary_positions``, in that order); made when first read (None if unknown).

        >>> import casadi
        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense
        >>> inverse = Transcription([], [], slice(0, 0), np.ones(0), ObjectiveSense.MIN)
        >>> inverse.integral_slopes is None
        True
        >>> I = casadi.MX.sym("I"); inverse.make_integral_slopes(
        ...     lambda: casadi.Function("s", [I], [casadi.jacobian(3 * I, I)]))
        >>> float(inverse.integral_slopes(1.0))
        3.0
        """
        if self._slopes is None and self._slopes_maker is not None:
            self._slopes, self._slopes_maker = self._slopes_maker(), None
        return self._slopes

    def make_integral_slopes(self, maker: Callable[[], casadi.Function]) -> None:
        """Give what makes :attr:`integral_slopes` when it is first read (see its example)."""
        self._slopes_maker, self._slopes = maker, None

    def objective_with(self, z: np.ndarray, values: dict[int, float]) -> float | None:
        """The user's objective at ``z`` with the integrals replaced by ``values`` (by the id
        of each Integral node; the others keep their NLP values), or None if unknown.

        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense
        >>> Transcription([], [], slice(0, 0), np.ones(0), ObjectiveSense.MIN).objective_with(
        ...     np.zeros(0), {}) is None
        True
        """
        if self.objective_of_integrals is None or any(id(n) not in values for n in self.integrals):
            return None
        # The function's inputs are the NLP's variable blocks, the ones ``columns`` records.
        parts = [np.asarray(z[block.start : block.stop], dtype=float) for block in self.columns]
        integrals = np.array([values[id(node)] for node in self.integrals], dtype=float)
        return _scalar_of(self.objective_of_integrals, [*parts, integrals])  # the user's sense

    def spans(self, z: np.ndarray) -> dict[int, tuple[float, float]]:
        """Each phase's initial and final times at ``z``, by phase index.

        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense
        >>> Transcription([], [], slice(0, 0), np.ones(0), ObjectiveSense.MIN).spans(np.ones(0))
        {}
        """
        return {k: phase.times(z) for k, phase in enumerate(self.phases)}

    def static_values(self, z: np.ndarray) -> dict[int, float]:
        """The static variables at ``z``, by variable index.

        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense
        >>> inverse = Transcription([], [4], slice(0, 1), np.array([10.0]), ObjectiveSense.MIN)
        >>> inverse.static_values(np.array([0.5]))  # NLP values are scaled by 10
        {4: 5.0}
        """
        values = z[self.static_slice] * self.static_scale
        return {index: float(v) for index, v in zip(self.statics, values)}

    def parameter_columns(self, problem) -> dict[int, int]:  # noqa: ANN001
        """The NLP column of each parameter of ``problem`` (see ``Problem.parameters``), by
        variable index: the parameters are statics held at their values by their bounds.

        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense, Problem
        >>> problem = Problem(); _ = problem.add_variable("k"); _ = problem.add_parameter("m", 2)
        >>> Transcription([], [0, 1], slice(3, 5), np.ones(2), ObjectiveSense.MIN
        ...               ).parameter_columns(problem)
        {1: 4}
        """
        return {
            index: self.static_slice.start + k
            for k, index in enumerate(self.statics)
            if problem.variables[index].parameter
        }

    def objective(self, f: float) -> float:
        """The user's objective from the NLP's (which minimises).

        >>> import numpy as np
        >>> from judo.interesso.transcription.mapping import Transcription
        >>> from judo.interface import ObjectiveSense
        >>> Transcription([], [], slice(0, 0), np.ones(0), ObjectiveSense.MAX).objective(3.0)
        -3.0
        """
        return -f if self.sense is ObjectiveSense.MAX else f


def _scalar_of(function: casadi.Function, arguments: list[np.ndarray]) -> float:
    """``function``'s first output, a number, at the dense ``arguments``: through CasADi's
    buffers on their memory (converted to DMs, the shuttle's node values cost 0.1 ms a call,
    a tenth of that so), else (a structural zero in or out) by a plain call.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.transcription.mapping import _scalar_of
    >>> x, y = casadi.MX.sym("x", 2), casadi.MX.sym("y")
    >>> _scalar_of(casadi.Function("f", [x, y], [x[0] * y + x[1]]), [np.ones(2), np.full(1, 3.0)])
    4.0
    """
    dense = function.sparsity_out(0).is_dense() and function.numel_out(0) == 1
    if not dense or not all(function.sparsity_in(k).is_dense() for k in range(len(arguments))):
        return float(function(*arguments))
    buffer, evaluate = function.buffer()
    kept = [np.ascontiguousarray(argument, dtype=float) for argument in arguments]
    for k, argument in enumerate(kept):
        buffer.set_arg(k, memoryview(argument))  # type: ignore[call-arg, arg-type]
    out = np.empty(1)
    buffer.set_res(0, memoryview(out))  # type: ignore[call-arg, arg-type]
    evaluate()
    return float(out[0])
