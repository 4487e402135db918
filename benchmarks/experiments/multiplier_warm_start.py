"""Multipliers carried to the next mesh, as an experiment (issue 19, item 3): how many IPOPT
iterations a real mapping saves, next to the upper bound of ``multiplier_oracle.py``.

After each solve, the NLP's multipliers are kept with its row and column blocks (the
``RowBlock`` names and node times of ``Transcription.rows`` and ``.columns``). The next mesh's
NLP starts from them, block by block (a block of the same names and phase):

- a block without node times (a boundary condition, a free time's bound) is copied when it has
  the same size;
- the collocation defects (RadauIIA and Radau, whose rows are the collocation nodes) as
  costates: ``Lambda_j = -lambda(t_j) s w_j``, with ``w_j`` the node's weight on its interval's
  reference span, so the density ``Lambda_j / w_j`` is interpolated in time and multiplied by
  the new nodes' weights;
- every other block with node times (path constraints, the variables' bound multipliers) as a
  density over the node spacing, interpolated likewise (impulses at junctions are smeared).

IPOPT then starts with ``warm_start_init_point`` and a barrier ``mu_init``. Monkeypatched into
judo's solve (nothing of judo changes); it prints, per problem, the iterations and the verdict
without and with the warm start, and the library's totals.

    PYTHONPATH=src python benchmarks/experiments/multiplier_warm_start.py [--mu 1e-8] [name ...]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from judo.interesso.points import Radau, RadauIIA  # noqa: E402
from judo.interesso.solvers import nlp as nlp_module
from judo.interesso.solving import meshsolve  # noqa: E402
from judo.problems import PROBLEMS  # noqa: E402
from judo.problems._runner import solve_row  # noqa: E402

PUSHES = ("warm_start_bound_push", "warm_start_mult_bound_push", "warm_start_slack_bound_push")


def _spacing(taus: np.ndarray) -> np.ndarray:
    """Each node's share of [0, 1]: half the distance between its neighbours (shared equally
    by nodes at the same time)."""
    unique, inverse, counts = np.unique(taus, return_inverse=True, return_counts=True)
    if unique.size == 1:
        return np.ones(taus.size)
    padded = np.concatenate(([unique[0]], unique, [unique[-1]]))
    share = (padded[2:] - padded[:-2]) / 2.0
    return np.maximum(share[inverse] / counts[inverse], 1e-12)


def _reference_weights(phase_map) -> np.ndarray | None:  # noqa: ANN001
    """The collocation nodes' weights on their intervals' reference spans, or None where the
    defect rows are not one per collocation node (Lobatto's shared nodes, Gauss's joins)."""
    grid = phase_map.grid
    if grid.family not in (Radau, RadauIIA):
        return None
    widths = grid.mesh.widths()
    weights = np.array(grid.weights, dtype=float)
    for k, (a, b) in enumerate(grid.collocation_slices):
        weights[a:b] *= 2.0 / widths[k]
    return weights


def _block_weights(block, phases) -> np.ndarray:  # noqa: ANN001
    phase_map = phases[block.phase]
    if block.start == phase_map.defect_rows.start and block.stop == phase_map.defect_rows.stop:
        weights = _reference_weights(phase_map)
        if weights is not None and weights.size == block.taus.size:
            return weights
    return _spacing(np.asarray(block.taus, dtype=float))


def mapped(old, new) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN001
    """The new NLP's starting multipliers (lam_g, lam_x) from the old solve's."""
    (old_tr, old_g, old_x), (new_tr, rows, columns) = old, new
    starts = []
    for old_blocks, values, new_blocks, size in (
        (old_tr.rows, old_g, new_tr.rows, rows),
        (old_tr.columns, old_x, new_tr.columns, columns),
    ):
        start = np.zeros(size)
        by_key = {}
        for block in old_blocks:
            by_key.setdefault((block.names, block.phase, block.taus is None), block)
        for block in new_blocks:
            source = by_key.get((block.names, block.phase, block.taus is None))
            if source is None:
                continue
            old_values = values[source.start : source.stop]
            if block.taus is None:
                if source.stop - source.start == block.stop - block.start:
                    start[block.start : block.stop] = old_values
                continue
            n = len(block.names)
            old_matrix = old_values.reshape((n, -1), order="F")
            old_taus = np.asarray(source.taus, dtype=float)
            new_taus = np.asarray(block.taus, dtype=float)
            fits = old_matrix.shape[1] == old_taus.size
            if not fits or block.stop - block.start != n * new_taus.size:
                continue
            density = old_matrix / _block_weights(source, old_tr.phases)[None, :]
            order = np.argsort(old_taus, kind="stable")
            new_weights = _block_weights(block, new_tr.phases)
            new_matrix = np.array(
                [np.interp(new_taus, old_taus[order], row[order]) for row in density]
            ) * new_weights[None, :]
            start[block.start : block.stop] = new_matrix.ravel(order="F")
        starts.append(start)
    return starts[0], starts[1]


class _Carry:
    """The monkeypatches: record each transcription and solve, and start the next from it."""

    def __init__(self, mu: float) -> None:
        self.mu = mu
        self.previous = None
        self.current = None
        self.transcribe = meshsolve.transcribe
        self.solve_nlp = meshsolve.solve_nlp

    def on_transcribe(self, *args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        nlp, transcription = self.transcribe(*args, **kwargs)
        self.current = transcription
        return nlp, transcription

    def on_solve(self, nlp, solver, options, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        start = None
        if self.previous is not None and solver == "ipopt" and "mu_init" in options:
            start = mapped(self.previous, (self.current, nlp.g.numel(), nlp.z.numel()))
            options = {**options, "warm_start_init_point": "yes", "mu_init": self.mu}
            options.update(dict.fromkeys(PUSHES, 1e-9))
        create = nlp_module._create

        def with_start(*a, **k):  # noqa: ANN002, ANN003, ANN202
            function = create(*a, **k)
            if start is None:
                return function
            return _Started(function, start)

        nlp_module._create = with_start
        try:
            result = self.solve_nlp(nlp, solver, options, *args, **kwargs)
        finally:
            nlp_module._create = create
        if result.lam_g is not None and self.current is not None:
            self.previous = (self.current, result.lam_g, result.lam_z)
        return result

    def __enter__(self) -> _Carry:
        meshsolve.transcribe, meshsolve.solve_nlp = self.on_transcribe, self.on_solve
        return self

    def __exit__(self, *exc: object) -> None:
        meshsolve.transcribe, meshsolve.solve_nlp = self.transcribe, self.solve_nlp


class _Started:
    """A CasADi solver called with the mapped multipliers as its start."""

    def __init__(self, function, start) -> None:  # noqa: ANN001
        self.function, self.start = function, start

    def __call__(self, **arguments):  # noqa: ANN003, ANN204
        return self.function(**arguments, lam_g0=self.start[0], lam_x0=self.start[1])

    def __getattr__(self, name: str):  # noqa: ANN204
        return getattr(self.function, name)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("names", nargs="*")
    parser.add_argument("--mu", type=float, default=1e-8)
    arguments = parser.parse_args()
    problems = [p for p in PROBLEMS if not arguments.names or p.name in arguments.names]
    totals = {"plain": {}, "carried": {}}
    print(f"| problem | iterations, plain | with multipliers (mu_init {arguments.mu:g}) | "
          "verdicts | seconds |\n|---|---:|---:|---|---|")  # fmt: skip
    for problem in problems:
        rows = {}
        for mode in ("plain", "carried"):
            started = time.perf_counter()
            if mode == "plain":
                row = solve_row(problem, max_wall_time=60.0)
            else:
                with _Carry(arguments.mu):
                    row = solve_row(problem, max_wall_time=60.0)
            rows[mode] = (row, time.perf_counter() - started)
            totals[mode][row.verdict] = totals[mode].get(row.verdict, 0) + 1
        (plain, t1), (carried, t2) = rows["plain"], rows["carried"]
        print(f"| {problem.name} | {plain.iterations} | {carried.iterations} | "
              f"{plain.verdict} / {carried.verdict} | {t1:.2f} / {t2:.2f} |")
    print(f"\ntotals, plain: {totals['plain']}; with multipliers: {totals['carried']}")


if __name__ == "__main__":
    main()
