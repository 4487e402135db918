"""What the backends on CasADi's ``nlpsol`` share: creating the solver with errors that name
the option, solving with Ctrl-C noted, silencing a plugin's printing, and the result.

A backend on ``nlpsol`` subclasses :class:`CasadiNlpsol` and gives its ``name`` (the plugin),
:meth:`CasadiNlpsol.casadi_options` and :meth:`~judo.interesso.solvers.base.NLPSolver.status`
(see :mod:`judo.interesso.solvers.ipopt` and :mod:`judo.interesso.solvers.casadi_plugin`).

>>> from judo.interesso.solvers.nlpsol import quiet
>>> with quiet(True) as captured:
...     print("hidden")
>>> captured.getvalue()
'hidden\\n'
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

import casadi
import numpy as np

from judo.interesso.solvers.base import NLPResult, NLPSolver
from judo.interesso.solving import progress
from judo.interface.errors import InvalidOption
from judo.interface.status import ResultStatus, TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP

__all__ = ["CasadiNlpsol", "InterruptWatch", "quiet"]


class InterruptWatch:
    """Notes a Ctrl-C during a solve, which CasADi turns into a solver exception.

    In the main thread, SIGINT is handled for the duration by a handler that records it and
    raises KeyboardInterrupt as Python's default does, so that CasADi stops the solver (and
    returns its last iterate) while judo can report INTERRUPTED.

    >>> from judo.interesso.solvers.nlpsol import InterruptWatch
    >>> with InterruptWatch() as watch:
    ...     pass
    >>> watch.interrupted
    False
    """

    def __init__(self) -> None:
        self.interrupted = False
        self._previous = None

    def _handle(self, signum, frame) -> None:  # noqa: ANN001
        self.interrupted = True
        raise KeyboardInterrupt

    def __enter__(self) -> InterruptWatch:
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)  # type: ignore[assignment]
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


class CasadiNlpsol(NLPSolver):
    """A backend that is a plugin of CasADi's ``nlpsol`` (``name``), given exact sparse
    derivatives of the NLP's MX graph.

    ``captures_output``: the plugin's printing (and the libraries' under it) is captured
    unless verbose, for a plugin that cannot be told to be silent.

    >>> from judo.interesso.solvers import solver
    >>> solver("ipopt").captures_output, solver("fatrop").captures_output
    (False, True)
    """

    captures_output: bool = True

    # What ``nlpsol`` would build and evaluate besides the NLP's derivatives: the Lagrangian's
    # gradient ``nlp_grad`` (a reverse sweep through the whole graph) serves ``lam_p``, and
    # judo's NLPs have no parameters. Without it the brachistochrone's first solver is built
    # in 1.7 ms instead of 2.1 (its second in 1.2 instead of 2.5), the iterates the same to
    # the bit; the sensitivities take grad f + jac_g^T lam_g instead
    # (``sensitivity.trajectories.lagrangian_derivatives``). Under the backend's and the
    # user's options.
    oracle_options: Mapping[str, Any] = {"no_nlp_grad": True, "calc_lam_p": False}
    # ``nlpsol``'s options for a solve whose iterations nobody watches (no live progress,
    # :mod:`judo.interesso.solving.progress`): none here; IPOPT's skips its per-iteration
    # callback (:data:`judo.interesso.solvers.ipopt.UNWATCHED_OPTIONS`).
    unwatched_options: Mapping[str, Any] = {}

    def casadi_options(self, user: Mapping[str, Any], expand: bool) -> dict[str, Any]:
        """The options of ``casadi.nlpsol``, the ``user``'s among them."""
        return {"expand": expand, "error_on_fail": False, **user}

    def derivatives(self, nlp: NLP, expand: bool) -> dict[str, casadi.Function]:
        """Derivative functions to give ``nlpsol`` in place of CasADi's own (none here)."""
        return {}

    def reason(self, text: str) -> str | None:
        """What a CasADi error creating this solver means, if the backend knows (else None)."""
        return None

    def create(self, problem: dict, casadi_options: dict, user: Mapping[str, Any]) -> Any:
        """``casadi.nlpsol``, its errors turned into an InvalidOption that says what is wrong."""
        printed = io.StringIO()
        try:
            # Always captured: a refused option's range is what the solver prints.
            with quiet(True) as printed:
                return casadi.nlpsol("interesso", self.name, problem, casadi_options)
        except RuntimeError as error:
            text = f"{error}\n{printed.getvalue()}"
            reason = self.reason(text) or self._reason(str(error))
            raise InvalidOption(
                f"Optimizer(solver={self.name!r}, solver_options={dict(user)!r}): {reason}"
            ) from error

    def _reason(self, text: str) -> str:
        solver = self.name
        if "type mismatch" in text:
            return "an option's value has the wrong type (a string for a number, say)"
        if "not available" in text or "Plugin" in text or "load" in text:
            return f"CasADi has no NLP solver plugin {solver!r} here (use e.g. 'ipopt')"
        if "print_options()" in text or "Unknown option" in text or "not recognized" in text:
            known = re.search(r"[Uu]nknown option:? *'?(\w+)", text)
            which = f" {known.group(1)!r}" if known else ""
            return (
                f"the {solver} plugin has no option{which} of these (see CasADi's list for "
                f"the plugin: casadi.doc_nlpsol({solver!r}))"
            )
        return text.strip().splitlines()[-1]

    def check(self, user: Mapping[str, Any]) -> None:
        """Create the solver on ``min z^2`` with the ``user``'s options (see :meth:`create`)."""
        z = casadi.MX.sym("z")
        self.create({"x": z, "f": z**2, "g": z}, self.casadi_options(user, False), user)

    def solve(
        self,
        nlp: NLP,
        start: np.ndarray,
        options: Mapping[str, Any],
        *,
        expand: bool = False,
        verbose: bool = False,
        function: Any = None,
    ) -> NLPResult:
        """Create the ``nlpsol`` solver (unless ``function``) and solve from ``start``; see
        :meth:`NLPSolver.solve <judo.interesso.solvers.base.NLPSolver.solve>`."""
        started = time.perf_counter()
        # Live progress (Optimizer(progress=...)): CasADi's iteration callback, while one is on.
        reporting, callback = progress.nlp_options(nlp)
        if function is None:
            # A constant objective (a feasibility problem) is a structural zero, which CasADi's
            # plugins refuse ("Expected a dense 'f'"): make it dense.
            problem = {"x": nlp.z, "f": casadi.densify(nlp.f), "g": nlp.g}
            unwatched = {} if reporting else self.unwatched_options
            made = {**self.oracle_options, **unwatched, **self.casadi_options(options, expand)}
            made.update(reporting)
            function = self.create(problem, {**made, **self.derivatives(nlp, expand)}, options)
        built = time.perf_counter()
        arguments = {"x0": start, "lbx": nlp.lbz, "ubx": nlp.ubz, "lbg": nlp.lbg, "ubg": nlp.ubg}
        if nlp.lam_z0 is not None and nlp.lam_g0 is not None:
            arguments.update(lam_x0=nlp.lam_z0, lam_g0=nlp.lam_g0)
        with InterruptWatch() as watch, quiet(self.captures_output and not verbose):
            try:
                result = function(**arguments)
            except RuntimeError as error:  # a plugin's failure inside its solve
                if watch.interrupted:
                    raise KeyboardInterrupt from error
                return self._raised(nlp, start, error, built - started, time.perf_counter() - built)
        solved = time.perf_counter()
        stats = function.stats()
        status, message = self.status(stats), str(stats.get("return_status", "unknown"))
        if watch.interrupted:
            status = TerminationStatus.INTERRUPTED
            message = f"interrupted (Ctrl-C); the solver said {message}"
        g = np.asarray(result["g"]).ravel()
        f, iterations = float(result["f"]), int(stats.get("iter_count", 0))
        progress.solve_finished(callback, f, g, iterations, z=result["x"])
        return self.result(
            nlp,
            np.asarray(result["x"]).ravel(),
            f,
            status,
            message,
            lam_g=np.asarray(result["lam_g"]).ravel(),
            lam_z=np.asarray(result["lam_x"]).ravel(),
            g=g,
            iterations=iterations,
            build_time=built - started,
            solve_time=solved - built,
            function=function,
            stats=stats,
        )

    def _raised(
        self,
        nlp: NLP,
        start: np.ndarray,
        error: RuntimeError,
        build_time: float,
        solve_time: float,
    ) -> NLPResult:
        """The result of a solve in which the plugin raised: OTHER_ERROR, the start point
        kept, and the plugin's own words as the message."""
        lines = [line.strip() for line in str(error).strip().splitlines() if line.strip()]
        reason = re.sub(r"^\.\.\./casadi/\S+: ", "", lines[-1]) if lines else "an exception"
        return NLPResult(
            z=np.asarray(start, dtype=float).ravel(),
            f=float("nan"),
            lam_g=np.zeros(nlp.g.numel()),
            lam_z=np.zeros(nlp.z.numel()),
            status=TerminationStatus.OTHER_ERROR,
            primal_status=ResultStatus.NO_SOLUTION,
            message=f"the {self.name} plugin raised: {reason}",
            iterations=0,
            build_time=build_time,
            solve_time=solve_time,
            g=None,
        )

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


@contextlib.contextmanager
def quiet(enabled: bool) -> Iterator[io.StringIO]:
    """Capture what is printed, by Python and by compiled libraries (file descriptors 1 and
    2), while ``enabled``; yields a buffer holding the captured text afterwards (see the
    module's example)."""
    buffer = io.StringIO()
    if not enabled:
        yield buffer
        return
    saved = []
    try:
        sys.stdout.flush()
        sys.stderr.flush()
        for fd in (1, 2):
            saved.append((fd, os.dup(fd)))
    except (OSError, ValueError, AttributeError):  # no real descriptors (some notebooks)
        for _, copy in saved:
            os.close(copy)
        saved = []
    with tempfile.TemporaryFile(mode="w+b") as sink:
        try:
            for fd, _ in saved:
                os.dup2(sink.fileno(), fd)
            with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer):
                yield buffer
        finally:
            _flush_c_streams()
            for fd, copy in saved:
                with contextlib.suppress(OSError):
                    os.dup2(copy, fd)
                os.close(copy)
            sink.seek(0)
            buffer.write(sink.read().decode(errors="replace"))


def _flush_c_streams() -> None:
    """Flush C's stdio buffers, so that a library's buffered output lands in the capture."""
    with contextlib.suppress(Exception):
        import ctypes

        ctypes.CDLL(None).fflush(None)
