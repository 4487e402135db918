"""The guards' overshoot checks: the trajectory sampled on all intervals at once finds the
same guards as one call per interval (the old loops, kept here to compare with)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from judo.interesso.mesh import Mesh
from judo.interesso.switching import guards
from judo.interesso.switching.guards import _largest, guarded
from judo.interesso.switching.junctions import on_bound
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.solution import PiecewisePolynomial
from judo.interface.problem import Problem
from judo.interface.sets import EqualTo


def _old_state_touched(mesh, problem, solution, phase, t0, tf, tolerance):  # noqa: ANN001, ANN202
    edges = np.asarray(mesh.boundaries)
    touched: set[int] = set()
    for index in problem.states(phase):
        variable = problem.variables[index]
        trajectory = solution.trajectories[index]
        scale = 1.0 + float(np.max(np.abs(np.concatenate(trajectory.node_values))))
        for support, values in zip(trajectory.supports, trajectory.node_values):
            for bound in (variable.lower, variable.upper):
                if not math.isfinite(bound) or not np.any(on_bound(values, bound, scale)):
                    continue
                between = trajectory(np.linspace(support[0], support[-1], 4 * support.size + 1))
                side = 1.0 if bound == variable.upper else -1.0
                if float(np.max(side * (between - bound))) > guards.OVERSHOOT * tolerance * scale:
                    touched |= guards._around(edges, support, t0, tf)
    return {k for k in touched if 0 <= k < mesh.intervals}


def _old_control_touched(mesh, problem, solution, phase, t0, tf, switches):  # noqa: ANN001, ANN202
    edges = np.asarray(mesh.boundaries)
    touched: set[int] = set()
    for index in problem.controls(phase):
        variable = problem.variables[index]
        trajectory = solution.trajectories[index]
        lower, upper = variable.lower, variable.upper
        for support in trajectory.supports:
            width = support[-1] - support[0]
            if any(support[0] - width <= time <= support[-1] + width for time in switches):
                continue
            between = trajectory(np.linspace(support[0], support[-1], 4 * support.size + 1))
            excess = float(np.max(np.maximum(between - upper, lower - between)))
            if excess > guards.CONTROL_OVERSHOOT * (upper - lower):
                middle = np.array([0.5 * (support[0] + support[-1])])
                touched |= guards._around(edges, middle, t0, tf)
    return {k for k in touched if 0 <= k < mesh.intervals}


@dataclasses.dataclass
class _Solved:
    trajectories: dict


def _case(seed: int):  # noqa: ANN202
    """A phase with two bounded states and two bounded controls on a random mesh of mixed
    degrees, their node values random with many nodes on the bounds."""
    rng = np.random.default_rng(seed)
    problem = Problem()
    t0, tf = 0.0, float(rng.uniform(0.5, 5.0))
    problem.add_phase("t", EqualTo(t0), EqualTo(tf))
    states = [problem.add_variable(f"x{k}", 0, lower=-1.0, upper=1.0) for k in range(2)]
    for state in states:
        problem.add_dynamics(state, 0.0 * state)
    for k in range(2):
        problem.add_variable(f"u{k}", 0, lower=0.0, upper=2.0)
    intervals = int(rng.integers(1, 12))
    degrees = [int(d) for d in rng.integers(1, 7, size=intervals)]
    edges = np.concatenate(([0.0], np.sort(rng.uniform(0, 1, intervals - 1)), [1.0]))
    mesh = Mesh(list(edges), degrees)
    grid = Grid(mesh)
    trajectories = {}
    for index in problem.states(0):
        values = np.clip(rng.normal(0.5, 0.8, grid.state_count), -1.0, 1.0)
        trajectories[index] = PiecewisePolynomial.for_state(grid, values, t0, tf)
    for index in problem.controls(0):
        values = np.clip(rng.normal(1.0, 1.5, grid.collocation_count), 0.0, 2.0)
        trajectories[index] = PiecewisePolynomial.for_control(grid, values, t0, tf)
    switches = tuple(rng.uniform(t0, tf, int(rng.integers(0, 3))))
    return mesh, problem, _Solved(trajectories), t0, tf, switches


@pytest.mark.parametrize("seed", range(200))
def test_guards_match_one_call_per_interval(seed: int) -> None:
    mesh, problem, solution, t0, tf, switches = _case(seed)
    result = guarded(mesh, problem, solution, 0, t0, tf, None, 1e-6, switches)
    assert set(result.guards) == _old_state_touched(mesh, problem, solution, 0, t0, tf, 1e-6)
    expected = _old_control_touched(mesh, problem, solution, 0, t0, tf, switches)
    assert set(result.control_guards) == expected


def test_guards_found_somewhere() -> None:
    # The random cases above are not all without guards (the comparison is not empty).
    found = [guarded(*_case(seed)[:2], _case(seed)[2], 0, *_case(seed)[3:5]) for seed in range(40)]
    assert any(mesh.guards for mesh in found) and any(mesh.control_guards for mesh in found)
    assert not all(mesh.guards for mesh in found)


def test_largest_samples_as_linspace() -> None:
    # The sampled times are np.linspace's to the bit, a zero-width support included.
    rng = np.random.default_rng(3)
    supports = [np.sort(rng.uniform(-3, 7, n)) for n in rng.integers(1, 9, size=60)]
    supports[5] = np.array([2.5])
    seen: list[np.ndarray] = []

    class Recorder:
        def __init__(self) -> None:
            self.supports = supports

        def __call__(self, times: np.ndarray) -> np.ndarray:
            seen.append(times.copy())
            return times

    largest = _largest(Recorder(), np.arange(len(supports)), lambda values: values)
    expected = [np.linspace(s[0], s[-1], 4 * s.size + 1) for s in supports]
    assert np.array_equal(seen[0], np.concatenate(expected))
    assert np.array_equal(largest, [np.max(e) for e in expected])
