"""A batch on a cluster never hangs and loses no healthy case: a case that kills its worker
every time ends as ``WorkerDied`` naming it, on a real Dask ``LocalCluster`` (skipped when
Dask is not installed) and on a stand-in executor that fails as Dask does (Dask's
``KilledWorker``), which needs no Dask. ``benchmarks/batch_faults.py`` repeats the cluster
run 20 times and counts the hangs."""

from __future__ import annotations

import threading
import time
from concurrent.futures import Executor, Future, ThreadPoolExecutor

import pytest

from judo import solve_batch
from judo.batch import ERROR, _running, pool
from judo.batch.faults import worker_died
from tests.batch import builders


class KilledWorker(Exception):
    """Named as Dask's: judo reads the fault by the exception's name."""


class DaskLike(Executor):
    """Runs cases in threads, but as a Dask cluster fails them: a case with ``"die"`` fails
    with KilledWorker, and so does any case in flight with it on its first attempt (Dask
    blames the tasks that were on the dying worker)."""

    def __init__(self) -> None:
        self.threads = ThreadPoolExecutor(2)
        self.in_flight: set[int] = set()
        self.attempts: list[tuple[int, int]] = []  # (case index, attempt) of each submission
        self.lock = threading.Lock()

    def submit(self, fn, /, *args, **kwargs) -> Future:  # type: ignore[override]
        case, index, attempt = args[1], args[2], kwargs["attempt"]
        self.attempts.append((index, attempt))
        with self.lock:
            killer_in_flight = any(k for k in self.in_flight if k == -1)
            self.in_flight.add(-1 if case.get("die") else index)
        if case.get("die") or (killer_in_flight and attempt == 0):
            future: Future = Future()
            time.sleep(0.05)
            with self.lock:
                self.in_flight.discard(-1 if case.get("die") else index)
            future.set_exception(KilledWorker(f"Attempted to run task 'solve_case-{index}'"))
            return future

        def run():
            try:
                return fn(*args, **kwargs)
            finally:
                with self.lock:
                    self.in_flight.discard(index)

        return self.threads.submit(run)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self.threads.shutdown(wait=wait)


def test_dask_s_killed_worker_is_read_as_a_dead_worker_without_dask() -> None:
    future: Future = Future()
    future.set_exception(KilledWorker("Attempted to run task 'x' on 4 different workers"))
    assert worker_died(future)
    other: Future = Future()
    other.set_exception(ValueError("the case's own error"))
    assert not worker_died(other)


def test_on_a_dask_like_executor_the_killer_is_worker_died_and_no_healthy_case_is_lost() -> None:
    cases = [{"p": float(k), "sleep": 0.2} for k in range(6)]
    cases[2] = {"p": 2.0, "die": True}
    executor = DaskLike()
    batch = solve_batch(builders.dying, cases, executor, workers=2)
    executor.shutdown()
    assert [r.status for r in batch] == ["LOCALLY_SOLVED"] * 2 + [ERROR] + ["LOCALLY_SOLVED"] * 3
    assert [batch[k].samples["p"] for k in (0, 1, 3, 4, 5)] == [0.0, 1.0, 3.0, 4.0, 5.0]
    assert batch[2].error.startswith("WorkerDied: the worker process running case 2 ({")
    assert "KilledWorker" in batch[2].error and "ran again alone" in batch[2].error
    # Each case run again is a new submission (a new task name on Dask): its attempt grows.
    assert (2, 1) in executor.attempts


def test_a_cluster_without_workers_ends_its_cases_within_the_grace(monkeypatch) -> None:
    """All workers gone for good (and the cluster cannot start them): every case not run ends
    as WorkerDied naming it, within the grace, instead of waiting for ever."""
    monkeypatch.setattr(_running, "NO_WORKER_GRACE", 2.0)
    monkeypatch.setattr(pool, "live_workers", lambda executor: 0)
    monkeypatch.setattr(pool, "restart_workers", lambda executor: False)

    class Stuck(DaskLike):
        def submit(self, fn, /, *args, **kwargs) -> Future:  # type: ignore[override]
            return Future()  # a task that no worker will ever run

    started = time.perf_counter()
    batch = solve_batch(builders.mock, [{"p": 1.0}, {"p": 2.0}, {"p": 3.0}], Stuck(), workers=1)
    assert time.perf_counter() - started < 10
    assert [r.status for r in batch] == [ERROR] * 3
    for index, result in enumerate(batch):
        assert result.error.startswith(f"WorkerDied: no worker was left to run case {index} (")


def test_a_cluster_case_far_over_its_time_limit_is_left_behind(monkeypatch) -> None:
    class Silent(DaskLike):
        def submit(self, fn, /, *args, **kwargs) -> Future:  # type: ignore[override]
            if args[1].get("hang"):
                return Future()  # never returns, as a worker stuck in compiled code
            return super().submit(fn, *args, **kwargs)

    cases = [{"p": 1.0, "hang": True}, {"p": 2.0}]
    started = time.perf_counter()
    batch = solve_batch(builders.dying, cases, Silent(), workers=1, time_limit=0.2)
    assert time.perf_counter() - started < 30
    assert [r.status for r in batch] == ["TIME_LIMIT", "LOCALLY_SOLVED"]
    assert "case 0 ({" in batch[0].error and "stopped waiting for it" in batch[0].error


@pytest.mark.parametrize("run", range(2))
def test_on_a_local_dask_cluster_a_killer_case_never_hangs_the_batch(run) -> None:
    distributed = pytest.importorskip("distributed", reason="dask's distributed is optional")
    import logging

    cases = [{"p": float(k), "sleep": 0.3} for k in range(8)]
    cases[2] = {"p": 2.0, "die": True}
    with (
        distributed.LocalCluster(
            n_workers=2,
            processes=True,
            threads_per_worker=1,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        batch = solve_batch(builders.dying, cases, client.get_executor())
    assert batch[2].status == ERROR
    assert batch[2].error.startswith("WorkerDied: the worker process running case 2 ({")
    healthy = [r for r in batch if r.index != 2]
    assert [r.status for r in healthy] == ["LOCALLY_SOLVED"] * 7
    assert [r.samples["p"] for r in healthy] == [cases[r.index]["p"] for r in healthy]
