"""judo: dynamic optimisation (optimal control) in Python.

The JuDO modelling language over a solver-independent interface (:mod:`judo.interface`),
solved by Interesso (:mod:`judo.interesso`), direct transcription on Legendre points through
CasADi and IPOPT.

>>> from judo import DynModel, initial, final, derivative, integral
>>> from judo import interesso
>>> dop = DynModel(interesso.Optimizer)
>>> t = dop.phase("t")
>>> _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x = dop.variable("x", defined_on=t)
>>> u = dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u)
>>> _ = dop.constraint(initial(x) == 1); _ = dop.constraint(final(x) == 0)
>>> dop.objective("min", integral(u**2))
>>> dop.optimize()
>>> round(dop.objective_value(), 8)  # the straight line x = 1 - t, u = -1
1.0
"""

from judo import interface
from judo._version import __version__ as __version__
from judo.batch import BatchResult, CaseResult, solve_batch
from judo.interface import elementary as _elementary
from judo.interface.arrays import ExpressionArray
from judo.interface.elementary import *  # noqa: F403  (judo.sin, ...: see __all__ below)
from judo.interface.errors import (
    BatchError,
    InvalidBound,
    InvalidModel,
    InvalidOption,
    JudoError,
    JudoWarning,
    ModelError,
    NoSolution,
    OptimizeNotCalled,
    SolutionFileError,
    UnsupportedError,
    VariableNotOwned,
    WarmstartError,
)
from judo.interface.functions import if_else, pi
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.tables import Interpolant, interpolant
from judo.interface.trajectory import Trajectory
from judo.model import (
    ArrayTrajectory,
    ConstraintRef,
    DynModel,
    NamedExpression,
    Phase,
    Variable,
    Verification,
    derivative,
    dyn_dual,
    dyn_value,
    final,
    initial,
    integral,
    optimize,
    phase_final,
    phase_initial,
    value,
    verify,
    warmstart,
)
from judo.plotting import plot, plot_accuracy, plot_path

__all__ = [
    "ArrayTrajectory",
    "BatchError",
    "BatchResult",
    "CaseResult",
    "ConstraintRef",
    "DynModel",
    "ExpressionArray",
    "Interpolant",
    "InvalidBound",
    "InvalidModel",
    "InvalidOption",
    "JudoError",
    "JudoWarning",
    "ModelError",
    "NamedExpression",
    "NoSolution",
    "OptimizeNotCalled",
    "SolutionFileError",
    "Phase",
    "ResultStatus",
    "TerminationStatus",
    "Trajectory",
    "UnsupportedError",
    "Variable",
    "VariableNotOwned",
    "Verification",
    "WarmstartError",
    "if_else",
    "pi",
    "derivative",
    "dyn_dual",
    "dyn_value",
    "final",
    "initial",
    "integral",
    "interesso",  # noqa: F405  (imported on first use, by __getattr__ below)
    "interface",
    "interpolant",
    "optimize",
    "phase_final",
    "phase_initial",
    "plot",
    "plot_accuracy",
    "plot_path",
    "solve_batch",
    "value",
    "verify",
    "warmstart",
]
__all__ += _elementary.__all__  # the elementary functions, from their registry


def __getattr__(name: str) -> object:
    # Interesso imports CasADi, so it is loaded on first use: the modelling layer runs without it.
    if name == "interesso":
        import importlib

        return importlib.import_module("judo.interesso")
    raise AttributeError(f"module 'judo' has no attribute {name!r}")
