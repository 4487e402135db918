"""Transcription: how a problem becomes an NLP, and how an NLP point becomes results again.

A phase's mesh gives its nodes, differentiation and quadrature (:mod:`~.grid`);
:mod:`~.transcribe` lays out each phase's variables, asks the user's method
(:mod:`judo.interesso.methods`) for the rows of its dynamics, and adds the path, boundary and
linkage rows (:mod:`~.ends`, :mod:`~.rows`, :mod:`~.switch_points` for switches made free),
with starts and scales from the user's guesses and bounds (:mod:`~.starts`). The result is an
:class:`~judo.interesso.transcription.mapping.NLP` with its inverse map
(:mod:`~.mapping`); :mod:`~.readback` turns a solved point back into the user's
trajectories (:mod:`~.solution`, the method's own piecewise polynomials) and duals, and
:mod:`~.periodic` wraps angle controls. Nothing here solves or refines: that is
:mod:`judo.interesso.solving` and :mod:`judo.interesso.refinement`.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.points import Radau
>>> from judo.interesso.transcription.grid import Grid
>>> Grid.__name__
'Grid'
"""
