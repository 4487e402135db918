"""The phase function evaluated on its packed signature, several sets of points in one call
(judo.interesso.assessment.evaluation), gives bitwise the values of the function's own call,
on every library problem; and the Hamiltonian's check reads the assessment's values only
where they are its own rule's at its own point."""

from __future__ import annotations

import numpy as np
import pytest

from judo.interesso.assessment import hamiltonian
from judo.interesso.assessment.accuracy import assess_phase
from judo.interesso.assessment.evaluation import RuleValues, evaluate_at
from judo.interesso.mesh import Mesh
from judo.interesso.transcription.transcribe import transcribe
from judo.interface.testing import MockOptimizer
from judo.problems import PROBLEMS


def _phases(entry):  # type: ignore[no-untyped-def]
    problem = entry.build(MockOptimizer).problem
    meshes = [Mesh((0.0, 0.4, 1.0), (3, 4)) for _ in problem.phases]
    nlp, transcription = transcribe(problem, meshes, True)
    return problem, transcription, np.asarray(nlp.z0, dtype=float)


@pytest.mark.parametrize("entry", PROBLEMS, ids=lambda entry: entry.name)
def test_the_packed_call_gives_the_functions_own_values(entry) -> None:  # type: ignore[no-untyped-def]
    problem, transcription, _ = _phases(entry)
    rng = np.random.default_rng(3)
    statics = rng.normal(size=len(problem.statics()))
    for phase_map in transcription.phases:
        if phase_map.functions is None:
            continue
        function = phase_map.functions.function
        sets = []
        for count in (7, 3):
            x = rng.normal(size=(function.numel_in(0), count))
            u = rng.normal(size=(function.numel_in(1), count))
            times = rng.uniform(0.0, 2.0, count)
            sets.append((x, u, times))
        found = evaluate_at(phase_map, statics, sets)
        for (x, u, times), values in zip(sets, found):
            parameters = np.tile(statics.reshape(-1, 1), (1, times.size))
            theirs = function(x, u, times.reshape(1, -1), parameters)
            for mine, their in zip((values.dynamics, values.path, values.integrands), theirs):
                expected = np.asarray(their, dtype=float).reshape(-1, times.size)
                assert mine.shape == expected.shape
                assert np.array_equal(mine, expected, equal_nan=True)


def test_the_hamiltonian_reads_the_assessments_values_at_its_point_only() -> None:
    entry = next(entry for entry in PROBLEMS if entry.name == "brachistochrone")
    problem, transcription, z = _phases(entry)
    phase_map = transcription.phases[0]
    statics = np.zeros(len(problem.statics()))
    accuracy = assess_phase(problem, phase_map, z, statics)
    assert isinstance(accuracy.evaluated, RuleValues)
    rule = phase_map.grid.assessment()

    class Solved:  # what _on_rule reads of a MeshSolve
        def __init__(self, point: np.ndarray) -> None:
            self.z, self.accuracy, self.transcription = point, [accuracy], transcription

    times, values = hamiltonian._on_rule(problem, Solved(z), phase_map, rule, statics)  # type: ignore[arg-type]
    assert values is accuracy.evaluated.values
    moved = z + 1e-3
    times, fresh = hamiltonian._on_rule(problem, Solved(moved), phase_map, rule, statics)  # type: ignore[arg-type]
    assert fresh is not accuracy.evaluated.values
    again = assess_phase(problem, phase_map, moved, statics).evaluated
    assert again is not None
    assert np.array_equal(times, again.times)
    assert np.array_equal(fresh.dynamics, again.values.dynamics)
    assert np.array_equal(fresh.integrands, again.values.integrands)


def test_the_buffered_columns_equal_the_maps_call_to_the_bit_across_chunks() -> None:
    # columns_of evaluates CHUNK columns at a time through buffers on NumPy's memory (the
    # last chunk padded); a function with a structural zero out is called plainly.
    import casadi

    from judo.interesso.assessment.evaluation import CHUNK, columns_of

    x = casadi.SX.sym("x", 3)
    outputs = (
        [x[0] * x[1] - casadi.sin(x[2]), casadi.log(x[0]), x[2] / x[1]],
        [x[0], casadi.SX(1, 1), casadi.SX(0.0)],
    )
    rng = np.random.default_rng(8)
    for rows in outputs:
        function = casadi.Function("f", [x], [casadi.vertcat(*rows)])
        for total in (1, 7, CHUNK - 1, CHUNK, CHUNK + 1, 3 * CHUNK + 5):
            stacked = rng.normal(size=(3, total))
            expected = np.asarray(function.map(total, "serial")(stacked), dtype=float)
            found = columns_of(function, stacked)
            assert found.flags["C_CONTIGUOUS"] and found.shape == expected.shape
            np.testing.assert_array_equal(found, expected)  # NaN (log of x < 0) where it is
    assert columns_of(function, np.zeros((3, 0))).shape == (3, 0)
