"""Batches whose cases change only the model's parameters: one model per worker."""

from concurrent.futures import ThreadPoolExecutor

import pytest

from judo import BatchError, solve_batch
from judo.interesso.solving import meshsolve
from tests.batch import builders


def test_a_parameter_sweep_builds_one_model_and_one_nlp(monkeypatch: pytest.MonkeyPatch) -> None:
    made = []
    original = meshsolve.transcribe

    def counting(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        made.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(meshsolve, "transcribe", counting)
    masses = [1.0, 2.0, 0.5, 3.0]
    batch = solve_batch(
        builders.weighted_double_integrator, masses, ThreadPoolExecutor(1), parameters="m"
    )
    table = batch.table()
    assert table["status"] == ["LOCALLY_SOLVED"] * 4
    assert table["objective"] == pytest.approx([12 * m**2 for m in masses], rel=1e-9)
    # The first case's transcription and its check's on halved meshes, solved again for the
    # others.
    assert len(made) == 2


def test_a_parameter_sweep_on_worker_processes() -> None:
    masses = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    batch = solve_batch(builders.weighted_double_integrator, masses, workers=2, parameters="m")
    assert batch.table()["objective"] == pytest.approx([12 * m**2 for m in masses], rel=1e-9)


@pytest.mark.parametrize(
    "options, words",
    [
        ({"parameters": "m", "warm_start": True}, "leave warm_start out"),
        ({"parameters": [3]}, "give the name of a parameter"),
    ],
)
def test_bad_parameter_batches_are_refused(options: dict, words: str) -> None:
    with pytest.raises(BatchError, match=words):
        solve_batch(builders.weighted_double_integrator, [1.0], ThreadPoolExecutor(1), **options)


def test_a_parameter_name_the_model_lacks_is_one_error_up_front() -> None:
    with pytest.raises(BatchError, match=r"the model of case 0 has no parameter 'mass' \(its "):
        solve_batch(
            builders.weighted_double_integrator,
            [1.0, 2.0],
            ThreadPoolExecutor(1),
            parameters="mass",
        )
