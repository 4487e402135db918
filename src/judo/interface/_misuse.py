"""What the user wrote when an expression was asked for a truth value or a strict comparison.

Python gives an expression no way to know why ``__bool__`` or ``__lt__`` was called: an
``if``, an ``or``, Python's ``min``, ``numpy.where`` and a chained comparison all end there.
The instruction the user's frame is executing, and the source line, tell them apart, so that
the error names what was written and points to what does it in judo. Everything here is best
effort: when the frame cannot be read (no source, another Python), the generic advice stands.

>>> from judo.interface._misuse import advice
>>> print(advice("min", "x"))
Python's min(...) compares `x`, but a judo expression has no value before solving; ...
"""

from __future__ import annotations

import dis
import linecache
import re
import sys
from types import FrameType

__all__ = ["CHAINED", "advice", "no_truth", "no_value", "stacklevel", "strict", "written"]

# A function of this line that compares or tests its arguments, with the name used in messages.
_CALLS = (
    (r"\bnp\.where\s*\(|\bnumpy\.where\s*\(", "where"),
    (r"\bnp\.clip\s*\(|\bnumpy\.clip\s*\(|\.clip\s*\(", "clip"),
    (r"\bnp\.(minimum|fmin|amin|min)\s*\(", "min"),
    (r"\bnp\.(maximum|fmax|amax|max)\s*\(", "max"),
    (r"(?<![\w.])min\s*\(", "min"),
    (r"(?<![\w.])max\s*\(", "max"),
    (r"(?<![\w.])sorted\s*\(|\.sort\s*\(", "sorted"),
    (r"(?<![\w.])bool\s*\(", "bool"),
)
_INTERNAL = ("judo.", "numpy", "_pytest", "pytest")

_SMOOTH_MIN = (
    "use judo.fmin(a, b) and judo.fmax(a, b) (exact, with a kink where a == b), or the smooth "
    "form min(a, b) ~ (a + b - sqrt((a - b)**2 + eps**2)) / 2 (and + for max) with a small eps, "
    "or, to keep an expression below or above a value, a constraint (`a <= b`) or the "
    "variable's bounds"
)
_SMOOTH_IF = (
    "use judo.if_else(condition, a, b) (condition: a comparison with <= or >=), or a smooth "
    "switch a + (b - a) * (1 + tanh(k * s)) / 2, where s > 0 selects b and k is large, or, "
    "to impose the condition, pass it to model.constraint(...) or give the variable bounds"
)


def written() -> str | None:
    """What the first frame outside judo and numpy is doing: ``"if"``, ``"while"``, ``"or"``,
    ``"and"``, ``"not"``, ``"chained"``, ``"compare"`` (a literal ``<`` or ``>``), or the name
    of the function it calls (``"min"``, ``"max"``, ``"where"``, ``"clip"``, ``"sorted"``,
    ``"bool"``); None if it cannot tell.

    >>> from judo.interface._misuse import written
    >>> written() is None or isinstance(written(), str)
    True
    """
    try:
        frame = _user_frame()
        if frame is None:
            return None
        return _classify(frame)
    except Exception:  # noqa: BLE001  (advice only: never let it hide the real error)
        return None


def _user_frame() -> FrameType | None:
    frame: FrameType | None = sys._getframe(1)
    while frame is not None:
        module = frame.f_globals.get("__name__", "") or ""
        if not module.startswith(_INTERNAL) and module != "judo":
            return frame
        frame = frame.f_back
    return None


def _classify(frame: FrameType) -> str | None:
    instructions = list(dis.get_instructions(frame.f_code))
    position = next(
        (k for k, instruction in enumerate(instructions) if instruction.offset == frame.f_lasti),
        None,
    )
    if position is None:
        return None
    name = instructions[position].opname
    before = [instruction.opname for instruction in instructions[max(0, position - 4) : position]]
    line = linecache.getline(frame.f_code.co_filename, frame.f_lineno)
    if name.startswith(("CALL", "PRECALL", "COMPARE_OP")):
        # A literal comparison on a line of np.where(...) or if is still what it is part of.
        for pattern, label in _CALLS:
            if re.search(pattern, line) and (label != "bool" or name != "COMPARE_OP"):
                return label
        if name != "COMPARE_OP":
            return None
        return "if" if re.match(r"\s*(if|elif|while)\b", line) else "compare"
    if name == "UNARY_NOT":
        return "not"
    if "JUMP" in name:
        if before and before[-1] == "COMPARE_OP" and "SWAP" in before:
            return "chained"
        if "TRUE" in name and "OR_POP" in name:
            return "or"
        if "FALSE" in name and "OR_POP" in name:
            return "and"
        stripped = line.strip()
        if stripped.startswith("while "):
            return "while"
        if re.search(r"\bor\b", line) and not stripped.startswith(("if ", "elif ")):
            return "or"
        if re.search(r"\band\b", line) and not stripped.startswith(("if ", "elif ")):
            return "and"
        return "if"
    return None


def advice(what: str | None, expression: str) -> str | None:
    """The message for ``what`` (from :func:`written`) done to the expression ``expression``,
    or None for no specific advice.

    >>> from judo.interface._misuse import advice
    >>> advice("if", "x >= 0").startswith("`if` cannot test `x >= 0`")
    True
    """
    unknown = "a judo expression has no value before solving"
    if what in ("min", "max"):
        return f"Python's {what}(...) compares `{expression}`, but {unknown}; " + _SMOOTH_MIN
    if what in ("minimum", "fmin", "maximum", "fmax"):
        return f"numpy.{what}(...) compares `{expression}`, but {unknown}; " + _SMOOTH_MIN
    if what == "clip":
        return (
            f"numpy.clip(...) compares `{expression}` with its limits, but {unknown}; to keep a "
            "variable within limits give it bounds (model.variable(..., lower=, upper=)) or "
            "constraints; " + _SMOOTH_MIN
        )
    if what == "where":
        return f"numpy.where(...) cannot test `{expression}`: {unknown}; " + _SMOOTH_IF
    if what == "sorted":
        return f"sorting compares `{expression}`, but {unknown}; sort the values after solving"
    if what in ("if", "while", "or", "and", "not"):
        return f"`{what}` cannot test `{expression}`: {unknown}; " + _SMOOTH_IF
    return None


def stacklevel() -> int:
    """The ``stacklevel`` of a warning raised here that points at the user's line: the first
    frame outside judo, counted from the caller of this function.

    >>> from judo.interface._misuse import stacklevel
    >>> stacklevel() >= 1
    True
    """
    level = 1
    frame: FrameType | None = sys._getframe(1)
    while frame is not None and (frame.f_globals.get("__name__", "") or "").startswith("judo"):
        level += 1
        frame = frame.f_back
    return level


def strict(relation: str, instead: str) -> str:
    """The message for a strict comparison ``relation`` (``x > 0``), with ``instead`` the
    comparison judo takes, and the advice for what it was part of (``min``, ``if``, ...).

    >>> from judo.interface._misuse import strict
    >>> strict("x > 0", ">=").startswith("strict inequality `x > 0`")
    True
    """
    specific = advice(written(), relation)
    if specific and not specific.startswith("`if`"):
        return specific  # min(...), max(...), np.where(...): the comparison is not the user's
    text = (
        f"strict inequality `{relation}` cannot be a judo constraint (an optimisation problem "
        f"cannot require a strict inequality); use `{instead}` instead."
    )
    if specific:
        return f"{text} {specific}"
    return (
        f"{text} An expression has no value before solving, so `if` cannot test it: to bound "
        "it, use variable bounds or model.constraint(...)"
    )


CHAINED = (
    "a chained comparison like `0 <= x <= 1` cannot be a judo constraint (Python evaluates "
    "it as `0 <= x and x <= 1`); use variable bounds, model.variable(..., lower=0, upper=1), "
    "or two constraints, model.constraint(x >= 0) and model.constraint(x <= 1)"
)


def no_truth(expression: str) -> str:
    """Why a judo expression has no truth value (where no more specific advice applies).

    >>> from judo.interface._misuse import no_truth
    >>> no_truth("x")[:44]
    'the truth value of the judo expression `x` i'
    """
    return (
        f"the truth value of the judo expression `{expression}` is not defined: an expression "
        "has no value until the model is solved. To constrain it, pass the comparison "
        "to model.constraint(...)"
    )


def no_value(expression: str) -> str:
    """Why a judo expression has no float value before solving.

    >>> from judo.interface._misuse import no_value
    >>> no_value("x")[:45]
    'the judo expression `x` has no numeric value '
    """
    return (
        f"the judo expression `{expression}` has no numeric value before solving; use judo's "
        "functions (judo.sin, judo.exp, ...) instead of math's, and read values after "
        "optimize() with dyn_value(model, expr)"
    )
