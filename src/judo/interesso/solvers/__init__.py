"""The NLP solvers: each backend a class with its options, capabilities and status table.

To add a backend (after cvxpy's ``Solver``), write one module with a subclass of
:class:`NLPSolver`:

1. Give it a ``name`` and implement :meth:`NLPSolver.solve`: solve the ``NLP`` (``min f(z)``
   s.t. ``lbg <= g(z) <= ubg``, ``lbz <= z <= ubz``) from ``start``. A backend outside CasADi
   evaluates :func:`nlp_functions` (f, g and exact sparse derivatives, as CasADi gives
   IPOPT) and returns :meth:`NLPSolver.result`; it never raises for a failed solve.
2. Implement :meth:`NLPSolver.status`, mapping what the solver reports to
   MathOptInterface's statuses by a table in the module, documented code by code.
3. Set the capabilities the refinement asks for (``takes_tolerance``, ``warm_barrier``,
   ``adaptive_barrier``) and honour them in :meth:`NLPSolver.options`; override
   :meth:`NLPSolver.check` to refuse the user's options when the optimizer is made.
4. Register it by name (:func:`register`), or pass an instance: ``Optimizer(solver=...)``.

A complete backend, SciPy's SLSQP (dense, for small NLPs; no multipliers), solving a model:

>>> import numpy as np
>>> from scipy.optimize import Bounds, NonlinearConstraint, minimize
>>> from judo import DynModel, TerminationStatus, derivative, final, initial, integral
>>> from judo.interesso import Optimizer
>>> from judo.interesso.solvers import NLPSolver, nlp_functions
>>> class Slsqp(NLPSolver):
...     name = "slsqp"
...     def solve(self, nlp, start, options, *, expand=False, verbose=False, function=None):
...         fn = nlp_functions(nlp)
...         g = NonlinearConstraint(fn.g, nlp.lbg, nlp.ubg, jac=lambda z: fn.jac_g(z).toarray())
...         out = minimize(fn.f, start, jac=fn.grad_f, bounds=Bounds(nlp.lbz, nlp.ubz),
...                        constraints=[g], method="SLSQP", options=dict(options))
...         return self.result(nlp, out.x, out.fun, self.status(out), out.message, g=fn.g(out.x))
...     def status(self, out):
...         table = {0: TerminationStatus.LOCALLY_SOLVED, 9: TerminationStatus.ITERATION_LIMIT}
...         return table.get(out.status, TerminationStatus.OTHER_ERROR)
>>> dop = DynModel(Optimizer(solver=Slsqp(), tolerance=None, intervals=4))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == 1)
>>> _ = dop.constraint(final(x) == 0); dop.objective("min", integral(u**2)); dop.optimize()
>>> dop.termination_status().name, round(dop.objective_value(), 6)  # u = -1
('LOCALLY_SOLVED', 1.0)
"""

from judo.interesso.solvers.base import NLPResult, NLPSolver, primal_status
from judo.interesso.solvers.casadi_plugin import CasadiPlugin
from judo.interesso.solvers.functions import NLPFunctions, nlp_functions
from judo.interesso.solvers.ipopt import IPOPT_STATUS, Ipopt
from judo.interesso.solvers.nlpsol import CasadiNlpsol
from judo.interesso.solvers.registry import SOLVERS, register, solver
from judo.interesso.solvers.scipy_trust_constr import TRUST_CONSTR_STATUS, ScipyTrustConstr

__all__ = [
    "IPOPT_STATUS",
    "SOLVERS",
    "TRUST_CONSTR_STATUS",
    "CasadiNlpsol",
    "CasadiPlugin",
    "Ipopt",
    "NLPFunctions",
    "NLPResult",
    "NLPSolver",
    "ScipyTrustConstr",
    "nlp_functions",
    "primal_status",
    "register",
    "solver",
]
