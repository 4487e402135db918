"""Transcription methods: collocation and the integrated residual family, behind one base.

>>> from judo.interesso.methods import Bounded, Collocation, IntegratedResiduals
>>> Collocation().name, IntegratedResiduals("penalty").mode, Bounded().describe()
('collocation', 'penalty', 'integrated residuals (bounded)')
"""

from judo.interesso.methods.base import AddConstraint, Imposed, Method, PhaseDynamics
from judo.interesso.methods.collocation import Collocation
from judo.interesso.methods.discretisation import Discretisation
from judo.interesso.methods.integrated_residuals import IntegratedResiduals
from judo.interesso.methods.residual_modes import Alternating, Bounded, Feasibility, Penalty
from judo.interesso.methods.scheme import OneSolve, Scheme

__all__ = [
    "AddConstraint",
    "Alternating",
    "Bounded",
    "Collocation",
    "Discretisation",
    "Feasibility",
    "Imposed",
    "IntegratedResiduals",
    "Method",
    "OneSolve",
    "Penalty",
    "PhaseDynamics",
    "Scheme",
]
