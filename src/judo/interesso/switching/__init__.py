"""Switching: non-smooth controls, found on a solution and put on the mesh.

After a solve, :mod:`~.switches` finds where a control jumps or meets a bound, :mod:`~.kinks`
where a model function of the states crosses zero, and :mod:`~.junctions` gathers both for a
whole problem (with the arcs on either side). :mod:`~.switch_mesh` places mesh boundaries at
those switches, :mod:`~.free_boundaries` makes them free in the next transcription (with the
control pinned beside them), and :mod:`~.guards` holds bounds between the nodes where the
solved polynomials overshot them; :mod:`~.pins` checks afterwards whether the pins held. A
control that chatters instead gets the remedy of :mod:`~.smoothing`: any method wrapped with a
small penalty on the control's steps. The refinement loop
(:mod:`judo.interesso.refinement`) decides when each of these runs.

>>> import numpy as np
>>> from judo.interesso.switching.switches import chattering
>>> chattering(np.array([0.0, 0.1, -0.1, 0.1, -0.1, 0.0]), -1.0, 1.0)
True
"""
