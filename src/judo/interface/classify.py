"""Where an expression lives: along one phase (a path expression), at boundaries, or nowhere.

This module sits below both :mod:`judo.interface.expressions` (whose ``.at()`` asks it) and
:mod:`judo.interface.problem` (whose constraints are of a :class:`ConstraintKind`). It names no
node class: each node type says where it lives by its class attribute ``_place``:
``"phase"`` (a variable or phase time, on a phase if its ``phase`` is not None),
``"boundary"`` (``initial``, ``final``, ``integral``, ``.at()``: a number), ``"derivative"``
(only on the left of a dynamic equation), or ``""`` (anything else: read its children).

>>> from judo.interface.classify import ConstraintKind, classify
>>> from judo.interface.expressions import Final, VariableRef
>>> x = VariableRef(0, "x", phase=0)
>>> classify(x + 1)
(<ConstraintKind.PATH: 'path'>, 0)
>>> classify(Final(x, 0)) == (ConstraintKind.BOUNDARY, None)
True
"""

from __future__ import annotations

from enum import Enum
from typing import Any

from judo.interface.errors import ModelError

__all__ = ["ConstraintKind", "at_phase", "classify"]


class ConstraintKind(Enum):
    """Where a constraint holds: along a phase (path) or at phase boundaries.

    >>> from judo.interface import ConstraintKind
    >>> ConstraintKind("path") is ConstraintKind.PATH
    True
    """

    PATH = "path"
    BOUNDARY = "boundary"


def classify(expression: Any) -> tuple[ConstraintKind | None, int | None]:
    """Say where an expression lives: along one phase (path), at boundaries, or nowhere.

    Returns ``(kind, phase)``: ``(PATH, p)`` for a dynamic expression of phase p,
    ``(BOUNDARY, None)`` for one built of ``initial``, ``final``, ``integral`` and static
    variables, and ``(None, None)`` for one of constants and static variables only.
    Raises :class:`ModelError` for an expression mixing the two, or dynamic terms of two phases.

    >>> from judo.interface import Final, VariableRef, classify
    >>> x = VariableRef(0, "x", phase=0)
    >>> classify(x + 1)
    (<ConstraintKind.PATH: 'path'>, 0)
    >>> classify(Final(x, 0))
    (<ConstraintKind.BOUNDARY: 'boundary'>, None)
    """
    path_terms: dict[int, Any] = {}
    boundary_term: Any = None
    stack = [expression]
    seen: set[int] = set()
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        place = getattr(node, "_place", "")
        if place == "boundary":
            if boundary_term is None:
                boundary_term = node
            continue  # the operand was checked when the boundary operator was built
        if place == "derivative":
            raise ModelError(
                f"{node} may only appear alone on the left of a dynamic equation "
                f"`derivative({node.variable.name}) == f`"
            )
        if place == "phase" and node.phase is not None:
            path_terms.setdefault(node.phase, node)
        stack.extend(reversed(node.children()))  # left to right, so messages read in order
    return _kind(expression, path_terms, boundary_term)


def _kind(
    expression: Any, path_terms: dict[int, Any], boundary_term: Any
) -> tuple[ConstraintKind | None, int | None]:
    if len(path_terms) > 1:
        names = " and ".join(f"`{term}`" for term in path_terms.values())
        raise ModelError(
            f"`{expression}` mixes {names}, which are defined on different phases; a path "
            "expression lives on one phase. To relate phases, use initial(...) and final(...)"
        )
    if path_terms and boundary_term is not None:
        (path_term,) = path_terms.values()
        raise ModelError(
            f"`{expression}` mixes the path term `{path_term}` (a function of time) with the "
            f"boundary term `{boundary_term}` (a number); write it either along the phase, "
            f"without initial/final/integral, or at a boundary, e.g. with final({path_term}) "
            "in place of the path term"
        )
    if path_terms:
        return ConstraintKind.PATH, next(iter(path_terms))
    if boundary_term is not None:
        return ConstraintKind.BOUNDARY, None
    return None, None


def at_phase(expression: Any, moment: Any) -> int:
    """The phase of ``expression.at(moment)``: ``expression`` must be a path expression, and
    ``moment`` not one (a number, or an expression of the phase's initial and final times).

    >>> from judo.interface.classify import at_phase
    >>> from judo.interface.expressions import Constant, VariableRef
    >>> at_phase(VariableRef(0, "x", phase=1), Constant(2.0))
    1
    """
    kind, phase = classify(expression)
    if kind is not ConstraintKind.PATH or phase is None:
        raise ModelError(
            f"`{expression}`.at(...): `{expression}` is not a dynamic expression (it has the same "
            "value everywhere, or is already a number such as final(x)); .at() takes an "
            "expression of a phase's variables"
        )
    when, _ = classify(moment)
    if when is ConstraintKind.PATH:
        raise ModelError(
            f"`{expression}`.at(`{moment}`): the time must be a number or an expression of the "
            "phase's initial and final times, e.g. initial(t) + 0.5 * (final(t) - "
            "initial(t)); not a function of time"
        )
    return phase
