"""Compilation: the model's expression trees as CasADi functions, built once per function.

:mod:`~.compile` folds each of a phase's expression trees (dynamics, path constraints,
integrands, the kinks' arguments) and the boundary terms into one CasADi function each, so
that the transcription maps them over all nodes and building the NLP costs Python time
independent of the mesh size. :mod:`~.resimulation` evaluates a phase's compiled dynamics on
numpy arrays, for the checks that re-integrate a solution. The transcription
(:mod:`judo.interesso.transcription`) and the optimizer call these; nothing here knows a mesh.

>>> from judo.interesso.compilation.compile import function_name
>>> function_name("phase", "burn", 0)
'phase_burn'
"""
