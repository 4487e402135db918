"""SciPy's ``minimize(method="trust-constr")``: a backend outside CasADi, for small NLPs.

CasADi only evaluates the NLP's functions and exact sparse derivatives
(:func:`~judo.interesso.solvers.functions.nlp_functions`); SciPy's interior point / SQP
trust-region method solves. It takes judo's NLP tolerance as its ``gtol`` and
``barrier_tol``; the user's ``solver_options`` are ``minimize``'s ``options`` (``maxiter``,
``xtol``, ``verbose``, ...: ``scipy.optimize.show_options("minimize", "trust-constr")``).
Its statuses are by :data:`TRUST_CONSTR_STATUS`.

>>> from judo import DynModel, derivative, final, initial, integral
>>> from judo.interesso import Optimizer
>>> dop = DynModel(Optimizer(solver="scipy-trust-constr", tolerance=None, intervals=4))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == 1)
>>> _ = dop.constraint(final(x) == 0); dop.objective("min", integral(u**2)); dop.optimize()
>>> dop.termination_status().name, round(dop.objective_value(), 6)  # u = -1
('LOCALLY_SOLVED', 1.0)
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.optimize import Bounds, NonlinearConstraint, OptimizeResult, minimize

from judo.interesso.solvers.base import NLPResult, NLPSolver
from judo.interesso.solvers.functions import NLPFunctions, nlp_functions
from judo.interesso.solving import progress
from judo.interface.errors import InvalidOption
from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP

__all__ = ["TRUST_CONSTR_STATUS", "ScipyTrustConstr"]

# trust-constr's ``status`` to MathOptInterface's statuses. A point whose numbers are not
# finite is NUMERICAL_ERROR whatever the status.
TRUST_CONSTR_STATUS: dict[int, TerminationStatus] = {
    # maxiter reached (SciPy's message says "function evaluations").
    0: TerminationStatus.ITERATION_LIMIT,
    # gtol: the Lagrangian's gradient and the constraint violation below gtol.
    1: TerminationStatus.LOCALLY_SOLVED,
    # xtol: the trust region shrank below xtol at a point feasible to gtol, its optimality
    # not shown: the steps stalled (IPOPT's Search_Direction_Becomes_Too_Small).
    2: TerminationStatus.SLOW_PROGRESS,
    # the callback asked to stop.
    3: TerminationStatus.INTERRUPTED,
    # gtol or xtol met with the constraints violated by more than gtol: a stationary point of
    # the infeasibility, as IPOPT's Infeasible_Problem_Detected.
    4: TerminationStatus.LOCALLY_INFEASIBLE,
}

# minimize's options for trust-constr (SciPy 1.11 to 1.17).
OPTIONS = frozenset(
    {
        "gtol", "xtol", "barrier_tol", "sparse_jacobian", "maxiter", "verbose",
        "finite_diff_rel_step", "initial_constr_penalty", "initial_tr_radius",
        "initial_barrier_parameter", "initial_barrier_tolerance", "factorization_method",
        "disp", "workers",
    }
)  # fmt: skip


class ScipyTrustConstr(NLPSolver):
    """``scipy.optimize.minimize(method="trust-constr")`` on the NLP, its derivatives from
    CasADi; see the module's docstring.

    >>> from judo.interesso.solvers.scipy_trust_constr import ScipyTrustConstr
    >>> ScipyTrustConstr().options({"maxiter": 50}, 1e-8)
    {'gtol': 1e-08, 'barrier_tol': 1e-08, 'maxiter': 50}
    """

    name = "scipy-trust-constr"
    takes_tolerance = True
    tolerance_name = "trust-constr's gtol"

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
        """``gtol`` and ``barrier_tol`` from the tolerance, ``verbose`` 2 if verbose, under
        the user's options (no warm start or adaptive barrier of its own)."""
        options: dict[str, Any] = {}
        if tolerance is not None:
            options.update(gtol=tolerance, barrier_tol=tolerance)
        if verbose:
            options["verbose"] = 2
        return {**options, **user}

    def tolerance_given(self, user: Mapping[str, Any]) -> bool:
        """Whether the user sets ``gtol``."""
        return "gtol" in user

    def check(self, user: Mapping[str, Any]) -> None:
        """Refuse an option trust-constr does not have, or values it cannot solve ``min z^2``
        with.

        >>> from judo import InvalidOption
        >>> from judo.interesso.solvers.scipy_trust_constr import ScipyTrustConstr
        >>> try:
        ...     ScipyTrustConstr().check({"max_iter": 5})
        ... except InvalidOption as error:
        ...     print(error)  # doctest: +ELLIPSIS
        Optimizer(solver='scipy-trust-constr', ...): trust-constr has no option 'max_iter' ...
        """
        given = f"Optimizer(solver={self.name!r}, solver_options={dict(user)!r})"
        unknown = sorted(set(user) - OPTIONS)
        if unknown:
            raise InvalidOption(
                f"{given}: trust-constr has no option {unknown[0]!r} (see "
                "scipy.optimize.show_options('minimize', 'trust-constr'))"
            )
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                square = lambda z: float(z[0] ** 2)  # noqa: E731
                minimize(square, np.ones(1), method="trust-constr", options=dict(user))
        except Exception as error:  # a value of the wrong type or out of range
            raise InvalidOption(f"{given}: trust-constr refused it: {error}") from error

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
        """Solve with trust-constr from ``start`` (moved into the bounds); ``function``: the
        :class:`~judo.interesso.solvers.functions.NLPFunctions` of an earlier solve."""
        started = time.perf_counter()
        functions: NLPFunctions = function if function is not None else nlp_functions(nlp)
        built = time.perf_counter()
        track = _Track(functions, nlp)
        z0 = np.clip(np.asarray(start, dtype=float).ravel(), nlp.lbz, nlp.ubz)
        track.z = z0
        try:
            out = _minimize(functions, nlp, z0, options, track)
        except KeyboardInterrupt:
            out = OptimizeResult(x=track.z, status=3, message="interrupted (Ctrl-C)", nit=track.n)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as error:
            out = OptimizeResult(x=track.z, status=-1, message=f"trust-constr raised: {error}")
        solved = time.perf_counter()
        z = np.asarray(out.x, dtype=float)
        f, g = functions.f(z), functions.g(z)
        out.fun, out.g = f, g
        status, iterations = self.status(out), int(out.get("nit", track.n))
        progress.report(iterations, nlp.sense_sign * f, _violation(g, nlp), force=True)
        multipliers = out.get("v") or []
        given: dict[str, Any] = {}
        if len(multipliers) == 2 or (len(multipliers) == 1 and not nlp.g.numel()):
            given["lam_g"] = multipliers[0] if nlp.g.numel() else np.zeros(0)
            given["lam_z"] = multipliers[-1]
        return self.result(
            nlp,
            z,
            f,
            status,
            str(out.message),
            g=g,
            iterations=iterations,
            build_time=built - started,
            solve_time=solved - built,
            function=functions,
            **given,
        )

    def status(self, stats: Any) -> TerminationStatus:
        """The status of trust-constr's result (an ``OptimizeResult``) by
        :data:`TRUST_CONSTR_STATUS`; OTHER_ERROR for a solve that raised, NUMERICAL_ERROR for
        numbers not finite.

        >>> from scipy.optimize import OptimizeResult
        >>> from judo.interesso.solvers.scipy_trust_constr import ScipyTrustConstr
        >>> ScipyTrustConstr().status(OptimizeResult(status=0, fun=1.0, x=[0.0])).name
        'ITERATION_LIMIT'
        """
        if not all(np.all(np.isfinite(stats.get(key, 0.0))) for key in ("x", "fun", "g")):
            return TerminationStatus.NUMERICAL_ERROR
        return TRUST_CONSTR_STATUS.get(int(stats.get("status", -1)), TerminationStatus.OTHER_ERROR)

    def __repr__(self) -> str:
        return "ScipyTrustConstr()"


class _Track:
    """trust-constr's callback: the last iterate (for an interrupted solve) and progress."""

    def __init__(self, functions: NLPFunctions, nlp: NLP) -> None:
        self.functions, self.nlp, self.z, self.n = functions, nlp, np.zeros(0), 0

    def __call__(self, x: np.ndarray, state: OptimizeResult) -> bool:
        self.z, self.n = np.array(state.x, dtype=float), int(state.nit)
        # With the sign of the user's objective (the NLP minimises -J for a maximisation).
        objective = self.nlp.sense_sign * float(state.fun)
        progress.report(self.n, objective, float(state.constr_violation))
        return False


def _minimize(
    functions: NLPFunctions,
    nlp: NLP,
    z0: np.ndarray,
    options: Mapping[str, Any],
    track: _Track,
) -> OptimizeResult:
    """``minimize(method="trust-constr")`` with the exact gradient, Jacobian and Hessians."""
    zeros = np.zeros(nlp.g.numel())
    constraints = []
    if nlp.g.numel():
        constraints.append(
            NonlinearConstraint(
                functions.g,
                nlp.lbg,
                nlp.ubg,
                jac=functions.jac_g,
                hess=lambda z, v: functions.hess_lag(z, 0.0, v),
            )
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "delta_grad == 0.0", a singular Jacobian, ...
        return minimize(
            functions.f,
            z0,
            jac=functions.grad_f,
            hess=lambda z: functions.hess_lag(z, 1.0, zeros),
            bounds=Bounds(nlp.lbz, nlp.ubz),
            constraints=constraints,
            method="trust-constr",
            options=dict(options),
            callback=track,
        )


def _violation(g: np.ndarray, nlp: NLP) -> float:
    """The largest violation of the constraints' bounds by ``g`` (0 for none)."""
    if not g.size:
        return 0.0
    return float(np.max(np.maximum(np.maximum(nlp.lbg - g, g - nlp.ubg), 0.0)))
