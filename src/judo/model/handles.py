"""The handles a model gives its user: phases, variables, named expressions and constraints.

Each handle is an expression node of :mod:`judo.interface.expressions` that also knows the
model it belongs to, so that judo can tell when an object of one model is used in another,
and so that ``phase_final(t)`` can find its model.

>>> from judo import DynModel
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> x = model.variable("x", defined_on=t)
>>> x.model is model, x.phase_handle is t
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from judo.interface.errors import ModelError, VariableNotOwned
from judo.interface.expressions import Expression, NamedRef, PhaseTime, VariableRef, walk

__all__ = ["Phase", "Variable", "NamedExpression", "ConstraintRef", "check_owned", "owned_phase"]

# A handle's model is the DynModel that made it. It is typed Any because the handles sit below
# the model: dynmodel.py imports this module, not the other way round.
_Model = Any


class Phase(PhaseTime):
    """A phase of a model, which is also its independent variable inside expressions.

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> t = DynModel(MockOptimizer).phase("t")
    >>> print(2 * t)
    2.0 * t
    """

    __slots__ = ("model",)

    def __init__(self, index: int, name: str, model: _Model) -> None:
        super().__init__(index, name)
        self.model = model


class Variable(VariableRef):
    """A variable of a model: dynamic (on a phase) or static.

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> p = DynModel(MockOptimizer).variable("p", lower=0)
    >>> p.is_dynamic
    False
    """

    __slots__ = ("model",)

    def __init__(self, index: int, name: str, phase: int | None, model: _Model) -> None:
        super().__init__(index, name, phase)
        self.model = model

    @property
    def phase_handle(self) -> Phase | None:
        """The phase this variable is defined on, or None for a static variable.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); t = model.phase("t")
        >>> model.variable("x", defined_on=t).phase_handle is t, model.variable("p").phase_handle
        (True, None)
        """
        return None if self.phase is None else self.model.phases()[self.phase]


class NamedExpression(NamedRef):
    """A named expression of a model (``model.expression("r", R_e + h)``).

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer)
    >>> h = model.variable("h", defined_on=model.phase("t"))
    >>> r = model.expression("r", 1.0 + h)
    >>> print(r, "=", r.expression)
    r = 1.0 + h
    """

    __slots__ = ("model",)

    def __init__(self, index: int, name: str, expression: Expression, model: _Model) -> None:
        super().__init__(index, name, expression)
        self.model = model


@dataclass(frozen=True)
class ConstraintRef:
    """A constraint added to a model: its name, its kind (``"path"``, ``"boundary"``,
    ``"dynamics"`` or ``"time"``), the model it belongs to and its identity in that model.

    Two references are equal only if they are the same constraint of the same model, so a
    dual or a deletion cannot reach a constraint of another model, nor another constraint of
    the same name (the model keeps the names of its constraints unique).

    >>> from judo import DynModel, final
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer)
    >>> x = model.variable("x", defined_on=model.phase("t"))
    >>> target = model.constraint(final(x) == 1, name="target")
    >>> target, target.model is model
    (ConstraintRef(name='target', kind='boundary'), True)
    """

    name: str
    kind: str
    model: _Model = field(default=None, repr=False)
    key: int = field(default=-1, repr=False)


def check_owned(expression: Expression, model: _Model, where: object) -> None:
    """Raise :class:`VariableNotOwned` if ``expression`` uses an object of another model.

    >>> from judo.model.handles import check_owned
    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> a, b = DynModel(MockOptimizer), DynModel(MockOptimizer)
    >>> check_owned(a.variable("p") + 1, b, "the objective")
    Traceback (most recent call last):
    ...
    judo.interface.errors.VariableNotOwned: the objective uses `p`, which belongs to another ...
    """
    for node in walk(expression):
        owner = getattr(node, "model", None)
        if isinstance(node, (Phase, Variable, NamedExpression)):
            if owner is not model:
                raise VariableNotOwned(
                    f"{where} uses `{node.name}`, which belongs to another model; create it "
                    "with this model's .variable(...) / .phase(...) / .expression(...)"
                )
        elif isinstance(node, (VariableRef, PhaseTime, NamedRef)):
            raise VariableNotOwned(
                f"{where} uses `{node.name}`, which was not created by a judo model; create it "
                "with model.variable(...) / model.phase(...) / model.expression(...)"
            )


def owned_phase(phase: object, model: _Model, where: str) -> Phase:
    """``phase`` itself if it is a phase of ``model``; else a :class:`ModelError` naming ``where``.

    >>> from judo.model.handles import owned_phase
    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer)
    >>> owned_phase(model.phase("t"), model, "phase_final").name
    't'
    >>> owned_phase("t", model, "phase_final")
    Traceback (most recent call last):
    ...
    judo.interface.errors.ModelError: phase_final('t'): expected a phase of this model ...
    """
    if isinstance(phase, Phase) and phase.model is model:
        return phase
    raise ModelError(f"{where}({phase!r}): expected a phase of this model (model.phase(...))")
