"""A batch survives its faults: a worker process that dies takes only its own case down (the
healthy cases in flight with it are run again on a fresh pool), and a case over its time
limit stops, in its worker or, stuck where no signal reaches, by its worker's termination.

The limits leave a healthy case seconds: at 0.3 to 1 s, a healthy case came back TIME_LIMIT
on a machine at load average 11 to 13 (two time-limit tests failed there, on main too)."""

import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from judo import BatchError, solve_batch
from judo.batch import ERROR, TIME_LIMIT, process_executor
from tests.batch import builders


def test_a_dying_worker_fails_only_its_case_and_the_healthy_ones_finish() -> None:
    cases = [{"p": float(k), "die": k == 2} for k in range(8)]
    batch = solve_batch(builders.dying, cases, workers=2)
    assert [result.status for result in batch] == ["LOCALLY_SOLVED"] * 2 + [ERROR] + [
        "LOCALLY_SOLVED"
    ] * 5
    assert [batch[k].samples["p"] for k in (0, 1, 3, 4, 5, 6, 7)] == [0.0, 1, 3, 4, 5, 6, 7]
    error = batch[2].error
    assert error.startswith("WorkerDied: the worker process running case 2 ({")
    assert "exit code 1" in error or "its exit code was not seen" in error
    assert "__main__" not in error  # the advice for a script without its guard does not apply


def test_a_pool_of_the_caller_is_replaced_and_left_to_the_caller() -> None:
    with process_executor(2) as executor:
        cases = [{"p": 1.0}, {"p": 2.0, "die": True}, {"p": 3.0}]
        batch = solve_batch(builders.dying, cases, executor)
    assert [result.status for result in batch] == ["LOCALLY_SOLVED", ERROR, "LOCALLY_SOLVED"]


def test_a_case_over_its_time_limit_is_stopped_in_its_worker() -> None:
    started = time.perf_counter()
    cases = [{"p": 1.0, "hang": 30.0}, {"p": 2.0}]
    batch = solve_batch(builders.dying, cases, workers=2, time_limit=2.0)
    assert time.perf_counter() - started < 20
    assert [result.status for result in batch] == [TIME_LIMIT, "LOCALLY_SOLVED"]
    assert "ran over its time_limit of 2 s (building)" in batch[0].error


def test_a_worker_stuck_past_its_time_limit_is_terminated_and_the_others_run_again() -> None:
    cases = [{"p": 1.0, "stuck": 120.0}, {"p": 2.0}, {"p": 3.0}]
    batch = solve_batch(builders.stuck, cases, workers=2, time_limit=2.0)
    assert [result.status for result in batch] == [TIME_LIMIT, "LOCALLY_SOLVED", "LOCALLY_SOLVED"]
    assert "its worker did not stop" in batch[0].error and "terminated" in batch[0].error


def test_in_threads_a_case_over_its_limit_is_reported_when_it_ends() -> None:
    cases = [{"p": 1.0, "hang": 2.5}, {"p": 2.0}]
    batch = solve_batch(builders.dying, cases, ThreadPoolExecutor(1), time_limit=1.5)
    assert [result.status for result in batch] == [TIME_LIMIT, "LOCALLY_SOLVED"]


@pytest.mark.parametrize("limit", [0, -1.0, "10", float("inf"), float("nan")])
def test_a_time_limit_that_is_not_a_positive_number_is_refused(limit) -> None:
    with pytest.raises(BatchError, match=r"time_limit=.*positive number"):
        solve_batch(builders.mock, [{"p": 1.0}], ThreadPoolExecutor(1), time_limit=limit)
