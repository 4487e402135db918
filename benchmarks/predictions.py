"""How well the refinement's predictions come true: each refined interval's error, predicted
when the mesh was made, against the error the next solve measured there.

Every call of the loop's ``refine_phase`` is recorded: the mesh, each interval's assessed
error, the next mesh. Each interval of the next mesh that was raised or split gets the
prediction of the ph rule's smooth model (:mod:`judo.interesso.refinement.ph`): its parent's
error ``e`` at degree ``N`` and width ``w``, at degree ``d`` and width ``w'``, falling like
``N^(N - d)`` in the degree and ``(w' / w)^d`` in the width,

    predicted = e * N^(N - d) * (w' / w)^d.

A raise (``w' = w``) is the rule's own prediction ``e * N^-P``; a split is the smooth model's
(the rule's split of Patterson, Hager and Rao keeps the nodes, not an error, and aims at
none). The ratio ``measured / predicted`` is printed per kind (a raise, a split) and, with
``--intervals``, per interval over the tolerance. A ratio over 1 is a miss, where the next
mesh has to be refined again.

With ``--floor``, the last mesh of the loop is solved again, cold, at IPOPT ``tol`` 1e-8 and
1e-12 (the loop's own tol and a tight one), for the part of the measured error that is the
NLP solver's, not the mesh's.

    PYTHONPATH=src python benchmarks/predictions.py                     # the five problems
    PYTHONPATH=src python benchmarks/predictions.py space_shuttle --intervals --floor
    PYTHONPATH=src python benchmarks/predictions.py --library           # the fast library
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from judo import interesso
from judo.interesso.mesh import Mesh
from judo.interesso.refinement import meshes as refinement_meshes

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import PROBLEMS  # noqa: E402

FIVE = ["space_shuttle", "cart_pole", "bryson_denham", "hypersensitive", "brachistochrone"]


@dataclass(frozen=True)
class Call:
    """One call of ``refine_phase``: the mesh, its interval errors, the mesh it gave."""

    mesh: Mesh
    errors: np.ndarray
    refined: Mesh


@dataclass(frozen=True)
class Outcome:
    """One refined interval: its kind, span, degree, prediction and measured error."""

    kind: str  # "raise" or "split"
    span: tuple[float, float]
    degree: int
    predicted: float
    measured: float


def recorded(build: Any, options: dict[str, Any]) -> tuple[Any, list[Call]]:
    """Solve ``build(optimizer)`` by default with every ``refine_phase`` call recorded."""
    calls: list[Call] = []
    original = refinement_meshes.refine_phase

    def traced(refinement, mesh, errors, before, tolerance, switches=None, kept=()):  # noqa: ANN001, ANN202
        refined = original(refinement, mesh, errors, before, tolerance, switches, kept)
        calls.append(Call(mesh, np.asarray(errors, dtype=float), refined))
        return refined

    refinement_meshes.refine_phase = traced
    try:
        dop = build(interesso.Optimizer(**options))
        dop.optimize()
    finally:
        refinement_meshes.refine_phase = original
    return dop, calls


def outcomes(calls: list[Call]) -> list[Outcome]:
    """Each refined interval of each recorded mesh that a later call measured: the first
    later call on that mesh (phase by phase; a mesh whose free boundaries moved is not
    followed)."""
    found = []
    for position, made in enumerate(calls):
        measured = _next_on(made.refined, calls[position + 1 :])
        if measured is None:
            continue
        parents = _parents(made.mesh, made.refined)
        for k, parent in enumerate(parents):
            if parent is None:
                continue
            old_degree = made.mesh.degrees[parent]
            degree = made.refined.degrees[k]
            width = made.refined.boundaries[k + 1] - made.refined.boundaries[k]
            old_width = made.mesh.boundaries[parent + 1] - made.mesh.boundaries[parent]
            ratio = width / old_width
            if ratio > 0.999 and degree == old_degree:
                continue  # not refined
            index = _index_in(measured.mesh, made.refined.boundaries[k])
            if index is None:
                continue
            error = float(made.errors[parent])
            rate = math.log(max(old_degree, 2))
            predicted = error * math.exp(rate * (old_degree - degree)) * ratio**degree
            kind = "raise" if ratio > 0.999 else "split"
            span = (made.refined.boundaries[k], made.refined.boundaries[k + 1])
            found.append(Outcome(kind, span, degree, predicted, float(measured.errors[index])))
    return found


def _next_on(mesh: Mesh, later: list[Call]) -> Call | None:
    """The first of ``later`` made on ``mesh`` (its boundaries within 1e-9)."""
    edges = np.asarray(mesh.boundaries)
    for call in later:
        other = np.asarray(call.mesh.boundaries)
        if other.size == edges.size and float(np.max(np.abs(other - edges))) < 1e-9:
            return call
    return None


def _parents(mesh: Mesh, refined: Mesh) -> list[int | None]:
    """The interval of ``mesh`` that holds each interval of ``refined`` (None if none does:
    a boundary moved)."""
    edges = np.asarray(mesh.boundaries)
    parents: list[int | None] = []
    for k in range(refined.intervals):
        start, end = refined.boundaries[k], refined.boundaries[k + 1]
        parent = int(np.searchsorted(edges, 0.5 * (start + end))) - 1
        inside = edges[parent] - 1e-12 <= start and end <= edges[parent + 1] + 1e-12
        parents.append(parent if inside else None)
    return parents


def _index_in(mesh: Mesh, start: float) -> int | None:
    """The interval of ``mesh`` that starts at ``start`` (None if none)."""
    for k, boundary in enumerate(mesh.boundaries[:-1]):
        if abs(boundary - start) < 1e-12:
            return k
    return None


def report(name: str, dop: Any, calls: list[Call], tolerance: float, show: bool) -> None:
    """Print the problem's meshes and its predictions' ratios."""
    summary = dop.summary()
    steps = summary.refinement or []
    errors = ", ".join(f"{step.max_error:.2e}" for step in steps)
    print(f"{name}: {len(steps)} meshes (errors {errors}), {summary.iterations} iterations")
    found = outcomes(calls)
    for kind in ("raise", "split"):
        ratios = [o.measured / o.predicted for o in found if o.kind == kind and o.predicted > 0]
        if not ratios:
            continue
        missed = sum(
            o.measured > tolerance for o in found if o.kind == kind and o.predicted <= tolerance
        )
        quartiles = np.percentile(ratios, [0, 25, 50, 75, 100])
        print(
            f"  {kind}: {len(ratios)} intervals, measured / predicted min {quartiles[0]:.1e}, "
            f"quartiles {quartiles[1]:.1e} {quartiles[2]:.1e} {quartiles[3]:.1e}, "
            f"max {quartiles[4]:.1e}; predicted to meet the tolerance but missed: {missed}"
        )
    if show:
        for o in found:
            if o.measured > tolerance:
                print(
                    f"    {o.kind} [{o.span[0]:.4f}, {o.span[1]:.4f}] degree {o.degree}: "
                    f"predicted {o.predicted:.2e}, measured {o.measured:.2e}"
                )


def floor(build: Any, mesh: Mesh) -> None:
    """The loop's last mesh solved cold at IPOPT tol 1e-8 and 1e-12: its largest errors."""
    for tol in (1e-8, 1e-12):
        dop = build(interesso.Optimizer(mesh=mesh, tolerance=None, solver_options={"tol": tol}))
        dop.optimize()
        accuracy = dop.summary().accuracy
        print(f"  the last mesh, cold, IPOPT tol {tol:.0e}: error {accuracy.max_error:.2e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", help="harness problems (default: the five)")
    parser.add_argument("--library", action="store_true", help="the fast library problems")
    parser.add_argument("--intervals", action="store_true", help="every missed interval")
    parser.add_argument("--floor", action="store_true", help="the last mesh at two IPOPT tols")
    args = parser.parse_args()
    runs: list[tuple[str, Any, dict[str, Any], float]] = []
    if args.library:
        from judo.problems import PROBLEMS as LIBRARY

        for problem in LIBRARY:
            if problem.fast:
                options = {"tolerance": problem.tolerance, **problem.options}
                runs.append((problem.name, problem.build, options, problem.tolerance))
    for name in args.problems or ([] if args.library else FIVE):
        runs.append((name, PROBLEMS[name].judo_build, {}, 1e-6))
    for name, build, options, tolerance in runs:
        dop, calls = recorded(build, options)
        report(name, dop, calls, tolerance, args.intervals)
        if args.floor and calls:
            floor(build, calls[-1].refined if dop.summary().accuracy.met is False else _last(dop))


def _last(dop: Any) -> Mesh:
    """The mesh the loop ended on (its one phase)."""
    step = dop.summary().refinement[-1]
    record = next(iter(step.meshes.values()))
    times = np.asarray(record.boundaries, dtype=float)
    taus = (times - times[0]) / (times[-1] - times[0])
    return Mesh(tuple(float(tau) for tau in taus), tuple(record.degrees))


if __name__ == "__main__":
    main()
