"""How a solution moves with a parameter: the derivatives an optimizer may offer beside it.

A :class:`~judo.interface.solution.Solution` may hold ``parameter_duals`` (dJ*/dp for each
parameter, read from the solver's multipliers) and ``sensitivities``, an object of a
:class:`Sensitivities` subclass that computes, on request, the :class:`SolutionDerivative`
of the whole solution with respect to one parameter. This module is data and one abstract
class; the numerics are the optimizer's (Interesso's are in
:mod:`judo.interesso.sensitivity.trajectories`).

>>> from judo.interface.sensitivity import SolutionDerivative
>>> derivative = SolutionDerivative(parameter=2, static_values={0: 0.5})
>>> derivative.static_values[0], derivative.phase_final
(0.5, [])
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

from judo.interface.trajectory import Trajectory

__all__ = ["Sensitivities", "SolutionDerivative"]


@dataclass
class SolutionDerivative:
    """The derivative of a solution with respect to one parameter (by variable index).

    Attributes:
        parameter: the parameter's variable index.
        trajectories: by dynamic variable index, ``dx*(t)/dp`` at a fixed time ``t``, on the
            solution's phase span.
        initial, final: by dynamic variable index, the derivative of the variable's value at
            its phase's initial (final) time, which moves with that time when it is free:
            ``d x*(t_f*)/dp``.
        static_values: by static variable index, ``ds*/dp``.
        phase_initial, phase_final: by phase, the derivatives of its initial and final times.

    >>> from judo.interface.sensitivity import SolutionDerivative
    >>> SolutionDerivative(parameter=0, phase_final=[2.0]).phase_final[0]
    2.0
    """

    parameter: int
    trajectories: dict[int, Trajectory] = field(default_factory=dict)
    initial: dict[int, float] = field(default_factory=dict)
    final: dict[int, float] = field(default_factory=dict)
    static_values: dict[int, float] = field(default_factory=dict)
    phase_initial: list[float] = field(default_factory=list)
    phase_final: list[float] = field(default_factory=list)


class Sensitivities(ABC):
    """What an optimizer attaches to a solution to differentiate it with respect to its
    parameters, without solving again.

    >>> from judo.interface.sensitivity import Sensitivities, SolutionDerivative
    >>> class Constant(Sensitivities):
    ...     def derivative(self, parameter):
    ...         return SolutionDerivative(parameter)
    >>> Constant().derivative(3).parameter
    3
    """

    @abstractmethod
    def derivative(self, parameter: int) -> SolutionDerivative:
        """The solution's derivative with respect to the parameter of variable index
        ``parameter``; raises :class:`~judo.interface.errors.UnsupportedError` when it is
        not defined there (say why)."""
