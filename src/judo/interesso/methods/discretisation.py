"""How a phase becomes NLP rows: the contract the transcription calls (:class:`Discretisation`).

A :class:`~judo.interesso.methods.base.Method` is a discretisation paired with the scheme of
solves it makes on a mesh (:mod:`judo.interesso.methods.scheme`); the transcription sees only
this half, and nothing here names a solve.

>>> from judo.interesso.methods import Collocation, Discretisation
>>> isinstance(Collocation(), Discretisation), Collocation().moves_knots
(True, True)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple, Protocol

import casadi
import numpy as np

if TYPE_CHECKING:
    from judo.interesso.assessment.tolerance import Tolerance
    from judo.interesso.compilation.compile import PhaseFunctions
    from judo.interesso.transcription.grid import Grid
    from judo.interesso.transcription.rows import Label

__all__ = [
    "AddConstraint",
    "CostateNodes",
    "Discretisation",
    "Imposed",
    "PhaseDynamics",
    "PhaseLimits",
]


class AddConstraint(Protocol):
    """How a method adds NLP rows: ``lower <= expression <= upper`` (flattened column-major),
    named by ``label`` in diagnostics; returns the rows' slice of the NLP's constraints.

    ``linear``, if given, is a part of the rows linear in the NLP variables, of the shape of
    ``expression``: the rows are then ``expression + linear``. Its Jacobian is taken once, as
    a constant, which is cheaper where it couples many variables (a differentiation matrix).

    >>> import casadi
    >>> import numpy as np
    >>> rows = []
    >>> def add_constraint(expression, lower, upper, label=None, linear=None):
    ...     rows.append(expression); return slice(0, expression.numel())
    >>> add_constraint(casadi.MX.sym("d", 3), np.zeros(3), np.zeros(3))
    slice(0, 3, None)
    """

    def __call__(
        self,
        expression: casadi.MX,
        lower: np.ndarray,
        upper: np.ndarray,
        label: Label | None = None,
        linear: casadi.MX | None = None,
    ) -> slice: ...


class PhaseLimits(NamedTuple):
    """A phase's bounds (unscaled): of each state and control, and of each path constraint.

    >>> import numpy as np
    >>> from judo.interesso.methods.base import PhaseLimits
    >>> none = (np.zeros(0), np.zeros(0))
    >>> PhaseLimits((np.zeros(1), np.ones(1)), none, none).state[1]
    array([1.])
    """

    state: tuple[np.ndarray, np.ndarray]
    control: tuple[np.ndarray, np.ndarray]
    path: tuple[np.ndarray, np.ndarray]
    path_names: tuple[str, ...] = ()


class CostateNodes(NamedTuple):
    """Costate values (states x nodes) at nodes ``tau`` of normalised time, interval k's
    nodes being ``tau[a:b]`` for ``(a, b) = slices[k]``.

    >>> import numpy as np
    >>> from judo.interesso.methods.base import CostateNodes
    >>> nodes = CostateNodes(np.array([0.25, 0.75]), [(0, 1), (1, 2)], np.array([[1.0, 2.0]]))
    >>> nodes.values[0, slice(*nodes.slices[1])]
    array([2.])
    """

    tau: np.ndarray
    slices: list[tuple[int, int]]
    values: np.ndarray


@dataclass(frozen=True, kw_only=True)
class PhaseDynamics:
    """What a method needs of one phase to impose its dynamics (scaled state nodes ``Zx``).

    ``dynamics`` is f at the collocation nodes; ``X`` and ``U`` the unscaled node values;
    ``add_variable(name, count)`` adds ``count`` free NLP variables (starting at zero) and
    returns them; ``limits`` are the bounds a method that evaluates the trajectories between
    the nodes imposes there too. The transcription builds one per phase, by keyword, and
    passes it to :meth:`Method.impose` (the class's example shows a method reading it).

    >>> from judo.interesso.methods.base import PhaseDynamics
    >>> "x_scale" in PhaseDynamics.__dataclass_fields__
    True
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
        penalty: a term added to the NLP objective as it is, after :meth:`Method.objective`
            (a wrapper's regularisation, :class:`~judo.interesso.switching.smoothing.Smoothed`), or
            None.

    >>> import casadi
    >>> from judo.interesso.methods.base import Imposed
    >>> imposed = Imposed(casadi.MX(0.0), dynamics_rows=slice(0, 6))
    >>> imposed.dynamics_rows, imposed.integrals is None
    (slice(0, 6, None), True)
    """

    objective: casadi.MX
    dynamics_rows: slice | None = None
    integrals: casadi.MX | None = None
    residual_points: np.ndarray | None = None
    penalty: casadi.MX | None = None


class Discretisation(ABC):
    """How ``x' = f`` is imposed on a phase's polynomials: the NLP rows and objective terms.

    This is the half of a :class:`~judo.interesso.methods.base.Method` that the transcription
    calls; the other half, the solves it makes on a mesh, is its
    :class:`~judo.interesso.methods.scheme.Scheme`. To implement a new one (after scipy's
    ``OdeSolver``):

    1. Implement :meth:`impose`. The transcription calls it once per phase with the phase's
       data (:class:`PhaseDynamics`), an :class:`AddConstraint` and the solve's ``data``: a
       value the method's scheme handed to the solve (the residual bounds of a bounded
       residual step, say), opaque to the transcription, None for none. It adds the method's
       NLP rows through ``add_constraint`` and returns an :class:`Imposed` record of what it
       imposed; nothing of the method is kept between calls (methods are frozen dataclasses).
    2. Override :meth:`objective` if the NLP's objective is not the user's alone (it gets the
       sum of the phases' ``Imposed.objective`` terms), and :meth:`nlp_objective` if the
       solve's ``data`` adds rows on the objective.
    3. Override :meth:`costates` to read costate estimates from the multipliers of the rows
       named in ``Imposed.dynamics_rows``, and :meth:`quadrature_points` if the integrals are
       not taken at the collocation nodes (then ``Imposed.integrals`` holds them).
    4. Override :meth:`check` to refuse the optimizer's options the method cannot work with.

    A complete method: collocation written out (the defects ``A x = duration B f`` of
    ``Grid.defects``, each state's rows divided by its scale), solved on a problem:

    >>> import casadi
    >>> import numpy as np
    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> from judo.interesso.methods import Imposed, Method
    >>> class Defects(Method):
    ...     name = "defects"
    ...     def impose(self, phase, add_constraint, data=None):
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
    def impose(
        self, phase: PhaseDynamics, add_constraint: AddConstraint, data: object = None
    ) -> Imposed:
        """Impose the dynamics of one phase; return what was imposed. ``data`` is what the
        method's scheme handed to this solve (opaque to the transcription), or None."""

    def nlp_objective(
        self, user: casadi.MX, terms: casadi.MX, add_constraint: AddConstraint, data: object = None
    ) -> casadi.MX:
        """The NLP's objective (see :meth:`objective`); a method whose ``data`` bounds the
        objective adds that row here through ``add_constraint``."""
        return self.objective(user, terms)

    def check(self, tolerance: Tolerance) -> None:  # noqa: B027 (every method can, by default)
        """Raise :class:`~judo.interface.errors.InvalidOption` if this method cannot work with
        the optimizer's tolerance."""

    def describe(self) -> str:
        """The method as the solve summary names it.

        >>> from judo.interesso.methods import Collocation
        >>> Collocation().describe()
        'collocation'
        """
        return self.name

    @property
    def moves_knots(self) -> bool:
        """Whether the mesh's free boundaries (``Mesh.free``) may be NLP variables: the
        transcription then scales ``PhaseDynamics.dynamics`` by each interval's width over its
        fixed one, which a method that imposes ``A x = duration B f`` needs and nothing else."""
        return False

    @property
    def path_duals_at_nodes(self) -> bool:
        """Whether the path constraints are imposed at the collocation nodes only, so that
        their node multipliers give the constraints' dual densities."""
        return False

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
