"""Mesh refinement: the loop of solves until the accuracy holds, and its strategies.

The loop (:mod:`~judo.interesso.refinement.driver`) is a small driver over an immutable
:class:`~judo.interesso.refinement.state.LoopState`. After each solve it asks its policies in
order (:mod:`~judo.interesso.refinement.policies`: the rescue of a failed first solve, the
check of the pins at switches, the stop once the tolerance holds, the tightening of a stalled
refinement, the chattering remedy, and the next mesh), each of which returns a
:class:`~judo.interesso.refinement.state.Decision` and writes into nothing another holds. The
final :class:`~judo.interface.solution.Solution` is built once from the chosen solve and the
loop's record (:mod:`~judo.interesso.refinement.finish`). Where each next mesh is split or
raised is a :class:`Refinement` strategy (:class:`PHRefinement` by default).

>>> import numpy as np
>>> from judo.interesso.refinement import PHRefinement
>>> from judo.interesso.mesh import Mesh
>>> PHRefinement().refine(Mesh.uniform(2, 3), np.array([1e-9, 1e-4]), tolerance=1e-6).degrees
(3, 8)
"""

from judo.interesso.refinement.ph import PHRefinement, Refinement

__all__ = ["PHRefinement", "Refinement"]
