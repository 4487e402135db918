"""The NLP as it is accumulated: blocks of variables and of rows, with their bounds, labels
and keys (the base of the transcription's builder, :mod:`~judo.interesso.transcription.transcribe`).
"""

from __future__ import annotations

from collections import OrderedDict

import casadi
import numpy as np

from judo.interesso.methods.discretisation import Discretisation, PhaseLimits
from judo.interesso.transcription._mx import column
from judo.interesso.transcription.linear import Factors, product_factors
from judo.interesso.transcription.mapping import PhaseMap, _Bounds
from judo.interesso.transcription.node_inputs import NodeCall
from judo.interesso.transcription.rows import ConstraintRows, Label, RowBlock, constraint_label
from judo.interesso.transcription.starts import evaluate_guess, variable_scale
from judo.interface.expressions import Expression
from judo.interface.guesses import linked_time_guesses
from judo.interface.problem import Problem, VariableData


class NLPBlocks:
    """Accumulates NLP variables and constraints as labelled blocks, with their bounds.

    >>> from judo.interface import Problem
    >>> from judo.interesso.methods.collocation import Collocation
    >>> from judo.interesso.transcription.blocks import NLPBlocks
    >>> blocks = NLPBlocks(Problem(), True, Collocation(), None)
    >>> _ = blocks._free_variables("w", 3); blocks.count
    3
    """

    def __init__(
        self,
        problem: Problem,
        scaling: bool,
        method: Discretisation,
        data: object,
    ) -> None:
        self.problem = problem
        self.scaling = scaling
        self.method = method
        self.data = data  # the method's, opaque here
        self.terms: list[casadi.MX] = []
        self.penalties: list[casadi.MX] = []
        # Each phase's model function mapped over its nodes (NodeCall): the derivatives'
        # per-node blocks (judo.interesso.solvers.node_derivatives).
        self.node_calls: list[NodeCall] = []
        self.variables: list[casadi.MX] = []
        self.local: list[bool] = []  # whether each block of variables is local (see _new)
        self.count = 0
        self.bounds = _Bounds()
        self.constraints: list[casadi.MX] = []  # each block of rows less its linear part
        self.linear: dict[int, casadi.MX] = {}  # a block's linear part, by block
        # Each linear part as a product (transcription.linear.product_factors), by block.
        self.linear_factors: dict[int, Factors | None] = {}
        self.constraint_bounds = _Bounds()
        self.rows = 0
        self.maps: list[PhaseMap] = []
        self.static_symbols = casadi.MX()
        self.row_blocks: list[RowBlock] = []
        self.phase_data = linked_time_guesses(problem)  # free times guessed through linkages
        self.columns: list[RowBlock] = []
        self.constraint_rows: dict[int, ConstraintRows] = {}  # by Constraint.key
        # Each variable's guess at an array of times, evaluated once: its scale and its
        # start both read it (see _guess_at).
        self._guesses: dict[tuple[int, int], tuple[np.ndarray, np.ndarray | None]] = {}

    def _keyed(self, positions: list[int], scales: np.ndarray | None = None) -> None:
        """Record the last block of rows as the constraints at ``positions`` (of
        ``problem.constraints``), one row of the block each, by their keys; ``scales``: what
        each row's function is divided by."""
        block, constraints = self.row_blocks[-1], self.problem.constraints
        for row, position in enumerate(positions):
            scale = 1.0 if scales is None else float(scales[row])
            self.constraint_rows[constraints[position].key] = ConstraintRows(block, row, scale)

    def _new(
        self,
        name: str,
        shape: tuple[int, int],
        label: Label | None = None,
        local: bool = False,
    ) -> tuple[casadi.MX, slice]:
        """A block of NLP variables; ``local``: node (or interval) values, each coupled to its
        neighbours only, unlike the times, statics and mesh boundaries (see NLP.blocks)."""
        symbol = casadi.MX.sym(name, shape[0] * shape[1])
        self.variables.append(symbol)
        self.local.append(local)
        block = slice(self.count, self.count + symbol.numel())
        self.count += symbol.numel()
        label = Label((name,)) if label is None else label
        self.columns.append(RowBlock(block.start, block.stop, *label))
        # A column is its own reshape (CasADi's returns it, after 20 to 40 us of dispatch).
        return symbol if shape[1] == 1 else casadi.reshape(symbol, shape[0], shape[1]), block

    def _limits(self, states: list[int], controls: list[int], path: list[int]) -> PhaseLimits:
        """The bounds of a phase's states, controls and path constraints, as arrays."""
        variables, constraints = self.problem.variables, self.problem.constraints

        def pairs(bounds: list[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
            array = np.array(bounds, dtype=float).reshape(-1, 2)
            return array[:, 0], array[:, 1]

        return PhaseLimits(
            pairs([(variables[i].lower, variables[i].upper) for i in states]),
            pairs([(variables[i].lower, variables[i].upper) for i in controls]),
            pairs([constraints[i].set.bounds() for i in path]),
            tuple(constraint_label(constraints[i]) for i in path),
        )

    def _equations(self, states: list[int]) -> tuple[str, ...]:
        """Each state's dynamic equation as text, for messages."""
        variables, dynamics = self.problem.variables, self.problem.dynamics
        return tuple(
            f"the dynamic equation `derivative({variables[i].name}) == {_text(dynamics[i].rhs)}`"
            for i in states
        )

    def _free_variables(self, name: str, count: int) -> casadi.MX:
        """``count`` unbounded NLP variables that start at zero (a method's own variables)."""
        symbol, _ = self._new(name, (count, 1), local=True)
        self.bounds.add(np.full(count, -np.inf), np.full(count, np.inf), np.zeros(count))
        return symbol

    def _constrain(
        self,
        expression: casadi.MX,
        lower: np.ndarray,
        upper: np.ndarray,
        label: Label | None = None,
        linear: casadi.MX | None = None,
    ) -> slice:
        # The rows are expression + linear; a linear part's Jacobian is taken once, as a
        # constant (see NLP.linear).
        if linear is not None:
            self.linear[len(self.constraints)] = column(linear)
            self.linear_factors[len(self.constraints)] = product_factors(linear)
        self.constraints.append(column(expression))
        self.constraint_bounds.add(lower, upper)
        rows = slice(self.rows, self.rows + expression.numel())
        self.rows += expression.numel()
        label = Label(("a constraint of the transcription",)) if label is None else label
        self.row_blocks.append(RowBlock(rows.start, rows.stop, *label))
        return rows

    def _scale(self, index: int, times: np.ndarray | None, span: tuple[float, float]) -> float:
        if not self.scaling:
            return 1.0
        return variable_scale(self.problem.variables[index], times, span, self._guess_at)

    def _guess_at(self, variable: VariableData, times: np.ndarray) -> np.ndarray | None:
        """:func:`evaluate_guess` of ``variable`` at ``times``, once per array of times (kept
        with the array, so that no other array takes its id)."""
        key = (variable.index, id(times))
        kept = self._guesses.get(key)
        if kept is None or kept[0] is not times:
            kept = (times, evaluate_guess(variable, times))
            self._guesses[key] = kept
        return kept[1]


# An expression's text, kept by identity (the expressions are immutable, and each entry keeps
# its expression alive, so that no other object takes its id): the refinement labels the
# same dynamic equations on every mesh, and rendering them was a twentieth of a transcription.
_TEXTS: OrderedDict[int, tuple[Expression, str]] = OrderedDict()
_TEXTS_KEPT = 256


def _text(expression: Expression) -> str:
    """``str(expression)``, made once per expression."""
    kept = _TEXTS.get(id(expression))
    if kept is None or kept[0] is not expression:
        kept = (expression, str(expression))
        _TEXTS[id(expression)] = kept
        while len(_TEXTS) > _TEXTS_KEPT:
            _TEXTS.popitem(last=False)
    return kept[1]
