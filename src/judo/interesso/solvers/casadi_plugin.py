"""The NLP solver plugins of CasADi other than IPOPT that Interesso runs, and those it refuses.

The other plugins CasADi carries that load here are run the same way: silenced (their own
printing, and what the libraries under them print to the terminal, is captured unless
``Optimizer(verbose=True)``), their return codes mapped to MathOptInterface's statuses
through CasADi's unified status, and an exception raised inside the solve returned as an
honest status naming the plugin. A plugin that cannot solve even ``min z^2`` here (a missing
linear solver, a missing library) or that cannot take the NLP Interesso builds is refused
when the optimizer is made, with the reason.

>>> from judo.interesso.solvers.casadi_plugin import REFUSED, plugin_status
>>> sorted(REFUSED)
['ampl', 'scpgen']
>>> plugin_status("sqpmethod", {"success": False, "unified_return_status": "SOLVER_RET_LIMITED"})
<TerminationStatus.ITERATION_LIMIT: ...>
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from judo.interesso.solvers.nlpsol import CasadiNlpsol, quiet
from judo.interface.errors import InvalidOption
from judo.interface.status import TerminationStatus

__all__ = ["REFUSED", "UNIFIED_STATUS", "CasadiPlugin", "plugin_options", "plugin_status"]

# Plugins that load but cannot solve what Interesso builds, and why.
REFUSED: dict[str, str] = {
    "ampl": "CasADi's 'ampl' plugin takes SX expressions only, and Interesso builds MX graphs",
    "scpgen": "CasADi's 'scpgen' is marked under development and needs a QP solver of its own; "
    "use 'sqpmethod' for an SQP method",
}

# CasADi's unified return status (any plugin's) to MathOptInterface's statuses.
UNIFIED_STATUS: dict[str, TerminationStatus] = {
    "SOLVER_RET_SUCCESS": TerminationStatus.LOCALLY_SOLVED,
    "SOLVER_RET_LIMITED": TerminationStatus.ITERATION_LIMIT,
    "SOLVER_RET_NAN": TerminationStatus.NUMERICAL_ERROR,
    "SOLVER_RET_INFEASIBLE": TerminationStatus.LOCALLY_INFEASIBLE,
    "SOLVER_RET_EXCEPTION": TerminationStatus.OTHER_ERROR,
    "SOLVER_RET_UNKNOWN": TerminationStatus.OTHER_ERROR,
}

# Return codes that say more than the unified status, by their text (several SQP plugins).
RETURN_STATUS: dict[str, TerminationStatus] = {
    "Maximum_Iterations_Exceeded": TerminationStatus.ITERATION_LIMIT,
    "Search_Direction_Becomes_Too_Small": TerminationStatus.SLOW_PROGRESS,
    "Infeasible_Problem_Detected": TerminationStatus.LOCALLY_INFEASIBLE,
    "Maximum_WallTime_Exceeded": TerminationStatus.TIME_LIMIT,
    "Maximum_CpuTime_Exceeded": TerminationStatus.TIME_LIMIT,
}

# What a QP subproblem solver needs so that its failure is the SQP method's status, not an
# exception.
_SQP = {"qpsol_options": {"error_on_fail": False}}
_DEFAULTS: dict[str, dict[str, Any]] = {
    "sqpmethod": _SQP,
    "qrsqp": _SQP,
    "feasiblesqpmethod": _SQP,
}


def plugin_options(solver: str, options: Mapping[str, Any]) -> dict[str, Any]:
    """CasADi's options for a plugin other than IPOPT: judo's defaults, then the user's (a
    dict option of both is merged, the user's entries winning).

    >>> from judo.interesso.solvers.casadi_plugin import plugin_options
    >>> plugin_options("sqpmethod", {"max_iter": 5})["qpsol_options"]
    {'error_on_fail': False}
    """
    merged: dict[str, Any] = {"print_time": False}
    for key, value in _DEFAULTS.get(solver, {}).items():
        merged[key] = dict(value) if isinstance(value, dict) else value
    for key, value in options.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = {**merged[key], **value}
        else:
            merged[key] = value
    return merged


def plugin_status(solver: str, stats: Mapping[str, Any]) -> TerminationStatus:
    """The status of a solve by a plugin other than IPOPT, from CasADi's stats: the return
    code's if :data:`RETURN_STATUS` has it, LOCALLY_SOLVED on success, else the unified
    status's by :data:`UNIFIED_STATUS` (never a success when CasADi says it failed).

    >>> from judo.interesso.solvers.casadi_plugin import plugin_status
    >>> plugin_status("bonmin", {"success": True, "return_status": "SUCCESS"}).name
    'LOCALLY_SOLVED'
    """
    message = str(stats.get("return_status", ""))
    if message in RETURN_STATUS:
        return RETURN_STATUS[message]
    if stats.get("success"):
        return TerminationStatus.LOCALLY_SOLVED
    unified = str(stats.get("unified_return_status", "SOLVER_RET_UNKNOWN"))
    status = UNIFIED_STATUS.get(unified, TerminationStatus.OTHER_ERROR)
    if status is TerminationStatus.LOCALLY_SOLVED:  # unified success, yet success is False
        return TerminationStatus.OTHER_ERROR
    return status


class CasadiPlugin(CasadiNlpsol):
    """Another plugin of CasADi's ``nlpsol`` by its name (``sqpmethod``, ``fatrop``,
    ``bonmin``, ...): judo's defaults under the user's options, its output captured unless
    verbose, statuses by :func:`plugin_status`; no capability of IPOPT's.

    >>> from judo.interesso.solvers.casadi_plugin import CasadiPlugin
    >>> plugin = CasadiPlugin("sqpmethod")
    >>> plugin.name, plugin.takes_tolerance, plugin.casadi_options({}, False)["qpsol_options"]
    ('sqpmethod', False, {'error_on_fail': False})
    """

    # nlpsol's own functions, all of them: fatrop evaluates the Lagrangian's gradient
    # ``nlp_grad`` that IPOPT does without ("No function nlp_grad" and an abort without it).
    oracle_options: Mapping[str, Any] = {}

    def __init__(self, name: str) -> None:
        self.name = name

    def casadi_options(self, user: Mapping[str, Any], expand: bool) -> dict[str, Any]:
        """judo's defaults for the plugin, then the user's (:func:`plugin_options`)."""
        return {"expand": expand, "error_on_fail": False, **plugin_options(self.name, user)}

    def create(self, problem: dict, casadi_options: dict, user: Mapping[str, Any]) -> Any:
        """``casadi.nlpsol``, refusing a plugin of :data:`REFUSED` with the reason."""
        if self.name in REFUSED:
            raise InvalidOption(
                f"Optimizer(solver={self.name!r}): {REFUSED[self.name]}; use 'ipopt' (the "
                "default), or another plugin such as 'sqpmethod', 'fatrop' or 'bonmin'"
            )
        return super().create(problem, casadi_options, user)

    def check(self, user: Mapping[str, Any]) -> None:
        """Refuse a plugin of :data:`REFUSED`, or one that cannot be created with the
        ``user``'s options or cannot solve even ``min z^2`` here, with the reason."""
        solver = self.name
        import casadi

        z = casadi.MX.sym("z")
        function = self.create({"x": z, "f": z**2, "g": z}, self.casadi_options(user, False), user)
        # A plugin may load yet fail to solve anything here (a linear solver it needs is not
        # installed, say): solve min z^2 now, so that it is refused here with the reason.
        try:
            with quiet(True):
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
                f"Optimizer(solver={solver!r}, solver_options={dict(user)!r}): the {solver} "
                f"plugin loads but cannot solve even min z^2 here: {reason}; use 'ipopt' (the "
                "default), or give the plugin options that avoid it"
            ) from error

    def status(self, stats: Any) -> TerminationStatus:
        """The status of the plugin's solve (:func:`plugin_status`)."""
        return plugin_status(self.name, stats)
