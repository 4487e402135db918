"""The base of the transcription methods: how the dynamics are imposed on the polynomials.

>>> from judo.interesso.methods import Collocation, IntegratedResiduals
>>> isinstance(Collocation(), Method), isinstance(IntegratedResiduals("bounded"), Method)
(True, True)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import casadi
import numpy as np

if TYPE_CHECKING:
    from judo.interesso.compile import PhaseFunctions
    from judo.interesso.grid import Grid

__all__ = ["CostateNodes", "Method", "PhaseDynamics", "PhaseLimits"]


class PhaseLimits(NamedTuple):
    """A phase's bounds (unscaled): of each state and control, and of each path constraint."""

    state: tuple[np.ndarray, np.ndarray]
    control: tuple[np.ndarray, np.ndarray]
    path: tuple[np.ndarray, np.ndarray]
    path_names: tuple[str, ...] = ()


class CostateNodes(NamedTuple):
    """Costate values (states x nodes) at nodes ``tau`` of normalised time, interval k's
    nodes being ``tau[a:b]`` for ``(a, b) = slices[k]``."""

    tau: np.ndarray
    slices: list[tuple[int, int]]
    values: np.ndarray


@dataclass
class PhaseDynamics:
    """What a method needs of one phase to impose its dynamics (scaled state nodes ``Zx``).

    ``dynamics`` is f at the collocation nodes; ``X`` and ``U`` the unscaled node values;
    ``add_variable(name, count)`` adds ``count`` free NLP variables (starting at zero) and
    returns them; ``limits`` are the bounds a method that evaluates the trajectories between
    the nodes imposes there too.
    """

    grid: Grid
    functions: PhaseFunctions
    Zx: casadi.MX
    X: casadi.MX
    U: casadi.MX
    t0: casadi.MX
    duration: casadi.MX
    statics: casadi.MX
    x_scale: np.ndarray
    dynamics: casadi.MX
    add_variable: Callable[[str, int], casadi.MX] | None = None
    u_scale: np.ndarray | None = None
    limits: PhaseLimits | None = None
    state_names: tuple[str, ...] = ()
    control_names: tuple[str, ...] = ()
    equations: tuple[str, ...] = ()  # each state's dynamic equation, as the user wrote it
    phase: int = 0
    # A method's evaluations, shared by its hooks; "dynamics_rows" holds the NLP rows (a slice)
    # whose multipliers give the costates.
    cache: dict = field(default_factory=dict)


class Method(ABC):
    """A way to impose ``x' = f`` on a phase's polynomials: its constraints and objective terms.

    ``impose`` adds constraints through ``add_constraint(expression, lower, upper)`` and
    returns an objective term (zero for none); ``objective`` combines the user's objective
    with the sum of those terms.
    """

    name: str = "method"

    @abstractmethod
    def impose(self, phase: PhaseDynamics, add_constraint, bounds=None) -> casadi.MX:  # noqa: ANN001
        """Impose the dynamics of one phase; return the phase's objective term."""

    @property
    def prices_objective(self) -> bool:
        """Whether the NLP minimises the user's objective, so that its multipliers are the
        user's costates and duals (not so for a pure feasibility solve)."""
        return True

    def costates(
        self, grid: Grid, multipliers: np.ndarray, x_scale: np.ndarray
    ) -> CostateNodes | None:
        """The costate estimates from the multipliers (states x rows) of the rows this method's
        ``impose`` stored as ``cache["dynamics_rows"]``, or None if it has none."""
        return None

    def integrals(self, phase: PhaseDynamics) -> casadi.MX | None:
        """The phase's integrals (one row each) by the method's own quadrature, or None for the
        quadrature at the collocation nodes. Call after ``impose``."""
        return None

    def objective(self, user: casadi.MX, terms: casadi.MX) -> casadi.MX:
        """The NLP's objective from the user's (already signed to be minimised) and the terms."""
        return user

    def quadrature_points(self, degree: int) -> int | None:
        """Gauss points per interval of degree n of the method's own quadrature of the
        integrals, or None for the quadrature at the collocation nodes (what ``integrals``
        returning None means); the assessment compares it with a finer rule."""
        return None

    def assessment_points(self, degree: int) -> int:
        """Gauss points in an interval of degree n for the assessment (finer than solving)."""
        return 2 * degree + 3
