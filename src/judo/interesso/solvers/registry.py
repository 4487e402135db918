"""The NLP solvers by name (after scipy's ``METHODS``): ``Optimizer(solver="...")``'s sugar.

>>> from judo.interesso.solvers.registry import SOLVERS, solver
>>> sorted(SOLVERS), solver("fatrop")
(['ipopt', 'scipy-trust-constr'], CasadiPlugin('fatrop'))
"""

from __future__ import annotations

from collections.abc import Callable

from judo.interesso.solvers.base import NLPSolver
from judo.interesso.solvers.casadi_plugin import CasadiPlugin
from judo.interesso.solvers.ipopt import Ipopt
from judo.interesso.solvers.scipy_trust_constr import ScipyTrustConstr

__all__ = ["SOLVERS", "register", "solver"]

# Each backend by its name; any other name is a plugin of CasADi's nlpsol (CasadiPlugin).
SOLVERS: dict[str, Callable[[], NLPSolver]] = {
    "ipopt": Ipopt,
    "scipy-trust-constr": ScipyTrustConstr,
}


def register(name: str, factory: Callable[[], NLPSolver]) -> None:
    """Make ``Optimizer(solver=name)`` solve with ``factory()`` (a class, say).

    >>> from judo.interesso.solvers.registry import SOLVERS, register, solver
    >>> from judo.interesso.solvers.ipopt import Ipopt
    >>> register("my-ipopt", Ipopt); solver("my-ipopt")
    Ipopt()
    >>> del SOLVERS["my-ipopt"]
    """
    SOLVERS[name] = factory


def solver(which: str | NLPSolver) -> NLPSolver:
    """The solver named ``which`` (a registered one, else CasADi's nlpsol plugin of that
    name), or ``which`` itself if it is one.

    >>> from judo.interesso.solvers.registry import solver
    >>> solver("ipopt"), solver("sqpmethod"), solver(solver("ipopt"))
    (Ipopt(), CasadiPlugin('sqpmethod'), Ipopt())
    """
    if isinstance(which, NLPSolver):
        return which
    factory = SOLVERS.get(which)
    return factory() if factory is not None else CasadiPlugin(which)
