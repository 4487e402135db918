"""The solves a method makes on one mesh: its :class:`Scheme`.

A scheme sequences NLP solves through the callable it is given (``solve(problem,
discretisation, data=..., warm=...)``, one transcription and NLP solve each, see
:class:`~judo.interesso.solving.meshsolve.OnMesh`) and returns the one the refinement goes on from.
It
never transcribes: what becomes rows is the discretisation's
(:mod:`judo.interesso.methods.discretisation`), and the ``data`` it hands a solve is opaque to
everything but that discretisation.

>>> from judo.interesso.methods import Collocation
>>> from judo.interesso.methods.scheme import OneSolve
>>> Collocation().scheme
OneSolve()
"""

from __future__ import annotations

import logging
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.assessment.tolerance import Tolerance
    from judo.interesso.methods.discretisation import Discretisation
    from judo.interface.problem import Problem

__all__ = ["OneSolve", "Scheme", "SolveOnMesh"]

LOG = logging.getLogger("judo.interesso")


class SolveOnMesh(Protocol):
    """One NLP solve on the meshes of a refinement iteration, as a scheme calls it: it returns
    a :class:`~judo.interesso.solving.meshsolve.MeshSolve` (typed ``Any`` here, so that this module,
    which the transcription's methods import, names nothing of the solve).

    ``warm`` says that the problem's guesses are a solution on an earlier mesh; ``tolerance``
    is the solve's resolved tolerance.

    >>> from judo.interesso.methods.scheme import SolveOnMesh
    >>> SolveOnMesh.__call__.__name__
    '__call__'
    """

    @property
    def tolerance(self) -> Tolerance: ...

    def __call__(
        self,
        problem: Problem,
        method: Discretisation,
        *,
        data: object = None,
        warm: bool = False,
    ) -> Any: ...


class Scheme(ABC):
    """The sequence of solves of a method on one mesh.

    To implement one, implement :meth:`solve_on_mesh`: call ``solve`` as often as the scheme
    needs, each time with the discretisation to transcribe by (``method`` itself, or another
    such as the collocation a residual method starts from) and the ``data`` that
    discretisation reads, and return the :class:`~judo.interesso.solving.meshsolve.MeshSolve` the
    refinement goes on from. A scheme holds nothing between calls.

    >>> from judo.interesso.methods import IntegratedResiduals
    >>> IntegratedResiduals("penalty").scheme
    FromCollocation()
    """

    @abstractmethod
    def solve_on_mesh(
        self, problem: Problem, method: Discretisation, solve: SolveOnMesh, warm: bool = False
    ) -> Any:
        """The solve(s) of ``method`` on one mesh (a
        :class:`~judo.interesso.solving.meshsolve.MeshSolve`); ``warm``: ``problem``'s guesses are a
        solution on an earlier mesh."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


@dataclass(frozen=True, repr=False)
class OneSolve(Scheme):
    """One solve; started from an earlier mesh's solution it begins with a small barrier
    (measured: the shuttle's second solve fell from 21 to 10 iterations, the cart-pole's from
    13 to 4), and if that fails it is solved again from the same start with the solver's
    default barrier.

    >>> from judo.interesso.methods.scheme import OneSolve
    >>> OneSolve()
    OneSolve()
    """

    def solve_on_mesh(
        self, problem: Problem, method: Discretisation, solve: SolveOnMesh, warm: bool = False
    ) -> Any:
        solved = solve(problem, method, warm=warm)
        status = solved.status
        # Not after the wall-time limit either: the time it allowed is spent (a check's budget).
        spent = (TerminationStatus.INTERRUPTED, TerminationStatus.TIME_LIMIT)
        if not warm or status.is_success or status in spent:
            return solved
        LOG.info("the warm-started solve ended %s; solving again with the default barrier", status)
        return solve(problem, method)
