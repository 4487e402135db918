"""judo.interface: the solver-independent description of dynamic optimisation problems.

After Julia's DynOptInterface: a :class:`Problem` of phases, dynamic variables and functions in
sets; an :class:`AbstractOptimizer` that any solver implements; statuses with MathOptInterface's
names; typed errors; and, in :mod:`judo.interface.testing`, a mock optimizer and reference
problems with known optima.

>>> from judo.interface import Problem, TerminationStatus
>>> Problem().phases, TerminationStatus.LOCALLY_SOLVED.is_success
([], True)
"""

from judo.interface import text as _text  # noqa: F401  (installs the printer of expressions)
from judo.interface.arrays import ExpressionArray
from judo.interface.calls import BinaryFunction, IfElse, Lookup
from judo.interface.errors import (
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
from judo.interface.expressions import (
    At,
    Binary,
    Comparison,
    Constant,
    Derivative,
    Expression,
    Final,
    Initial,
    Integral,
    NamedRef,
    PhaseTime,
    Unary,
    VariableRef,
)
from judo.interface.optimizer import AbstractOptimizer, OptimizerLike
from judo.interface.problem import (
    Constraint,
    ConstraintKind,
    DynamicEquation,
    Objective,
    ObjectiveSense,
    PhaseData,
    Problem,
    VariableData,
    at_fraction,
    classify,
    conditioned_controls,
    structure,
)
from judo.interface.sensitivity import Sensitivities, SolutionDerivative
from judo.interface.sets import EqualTo, GreaterThan, Interval, LessThan, Set
from judo.interface.solution import Solution, SolveSummary
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.tables import Interpolant
from judo.interface.trajectory import Trajectory

__all__ = [
    "AbstractOptimizer",
    "OptimizerLike",
    "At",
    "Binary",
    "BinaryFunction",
    "Comparison",
    "Constant",
    "Constraint",
    "ConstraintKind",
    "Derivative",
    "DynamicEquation",
    "EqualTo",
    "Expression",
    "ExpressionArray",
    "Final",
    "GreaterThan",
    "IfElse",
    "Initial",
    "Integral",
    "Interpolant",
    "Interval",
    "InvalidBound",
    "InvalidModel",
    "InvalidOption",
    "JudoError",
    "JudoWarning",
    "LessThan",
    "Lookup",
    "ModelError",
    "NamedRef",
    "NoSolution",
    "Objective",
    "ObjectiveSense",
    "OptimizeNotCalled",
    "SolutionFileError",
    "PhaseData",
    "PhaseTime",
    "Problem",
    "ResultStatus",
    "Set",
    "Sensitivities",
    "Solution",
    "SolutionDerivative",
    "SolveSummary",
    "TerminationStatus",
    "Trajectory",
    "Unary",
    "UnsupportedError",
    "VariableData",
    "VariableNotOwned",
    "VariableRef",
    "WarmstartError",
    "at_fraction",
    "classify",
    "conditioned_controls",
    "structure",
]
