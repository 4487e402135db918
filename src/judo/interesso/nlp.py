"""Solving the transcribed NLP through CasADi, and the one table of IPOPT statuses.

>>> from judo.interesso.nlp import IPOPT_STATUS
>>> IPOPT_STATUS["Solve_Succeeded"].name
'LOCALLY_SOLVED'
"""

from __future__ import annotations

import re
import signal
import threading
import time
from dataclasses import dataclass
from typing import Any

import casadi
import numpy as np

from judo.interesso import plugins, progress
from judo.interesso.transcription.transcribe import NLP
from judo.interface.errors import InvalidOption
from judo.interface.status import ResultStatus, TerminationStatus

__all__ = ["IPOPT_STATUS", "NLPResult", "solve_nlp"]

# IPOPT's return codes, as CasADi reports them, to MathOptInterface's statuses (as Ipopt.jl).
IPOPT_STATUS: dict[str, TerminationStatus] = {
    "Solve_Succeeded": TerminationStatus.LOCALLY_SOLVED,
    "Solved_To_Acceptable_Level": TerminationStatus.ALMOST_LOCALLY_SOLVED,
    "Feasible_Point_Found": TerminationStatus.LOCALLY_SOLVED,
    "Infeasible_Problem_Detected": TerminationStatus.LOCALLY_INFEASIBLE,
    "Search_Direction_Becomes_Too_Small": TerminationStatus.SLOW_PROGRESS,
    "Diverging_Iterates": TerminationStatus.NORM_LIMIT,
    "User_Requested_Stop": TerminationStatus.INTERRUPTED,
    "Maximum_Iterations_Exceeded": TerminationStatus.ITERATION_LIMIT,
    "Maximum_CpuTime_Exceeded": TerminationStatus.TIME_LIMIT,
    "Maximum_WallTime_Exceeded": TerminationStatus.TIME_LIMIT,
    "Restoration_Failed": TerminationStatus.NUMERICAL_ERROR,
    "Error_In_Step_Computation": TerminationStatus.NUMERICAL_ERROR,
    "Invalid_Number_Detected": TerminationStatus.NUMERICAL_ERROR,
    "Not_Enough_Degrees_Of_Freedom": TerminationStatus.INVALID_MODEL,
    "Invalid_Problem_Definition": TerminationStatus.INVALID_MODEL,
    "Invalid_Option": TerminationStatus.INVALID_OPTION,
    "Insufficient_Memory": TerminationStatus.MEMORY_LIMIT,
    "Unrecoverable_Exception": TerminationStatus.OTHER_ERROR,
    "NonIpopt_Exception_Thrown": TerminationStatus.OTHER_ERROR,
    "Internal_Error": TerminationStatus.OTHER_ERROR,
}


@dataclass
class NLPResult:
    """What the NLP solver returned.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.nlp import solve_nlp
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); bounds = -np.ones(1), np.ones(1), np.zeros(0), np.zeros(0)
    >>> nlp = NLP(z, z**2, casadi.MX(0, 1), *bounds, z0=np.ones(1))  # -1 <= z <= 1
    >>> result = solve_nlp(nlp, "ipopt", {}, expand=True)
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
    function: Any = None  # the CasADi solver that solved it, to solve the same NLP again


class _InterruptWatch:
    """Notes a Ctrl-C during a solve, which CasADi turns into a solver exception.

    In the main thread, SIGINT is handled for the duration by a handler that records it and
    raises KeyboardInterrupt as Python's default does, so that CasADi stops the solver (and
    returns its last iterate) while judo can report INTERRUPTED.
    """

    def __init__(self) -> None:
        self.interrupted = False
        self._previous = None

    def _handle(self, signum, frame) -> None:  # noqa: ANN001
        self.interrupted = True
        raise KeyboardInterrupt

    def __enter__(self) -> _InterruptWatch:
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)  # type: ignore[assignment]
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def _plugin_options(solver: str, options: dict[str, Any], expand: bool) -> dict[str, Any]:
    """CasADi's options for a plugin: the user's go to IPOPT's own dictionary."""
    if solver == "ipopt":
        return {
            "expand": expand,
            "error_on_fail": False,
            "print_time": False,
            "ipopt": {"print_level": 0, "sb": "yes", **options},
        }
    return {"expand": expand, "error_on_fail": False, **plugins.plugin_options(solver, options)}


def _create(
    solver: str, problem: dict, plugin_options: dict[str, Any], options: dict[str, Any]
) -> casadi.Function:
    """``casadi.nlpsol``, with its errors turned into an InvalidOption that says what is wrong."""
    if solver in plugins.REFUSED:
        raise InvalidOption(
            f"Optimizer(solver={solver!r}): {plugins.REFUSED[solver]}; use 'ipopt' (the "
            "default), or another plugin such as 'sqpmethod', 'fatrop' or 'bonmin'"
        )
    try:
        with plugins.quiet(solver != "ipopt"):
            return casadi.nlpsol("interesso", solver, problem, plugin_options)
    except RuntimeError as error:
        text = str(error)
        unknown = re.search(r"No such IPOPT option: (\w+)", text)
        if unknown:
            reason = (
                f"IPOPT has no option {unknown.group(1)!r}; see the options reference at "
                "https://coin-or.github.io/Ipopt/OPTIONS.html"
            )
        elif "type mismatch" in text:
            reason = "an option's value has the wrong type (a string for a number, say)"
        elif "Invalid options were detected by Ipopt" in text:
            reason = "IPOPT rejected an option's value (out of range, or not one of its choices)"
        elif "not available" in text or "Plugin" in text or "load" in text:
            reason = f"CasADi has no NLP solver plugin {solver!r} here (use e.g. 'ipopt')"
        elif "print_options()" in text or "Unknown option" in text or "not recognized" in text:
            known = re.search(r"[Uu]nknown option:? *'?(\w+)", text)
            which = f" {known.group(1)!r}" if known else ""
            reason = (
                f"the {solver} plugin has no option{which} of these (see CasADi's list for "
                f"the plugin: casadi.doc_nlpsol({solver!r}))"
            )
        else:
            reason = text.strip().splitlines()[-1]
        raise InvalidOption(
            f"Optimizer(solver={solver!r}, solver_options={options!r}): {reason}"
        ) from error


def _derivative_options(nlp: NLP) -> dict[str, casadi.Function]:
    """IPOPT's constraint Jacobian ``(x, p) -> (g, jac_g_x)`` and Hessian of the Lagrangian
    ``(x, p, lam_f, lam_g) -> triu_hess_gamma_x_x``, where the rows are split into a linear
    part and the rest (``NLP.linear``): the linear part's Jacobian evaluated once, as a
    constant, plus CasADi's Jacobian of the rest; the Hessian of the rest alone (the linear
    part has none). Empty when there is no split.

    CasADi colours the Jacobian's columns and pushes one direction per colour through the
    whole graph. The collocation defects' differentiation matrix couples every node of an
    interval, which takes as many colours as an interval has node values (62 on the refined
    shuttle) through the mapped model functions; without it, each node's own values and the
    free times (nine there).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.nlp import _derivative_options
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z", 2); ones = np.ones(2)
    >>> nlp = NLP(z, z[0], z[1] ** 2 + 3 * z[0], -ones, ones, -ones[:1], ones[:1], z0=ones,
    ...           linear=(3 * z[0], z[1] ** 2))
    >>> options = _derivative_options(nlp)
    >>> print(options["jac_g"](np.array([1.0, 2.0]), np.zeros(0))[1])
    [[3, 4]]
    """
    if nlp.linear is None:
        return {}
    linear, rest = nlp.linear
    z, p = nlp.z, casadi.MX.sym("p", 0, 1)
    linear_jacobian = casadi.jacobian(linear, z)
    if casadi.depends_on(linear_jacobian, z):
        raise ValueError(
            "a method's add_constraint(..., linear=...) part is not linear in the NLP's "
            "variables: pass it in the expression instead"
        )
    constant = casadi.Function("linear_jacobian", [z], [linear_jacobian])
    jacobian = casadi.jacobian(rest, z) + constant(np.zeros(z.numel()))
    lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
    lagrangian = lam_f * casadi.densify(nlp.f) + casadi.dot(lam_g, rest)
    hessian = casadi.triu(_hessian(lagrangian, z, nlp.blocks))
    return {
        "jac_g": casadi.Function(
            "nlp_jac_g", [z, p], [nlp.g, jacobian], ["x", "p"], ["g", "jac_g_x"]
        ),
        "hess_lag": casadi.Function(
            "nlp_hess_l",
            [z, p, lam_f, lam_g],
            [hessian],
            ["x", "p", "lam_f", "lam_g"],
            ["triu_hess_gamma_x_x"],
        ),
    }


def _hessian(
    lagrangian: casadi.MX, z: casadi.MX, blocks: list[tuple[casadi.MX, bool]] | None
) -> casadi.MX:
    """The Hessian of ``lagrangian`` in ``z``, in blocks: local variables w against w
    (star-coloured: each couples its neighbours only), against the global ones d (a few
    forward directions), and d against d.

    A free final time multiplies every node's rates, so taken whole the Hessian has a dense
    row and column, and CasADi's sparsity sweeps and star colouring of it grow as the square
    of the variables (10.6 s of the shuttle's solver build on 2000 intervals).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.nlp import _hessian
    >>> x, d, y = casadi.MX.sym("x"), casadi.MX.sym("d"), casadi.MX.sym("y")
    >>> z, blocks = casadi.vertcat(x, d, y), [(x, True), (d, False), (y, True)]
    >>> H = _hessian(d * (x**2 + y**2), z, blocks)  # at (x, d, y) = (1, 2, 3):
    >>> print(np.array(casadi.evalf(casadi.substitute(H, z, casadi.DM([1, 2, 3])))))
    [[4. 2. 0.]
     [2. 0. 6.]
     [0. 6. 4.]]
    """
    blocks = blocks or []
    sizes = [(symbol.numel(), local) for symbol, local in blocks]
    if not any(n and local for n, local in sizes) or not any(n and not l for n, l in sizes):
        return casadi.hessian(lagrangian, z)[0]  # one kind of variables only: nothing to split
    w = casadi.vertcat(*[symbol for symbol, local in blocks if local])
    d = casadi.vertcat(*[symbol for symbol, local in blocks if not local])
    gradient = casadi.gradient(lagrangian, w)
    ww = casadi.jacobian(gradient, w, {"symmetric": True})
    wd = casadi.jacobian(gradient, d)
    dd = casadi.hessian(lagrangian, d)[0]
    whole = casadi.blockcat([[ww, wd], [wd.T, dd]])  # in the order (w, d)
    # Each variable's place in (w, d), in z's order.
    starts = np.cumsum([0] + [n for n, _ in sizes])
    order = np.concatenate(
        [np.arange(starts[k], starts[k + 1]) for k, (_, local) in enumerate(blocks) if local]
        + [np.arange(starts[k], starts[k + 1]) for k, (_, local) in enumerate(blocks) if not local]
    )
    place = np.empty(order.size, dtype=int)
    place[order] = np.arange(order.size)
    return whole[place.tolist(), place.tolist()]


def check_solver_options(solver: str, options: dict[str, Any]) -> None:
    """Raise InvalidOption now if CasADi cannot create ``solver`` with ``options``.

    >>> from judo import InvalidOption
    >>> from judo.interesso.nlp import check_solver_options
    >>> check_solver_options("ipopt", {"max_iter": 100})
    >>> try:
    ...     check_solver_options("ipopt", {"max_itr": 100})
    ... except InvalidOption as error:
    ...     print(error)
    Optimizer(solver='ipopt', solver_options={'max_itr': 100}): IPOPT has no option 'max_itr'; ...
    """
    z = casadi.MX.sym("z")
    function = _create(
        solver, {"x": z, "f": z**2, "g": z}, _plugin_options(solver, options, False), options
    )
    if solver == "ipopt":
        return
    # Another plugin may load yet fail to solve anything here (a linear solver it needs is not
    # installed, say): solve min z^2 now, so that it is refused here with the reason.
    try:
        with plugins.quiet(True):
            function(x0=1.0, lbg=-10.0, ubg=10.0)
    except RuntimeError as error:
        lines = [line.strip() for line in str(error).strip().splitlines() if line.strip()]
        missing = re.search(r"(lib\w+\.so)[^:]*: cannot open shared object", str(error))
        reason = (
            f"it needs {missing.group(1)}, which is not installed here"
            if missing
            else (lines[-1] if lines else "it raised")
        )
        raise InvalidOption(
            f"Optimizer(solver={solver!r}, solver_options={options!r}): the {solver} plugin "
            f"loads but cannot solve even min z^2 here: {reason}; use 'ipopt' (the default), "
            "or give the plugin options that avoid it"
        ) from error


def solve_nlp(
    nlp: NLP,
    solver: str,
    options: dict[str, Any],
    expand: bool,
    verbose: bool = False,
    function: Any = None,
) -> NLPResult:
    """Create the CasADi NLP solver (exact sparse derivatives) and solve from ``nlp.z0``;
    with ``function`` (``NLPResult.function`` of an earlier solve of the same NLP, its bounds
    and start free to differ), solve with it, without building anything.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.nlp import solve_nlp
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); bounds = np.zeros(1), np.full(1, 5.0), np.zeros(0), np.zeros(0)
    >>> nlp = NLP(z, (z - 2) ** 2, casadi.MX(0, 1), *bounds, z0=np.ones(1))  # 0 <= z <= 5
    >>> result = solve_nlp(nlp, "ipopt", {}, expand=True)
    >>> result.status.name, round(float(result.z[0]), 6)
    ('LOCALLY_SOLVED', 2.0)
    """
    started = time.perf_counter()
    plugin_options = _plugin_options(solver, options, expand)
    # Live progress (Optimizer(progress=...)): CasADi's iteration callback, while one is on.
    reporting, callback = progress.nlp_options(nlp)
    # A constant objective (a feasibility problem) is a structural zero, which CasADi's
    # plugins refuse ("Expected a dense 'f'"): make it dense.
    objective = casadi.densify(nlp.f)
    if function is None:
        derivatives = _derivative_options(nlp) if solver == "ipopt" and not expand else {}
        function = _create(
            solver,
            {"x": nlp.z, "f": objective, "g": nlp.g},
            {**plugin_options, **reporting, **derivatives},
            options,
        )
    built = time.perf_counter()
    arguments = {"x0": nlp.z0, "lbx": nlp.lbz, "ubx": nlp.ubz, "lbg": nlp.lbg, "ubg": nlp.ubg}
    with _InterruptWatch() as watch, plugins.quiet(solver != "ipopt" and not verbose):
        try:
            result = function(**arguments)
        except RuntimeError as error:  # another plugin's failure inside its solve
            if watch.interrupted:
                raise KeyboardInterrupt from error
            return _raised(nlp, solver, error, built - started, time.perf_counter() - built)
    solved = time.perf_counter()
    stats = function.stats()
    message = str(stats.get("return_status", "unknown"))
    if solver == "ipopt":
        unknown = (
            TerminationStatus.LOCALLY_SOLVED
            if stats.get("success")
            else TerminationStatus.OTHER_ERROR
        )
        status = IPOPT_STATUS.get(message, unknown)
    else:
        status = plugins.plugin_status(solver, stats)
    if watch.interrupted:
        status = TerminationStatus.INTERRUPTED
        message = f"interrupted (Ctrl-C); the solver said {message}"
    z = np.asarray(result["x"]).ravel()
    f = float(result["f"])
    g = np.asarray(result["g"]).ravel()
    progress.solve_finished(callback, f, g, int(stats.get("iter_count", 0)))
    if nlp.user_objective is not None:
        # The user's objective, which differs from f for residual-minimising methods.
        f = float(casadi.Function("objective", [nlp.z], [nlp.user_objective])(z))
    feasible = status in (TerminationStatus.LOCALLY_SOLVED, TerminationStatus.OPTIMAL)
    if feasible:
        primal = ResultStatus.FEASIBLE_POINT
    elif status is TerminationStatus.ALMOST_LOCALLY_SOLVED:
        primal = ResultStatus.NEARLY_FEASIBLE_POINT
    else:
        primal = ResultStatus.INFEASIBLE_POINT
    return NLPResult(
        z=z,
        f=f,
        lam_g=np.asarray(result["lam_g"]).ravel(),
        lam_z=np.asarray(result["lam_x"]).ravel(),
        status=status,
        primal_status=primal,
        message=message,
        iterations=int(stats.get("iter_count", 0)),
        build_time=built - started,
        solve_time=solved - built,
        g=g,
        function=function,
    )


def _raised(
    nlp: NLP, solver: str, error: RuntimeError, build_time: float, solve_time: float
) -> NLPResult:
    """The result of a solve in which the plugin raised: OTHER_ERROR, the start point kept,
    and the plugin's own words as the message."""
    lines = [line.strip() for line in str(error).strip().splitlines() if line.strip()]
    reason = re.sub(r"^\.\.\./casadi/\S+: ", "", lines[-1]) if lines else "an exception"
    return NLPResult(
        z=np.asarray(nlp.z0, dtype=float).ravel(),
        f=float("nan"),
        lam_g=np.zeros(nlp.g.numel()),
        lam_z=np.zeros(nlp.z.numel()),
        status=TerminationStatus.OTHER_ERROR,
        primal_status=ResultStatus.NO_SOLUTION,
        message=f"the {solver} plugin raised: {reason}",
        iterations=0,
        build_time=build_time,
        solve_time=solve_time,
        g=None,
    )
