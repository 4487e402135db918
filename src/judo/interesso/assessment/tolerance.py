"""The accuracy a solve is asked for, and everything that is derived from it, in one place.

``Optimizer(tolerance=...)`` is resolved once, at the start of ``optimize``, into a
:class:`Tolerance`, which every part that depends on it reads: the assessment (met or not),
the refinement (which intervals to refine), the NLP solver's own tolerance, and the residual
methods' bounds and slacks.

>>> from judo.interesso.assessment.tolerance import Tolerance
>>> tolerance = Tolerance(1e-6)
>>> tolerance.refines, tolerance.residual_bound, tolerance.nlp_tol()
(True, 1e-12, 1e-08)
>>> Tolerance(None).refines, Tolerance(None).nlp_tol()
(False, None)
"""

from __future__ import annotations

from dataclasses import dataclass

from judo.interface.errors import InvalidOption

__all__ = ["Tolerance"]

# On a fixed mesh (no tolerance), the alternating residual method still bounds the objective
# of its residual step by collocation's plus a relative slack: this one.
FIXED_MESH_SLACK = 1e-6

# IPOPT's tol is at most this, and at least NLP_TOL_FLOOR however often it is tightened.
NLP_TOL_CEILING = 1e-8
NLP_TOL_FLOOR = 1e-13


@dataclass(frozen=True)
class Tolerance:
    """The accuracy to refine the mesh to, or None for one solve on the given mesh.

    Attributes:
        value: the tolerance every assessed error must meet (see
            :mod:`judo.interesso.assessment.accuracy`), or None.
        tightened: how many times the NLP tolerance was tightened by 100 after a stalled
            refinement (see :meth:`tighter`).

    >>> from judo.interesso.assessment.tolerance import Tolerance
    >>> Tolerance(1e-4).objective_slack(2.0), Tolerance(1e-4).residual_bound
    (0.0002, 1e-08)
    """

    value: float | None
    tightened: int = 0

    @property
    def refines(self) -> bool:
        """Whether the mesh is refined until the tolerance holds (else: one solve)."""
        return self.value is not None

    @property
    def residual_bound(self) -> float:
        """The bound on every interval's integrated squared residual ``E_ki``: tolerance^2,
        since the assessed error is ``sqrt(E_ki)`` (see
        :mod:`judo.interesso.methods.integrated_residuals`)."""
        if self.value is None:
            raise InvalidOption("a residual bound needs Optimizer(tolerance=...), got None")
        return self.value**2

    @property
    def residual_floor(self) -> float:
        """The least bound the alternating method relaxes ``E_ki`` to (tolerance^2, or a tiny
        positive number on a fixed mesh).

        >>> from judo.interesso.assessment.tolerance import Tolerance
        >>> Tolerance(None).residual_floor
        1e-30
        """
        return max(1e-30, 0.0 if self.value is None else self.value**2)

    def objective_slack(self, objective: float) -> float:
        """How far the alternating method's residual step may raise the objective it starts
        from: the tolerance relative to ``max(1, |objective|)``.

        >>> from judo.interesso.assessment.tolerance import Tolerance
        >>> Tolerance(1e-4).objective_slack(500.0)
        0.05
        """
        relative = FIXED_MESH_SLACK if self.value is None else self.value
        return max(1.0, abs(objective)) * relative

    def nlp_tol(self) -> float | None:
        """IPOPT's ``tol``: a hundredth of the tolerance, at most 1e-8, divided by 100 for each
        tightening, at least 1e-13 (None: IPOPT's own default, for one solve). The assessed
        residual cannot fall below what the NLP solver leaves in the defects.

        >>> from judo.interesso.assessment.tolerance import Tolerance
        >>> Tolerance(1e-7).nlp_tol(), Tolerance(1e-6, tightened=1).nlp_tol()
        (1e-09, 1e-10)
        """
        if self.value is None:
            return None
        tol = min(NLP_TOL_CEILING, 1e-2 * self.value) * 1e-2**self.tightened
        return max(tol, NLP_TOL_FLOOR)

    def tighter(self) -> Tolerance | None:
        """The same tolerance with the NLP's tightened by 100, or None once it is at 1e-12.

        >>> from judo.interesso.assessment.tolerance import Tolerance
        >>> Tolerance(1e-6).tighter().nlp_tol()
        1e-10
        """
        tol = self.nlp_tol()
        if tol is None or tol <= 1e-12:
            return None
        return Tolerance(self.value, self.tightened + 1)
