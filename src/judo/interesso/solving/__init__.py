"""Solving: one solve on one mesh, and the variants that repeat it.

:mod:`~.meshsolve` is the unit the refinement repeats: transcribe the problem on a mesh
(:mod:`judo.interesso.transcription`), solve the NLP with the chosen backend
(:mod:`judo.interesso.solvers`), read the point back and assess it
(:mod:`judo.interesso.assessment`), all returned as one named result. :mod:`~.receding`
keeps one transcription on a fixed mesh and solves it again and again, warm-started, for
model predictive control (:mod:`judo.mpc`). :mod:`~.progress` shows a live line per mesh while
the solver runs. The loop over meshes is :mod:`judo.interesso.refinement`.

>>> from judo.interesso.solving.meshsolve import MeshSolver
>>> MeshSolver.__name__
'MeshSolver'
"""
