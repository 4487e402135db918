"""Live progress of a solve: one updating line per mesh while IPOPT runs.

``interesso.Optimizer(progress=True)`` shows, for each mesh of the refinement, its step and
size, IPOPT's iteration, the user's objective at the iterate (with its sign: a maximisation
shows the value it maximises, not the negated one the NLP minimises; a backend without
CasADi's iteration callback, such as ``scipy-trust-constr``, shows its NLP's objective with
that sign), the
NLP's largest constraint violation (on the scaled NLP, as IPOPT sees it) and the time
elapsed since the solve began. In a terminal the
line is rewritten in place on standard error and kept when the mesh is done; in a notebook
it is one output that updates; elsewhere (a log file) a line is written at most once a
second and at the end of each mesh. ``progress=None`` (the default) turns it on in a
notebook's main thread only: scripts, tests and batch workers stay silent.

The solver's side is one hook: :func:`nlp_options` adds CasADi's ``iteration_callback`` to
the options of ``nlpsol`` in :func:`judo.interesso.solvers.nlp.solve_nlp` while a reporter is
active,
and :func:`solve_finished` closes the line after the solve. The optimizer activates a
reporter for the duration of ``optimize`` (:func:`reporting`) and names each mesh
(:func:`step`).

>>> import io
>>> from judo.interesso.solving.progress import Reporter, _TextWriter
>>> out = io.StringIO()
>>> reporter = Reporter(_TextWriter(out, live=False))
>>> reporter.step("refinement 0: 20 intervals")
>>> reporter.iterate(12, 1.5, 3e-7, force=True)
>>> reporter.finish()
>>> print(out.getvalue().strip().splitlines()[-1])  # doctest: +ELLIPSIS
judo refinement 0: 20 intervals  iter   12  objective  1.500000e+00  infeasibility 3.0e-07  ... s
"""

from __future__ import annotations

import contextvars
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import IO, Any

import numpy as np

__all__ = [
    "Reporter",
    "in_notebook",
    "nlp_options",
    "report",
    "reporting",
    "solve_finished",
    "step",
]

_ACTIVE: contextvars.ContextVar[Reporter | None] = contextvars.ContextVar(
    "judo_progress", default=None
)


def in_notebook() -> bool:
    """Whether this runs in the main thread of a Jupyter (IPython kernel) session."""
    shell = sys.modules.get("IPython")
    if shell is None or threading.current_thread() is not threading.main_thread():
        return False
    try:
        ipython = shell.get_ipython()
    except Exception:  # pragma: no cover - an IPython too old or too odd
        return False
    return ipython is not None and type(ipython).__name__ == "ZMQInteractiveShell"


class _TextWriter:
    """Writes the line to a text stream: in place on a terminal, as new lines elsewhere."""

    def __init__(self, stream: IO[str], live: bool) -> None:
        self.stream, self.live, self._width, self._written = stream, live, 0, ""
        self.interval = 0.1 if live else 1.0  # a log gets a line a second at most

    def show(self, text: str, final: bool) -> None:
        if text == self._written and not (final and self.live):
            return
        self._written = text
        if self.live:
            padded = text.ljust(self._width)
            self._width = len(text)
            self.stream.write("\r" + padded + ("\n" if final else ""))
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
        if final:
            self._width = 0


class _Text:
    """A plain-text display object for the notebook's updating output."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


class _NotebookWriter:
    """One updating output per mesh in a notebook (IPython's display with a display id)."""

    interval = 0.1

    def __init__(self) -> None:
        self._handle: Any = None

    def show(self, text: str, final: bool) -> None:
        from IPython.display import display

        if self._handle is None:
            self._handle = display(_Text(text), display_id=True)
        else:
            self._handle.update(_Text(text))
        if final:
            self._handle = None


class Reporter:
    """The progress of one ``optimize``: the current mesh's line and the time since it began.

    Args:
        writer: where the line goes (a terminal, a notebook output or a log stream); its
            ``interval`` is the least time between two updates of the line, in seconds.
    """

    def __init__(self, writer: Any) -> None:
        self.writer = writer
        self.interval = float(getattr(writer, "interval", 0.1))
        self.started = time.perf_counter()
        self.label = "solve"
        self._shown = -np.inf
        self._last = ""
        self._open = False

    def step(self, label: str) -> None:
        """Begin the line of a new mesh (the previous one is kept as it ended)."""
        self.finish()
        self.label = label

    def iterate(self, iteration: int, objective: float, infeasibility: float, force: bool = False):
        """Update the line with IPOPT's iteration (throttled to ``interval`` unless forced)."""
        now = time.perf_counter()
        self._last = (
            f"judo {self.label}  iter {iteration:4d}  objective {objective: .6e}  "
            f"infeasibility {infeasibility:.1e}  {now - self.started:7.2f} s"
        )
        self._open = True
        if force or now - self._shown >= self.interval:
            self._shown = now
            self.writer.show(self._last, final=False)

    def finish(self) -> None:
        """Close the current mesh's line, as it last read."""
        if self._open:
            self.writer.show(self._last, final=True)
            self._open = False
            self._shown = -np.inf


def _writer() -> Any:
    if in_notebook():
        return _NotebookWriter()
    stream = sys.stderr
    live = bool(getattr(stream, "isatty", lambda: False)())
    return _TextWriter(stream, live)


@contextmanager
def reporting(progress: bool | None) -> Iterator[Reporter | None]:
    """Activate a reporter for the block if ``progress`` is True (or None in a notebook)."""
    enabled = in_notebook() if progress is None else progress
    if not enabled:
        yield None
        return
    reporter = Reporter(_writer())
    token = _ACTIVE.set(reporter)
    try:
        yield reporter
    finally:
        reporter.finish()
        _ACTIVE.reset(token)


def step(label: str) -> None:
    """Name the mesh being solved next (nothing when no reporter is active)."""
    reporter = _ACTIVE.get()
    if reporter is not None:
        reporter.step(label)


def _callback_class() -> type:
    import casadi

    class _IterationCallback(casadi.Callback):
        """CasADi's ``iteration_callback``: called by the solver with its current iterate."""

        def __init__(
            self, reporter: Reporter, sizes: dict[str, int], lbg: Any, ubg: Any, objective: Any
        ):
            casadi.Callback.__init__(self)
            self.reporter, self.sizes, self.objective = reporter, sizes, objective
            self.lbg = np.asarray(lbg, dtype=float).ravel()
            self.ubg = np.asarray(ubg, dtype=float).ravel()
            self.iteration = 0
            self.construct("judo_progress", {})

        def get_n_in(self) -> int:
            return casadi.nlpsol_n_out()

        def get_n_out(self) -> int:
            return 1

        def get_name_in(self, index: int) -> str:
            return casadi.nlpsol_out(index)

        def get_sparsity_in(self, index: int) -> Any:
            rows = self.sizes.get(casadi.nlpsol_out(index), 0)
            return casadi.Sparsity.dense(rows, 1)

        def eval(self, arguments: Sequence[Any]) -> list[Any]:
            reporter = self.reporter
            now = time.perf_counter()
            if now - reporter._shown >= reporter.interval:
                g = np.asarray(arguments[2]).ravel()
                violation = 0.0
                if g.size:
                    violation = float(
                        np.max(np.maximum(np.maximum(self.lbg - g, g - self.ubg), 0.0))
                    )
                value = user_objective(self, arguments[0], float(arguments[1]))
                reporter.iterate(self.iteration, value, violation)
            self.iteration += 1
            return [0]

    return _IterationCallback


def nlp_options(nlp: Any) -> tuple[dict[str, Any], Any]:
    """The ``nlpsol`` options that report this solve's iterations, and the callback to keep
    alive while it runs (``({}, None)`` when no reporter is active)."""
    reporter = _ACTIVE.get()
    if reporter is None:
        return {}, None
    sizes = {
        "x": int(nlp.z.numel()),
        "f": 1,
        "g": int(nlp.g.numel()),
        "lam_x": int(nlp.z.numel()),
        "lam_g": int(nlp.g.numel()),
        "lam_p": 0,
    }
    callback = _callback_class()(reporter, sizes, nlp.lbg, nlp.ubg, _objective_function(nlp))
    return {"iteration_callback": callback}, callback


def _objective_function(nlp: Any) -> Any:
    """The user's objective (signed as the user wrote it) as a CasADi function of the NLP's
    point, or None where the NLP does not carry it (then the NLP's own is shown)."""
    import casadi

    minimised = getattr(nlp, "user_objective", None)
    if minimised is None:
        return None
    # The NLP minimises the user's objective times its sense's sign (-1 for "max").
    objective = float(getattr(nlp, "sense_sign", 1.0)) * minimised
    return casadi.Function("judo_progress_objective", [nlp.z], [objective])


def user_objective(callback: Any, z: Any, nlp_objective: float) -> float:
    """The user's objective at the NLP point ``z``, or the NLP's own where the callback has
    no function for it.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.solving.progress import user_objective
    >>> user_objective(SimpleNamespace(objective=None), None, 2.5)
    2.5
    """
    if callback.objective is None or z is None:
        return nlp_objective
    return float(callback.objective(z))


def solve_finished(
    callback: Any, objective: float, g: np.ndarray, iterations: int, z: Any = None
) -> None:
    """Show the solve's last line (its returned point ``z``), after ``nlpsol`` returned."""
    if callback is None:
        return
    objective = user_objective(callback, z, objective)
    lbg, ubg = callback.lbg, callback.ubg
    violation = 0.0
    if g.size:
        violation = float(np.max(np.maximum(np.maximum(lbg - g, g - ubg), 0.0)))
    callback.reporter.iterate(iterations, objective, violation, force=True)


def report(iteration: int, objective: float, infeasibility: float, force: bool = False) -> None:
    """Update the active reporter's line with a solver's iterate, for a backend without
    CasADi's iteration callback (nothing when no reporter is active).

    >>> from judo.interesso.solving.progress import report
    >>> report(3, 1.0, 0.0)  # no reporter active: nothing shown
    """
    reporter = _ACTIVE.get()
    if reporter is not None:
        reporter.iterate(iteration, objective, infeasibility, force=force)
