"""The multipliers of a state's bounds carried off a transcription that guarded them between
the nodes onto one that does not (the certificate's check: every interval halved, no guards).

A state's bounds hold at its nodes and, on a guarded interval, at the guard points between
them (``Mesh.guards``, transcription/switch_points.py's ``guard_rows``); their multipliers
together approximate the bound's multiplier, a measure in time, and at a junction of a
bound arc mostly an atom: Bryson-Denham's (l = 1/9) sits on the guard points beside
t = 1/3 (0.83 and 1.08) and on the node at 2/3 (1.34), the nodes around carrying 1e-3.
Carried as a density (transcription/duals.py) the nodes' multipliers alone leave out the
guards' share (2.49 of the bound's 4.0) and spread an atom at a node of small weight over its
neighbours. Here the bound's multipliers at the old interior nodes and guard points are
moved as masses onto the new interior nodes, each split between the two new nodes around
it in proportion to its distance from each (so that the mass and its mean time are kept):
Bryson-Denham's check, 5 IPOPT iterations to 3. Multipliers in physical units (the state
scales of the two NLPs may differ); a phase's end nodes keep theirs (a boundary condition's).

>>> import numpy as np
>>> from judo.interesso.transcription.guard_duals import split_masses
>>> split_masses(np.array([0.25, 0.5]), np.array([2.0, 1.0]), np.array([0.0, 1.0]))
array([2., 1.])
"""

from __future__ import annotations

import numpy as np

from judo.interesso.transcription.mapping import Transcription
from judo.interesso.transcription.rows import RowBlock
from judo.interesso.transcription.switch_points import guard_name, is_guard_name

__all__ = ["folded_guards", "split_masses"]


def split_masses(at: np.ndarray, masses: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """The ``masses`` at the times ``at`` moved onto the increasing ``nodes``: each split
    between the two nodes around it by its distance from each, all of it onto the nearer
    end node beyond them (see the module's example).

    >>> import numpy as np
    >>> from judo.interesso.transcription.guard_duals import split_masses
    >>> split_masses(np.array([-1.0, 0.75]), np.array([1.0, 4.0]), np.array([0.0, 0.5, 1.0]))
    array([1., 2., 2.])
    """
    moved = np.zeros(nodes.size)
    if nodes.size == 1:
        moved[0] = masses.sum()
        return moved
    right = np.clip(np.searchsorted(nodes, at), 1, nodes.size - 1)
    left = right - 1
    share = np.clip((at - nodes[left]) / (nodes[right] - nodes[left]), 0.0, 1.0)
    np.add.at(moved, left, masses * (1.0 - share))
    np.add.at(moved, right, masses * share)
    return moved


def folded_guards(
    old: Transcription, lam_g: np.ndarray, lam_z: np.ndarray, new: Transcription, lam_z0: np.ndarray
) -> None:
    """Set in ``lam_z0`` (``new``'s variables' starting multipliers, carried already) each
    state's bound multipliers at its interior nodes from ``old``'s (``lam_z`` at its nodes,
    ``lam_g`` at its guard rows), for each state that ``old`` guards and ``new`` does not
    (see the module).

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.transcription.guard_duals import folded_guards
    >>> from judo.interesso.transcription.transcribe import transcribe
    >>> from judo.interface.sets import EqualTo
    >>> from judo.interface.problem import Problem
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
    >>> x = problem.add_variable("x", 0, upper=1.0); problem.add_dynamics(x, -x)
    >>> nlp, old = transcribe(problem, [Mesh((0.0, 0.5, 1.0), (3, 3), guards=(1,))])
    >>> bigger, new = transcribe(problem, [Mesh.uniform(4, 3)])
    >>> lam_g = np.zeros(nlp.g.numel()); lam_g[-1] = 2.0  # the last guard point's
    >>> lam_z0 = np.zeros(bigger.z.numel())
    >>> folded_guards(old, lam_g, np.zeros(nlp.z.numel()), new, lam_z0)
    >>> round(float(lam_z0.sum()), 12)  # onto the nodes around it
    2.0
    """
    for phase, (before, after) in enumerate(zip(old.phases, new.phases)):
        old_columns, new_columns = _states(old, phase), _states(new, phase)
        if old_columns is None or new_columns is None:
            continue
        old_guards, new_guards = _guards(old, phase), _guards(new, phase)
        for i, name in enumerate(new_columns.names):
            guarded = [block for block in old_guards if guard_name(name) in block.names]
            if not guarded or any(guard_name(name) in block.names for block in new_guards):
                continue
            if name not in old_columns.names:
                continue
            k = old_columns.names.index(name)
            at, masses = _node_masses(old_columns, lam_z, k)
            for block in guarded:
                row = block.names.index(guard_name(name))
                values = np.asarray(lam_g[block.start : block.stop], dtype=float)
                at = np.concatenate((at, block.taus))  # type: ignore[arg-type]
                masses = np.concatenate((masses, values[row :: len(block.names)]))
            masses = masses / before.x_scale[k]
            assert new_columns.taus is not None
            inner = np.flatnonzero((new_columns.taus > 0.0) & (new_columns.taus < 1.0))
            if inner.size == 0:
                continue
            order = np.argsort(new_columns.taus[inner], kind="stable")
            moved = split_masses(at, masses, new_columns.taus[inner][order])
            places = new_columns.start + i + len(new_columns.names) * inner[order]
            lam_z0[places] = moved * after.x_scale[i]


def _node_masses(columns: RowBlock, lam_z: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The times and multipliers of the state ``k``'s interior nodes (scaled, as the NLP's)."""
    assert columns.taus is not None
    values = np.asarray(lam_z[columns.start : columns.stop], dtype=float)
    values = values[k :: len(columns.names)]
    inner = (columns.taus > 0.0) & (columns.taus < 1.0)
    return columns.taus[inner], values[inner]


def _states(transcription: Transcription, phase: int) -> RowBlock | None:
    """The block of ``phase``'s state columns, if it has times."""
    x = transcription.phases[phase].x_slice
    for block in transcription.columns:
        if block.phase == phase and (block.start, block.stop) == (x.start, x.stop):
            return block if block.taus is not None and block.stop > block.start else None
    return None


def _guards(transcription: Transcription, phase: int) -> list[RowBlock]:
    """``phase``'s blocks of guard rows."""
    return [
        block
        for block in transcription.rows
        if block.phase == phase
        and block.taus is not None
        and block.names
        and all(is_guard_name(name) for name in block.names)
    ]
