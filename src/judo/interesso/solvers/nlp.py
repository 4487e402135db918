"""Solving the transcribed NLP with a solver by name or object (:mod:`judo.interesso.solvers`).

The backends, their options and status tables live in :mod:`judo.interesso.solvers`; this
module keeps the entry points the rest of Interesso calls.

>>> from judo.interesso.solvers.nlp import IPOPT_STATUS
>>> IPOPT_STATUS["Solve_Succeeded"].name
'LOCALLY_SOLVED'
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from judo.interesso.solvers import IPOPT_STATUS, NLPResult, NLPSolver, solver
from judo.interesso.solvers.functions import block_hessian as _hessian
from judo.interesso.solvers.functions import derivative_options as _derivative_options
from judo.interesso.solvers.nlpsol import InterruptWatch as _InterruptWatch
from judo.interesso.transcription.transcribe import NLP

__all__ = ["IPOPT_STATUS", "NLPResult", "check_solver_options", "solve_nlp"]
__all__ += ["_InterruptWatch", "_derivative_options", "_hessian"]  # the tests' handles


def check_solver_options(which: str | NLPSolver, options: Mapping[str, Any]) -> None:
    """Raise InvalidOption now if the solver cannot run here with ``options``.

    >>> from judo import InvalidOption
    >>> from judo.interesso.solvers.nlp import check_solver_options
    >>> check_solver_options("ipopt", {"max_iter": 100})
    >>> try:
    ...     check_solver_options("ipopt", {"max_itr": 100})
    ... except InvalidOption as error:
    ...     print(error)
    Optimizer(solver='ipopt', solver_options={'max_itr': 100}): IPOPT has no option 'max_itr'; ...
    """
    solver(which).check(options)


def solve_nlp(
    nlp: NLP,
    which: str | NLPSolver,
    options: Mapping[str, Any],
    expand: bool,
    verbose: bool = False,
    function: Any = None,
) -> NLPResult:
    """Solve ``nlp`` from ``nlp.z0`` with the solver ``which`` (exact sparse derivatives);
    with ``function`` (``NLPResult.function`` of an earlier solve of the same NLP, its bounds
    and start free to differ), solve with it, without building anything.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.nlp import solve_nlp
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); bounds = np.zeros(1), np.full(1, 5.0), np.zeros(0), np.zeros(0)
    >>> nlp = NLP(z, (z - 2) ** 2, casadi.MX(0, 1), *bounds, z0=np.ones(1))  # 0 <= z <= 5
    >>> result = solve_nlp(nlp, "ipopt", {}, expand=True)
    >>> result.status.name, round(float(result.z[0]), 6)
    ('LOCALLY_SOLVED', 2.0)
    """
    return solver(which).solve(
        nlp, nlp.z0, options, expand=expand, verbose=verbose, function=function
    )
