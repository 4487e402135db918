"""Model-predictive control on a judo model: a receding-horizon :class:`Controller` whose
``step(state, time)`` re-solves the model on a fixed mesh from its shifted last plan
(building nothing), and :func:`simulate`, a closed loop with a plant, disturbances and
measurement noise whose :class:`ClosedLoop` ``judo.plot`` draws.

The model's initial state is parameters (``x0 = dop.parameter("x0", 0.0)`` and
``dop.constraint(initial(x) == x0)``); the controller writes each measured state into them.
See the guide's page *Model-predictive control*.

>>> from judo.mpc import Controller, simulate
>>> Controller.__name__, simulate.__name__
('Controller', 'simulate')
"""

from judo.mpc.controller import Controller, StepRecord
from judo.mpc.simulate import ClosedLoop, SampledTrajectory, simulate

__all__ = ["ClosedLoop", "Controller", "SampledTrajectory", "StepRecord", "simulate"]
