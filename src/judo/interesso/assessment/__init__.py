"""Assessment: how accurate a solve is, measured rather than assumed, and why one failed.

The user's tolerance and what derives from it (the NLP's tolerance, the residual bounds of
the integrated residual methods) is one value object (:mod:`~.tolerance`). After each solve,
:mod:`~.accuracy` integrates the dynamics residual of the solution on a Gauss rule finer than
the one solved on, per interval and per state, relative to each state's scale; where judo
estimates costates, :mod:`~.hamiltonian` adds how far the Hamiltonian strays from what the
optimality conditions ask. A failed or poor solve is explained by :mod:`~.diagnose`: which
user functions are not finite at the start and which rows are violated most. The solve on
one mesh (:mod:`judo.interesso.solving`) calls these; the refinement
(:mod:`judo.interesso.refinement`) reads what they found.

>>> from judo.interesso.assessment.tolerance import Tolerance
>>> Tolerance(1e-6).refines, Tolerance(None).refines
(True, False)
"""
