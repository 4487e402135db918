"""Transcription methods: collocation and the integrated residual family, behind one base.

>>> from judo.interesso.methods import Collocation, IntegratedResiduals
>>> Collocation().name, IntegratedResiduals("penalty").mode
('collocation', 'penalty')
"""

from judo.interesso.methods.base import Imposed, Method, PhaseDynamics
from judo.interesso.methods.collocation import Collocation
from judo.interesso.methods.integrated_residuals import IntegratedResiduals

__all__ = ["Collocation", "Imposed", "IntegratedResiduals", "Method", "PhaseDynamics"]
