"""What the refinement loop carries from one solve to the next, and what a policy decides.

Both are frozen: a policy returns a new :class:`LoopState` inside its :class:`Decision`, and the
driver is the only one to move from one state to the next.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.methods import Collocation
>>> from judo.interesso.points import RadauIIA
>>> from judo.interesso.refinement.state import LoopState
>>> from judo.interesso.assessment.tolerance import Tolerance
>>> state = LoopState((Mesh.uniform(4, 3),), Collocation(), RadauIIA, Tolerance(1e-6), None)
>>> state.replace(pinning=False).pinning, state.pinning
(False, True)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interesso.solving.meshsolve import Cost, MeshSolve

if TYPE_CHECKING:
    from judo.interesso.assessment.tolerance import Tolerance
    from judo.interesso.methods.base import Method
    from judo.interesso.points import Points
    from judo.interface.problem import Problem
    from judo.interface.records import RefinementStep

__all__ = ["Assessed", "Decision", "Entry", "LoopState"]

# A phase's mesh of the solve before, with that solve's error of each interval (None, None
# before the first).
Assessed = tuple[Mesh | None, np.ndarray | None]


@dataclass(frozen=True)
class LoopState:
    """The refinement loop between two solves.

    Attributes:
        meshes: each phase's mesh of the next solve.
        method: the method it is solved by (the user's, or the user's smoothed by the remedy).
        family: the point family (the user's, unless a rescue moved it).
        tolerance: the resolved tolerance (a stalled refinement tightens the NLP's).
        start: the problem with the guesses of the next solve (the last solution's, after
            the first).
        warm: whether ``start``'s guesses are a solution on an earlier mesh.
        pinning: whether switches are placed on the mesh with the controls pinned beside them
            (until a pin proves wrong).
        previous: each phase's mesh of the solve before, with its interval errors.
        last_objective: the objective of the last usable solve.
        shares: how much of the controls chattered, and the error, solve by solve.
        iteration: the number of refined solves so far.
        checks: how far the objective moved on each failed check on halved meshes.
    """

    meshes: tuple[Mesh, ...]
    method: Method
    family: type[Points]
    tolerance: Tolerance
    start: Problem
    warm: bool = False
    pinning: bool = True
    previous: tuple[Assessed, ...] = ()
    last_objective: float | None = None
    shares: tuple[tuple[float, float], ...] = ()
    iteration: int = 0
    checks: tuple[float, ...] = ()

    def replace(self, **changes: Any) -> LoopState:
        """This state with ``changes`` (see the module's example)."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class Decision:
    """What a policy decided after a solve.

    Attributes:
        state: the state to go on from.
        solved: a solve that replaces the one the policy was given (a rescue's, or the solve
            again without pins), or None to keep it.
        cost: what the policy's own solves cost.
        notes: what it did, for the summary.
        stop: whether the loop ends here.
        append: whether ``solved`` is a new solve of the record (else it replaces the last).
        proceed: whether the next policies are asked too (the decision only amended the
            solve).

    >>> from judo.interesso.refinement.state import Decision
    >>> Decision(None, stop=True).notes
    ()
    """

    state: LoopState
    solved: MeshSolve | None = None
    cost: Cost = Cost()
    notes: tuple[str, ...] = ()
    stop: bool = False
    append: bool = False
    proceed: bool = False


class Entry(NamedTuple):
    """One solve of the loop's record: the solve, the method it was made by, and its row of
    the summary's refinement table.

    >>> from judo.interesso.refinement.state import Entry
    >>> Entry._fields
    ('solved', 'method', 'step')
    """

    solved: MeshSolve
    method: Method
    step: RefinementStep
