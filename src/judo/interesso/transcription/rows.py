"""Names for the rows and variables of a transcribed NLP, so that solver results can be read
back as the user's constraints at times: "constraint c at t = 0.35 violated by 2e-3".

Each block of rows (or of variables) comes from one matrix of ``names x columns``, flattened
column by column as CasADi's ``vec`` does; a column may belong to a node with a normalised
time tau in [0, 1] of a phase.

>>> import numpy as np

from judo.interface.problem import Constraint
>>> from judo.interesso.transcription.rows import RowBlock
>>> block = RowBlock(10, 16, ("the dynamics of x", "the dynamics of v"), np.array([0, 0.5, 1]), 0)
>>> block.locate(13, {0: (0.0, 2.0)})
('the dynamics of v', 1.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from judo.interface.problem import Constraint

__all__ = ["ConstraintRows", "Label", "RowBlock", "Violation", "constraint_label", "locate"]


@dataclass(frozen=True)
class RowBlock:
    """Rows ``start:stop`` of the NLP, a ``len(names) x columns`` matrix flattened by columns.

    ``taus`` gives each column's normalised time (None for rows without a time) in phase
    ``phase``; ``scaled`` says the values are divided by the scale of their variable.
    """

    start: int
    stop: int
    names: tuple[str, ...]
    taus: np.ndarray | None = None
    phase: int | None = None
    scaled: bool = False

    def locate(self, index: int, spans: dict[int, tuple[float, float]]) -> tuple[str, float | None]:
        """The name and time (None if it has none) of the NLP row ``index`` of this block.

        >>> from judo.interesso.transcription.rows import RowBlock
        >>> RowBlock(0, 2, ("c",)).locate(1, {})
        ('c', None)
        """
        offset = index - self.start
        name = self.names[offset % len(self.names)]
        if self.taus is None or self.phase is None:
            return name, None
        column = min(offset // len(self.names), self.taus.size - 1)
        t0, tf = spans[self.phase]
        return name, float(t0 + (tf - t0) * self.taus[column])


@dataclass(frozen=True)
class ConstraintRows:
    """Where one of the user's constraints is in the NLP: row ``row`` of ``block``'s names, in
    each of its columns (a boundary constraint's one row, a path constraint's rows at the
    nodes). The transcription gives these by the constraint's key (``Constraint.key``), so
    that the solver's multipliers are read back by identity, not by the label of the row.

    >>> from judo.interesso.transcription.rows import ConstraintRows, RowBlock
    >>> rows = ConstraintRows(RowBlock(10, 16, ("constraint a", "constraint b")), 1)
    >>> list(range(16)[rows.indices()])
    [11, 13, 15]
    """

    block: RowBlock
    row: int
    scale: float = 1.0  # the row is the constraint's function divided by this

    def indices(self) -> slice:
        """The constraint's rows of the NLP (a strided slice of the block's)."""
        return slice(self.block.start + self.row, self.block.stop, len(self.block.names))


@dataclass(frozen=True)
class Violation:
    """How much one row of the NLP misses its bounds, named after the user's constraint.

    >>> from judo.interesso.transcription.rows import Violation
    >>> print(Violation("constraint c: `x <= 1`", 0.35, 2e-3))
    constraint c: `x <= 1` at t = 0.35 violated by 0.002
    """

    name: str
    time: float | None
    amount: float
    scaled: bool = False

    def __str__(self) -> str:
        where = "" if self.time is None else f" at t = {self.time:.6g}"
        units = " (in scaled units)" if self.scaled else ""
        return f"{self.name}{where} violated by {self.amount:.3g}{units}"


def locate(blocks: list[RowBlock], index: int) -> RowBlock | None:
    """The block that holds row ``index``, or None.

    >>> from judo.interesso.transcription.rows import RowBlock, locate
    >>> locate([RowBlock(0, 3, ("a",)), RowBlock(3, 5, ("b",))], 4).names
    ('b',)
    """
    for block in blocks:
        if block.start <= index < block.stop:
            return block
    return None


class Label(NamedTuple):
    """What a block of rows is, before its place in the NLP is known (see :class:`RowBlock`).

    >>> from judo.interesso.transcription.rows import Label
    >>> Label(("c",)).names
    ('c',)
    """

    names: tuple[str, ...]
    taus: np.ndarray | None = None
    phase: int | None = None
    scaled: bool = False


def constraint_label(constraint: Constraint) -> str:
    """How a constraint is named in messages: ``constraint c3: `x <= 1.0``` (for messages
    only: its rows are found by its key, ``Transcription.constraint_rows``).

    >>> from judo.interesso.transcription.rows import constraint_label
    >>> from judo.interface import Constraint, ConstraintKind
    >>> from judo.interface.expressions import Constant
    >>> from judo.interface.sets import LessThan
    >>> constraint_label(Constraint(Constant(1.0), LessThan(2.0), ConstraintKind.PATH, 0, "c3"))
    'constraint c3: `1.0 <= 2`'
    """
    return f"constraint {constraint.name}: `{constraint.function} {constraint.set}`"
