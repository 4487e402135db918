"""judo.interesso: the integrated residuals solver (direct transcription through CasADi).

>>> from judo import interesso
>>> interesso.Optimizer(points=interesso.Radau(3), intervals=50)
interesso.Optimizer(points=Radau(3), 50 intervals, tolerance=1e-06, solver='ipopt')
"""

from judo.interesso.mesh import Mesh
from judo.interesso.methods import Collocation, IntegratedResiduals, Method
from judo.interesso.optimizer import Optimizer
from judo.interesso.points import Gauss, Lobatto, Points, Radau, RadauIIA
from judo.interesso.refinement import PHRefinement, Refinement

__all__ = [
    "Collocation",
    "IntegratedResiduals",
    "Method",
    "Gauss",
    "Lobatto",
    "Mesh",
    "Optimizer",
    "PHRefinement",
    "Points",
    "Radau",
    "RadauIIA",
    "Refinement",
]
