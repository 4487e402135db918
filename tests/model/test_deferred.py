"""A statement's text is printed only when a message needs it (judo.model._deferred)."""

from __future__ import annotations

import pytest

from judo import DynModel, derivative, final, initial
from judo.interface import text
from judo.interface.errors import ModelError
from judo.interface.testing import MockOptimizer
from judo.model._deferred import Deferred


def test_adding_constraints_prints_no_expression(monkeypatch: pytest.MonkeyPatch) -> None:
    # The checks of a constraint named it in every message they might raise, printing the
    # comparison four times for each constraint (half of a small model's build).
    model = DynModel(MockOptimizer)
    t = model.phase("t")
    x = model.variable("x", defined_on=t, lower=-2.0)
    u = model.variable("u", defined_on=t)
    printed: list[object] = []
    original = text.INSTALLED["text"]
    monkeypatch.setitem(text.INSTALLED, "text", lambda e: printed.append(e) or original(e))
    model.constraint(initial(t) == 0)
    model.constraint(final(t) <= 2)
    model.constraint(derivative(x) == u - x)
    model.constraint(x**2 + u <= 4)
    model.constraint(final(x) == 1)
    assert printed == []


def test_a_message_still_names_the_statement() -> None:
    model = DynModel(MockOptimizer)
    x = model.variable("x", defined_on=model.phase("t"))
    with pytest.raises(ModelError, match=r"constraint `nan \* x <= 1.0`: `nan \* x` holds a NaN"):
        model.constraint(float("nan") * x <= 1)
    with pytest.raises(ModelError, match=r"`derivative\(x\) <= x`: a derivative can only"):
        model.constraint(derivative(x) <= x)


def test_deferred_formats_as_its_text() -> None:
    where = Deferred("constraint `{}`", "x <= 1")
    assert f"{where}!" == "constraint `x <= 1`!" and repr(where) == "'constraint `x <= 1`'"
    assert f"{where:>22}" == "   constraint `x <= 1`"
