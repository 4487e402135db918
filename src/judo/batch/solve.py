"""``solve_batch``: many cases of one model, built, solved and reduced to plain results on any
``concurrent.futures.Executor`` (local processes by default, or a Dask cluster).

>>> from concurrent.futures import ThreadPoolExecutor
>>> from judo import DynModel, solve_batch
>>> from judo.interface.testing import MockOptimizer
>>> def build(start):
...     model = DynModel(MockOptimizer); _ = model.variable("p", start=start)
...     return model
>>> batch = solve_batch(build, [1.0, 2.0], executor=ThreadPoolExecutor(1))
>>> [result.samples["p"] for result in batch]
[1.0, 2.0]
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor
from typing import Any

from numpy.typing import ArrayLike

from judo.batch import pool
from judo.batch._running import Batch, Progress
from judo.batch.continuation import Continuation
from judo.batch.pool import process_executor
from judo.batch.results import BatchResult
from judo.batch.varied import Varied
from judo.interface.errors import BatchError
from judo.model.dynmodel import DynModel

__all__ = ["solve_batch", "process_executor"]


def solve_batch(
    build: Callable[[Any], DynModel],
    cases: Iterable[Any],
    executor: Executor | None = None,
    *,
    times: int | ArrayLike | None = None,
    warm_start: bool = False,
    distance: Callable[[Any, Any], float] | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
    time_limit: float | None = None,
    parameters: str | Sequence[str] | None = None,
) -> BatchResult:
    """Build, solve and reduce every case, in parallel; the results come back in case order.

    Each case runs in a worker as ``build(case)`` (which returns the case's
    :class:`~judo.DynModel`), ``optimize()``, and a reduction to a plain
    :class:`~judo.CaseResult`: status, objective, final time, accuracy, iterations, timings,
    the trajectories sampled on ``times``, and the error text of a case that raised. No
    CasADi object crosses a process boundary; a case that raises or fails to solve never
    stops the others.

    Args:
        build: a function of one case that returns its model. To run in other processes it
            must be importable there: a function defined with ``def`` at the top level of a
            module, or of the script run as ``__main__`` (with the batch under
            ``if __name__ == "__main__":``); not a lambda, nor a function inside another.
        cases: the cases, any iterable of picklable parameters (numbers, tuples, dicts, ...).
        executor: where the cases run: any ``concurrent.futures.Executor``. By default, local
            processes over all cores (:func:`process_executor`, started with ``spawn``),
            closed when the batch ends. ``distributed.Client(address).get_executor()`` runs
            the same batch on a Dask cluster; ``ThreadPoolExecutor(1)`` runs it in this
            process, one case at a time (for a debugger, or a ``build`` of a notebook).
        times: where each case's trajectories are sampled: None for the solution's nodes,
            an int ``n`` for ``n`` equally spaced times over each phase's solved span (the
            same number of samples for every case, for a table of trajectories), or an
            array of times (NaN outside a phase).
        warm_start: start each case from the solution of its nearest solved case
            (continuation along a sweep) instead of its builder's guess; see below.
        distance: with ``warm_start``, ``distance(a, b) -> float`` between two cases; by
            default the Euclidean distance between the cases as vectors of numbers (dicts
            of numbers by key). It runs in this process.
        workers: the number of processes of the default executor, and the number of cases
            kept in flight (default: the executor's workers when it says, else the cores).
        progress: called in this process as ``progress(result, done, total)`` as each case
            finishes. Each finished case is also logged as one line to the ``judo.batch``
            logger (``logging.basicConfig(level="INFO")`` to see them).
        time_limit: the seconds each case may take (building and solving); a case over it
            ends with status ``"TIME_LIMIT"``. A process worker stops the case at the limit
            (its solver is interrupted); one that does not return within twice the limit
            plus 5 s (stuck in compiled code) is terminated, and the other cases it held
            are run again. Cases in threads cannot be stopped: one over the limit is
            reported ``"TIME_LIMIT"`` when it ends.
        parameters: the name (or names) of the model's parameters (``model.parameter``)
            that the cases give values to: a number per case for one name, a dict by name
            or a sequence in order for several. Each worker then calls ``build`` once and
            solves its model again for each case with the new values
            (:mod:`judo.batch.varied`): the same NLP and CasADi solver, from the worker's
            last solution, nothing built.

    A worker process that dies (a crash in compiled code, ``os._exit``, the out-of-memory
    killer) breaks a process pool, failing every case in flight. The batch then runs those
    cases again on a fresh pool, one at a time, so that the one whose worker dies again is
    found: only it is marked ``"ERROR"`` (its worker died, with the exit code); the others
    finish as they would have. A pool the caller passed is left broken, its replacement
    closed at the end. On a Dask cluster, a case whose workers all died (Dask's
    ``KilledWorker``) is run again alone the same way; the other cases go on. A cluster left
    without workers is asked to start them again (a ``LocalCluster`` in this process), and
    after :data:`~judo.batch._running.NO_WORKER_GRACE` seconds without any, its cases not run end as
    ``WorkerDied``: a batch never waits for ever. With ``parameters``, the first case is
    built in this process too, to refuse a name the model does not have before any runs.

    Returns:
        a :class:`~judo.BatchResult`: the results in case order, the batch's wall time, and
        whether it was interrupted. Ctrl-C during the batch (or KeyboardInterrupt raised by
        ``progress``) returns what finished and marks the rest ``"NOT_RUN"``.

    Warm starts and parallel workers: a warm start needs its source solved first, so with
    ``warm_start`` the batch keeps only ``workers`` cases in flight and chooses each next
    case when a worker is free. It starts with one seed per worker from the builder's own
    guess (the first case, then each time the case farthest from those started), then always
    the unsolved case nearest to a solved one, from that solved case's samples (matched by
    names, as :meth:`~judo.DynModel.load_warmstart`). With one worker a sorted 1-D sweep is
    walked in order; with W workers, W chains grow from the seeds and meet. Which solved
    neighbour starts a case can depend on which worker finished first; the optima of a
    well-posed sweep do not. Only solved cases (``OPTIMAL``, ``LOCALLY_SOLVED``) are sources.
    The warm start interpolates the samples on ``times``, so the nodes (the default) give
    the closest start.

    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from judo import DynModel, derivative, final, initial, integral, interesso, solve_batch
    >>> def build(target):  # x' = u from x(0) = 0 to x(1) = target, least integral of u^2
    ...     dop = DynModel(interesso.Optimizer(tolerance=None, intervals=2)); t = dop.phase("t")
    ...     _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
    ...     x = dop.variable("x", defined_on=t); u = dop.variable("u", defined_on=t)
    ...     _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == 0)
    ...     _ = dop.constraint(final(x) == target); dop.objective("min", integral(u**2))
    ...     return dop
    >>> batch = solve_batch(build, [1.0, 2.0, 3.0], ThreadPoolExecutor(1), warm_start=True)
    >>> [round(result.objective, 6) for result in batch]  # target^2
    [1.0, 4.0, 9.0]
    >>> [result.warm_start for result in batch]
    [None, 0, 1]
    """
    build = _checked_build(build, workers, time_limit, parameters, warm_start, distance)
    cases = list(cases)
    grid = pool.grid_of(times)
    plan = Continuation(cases, distance) if warm_start else None
    own = executor is None
    if executor is None:
        executor = process_executor(workers)
    try:
        pool.check_sendable(build, executor)
        pool.check_cases_sendable(cases, executor)
        if isinstance(build, Varied) and cases:
            build.check_names(cases[0])
    except BatchError:
        if own:
            executor.shutdown()
        raise
    count = workers or pool.worker_count(executor)
    batch = Batch(build, cases, executor, grid, plan, count, progress, time_limit)
    try:
        batch.run()
    finally:
        batch.close(own)
    return batch.result()


def _checked_build(
    build: Callable[[Any], DynModel],
    workers: int | None,
    time_limit: float | None,
    parameters: str | Sequence[str] | None,
    warm_start: bool,
    distance: Callable[[Any, Any], float] | None,
) -> Callable[[Any], DynModel]:
    """The builder the workers run, once :func:`solve_batch`'s arguments are checked: the
    user's ``build``, or with ``parameters`` a :class:`~judo.batch.varied.Varied` around it.
    Raises :class:`~judo.BatchError` naming the argument to fix."""
    if getattr(pool.current_process(), "_inheriting", False):
        raise BatchError(
            "solve_batch was called while a new worker process imported your script to find "
            '`build`; put the script\'s batch under `if __name__ == "__main__":` so that '
            "importing the script defines `build` without running the batch"
        )
    if not callable(build):
        raise BatchError(
            f"solve_batch(build={build!r}): build must be a function of one case "
            "that returns its DynModel"
        )
    if workers is not None and (not isinstance(workers, numbers.Integral) or workers < 1):
        raise BatchError(f"solve_batch(workers={workers!r}): give a whole number of at least 1")
    if time_limit is not None and (
        not isinstance(time_limit, numbers.Real) or not time_limit > 0 or time_limit == math.inf
    ):
        raise BatchError(
            f"solve_batch(time_limit={time_limit!r}): give the seconds a case may take, a "
            "positive number, or None for no limit"
        )
    if parameters is not None:
        names = (parameters,) if isinstance(parameters, str) else tuple(parameters)
        if not names or not all(isinstance(name, str) for name in names):
            raise BatchError(
                f"solve_batch(parameters={parameters!r}): give the name of a parameter of "
                "the model (model.parameter(name, value)), or a list of them"
            )
        if warm_start:
            raise BatchError(
                "solve_batch(parameters=..., warm_start=True): with parameters, each case "
                "already starts from its worker's last solution; leave warm_start out"
            )
        build = Varied(build, names)
    if distance is not None and not warm_start:
        raise BatchError("solve_batch(distance=...) chooses warm starts; pass warm_start=True")
    return build
