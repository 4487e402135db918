"""A running batch: the cases in flight on an executor, what finished, what comes next, and
the recovery from workers that die or a cluster left without any (:class:`Batch`, driven by
:func:`judo.batch.solve_batch`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import time
from collections.abc import Callable
from concurrent.futures import (
    FIRST_COMPLETED,
    CancelledError,
    Executor,
    Future,
    ProcessPoolExecutor,
    ThreadPoolExecutor,
    wait,
)
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from judo.batch import faults, pool
from judo.batch.case import Grid, solve_case
from judo.batch.continuation import Continuation
from judo.batch.results import ERROR, NOT_RUN, BatchResult, CaseResult, show_case
from judo.model.dynmodel import DynModel

_log = logging.getLogger("judo.batch")

Progress = Callable[[CaseResult, int, int], None]


NO_WORKER_GRACE = 60.0
"""The seconds a cluster may have no worker (all died, none restarted) before the cases it
has not run end as ``WorkerDied``: a batch never waits for workers that do not come."""


_RESTART_AFTER = 5.0  # seconds without a worker before the batch asks a local cluster again


class Batch:
    """The state of one running batch: what is in flight, what finished, what comes next."""

    def __init__(
        self,
        build: Callable[[Any], DynModel],
        cases: list[Any],
        executor: Executor,
        grid: Grid,
        plan: Continuation | None,
        workers: int,
        progress: Progress | None,
        time_limit: float | None = None,
    ) -> None:
        self.build, self.cases, self.executor, self.grid = build, cases, executor, grid
        self.plan, self.progress, self.time_limit = plan, progress, time_limit
        # A warm start needs its source solved: keep one case per worker in flight. Otherwise
        # keep each worker's next case queued too, so that no worker waits for this process.
        self.limit = workers if plan is not None else 2 * workers
        self.results = [CaseResult(index=i, case=case) for i, case in enumerate(cases)]
        self.futures: dict[Future, int] = {}
        self.sources: dict[int, int | None] = {}  # each case in flight's warm-start source
        self.running_since: dict[Future, float] = {}
        self.next_index = 0
        self.done = 0
        self.interrupted = False
        # After a worker died: the cases that were in flight, run again one at a time.
        self.suspects: list[tuple[int, int | None]] = []
        self.requeued: list[tuple[int, int | None]] = []  # run again, not suspected
        self.replacements: list[Executor] = []  # pools this batch made, closed at its end
        self.isolating = False  # whether the case in flight is a suspect run alone
        self.processes: dict[int, Any] = {}  # the worker processes of the current pool
        self.returned = 0  # cases a worker returned (a pool that never does cannot start)
        self.stopping: int | None = None  # the case whose worker the batch stopped (time)
        self.attempts: dict[int, int] = {}  # submissions of each case (a fresh Dask key each)
        self.submitted: dict[Future, float] = {}  # when each future in flight was submitted
        self.no_worker_since: float | None = None  # since when a cluster has had no worker
        self.restarted_at: float | None = None  # when the batch last asked it for workers
        plural = "s" if workers != 1 else ""
        self.description = f"{type(executor).__name__} ({workers} worker{plural})"
        self.started = time.perf_counter()

    def run(self) -> None:
        how = ", each warm-started from its nearest solved case" if self.plan else ""
        _log.info("solving %d cases on %s%s", len(self.cases), self.description, how)
        try:
            self._top_up()
            while self.futures:
                # Look often while a suspect runs alone: its worker's exit code is kept only
                # if the process was seen before it died.
                poll = 0.05 if self.isolating else None if self.time_limit is None else 0.25
                if self.cluster:
                    poll = 1.0 if poll is None else poll  # to see a cluster without workers
                done, _ = wait(self.futures, timeout=poll, return_when=FIRST_COMPLETED)
                self.processes.update(pool.workers_of(self.executor))
                died: list[tuple[int, int | None]] = []
                for future in sorted(done, key=self.futures.__getitem__):
                    index = self._forget(future)
                    if faults.worker_died(future):
                        died.append((index, self.sources.get(index)))
                    else:
                        self._finish(self._result_of(future, index))
                if died:
                    self._recover(died)
                self._watch_time()
                self._watch_workers()
                self._top_up()
        except KeyboardInterrupt:
            self.interrupted = True
            self._keep_what_finished()

    @property
    def local(self) -> bool:
        """Whether the cases run on a local process pool (which breaks when a worker dies),
        rather than threads or a cluster (whose futures fail one by one)."""
        return isinstance(self.executor, ProcessPoolExecutor)

    @property
    def cluster(self) -> bool:
        """Whether the cases run elsewhere than local processes or threads (a Dask cluster)."""
        return not self.local and not isinstance(self.executor, ThreadPoolExecutor)

    def _forget(self, future: Future) -> int:
        """Take a future out of flight; its case's index."""
        self.running_since.pop(future, None)
        self.submitted.pop(future, None)
        return self.futures.pop(future)

    def close(self, own: bool) -> None:
        """Shut down the pools this batch made (and the executor, if it is the batch's)."""
        pools = self.replacements + ([self.executor] if own else [])
        for executor in dict.fromkeys(pools):  # each once, in order
            with contextlib.suppress(Exception):
                executor.shutdown(wait=not self.interrupted, cancel_futures=True)

    def result(self) -> BatchResult:
        batch = BatchResult(
            self.results, time.perf_counter() - self.started, self.interrupted, self.description
        )
        counts = ", ".join(f"{count} {status}" for status, count in batch.counts().items())
        finished = sum(result.status != NOT_RUN for result in self.results)
        rate = finished / batch.wall_time if batch.wall_time > 0 else 0.0
        note = " (interrupted)" if self.interrupted else ""
        _log.info(
            "%d cases in %.2f s (%.1f finished per s): %s%s",
            len(self.cases),
            batch.wall_time,
            rate,
            counts,
            note,
        )
        return batch

    def _top_up(self) -> None:
        if self.suspects:
            # One suspect at a time, alone, so that a worker that dies names its case.
            if not self.futures:
                self.isolating = True
                self._submit(*self.suspects.pop(0))
            return
        if self.isolating and self.futures:
            return  # the last suspect is still running alone
        self.isolating = False
        while len(self.futures) < self.limit:
            chosen = self._next()
            if chosen is None:
                return
            self._submit(*chosen)

    def _next(self) -> tuple[int, int | None] | None:
        if self.requeued:
            return self.requeued.pop(0)
        if self.plan is not None:
            return self.plan.next()
        if self.next_index >= len(self.cases):
            return None
        self.next_index += 1
        return self.next_index - 1, None

    def _submit(self, index: int, source: int | None) -> None:
        samples = phase_times = None
        if source is not None:
            samples, phase_times = self.results[source].samples, self.results[source].phase_times
        arguments = (self.build, self.cases[index], index, self.grid, samples, phase_times, source)
        # A case run again is a new task: Dask names a task by its arguments, and would
        # answer the same name with the failure it remembers instead of running it.
        attempt = self.attempts[index] = self.attempts.get(index, -1) + 1
        try:
            future = self.executor.submit(
                solve_case, *arguments, time_limit=self.time_limit, attempt=attempt
            )
        except Exception as error:  # a broken or closed executor refuses the case
            self._finish(faults.failed(index, self.cases[index], error))
            return
        self.futures[future] = index
        self.submitted[future] = time.perf_counter()
        self.sources[index] = source
        self.processes.update(pool.workers_of(self.executor))  # a broken pool forgets them

    def _recover(self, died: list[tuple[int, int | None]]) -> None:
        """A worker died: the cases in flight failed with it. Find the one that killed it,
        and run the others again, on a fresh pool."""
        self.processes.update(pool.workers_of(self.executor))
        codes = [code for code in pool.exit_codes(self.processes) if code not in (0, -15)]
        # The other cases in flight fail with the same pool: collect them too. On a cluster
        # they go on (Dask runs them again on the workers left): leave them in flight.
        for future in list(self.futures) if self.local else []:
            with contextlib.suppress(Exception):
                future.exception(timeout=10)
            index = self._forget(future)
            if faults.worker_died(future):
                died.append((index, self.sources.get(index)))
            else:
                self._finish(self._result_of(future, index))
        alone = len(died) == 1 and self.isolating and not self.futures
        if alone and not self.returned and self.local:
            # No worker ever returned a case: the pool cannot start (a script without its
            # main guard, say), and running each case again would only repeat it.
            self._give_up(died + self.suspects)
            return
        if alone:
            index, _ = died[0]
            self._finish(faults.died(index, self.cases[index], codes, pool=self.local))
        elif self.stopping is not None:
            self.requeued = [case for case in died if case[0] != self.stopping] + self.requeued
        else:
            self.suspects.extend(died)
            _log.warning(
                "a worker process died (exit code %s) with cases %s in flight; running them "
                "again one at a time%s",
                ", ".join(map(str, codes)) or "unknown",
                ", ".join(str(index) for index, _ in died),
                " on a fresh pool" if self.local else "",
            )
        self.stopping = None
        self._replace_pool()

    def _give_up(self, died: list[tuple[int, int | None]]) -> None:
        """Mark every case not run as failed with a pool that cannot start, and stop."""
        error = BrokenProcessPool("no worker process could run a case")
        self.suspects, self.requeued = [], []
        for index, _ in died:
            self._finish(faults.failed(index, self.cases[index], error))
        while (chosen := self._next()) is not None:
            self._finish(faults.failed(chosen[0], self.cases[chosen[0]], error))

    def _replace_pool(self) -> None:
        if not isinstance(self.executor, ProcessPoolExecutor):
            return
        broken = self.executor
        self.executor = pool.fresh_pool(broken)
        self.processes = {}
        self.replacements.append(self.executor)
        if broken in self.replacements:
            with contextlib.suppress(Exception):
                broken.shutdown(wait=False, cancel_futures=True)

    def _watch_time(self) -> None:
        """Stop a process worker whose case is far over its time limit (stuck where the
        in-worker limit cannot reach); its case is marked TIME_LIMIT."""
        if self.time_limit is None:
            return
        now = time.perf_counter()
        grace = 2 * self.time_limit + 5.0
        if not self.local:
            if not self.cluster:
                return  # a thread cannot be stopped: its case is reported when it ends
            # A cluster's future does not say when it starts running: allow it the time of
            # the cases queued before it (at most the cases in flight) too, and leave it.
            for future, index in list(self.futures.items()):
                waited = now - self.submitted.get(future, now)
                if waited > grace * max(1, len(self.futures)):
                    self._forget(future)
                    future.cancel()
                    self._finish(faults.stopped(index, self.cases[index], self.time_limit, False))
            return
        for future, index in list(self.futures.items()):
            if future.running():
                since = self.running_since.setdefault(future, now)
                if now - since > grace and self.stopping is None:
                    self.stopping = index
                    self._forget(future)
                    self._finish(faults.stopped(index, self.cases[index], self.time_limit))
                    pool.stop_workers(self.executor)
                    return

    def _watch_workers(self) -> None:
        """End every case not finished once a cluster has had no worker for
        :data:`NO_WORKER_GRACE` seconds: its tasks would wait for a worker forever."""
        if not self.cluster or not (self.futures or self.suspects or self.requeued):
            return
        count = pool.live_workers(self.executor)
        now = time.perf_counter()
        if count is None or count > 0:
            self.no_worker_since = self.restarted_at = None
            return
        if self.no_worker_since is None:
            self.no_worker_since = now
        if now - self.no_worker_since < NO_WORKER_GRACE:
            # A local Dask cluster gives up on a worker that dies again while it restarts
            # (its lost-worker-timeout): ask it for its workers again, every few seconds.
            if now - (self.restarted_at or self.no_worker_since) >= _RESTART_AFTER:
                self.restarted_at = now
                if pool.restart_workers(self.executor):
                    _log.warning("the cluster lost all its workers: asked it to start them again")
            return
        _log.error("the cluster has had no worker for %.0f s: ending the batch", NO_WORKER_GRACE)
        left = [self._forget(future) for future in list(self.futures)]
        left += [index for index, _ in self.suspects + self.requeued]
        self.suspects, self.requeued = [], []
        while (chosen := self._next()) is not None:
            left.append(chosen[0])
        for index in left:
            self._finish(faults.no_workers(index, self.cases[index], NO_WORKER_GRACE))

    def _result_of(self, future: Future, index: int) -> CaseResult:
        try:
            result = future.result()
            self.returned += 1
        except CancelledError:
            return CaseResult(index=index, case=self.cases[index], status=NOT_RUN)
        except Exception as error:  # the executor could not run it: pickling, a dead worker
            return faults.failed(index, self.cases[index], error)
        return dataclasses.replace(result, index=index, case=self.cases[index])

    def _finish(self, result: CaseResult) -> None:
        self.results[result.index] = result
        self.done += 1
        if self.plan is not None and result.solved:
            self.plan.solved(result.index)
        _log_case(result, self.done, len(self.cases), time.perf_counter() - self.started)
        if self.progress is not None:
            self.progress(result, self.done, len(self.cases))

    def _keep_what_finished(self) -> None:
        """After an interruption: keep the cases that finished, cancel the others."""
        for future, index in self.futures.items():
            if future.done() and not future.cancelled():
                # A case interrupted in its worker raises KeyboardInterrupt: it stays NOT_RUN.
                with contextlib.suppress(BaseException):
                    self.results[index] = self._result_of(future, index)
            else:
                future.cancel()
        self.futures.clear()
        not_run = sum(result.status == NOT_RUN for result in self.results)
        _log.warning(
            "interrupted: %d cases finished, %d not run", len(self.cases) - not_run, not_run
        )


def _log_case(result: CaseResult, done: int, total: int, elapsed: float) -> None:
    case = show_case(result.case)
    case = case if len(case) <= 40 else case[:37] + "..."
    if result.status == ERROR:
        _log.warning(
            "case %d (%s): ERROR %s [%d/%d done, %.1f s]",
            result.index,
            case,
            result.error,
            done,
            total,
            elapsed,
        )
    else:
        _log.info(
            "case %d (%s): %s, objective %.10g, %.2f s [%d/%d done, %.1f s]",
            result.index,
            case,
            result.status,
            result.objective,
            result.total_time,
            done,
            total,
            elapsed,
        )
