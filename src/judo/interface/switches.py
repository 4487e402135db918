"""Switches found on a solution: where a control jumps, meets a bound or kinks, and what
holds there (:class:`Switch`, its :class:`SwitchKind` and its typed source).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import TypeAlias

__all__ = [
    "ConstraintSource",
    "KinkSource",
    "Switch",
    "SwitchKind",
    "SwitchSource",
    "VariableSource",
]


class SwitchKind(str, Enum):
    """What happens to a control (or to a path constraint, or a state) at a :class:`Switch`.

    Each member's value is how it prints (``str(kind)``, and in ``"switch ..."`` notes); a
    member equals its value (``SwitchKind.KINK == "kink"``).

    >>> from judo.interface.switches import SwitchKind
    >>> str(SwitchKind.BANG_BANG), SwitchKind("arc entry") is SwitchKind.ARC_ENTRY
    ('bang-bang', True)
    """

    BANG_BANG = "bang-bang"
    """The control jumps from one of its bounds to the other."""

    KINK = "kink"
    """A junction: a bound meets an interior arc (the entry or exit of a singular or
    unconstrained arc) and the control is continuous there, its slope jumps. A path
    constraint's kink is where it becomes active or inactive."""

    JUMP = "jump"
    """A junction at which the control jumps from a bound onto an interior arc (or off it):
    reported, never put on the mesh."""

    ARC_JUNCTION = "arc junction"
    """A junction at which the control jumps from a bound onto a state's (or a state
    constraint's) boundary arc, or off it onto a bound: put on the mesh as a free boundary
    with the control pinned at its bound on the bang side."""

    ARC_ENTRY = "arc entry"
    """The first node of a state's (or a state constraint's) arc on its bound: reported, never
    put on the mesh."""

    ARC_EXIT = "arc exit"
    """The last node of a state's (or a state constraint's) arc on its bound: reported, never
    put on the mesh."""

    CROSSING = "crossing"
    """The argument of a kink of the model's functions (``fmax``, ``fmin``, ``abs``, ``sign``
    or an ``if_else`` condition), a function of the states, crosses zero: the dynamics or an
    integrand kinks (or jumps) there in time. Put on the mesh as a free boundary at which the
    argument is held at zero (a :class:`KinkSource`)."""

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return format(str(self.value), spec)


@dataclass(frozen=True)
class VariableSource:
    """The variable a :class:`Switch` was found in: a control (its switches and junctions) or a
    state (its arcs on a bound), by its index in ``Problem.variables``; ``name`` is for
    messages.

    >>> from judo.interface.switches import VariableSource
    >>> print(VariableSource(1, "u"))
    u
    """

    index: int
    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class ConstraintSource:
    """The path constraint a :class:`Switch` was found in (a junction of it), by its key
    (``Constraint.key``); ``name`` is for messages.

    >>> from judo.interface.switches import ConstraintSource
    >>> print(ConstraintSource(3, "c3"))
    constraint c3
    """

    key: int
    name: str

    def __str__(self) -> str:
        return f"constraint {self.name}"


@dataclass(frozen=True)
class KinkSource:
    """The kink a :class:`Switch` of kind ``"crossing"`` was found at: the argument of a kink
    of the model's functions, by its position among its phase's (see
    :func:`judo.interesso.switching.kinks.kink_arguments`); ``argument`` and ``function`` (the
    argument's and the kinked function's text) are for messages.

    >>> from judo.interface.switches import KinkSource
    >>> print(KinkSource(0, "x", "fmax(x, 0.0)"))
    x in fmax(x, 0.0)
    """

    position: int
    argument: str
    function: str

    def __str__(self) -> str:
        return f"{self.argument} in {self.function}"


SwitchSource: TypeAlias = VariableSource | ConstraintSource | KinkSource
"""What a :class:`Switch` was found in."""


@dataclass(frozen=True)
class Switch:
    """A time at which a control jumps or kinks (or a path constraint or a state meets or
    leaves its bound).

    Attributes:
        time: the estimated switch time (physical).
        source: what it was found in: a :class:`VariableSource` (a control, or a state's arc
            on a bound) or a :class:`ConstraintSource` (a path constraint's junction, found on
            its multiplier: reported, and put on the mesh only as a free boundary; measured:
            on min_fuel_double_integrator, ``up + um <= 1`` has junctions at the switches, and
            their estimates, a little off those of the controls, put extra boundaries beside
            them; on rayleigh_mixed the placement did not meet the tolerance either).
        kind: a :class:`SwitchKind` (a string, ``"bang-bang"``, is read as its member).
        before: the control's value just before (a bound, or the interior arc's).
        after: the control's value just after.
        phase: the phase's index.
        width: the length of the span that held the transition (an error bound on ``time``
            before it is iterated).
        chattering: the interior arc's nodes chatter
            (:func:`judo.interesso.switching.switches.chattering`), which makes the estimate
            unreliable: such a switch is reported, not put on the mesh.
        arc: of an ``"arc junction"``, what is on its bound on the arc's side (a state's
            :class:`VariableSource` or a path constraint's :class:`ConstraintSource`) and
            that bound; else None.

    ``control`` (the source as printed) and ``constraint`` (whether the source is a path
    constraint) are read from ``source``.

    >>> from judo.interface.switches import Switch, SwitchKind, VariableSource
    >>> switch = Switch(1.2247, VariableSource(1, "u"), SwitchKind.BANG_BANG, 1.0, -1.0)
    >>> print(switch)
    u: bang-bang 1 -> -1 at t = 1.2247
    >>> switch.control, switch.constraint
    ('u', False)
    >>> print(Switch(0.51, VariableSource(0, "v"), SwitchKind.ARC_ENTRY, float("nan"), -0.5))
    v: arc entry on its bound -0.5 at t = 0.51
    """

    time: float
    source: SwitchSource
    kind: SwitchKind
    before: float
    after: float
    phase: int = 0
    width: float = math.nan
    chattering: bool = False
    arc: tuple[SwitchSource, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", SwitchKind(self.kind))

    @property
    def control(self) -> str:
        """The source as printed: a variable's name, or ``"constraint NAME"`` (for messages).

        >>> from judo.interface.switches import ConstraintSource, Switch
        >>> Switch(0.5, ConstraintSource(2, "c"), "kink", 0.0, -1.0).control
        'constraint c'
        """
        return str(self.source)

    @property
    def constraint(self) -> bool:
        """Whether the switch is a path constraint's junction.

        >>> from judo.interface.switches import ConstraintSource, Switch
        >>> Switch(0.5, ConstraintSource(2, "c"), "kink", 0.0, -1.0).constraint
        True
        """
        return isinstance(self.source, ConstraintSource)

    def __str__(self) -> str:
        change = f"{self.before:.4g} -> {self.after:.4g}"
        if self.kind in (SwitchKind.ARC_ENTRY, SwitchKind.ARC_EXIT):
            # A state's arc has a value on one side only (its bound): "nan -> -0.5" read as
            # a number that was not one.
            bound = self.after if self.kind is SwitchKind.ARC_ENTRY else self.before
            change = f"on its bound {bound:.4g}"
        elif self.kind is SwitchKind.CROSSING:
            change = "below 0 -> above 0" if self.after > self.before else "above 0 -> below 0"
        text = f"{self.source}: {self.kind} {change} at t = {self.time:.10g}"
        return text + (" (onto a chattering arc: not placed)" if self.chattering else "")
