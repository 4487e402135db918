"""The multipliers of one transcription carried onto another of the same problem: a dual warm
start for a solve on a nearby mesh (the certificate's check on halved meshes).

Rows and variables are matched by what they are (:class:`~judo.interesso.transcription.rows.
RowBlock`: the same names in the same phase), never by position. A block without times (a
boundary condition, a free time, a static) keeps its multipliers where its size is the same.
The collocation defects' multipliers are carried as the costates they estimate
(``Collocation.costates``: ``lambda = -B^T Lambda / (s W)``), interpolated linearly in tau
onto the new collocation nodes and turned back into multipliers there. Any other block at
nodes carries its multipliers as a density in tau: a node's multiplier is a density times the
node's weight (the collocation nodes' quadrature weights, ``Grid.weights``, where the block
sits on them, else the width of the node's cell between its neighbours), as for the path
constraints' duals (``read_duals``); a state's node at a phase's end keeps its multiplier as
it is (a boundary condition's, a point value). Scaled rows and variables are carried in their
physical units (the scales of the two NLPs may differ). What has no counterpart starts at
zero. The residual methods' rows are carried as densities.

>>> import numpy as np
>>> from judo.interesso.transcription.duals import density_weights
>>> density_weights(np.array([0.0, 0.5, 1.0]))
array([0.25, 0.5 , 0.25])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sparse

from judo.interesso.transcription.guard_duals import folded_guards
from judo.interesso.transcription.mapping import NLP, PhaseMap, Transcription
from judo.interesso.transcription.rows import RowBlock

__all__ = ["carried_duals", "density_weights", "start_duals"]


def density_weights(taus: np.ndarray) -> np.ndarray:
    """Each node's share of [0, 1]: the cell between the midpoints to its neighbours (the
    first and last cells reach 0 and 1); nodes at the same tau share their cell equally (see
    the module's example).

    >>> import numpy as np
    >>> from judo.interesso.transcription.duals import density_weights
    >>> density_weights(np.array([0.5, 0.5]))
    array([0.5, 0.5])
    """
    unique, inverse, counts = np.unique(taus, return_inverse=True, return_counts=True)
    edges = np.concatenate(([0.0], 0.5 * (unique[:-1] + unique[1:]), [1.0]))
    cells = np.diff(edges)
    return cells[inverse] / counts[inverse]


def carried_duals(
    old: Transcription,
    lam_g: np.ndarray,
    lam_z: np.ndarray,
    new: Transcription,
    sizes: tuple[int, int],
    costates: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """The multipliers of ``new``'s variables and rows (``sizes``: their numbers), carried
    from ``old``'s (``lam_z``, ``lam_g``; see the module); ``costates``: both are
    collocation's, whose defects' multipliers are carried as costates (else as densities).

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.transcription.duals import carried_duals
    >>> from judo.interesso.transcription.transcribe import transcribe
    >>> from judo.interface.sets import EqualTo
    >>> from judo.interface.problem import Problem
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
    >>> x = problem.add_variable("x", 0); problem.add_dynamics(x, -x)
    >>> nlp, old = transcribe(problem, [Mesh.uniform(2, 3)])
    >>> bigger, new = transcribe(problem, [Mesh.uniform(4, 3)])
    >>> def multipliers(phase):  # those of the costate 1 (Collocation.costates)
    ...     return -phase.grid.weights / phase.grid.defects[1].diagonal()
    >>> lam_z0, lam_g0 = carried_duals(old, multipliers(old.phases[0]), np.zeros(nlp.z.numel()),
    ...                                new, (bigger.z.numel(), bigger.g.numel()))
    >>> bool(np.allclose(lam_g0, multipliers(new.phases[0])))  # the costate 1, carried
    True
    """
    lam_z0 = _carried(old, old.columns, lam_z, new, new.columns, sizes[0], False, False)
    lam_g0 = _carried(old, old.rows, lam_g, new, new.rows, sizes[1], True, costates)
    return lam_z0, lam_g0


def _carried(
    old: Transcription,
    old_blocks: Sequence[RowBlock],
    values: np.ndarray,
    new: Transcription,
    new_blocks: Sequence[RowBlock],
    size: int,
    rows: bool,
    costates: bool,
) -> np.ndarray:
    """One vector of multipliers (the rows' or the variables') carried block by block."""
    carried = np.zeros(size)
    found = {_key(block): block for block in old_blocks}
    for block in new_blocks:
        source = found.get(_key(block))
        if source is None or block.stop <= block.start:
            continue
        before = np.asarray(values[source.start : source.stop], dtype=float)
        if block.taus is None or source.taus is None:
            # (Not a phase's states, controls or defects: scaled, if at all, by the bounds.)
            if source.stop - source.start == block.stop - block.start:
                carried[block.start : block.stop] = before
            continue
        scale_before = _scales(old, source, rows)
        scale_after = _scales(new, block, rows)
        names = len(block.names)
        matrix = before.reshape((names, -1), order="F") / scale_before[:, None]
        if costates and _is_defects(old, source) and _is_defects(new, block):
            moved = _defects_carried(old, source, matrix, new, block)
        else:
            moved = _density_carried(old, source, matrix, new, block, rows)
        carried[block.start : block.stop] = (moved * scale_after[:, None]).ravel(order="F")
    return carried


def _key(block: RowBlock) -> tuple[object, ...]:
    """What a block is, across meshes: its names, its phase, whether it has times, and the
    time of a block at one node (the path constraints' rows at a phase's end that is not a
    collocation node have the names of those at the collocation nodes: keyed alike, the
    collocation nodes' rows were carried from the end's one row)."""
    point = float(block.taus[0]) if block.taus is not None and block.taus.size == 1 else None
    return (block.names, block.phase, block.taus is None, point)


def _density_carried(
    old: Transcription,
    source: RowBlock,
    matrix: np.ndarray,
    new: Transcription,
    block: RowBlock,
    rows: bool,
) -> np.ndarray:
    """A block's multipliers at its nodes (names x nodes, physical units), carried as
    densities onto ``block``'s nodes."""
    assert source.taus is not None and block.taus is not None
    before_weights = _node_weights(old, source)
    after_weights = _node_weights(new, block)
    inside = np.ones(source.taus.size, dtype=bool)
    ends = not rows and _is_states(old, source) and _is_states(new, block)
    if ends:
        # A state's end nodes: a boundary condition's multiplier is a point value, not part
        # of the density.
        inside = (source.taus > 0.0) & (source.taus < 1.0)
    order = np.argsort(source.taus[inside], kind="stable")
    taus = source.taus[inside][order]
    density = (matrix / before_weights[None, :])[:, inside][:, order]
    moved = np.array([np.interp(block.taus, taus, row) for row in density])
    moved *= after_weights[None, :]
    if ends:
        for end in (0.0, 1.0):
            at_before, at_after = source.taus == end, block.taus == end
            if at_before.sum() == 1 and at_after.sum() == 1:
                moved[:, at_after] = matrix[:, at_before]
    return moved


def _defects_carried(
    old: Transcription, source: RowBlock, matrix: np.ndarray, new: Transcription, block: RowBlock
) -> np.ndarray:
    """The defects' multipliers (states x rows, the rows' own scale), carried as costates."""
    before, after = _phase(old, source), _phase(new, block)
    assert before is not None and after is not None
    _, b_before = before.grid.defects
    # The costates at the old collocation nodes, physical (see Collocation.costates, which
    # takes the scaled rows' multipliers and divides by the scale: ``matrix`` is divided by it
    # already).
    costates = -_times_coupling(matrix, b_before) / before.grid.weights[None, :]
    taus = before.grid.collocation_tau
    order = np.argsort(taus, kind="stable")
    at = after.grid.collocation_tau
    interpolated = np.array([np.interp(at, taus[order], row[order]) for row in costates])
    # Back to multipliers of the new rows: each collocation node's value shared by its rows.
    _, b_after = after.grid.defects
    rows, nodes, values = _entries(b_after)
    shares = np.bincount(nodes, minlength=at.size).astype(float)
    target = -interpolated * after.x_scale[:, None] * after.grid.weights[None, :]
    moved = np.zeros((matrix.shape[0], b_after.shape[0]))
    kept = values != 0
    rows, nodes, values = rows[kept], nodes[kept], values[kept]
    # Each entry's share added to its row, in the entries' order (as one loop over them).
    _add_at(moved.T, rows, (target[:, nodes] / (values * shares[nodes])).T)
    # Back in physical units, as the caller scales them again.
    return moved / after.x_scale[:, None]


def _entries(matrix: sparse.csr_matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A CSR matrix's stored entries in its order: their rows, columns and values (what
    ``tocoo()`` gives, without making a matrix; a defects' B has one entry a row)."""
    rows = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr))
    return rows, matrix.indices, matrix.data


def _times_coupling(values: np.ndarray, coupling: sparse.csr_matrix) -> np.ndarray:
    """``values @ coupling`` (dense names x rows, CSR rows x nodes): each entry's product
    added to its node in the entries' order, as SciPy's ``(coupling.T @ values.T).T`` sums
    them (the same floats), at a tenth of its cost on the few entries of a defects' B."""
    rows, nodes, weights = _entries(coupling)
    product = np.zeros((coupling.shape[1], values.shape[0]))
    _add_at(product, nodes, weights[:, None] * values.T[rows])
    return product.T


def _add_at(target: np.ndarray, index: np.ndarray, values: np.ndarray) -> None:
    """``np.add.at(target, index, values)``; where no index repeats (a defects' B of one
    entry a row and a node), one ``+=`` on the rows, the same sums at a fraction of its cost."""
    if index.size and np.bincount(index).max() > 1:
        np.add.at(target, index, values)
    else:
        target[index] += values


def _is_defects(transcription: Transcription, block: RowBlock) -> bool:
    """Whether ``block`` is a phase's defect rows."""
    phase = _phase(transcription, block)
    return phase is not None and (block.start, block.stop) == (
        phase.defect_rows.start,
        phase.defect_rows.stop,
    )


def _node_weights(transcription: Transcription, block: RowBlock) -> np.ndarray:
    """The weight of each of a block's nodes: the phase's quadrature weights where the block
    sits on its collocation nodes, else each node's cell (:func:`density_weights`)."""
    assert block.taus is not None
    phase = _phase(transcription, block)
    if phase is not None:
        grid = phase.grid
        if np.array_equal(block.taus, grid.collocation_tau):
            return np.asarray(grid.weights, dtype=float)
        if block.taus.size == grid.collocation_tau.size + 1 and np.array_equal(
            block.taus[1:], grid.collocation_tau
        ):
            # A state's nodes: the phase's first node, then the collocation nodes.
            first = density_weights(block.taus)[:1]
            return np.concatenate((first, np.asarray(grid.weights, dtype=float)))
    weights = density_weights(block.taus)
    return np.where(weights > 0, weights, 1.0)


def _phase(transcription: Transcription, block: RowBlock) -> PhaseMap | None:
    """The phase map of the block's phase, if it has one."""
    if block.phase is None or not 0 <= block.phase < len(transcription.phases):
        return None
    return transcription.phases[block.phase]


def _is_states(transcription: Transcription, block: RowBlock) -> bool:
    """Whether ``block`` is a phase's state columns."""
    phase = _phase(transcription, block)
    return phase is not None and (block.start, block.stop) == (
        phase.x_slice.start,
        phase.x_slice.stop,
    )


def _scales(transcription: Transcription, block: RowBlock, rows: bool) -> np.ndarray:
    """The scale of each of a block's names (its values are the physical ones over it): a
    phase's state scales for its defect rows and state columns, its control scales for its
    control columns, else one."""
    ones = np.ones(max(len(block.names), 1))
    phase = _phase(transcription, block)
    if phase is None or not block.scaled:
        return ones
    span = (block.start, block.stop)
    if rows:
        defects = (phase.defect_rows.start, phase.defect_rows.stop)
        same = span == defects and len(block.names) == len(phase.states)
        return np.asarray(phase.x_scale, dtype=float) if same else ones
    if span == (phase.x_slice.start, phase.x_slice.stop):
        return np.asarray(phase.x_scale, dtype=float)
    if span == (phase.u_slice.start, phase.u_slice.stop):
        return np.asarray(phase.u_scale, dtype=float)
    return ones


def start_duals(
    nlp: NLP,
    new: Transcription,
    old: Transcription,
    lam_g: np.ndarray,
    lam_z: np.ndarray | None,
    costates: bool,
) -> bool:
    """Set ``nlp``'s starting multipliers (``NLP.lam_z0``, ``lam_g0``; ``new`` its
    transcription) to those of ``old``'s solve (``lam_g``, ``lam_z``: zeros if None), carried
    by :func:`carried_duals` (and a state's bounds' at its guard points onto nodes without
    guards: :func:`~judo.interesso.transcription.guard_duals.folded_guards`), where every
    defect row of both is a collocation row; whether it did. A Gauss grid's continuity rows
    carry the costates' jumps between intervals, which are not carried: started without them,
    IPOPT's iterations on the shuttle at 1e-8 cost three times as much and its check on 11163
    variables did not end in 300 s (18 iterations, 12 s, from the solution alone).

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.transcription.duals import start_duals
    >>> from judo.interesso.transcription.transcribe import transcribe
    >>> from judo.interface.sets import EqualTo
    >>> from judo.interface.problem import Problem
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
    >>> x = problem.add_variable("x", 0); problem.add_dynamics(x, -x)
    >>> nlp, old = transcribe(problem, [Mesh.uniform(2, 3)])
    >>> start_duals(nlp, old, old, np.ones(nlp.g.numel()), None, True)
    True
    >>> bool(np.allclose(nlp.lam_g0, 1.0)), nlp.lam_z0.size  # the same mesh: the same ones
    (True, 7)
    """
    if not (_collocation_rows_only(old) and _collocation_rows_only(new)):
        return False
    zeros = np.zeros(sum(block.stop - block.start for block in old.columns))
    sizes = (nlp.z.numel(), nlp.g.numel())
    lam_z = zeros if lam_z is None else lam_z
    nlp.lam_z0, nlp.lam_g0 = carried_duals(old, lam_g, lam_z, new, sizes, costates)
    # A state's bound multipliers at its guard points, where the new mesh has none.
    folded_guards(old, lam_g, lam_z, new, nlp.lam_z0)
    return True


def _collocation_rows_only(transcription: Transcription) -> bool:
    """Whether every defect row of every phase is a collocation row (has dynamics in it)."""
    for phase in transcription.phases:
        if phase.states and np.any(np.diff(phase.grid.defects[1].tocsr().indptr) == 0):
            return False
    return True
