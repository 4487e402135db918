"""Sensitivity: how a solved problem's answer moves with its parameters, without re-solving.

:mod:`~.kkt` differentiates the KKT system of a solved NLP along a parameter's column
(``dz*/dp``), with the active set read from the multipliers; :mod:`~.trajectories` reads that
derivative back as the user's trajectories, statics, end values and phase times, behind the
:class:`~judo.interface.sensitivity.Sensitivities` contract of the interface. The solve on one
mesh (:mod:`judo.interesso.solving.meshsolve`) attaches it to its solution.

>>> from judo.interesso.sensitivity.trajectories import KKTSensitivities
>>> KKTSensitivities.__mro__[1].__name__
'Sensitivities'
"""
