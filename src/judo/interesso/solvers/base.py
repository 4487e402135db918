"""The contract every NLP solver backend implements, and what a solve returns.

>>> from judo.interesso.solvers.base import NLPSolver
>>> sorted(name for name in ("takes_tolerance", "warm_barrier", "adaptive_barrier")
...        if getattr(NLPSolver, name))
[]
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import casadi
import numpy as np

from judo.interface.status import ResultStatus, TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP
    from judo.interface.problem import Problem

__all__ = ["NLPResult", "NLPSolver", "primal_status", "user_objective_at"]


@dataclass
class NLPResult:
    """What the NLP solver returned.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers import solver
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); bounds = -np.ones(1), np.ones(1), np.zeros(0), np.zeros(0)
    >>> nlp = NLP(z, z**2, casadi.MX(0, 1), *bounds, z0=np.ones(1))  # -1 <= z <= 1
    >>> result = solver("ipopt").solve(nlp, nlp.z0, {}, expand=True)
    >>> result.message, result.primal_status.name
    ('Solve_Succeeded', 'FEASIBLE_POINT')
    """

    z: np.ndarray
    f: float
    lam_g: np.ndarray
    lam_z: np.ndarray
    status: TerminationStatus
    primal_status: ResultStatus
    message: str
    iterations: int
    build_time: float
    solve_time: float
    g: np.ndarray | None = None  # the constraint values at z
    function: Any = None  # what the solver built for this NLP, to solve the same NLP again
    stats: dict[str, Any] | None = None  # what the solver reported of this solve (CasADi's)


def user_objective_at(nlp: NLP, z: np.ndarray, function: Any = None) -> float:
    """The user's objective (``nlp.user_objective``, signed as the NLP minimises it) at the NLP
    point ``z``: by the solver ``function``'s own objective (CasADi's ``nlp_f``) where the
    NLP's objective is the user's expression and that function evaluates the same MX graph
    (the same operations on the same values: the same number), else by a function made of
    it. Making that function cost about 0.26 ms a solve (three or four a default solve of a
    small problem).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.base import user_objective_at
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); bounds = -np.ones(1), np.ones(1), np.zeros(0), np.zeros(0)
    >>> nlp = NLP(z, z**2, casadi.MX(0, 1), *bounds, z0=np.ones(1))
    >>> nlp.user_objective = 3 * z
    >>> user_objective_at(nlp, np.full(1, 2.0))
    6.0
    """
    objective: Any = nlp.user_objective
    if _same_graph(function, nlp.f, objective):
        return float(function.get_function("nlp_f")(z, np.zeros(0)))
    return float(casadi.Function("objective", [nlp.z], [objective])(z))


def _same_graph(function: Any, nlp_objective: casadi.MX, objective: Any) -> bool:
    """Whether ``function`` is an ``nlpsol`` whose objective function is the MX graph of
    ``nlp_objective`` and that is the expression ``objective`` (equal node for node)."""
    if not isinstance(function, casadi.Function) or not function.has_function("nlp_f"):
        return False
    if not isinstance(objective, casadi.MX) or not casadi.is_equal(nlp_objective, objective, 4):
        return False
    return function.get_function("nlp_f").class_name() == "MXFunction"


def primal_status(status: TerminationStatus) -> ResultStatus:
    """The primal status of a solve's point from its termination status.

    >>> from judo.interesso.solvers.base import primal_status
    >>> from judo.interface.status import TerminationStatus
    >>> primal_status(TerminationStatus.ALMOST_LOCALLY_SOLVED).name
    'NEARLY_FEASIBLE_POINT'
    """
    if status in (TerminationStatus.LOCALLY_SOLVED, TerminationStatus.OPTIMAL):
        return ResultStatus.FEASIBLE_POINT
    if status is TerminationStatus.ALMOST_LOCALLY_SOLVED:
        return ResultStatus.NEARLY_FEASIBLE_POINT
    return ResultStatus.INFEASIBLE_POINT


class NLPSolver(ABC):
    """A backend that solves the transcribed NLP (after cvxpy's ``Solver``): the package's
    docstring (:mod:`judo.interesso.solvers`) states the contract and solves with one.

    Capabilities (class attributes, read by the refinement, never an ``isinstance``):

    - ``takes_tolerance``: :meth:`options` sets the NLP's convergence tolerance from judo's
      (``tolerance``), which a stalled refinement may then tighten; ``tolerance_name`` is how
      the notes name it.
    - ``warm_barrier``: :meth:`options` with ``warm=True`` keeps an interior point solve near
      a start that is an earlier mesh's solution (a small initial barrier).
    - ``adaptive_barrier``: :meth:`options` with ``adaptive=True`` asks for an adaptive
      barrier update, a rescue of a failed first solve; ``adaptive_name`` names it in notes.
    - ``warm_duals``: a solve may start from given multipliers (``NLP.lam_z0`` and
      ``lam_g0``) with :meth:`dual_options` and :meth:`near_options`.

    >>> from judo.interesso.solvers import solver
    >>> ipopt = solver("ipopt")
    >>> ipopt.name, ipopt.takes_tolerance, ipopt.warm_barrier, ipopt.adaptive_barrier
    ('ipopt', True, True, True)
    """

    name: str = "nlp solver"
    takes_tolerance: bool = False
    warm_barrier: bool = False
    adaptive_barrier: bool = False
    warm_duals: bool = False
    tolerance_name: str = "the NLP solver's tolerance"
    adaptive_name: str = "an adaptive barrier"

    def options(
        self,
        user: Mapping[str, Any],
        tolerance: float | None = None,
        *,
        warm: bool = False,
        adaptive: bool = False,
        scaled: bool = False,
        verbose: bool = False,
    ) -> dict[str, Any]:
        """The options of a solve: the ``user``'s (``Optimizer(solver_options=...)``) over
        judo's for the NLP ``tolerance`` (None: the solver's default), a ``warm`` start, an
        ``adaptive`` barrier, ``scaled`` variables and ``verbose`` output, as far as the
        solver has them. With no flags and no tolerance, exactly the user's (so that
        ``options({}, adaptive=True)`` is what an adaptive barrier adds).

        >>> from judo.interesso.solvers import solver
        >>> solver("sqpmethod").options({"max_iter": 5}, 1e-8, warm=True)
        {'max_iter': 5}
        """
        return dict(user)

    def tolerance_given(self, user: Mapping[str, Any]) -> bool:
        """Whether the ``user``'s options set the convergence tolerance (then judo does not).

        >>> from judo.interesso.solvers import solver
        >>> solver("ipopt").tolerance_given({"tol": 1e-9}), solver("ipopt").tolerance_given({})
        (True, False)
        """
        return False

    def near_options(
        self, user: Mapping[str, Any], tolerance: float | None = None
    ) -> dict[str, Any]:
        """Options for a solve whose start is a solution of the same problem on a nearby
        discretisation (the certificate's check), beyond those of any warm start, leaving out
        what the ``user`` sets, for a solve to the solver's ``tolerance`` (judo's, when the
        user gives none); none by default.

        >>> from judo.interesso.solvers import solver
        >>> solver("sqpmethod").near_options({})
        {}
        """
        return {}

    def near_linear_options(self, user: Mapping[str, Any]) -> dict[str, Any]:
        """The linear solver's options for a warm solve that starts near a solution of the same
        NLP on another mesh (the certificate's check, a refinement from a solve near its
        tolerance; with or without its multipliers), leaving out what the ``user`` sets; none
        by default.

        >>> from judo.interesso.solvers import solver
        >>> solver("sqpmethod").near_linear_options({})
        {}
        """
        return {}

    def new_guards_options(self, user: Mapping[str, Any]) -> dict[str, Any]:
        """Options for a refinement's warm solve from carried multipliers whose meshes hold
        bounds between the nodes on more intervals than the solve it starts from (new guards,
        started violated and without multipliers), leaving out what the ``user`` sets; none by
        default.

        >>> from judo.interesso.solvers import solver
        >>> solver("sqpmethod").new_guards_options({})
        {}
        """
        return {}

    def dual_options(self, user: Mapping[str, Any]) -> dict[str, Any]:
        """Options for a solve that starts from given multipliers (``NLP.lam_z0`` and
        ``lam_g0``, a dual warm start), leaving out what the ``user`` sets; none by default.

        >>> from judo.interesso.solvers import solver
        >>> solver("sqpmethod").dual_options({})
        {}
        """
        return {}

    def problem_options(self, user: Mapping[str, Any], problem: Problem) -> dict[str, Any]:
        """Options for the NLPs of ``problem`` from its structure (its phases' numbers of
        states, say), leaving out what the ``user`` sets; none by default.

        >>> from judo.interesso.solvers import solver
        >>> from judo.interface import Problem
        >>> solver("sqpmethod").problem_options({}, Problem())
        {}
        """
        return {}

    def check(self, user: Mapping[str, Any]) -> None:  # noqa: B027 (nothing to check, by default)
        """Raise :class:`~judo.interface.errors.InvalidOption` now, when the optimizer is
        made, if this solver cannot run here with the ``user``'s options.

        >>> from judo.interesso.solvers import solver
        >>> solver("ipopt").check({"max_iter": 100})
        """

    @abstractmethod
    def solve(
        self,
        nlp: NLP,
        start: np.ndarray,
        options: Mapping[str, Any],
        *,
        expand: bool = False,
        verbose: bool = False,
        function: Any = None,
    ) -> NLPResult:
        """Solve ``nlp`` from ``start`` with ``options`` (from :meth:`options`); ``expand``:
        CasADi's scalar graph may be used; ``verbose``: the solver's own output is shown;
        ``function``: ``NLPResult.function`` of an earlier solve of the same NLP (its bounds
        and start free to differ), to solve without building anything again. Never raises
        for a failed solve: the status says it."""

    @abstractmethod
    def status(self, stats: Any) -> TerminationStatus:
        """The termination status of a solve, from what the solver reported (``stats``), by
        the backend's documented table."""

    def result(
        self,
        nlp: NLP,
        z: np.ndarray,
        f: float,
        status: TerminationStatus,
        message: str,
        **given: Any,
    ) -> NLPResult:
        """The :class:`NLPResult` of a solve that ended at ``z`` (with the NLP's objective
        ``f`` there): the user's objective where the NLP's differs, the primal status from
        ``status``, zero multipliers unless ``given`` (``lam_g``, ``lam_z``, ``g``,
        ``iterations``, ``build_time``, ``solve_time``, ``function``, ``stats``).

        >>> import casadi
        >>> import numpy as np
        >>> from judo.interesso.solvers import solver
        >>> from judo.interesso.transcription.mapping import NLP
        >>> from judo.interface.status import TerminationStatus
        >>> z = casadi.MX.sym("z"); bounds = -np.ones(1), np.ones(1), np.zeros(0), np.zeros(0)
        >>> nlp = NLP(z, z**2, casadi.MX(0, 1), *bounds, z0=np.ones(1))
        >>> solved = TerminationStatus.LOCALLY_SOLVED
        >>> done = solver("ipopt").result(nlp, np.zeros(1), 0.0, solved, "ok")
        >>> done.primal_status.name, done.lam_g.size, done.lam_z.size
        ('FEASIBLE_POINT', 0, 1)
        """
        z = np.asarray(z, dtype=float).ravel()
        if nlp.user_objective is not None:
            # The user's objective, which differs from f for residual-minimising methods.
            f = user_objective_at(nlp, z, given.get("function"))
        zeros_g, zeros_z = np.zeros(nlp.g.numel()), np.zeros(nlp.z.numel())
        return NLPResult(
            z=z,
            f=float(f),
            lam_g=np.asarray(given.get("lam_g", zeros_g), dtype=float).ravel(),
            lam_z=np.asarray(given.get("lam_z", zeros_z), dtype=float).ravel(),
            status=status,
            primal_status=primal_status(status),
            message=message,
            iterations=int(given.get("iterations", 0)),
            build_time=float(given.get("build_time", 0.0)),
            solve_time=float(given.get("solve_time", 0.0)),
            g=given.get("g"),
            function=given.get("function"),
            stats=given.get("stats"),
        )

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and vars(other) == vars(self)

    def __hash__(self) -> int:
        return hash((type(self), tuple(sorted(vars(self).items()))))

    def __str__(self) -> str:
        return self.name

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"
