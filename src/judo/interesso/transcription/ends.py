"""A phase's values where boundary terms read them: its ends (``initial``, ``final``), the
times of its ``x.at(...)`` terms, and the boundary conditions that are bounds of its end
nodes.

>>> from judo.interesso import Mesh
>>> from judo.interesso.transcription.grid import Grid
>>> from judo.interesso.transcription.ends import ends
>>> import casadi
>>> x0, xf, u0, uf, t0, tf = ends(Grid(Mesh.uniform(2, 2)), casadi.MX.sym("X", 1, 5),
...                               casadi.MX.sym("U", 1, 4), casadi.MX(0.0), casadi.MX(1.0))
>>> x0.shape, uf.shape
((1, 1), (1, 1))
"""

from __future__ import annotations

import casadi
import numpy as np

from judo.interesso.transcription.grid import Grid
from judo.interface.errors import InvalidOption
from judo.interface.expressions import Final, Initial, VariableRef
from judo.interface.problem import Constraint, ConstraintKind, Problem

__all__ = ["ends", "state_end", "values_at"]


def state_end(constraint: Constraint, problem: Problem) -> tuple[int, int] | None:
    """``(state index, node)`` if the constraint is ``initial(x)`` or ``final(x)`` of a state
    in a set (node 0 or -1), which the transcription imposes as a bound; else None.

    >>> from judo.interface import Constraint, ConstraintKind, Final, Problem
    >>> from judo.interface.sets import EqualTo
    >>> from judo.interesso.transcription.ends import state_end
    >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", 0)
    >>> problem.add_dynamics(x, -x)
    >>> state_end(Constraint(Final(x, 0), EqualTo(1.0), ConstraintKind.BOUNDARY, None, "c1"),
    ...           problem)
    (0, -1)
    """
    function = constraint.function
    if constraint.kind is not ConstraintKind.BOUNDARY:
        return None
    if not isinstance(function, (Initial, Final)) or not isinstance(function.argument, VariableRef):
        return None
    if function.argument.index not in problem.dynamics:
        return None
    return function.argument.index, 0 if isinstance(function, Initial) else -1


def values_at(
    grid: Grid,
    X: casadi.MX,
    U: casadi.MX,
    t0: casadi.MX,
    tf: casadi.MX,
    points: tuple[float, ...],
    phase: int,
) -> list[casadi.MX]:
    """A phase's states, controls and time at each of ``points`` (fractions of its span, each
    a mesh boundary): the state's node there, the control of the interval that starts there
    (of the last interval at the phase's end).

    >>> import casadi
    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.ends import values_at
    >>> grid = Grid(Mesh.uniform(2, 2))
    >>> x, u, t = values_at(grid, casadi.MX.sym("X", 1, 5), casadi.MX.sym("U", 1, 4),
    ...                     casadi.MX(0.0), casadi.MX(2.0), (0.5,), 0)
    >>> float(casadi.evalf(t))  # half way through [0, 2]
    1.0
    """
    edges = np.asarray(grid.mesh.boundaries)
    values: list[casadi.MX] = []
    empty = casadi.MX(0, 1)
    for fraction in points:
        hits = np.flatnonzero(np.abs(edges - fraction) < 1e-12)
        if not hits.size:
            raise InvalidOption(
                f"the mesh of phase {phase} has no boundary at {fraction:g} of its span, where an "
                ".at() term needs one; give a mesh with a boundary there (Optimizer(mesh=...))"
            )
        b = int(hits[0])
        last = b == grid.mesh.intervals
        state = X[:, -1] if last else X[:, grid.state_slices[b][0]]
        row = grid.control_row(b - 1, 1) if last else grid.control_row(b, 0)
        values += [
            state if X.size1() else empty,
            casadi.mtimes(U, casadi.DM(row)) if U.size1() else empty,
            t0 + fraction * (tf - t0),
        ]
    return values


def ends(grid: Grid, X: casadi.MX, U: casadi.MX, t0: casadi.MX, tf: casadi.MX) -> list[casadi.MX]:
    """A phase's boundary values ``x0, xf, u0, uf, t0, tf`` in the boundary function's order."""
    u_first, u_last = grid.control_end_rows()
    empty = casadi.MX(0, 1)
    has_states, has_controls = X.size1() > 0, U.size1() > 0
    return [
        X[:, 0] if has_states else empty,
        X[:, -1] if has_states else empty,
        casadi.mtimes(U, casadi.DM(u_first)) if has_controls else empty,
        casadi.mtimes(U, casadi.DM(u_last)) if has_controls else empty,
        t0,
        tf,
    ]
