"""The base of the transcription methods: how the dynamics are imposed on the polynomials.

>>> from judo.interesso.methods import Collocation, IntegratedResiduals
>>> isinstance(Collocation(), Method), isinstance(IntegratedResiduals("bounded"), Method)
(True, True)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import casadi
import numpy as np

if TYPE_CHECKING:
    from judo.interesso.compile import PhaseFunctions
    from judo.interesso.grid import Grid

__all__ = ["CostateNodes", "Imposed", "Method", "PhaseDynamics", "PhaseLimits"]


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


@dataclass(frozen=True)
class Imposed:
    """What a method imposed on one phase: everything the transcription reads back from it.

    Attributes:
        objective: the phase's term of the NLP objective (``casadi.MX(0.0)`` for none), which
            the method's :meth:`Method.objective` combines with the user's.
        dynamics_rows: the NLP rows (a slice of the constraints) whose multipliers give the
            costates, read by :meth:`Method.costates`; None for the rows the method added.
        integrals: the phase's integrals (one row each, in the order of the phase's
            ``functions.integrals``) by the method's own quadrature, or None for the quadrature
            at the collocation nodes.
        residual_points: the normalised times at which the method evaluates the dynamics
            between the nodes, or None.

    >>> imposed = Imposed(casadi.MX(0.0), dynamics_rows=slice(0, 6))
    >>> imposed.dynamics_rows, imposed.integrals is None
    (slice(0, 6, None), True)
    """

    objective: casadi.MX
    dynamics_rows: slice | None = None
    integrals: casadi.MX | None = None
    residual_points: np.ndarray | None = None


class Method(ABC):
    """A way to impose ``x' = f`` on a phase's polynomials: its constraints and objective terms.

    The contract: :meth:`impose` is called once per phase with the phase's data
    (:class:`PhaseDynamics`) and ``add_constraint(expression, lower, upper, label)``, which adds
    NLP rows and returns their slice; it returns an :class:`Imposed` record, and nothing else
    of the method is kept between calls. :meth:`objective` combines the user's objective with
    the sum of the phases' terms; :meth:`costates` reads the multipliers of the rows named in
    ``Imposed.dynamics_rows``; :meth:`quadrature_points` and :meth:`assessment_points` say
    which Gauss rule the method integrates with and which finer one assesses it.

    A complete method: collocation written out (the defects ``A x = duration B f`` of
    ``Grid.defects``, each state's rows divided by its scale), solved on a problem:

    >>> import casadi
    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> class Defects(Method):
    ...     name = "defects"
    ...     def impose(self, phase, add_constraint, bounds=None):
    ...         A, B = (casadi.DM(matrix) for matrix in phase.grid.defects)
    ...         inverse = casadi.diag(casadi.DM(1.0 / phase.x_scale))
    ...         defects = (casadi.mtimes(phase.Zx, A.T)
    ...                    - phase.duration * inverse @ phase.dynamics @ B.T)
    ...         zeros = np.zeros(defects.numel())
    ...         rows = add_constraint(defects, zeros, zeros)
    ...         return Imposed(casadi.MX(0.0), dynamics_rows=rows)
    >>> dop = DynModel(Optimizer(method=Defects(), tolerance=None))
    >>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
    >>> x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
    >>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == 0)
    >>> _ = dop.constraint(final(x) == 1); dop.objective("min", integral(u**2)); dop.optimize()
    >>> round(dop.objective_value(), 9)  # u = 1
    1.0
    """

    name: str = "method"

    @abstractmethod
    def impose(self, phase: PhaseDynamics, add_constraint, bounds=None) -> Imposed:  # noqa: ANN001
        """Impose the dynamics of one phase; return what was imposed."""

    @property
    def prices_objective(self) -> bool:
        """Whether the NLP minimises the user's objective, so that its multipliers are the
        user's costates and duals (not so for a pure feasibility solve)."""
        return True

    def costates(
        self, grid: Grid, multipliers: np.ndarray, x_scale: np.ndarray
    ) -> CostateNodes | None:
        """The costate estimates from the multipliers (states x rows) of the rows this method's
        ``impose`` named in ``Imposed.dynamics_rows``, or None if it has none."""
        return None

    def objective(self, user: casadi.MX, terms: casadi.MX) -> casadi.MX:
        """The NLP's objective from the user's (already signed to be minimised) and the terms."""
        return user

    def quadrature_points(self, degree: int) -> int | None:
        """Gauss points per interval of degree n of the method's own quadrature of the
        integrals, or None for the quadrature at the collocation nodes (``Imposed.integrals``
        None); the assessment compares it with a finer rule."""
        return None

    def assessment_points(self, degree: int) -> int:
        """Gauss points in an interval of degree n for the assessment (finer than solving)."""
        return 2 * degree + 3
