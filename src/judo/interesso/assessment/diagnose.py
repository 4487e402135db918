"""After a failed or poor solve: which of the user's functions are not finite, and which
constraints are violated, where and by how much.

Both read the NLP through the names of its rows and variables
(:mod:`judo.interesso.transcription.rows`), so that a message names the user's constraint or
dynamic equation and the time of its node.

>>> import numpy as np
>>> from judo.interesso.assessment.diagnose import non_finite
>>> from judo.interface.sets import EqualTo
>>> from judo.interface.problem import Problem
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.transcription.transcribe import transcribe
>>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
>>> x = problem.add_variable("x", 0); problem.add_dynamics(x, 1.0 / x)
>>> nlp, inverse = transcribe(problem, [Mesh.uniform(2, 2)])
>>> print(non_finite(nlp, inverse, np.zeros(nlp.z.numel()))[0])  # doctest: +ELLIPSIS
the dynamic equation `derivative(x) == 1.0 / x` is not finite (inf or NaN) at t = 0, at the ...
"""

from __future__ import annotations

import casadi
import numpy as np

from judo.interesso.transcription.rows import RowBlock, Violation, locate
from judo.interesso.transcription.transcribe import NLP, Transcription

__all__ = ["non_finite", "worst_violations"]


def _named(blocks: list[RowBlock], indices: np.ndarray, spans: dict, limit: int) -> list[tuple]:
    """``(name, time)`` of the first index of each distinct name, at most ``limit`` of them."""
    seen: dict[str, float | None] = {}
    for index in indices:
        block = locate(blocks, int(index))
        if block is None:
            continue
        name, time = block.locate(int(index), spans)
        if name not in seen:
            seen[name] = time
        if len(seen) >= limit:
            break
    return list(seen.items())


def non_finite(
    nlp: NLP,
    transcription: Transcription,
    z: np.ndarray,
    where: str = "at the start point",
    limit: int = 3,
) -> list[str]:
    """Messages naming the functions whose values, or derivatives, are not finite at ``z``."""
    spans = transcription.spans(z)
    values = casadi.Function("values", [nlp.z], [nlp.f, nlp.g])
    f, g = (np.asarray(v, dtype=float).ravel() for v in values(z))
    messages = []

    def say(name: str, time: float | None, what: str) -> None:
        at = "" if time is None else f" at t = {time:.6g}"
        messages.append(
            f"{name} {what}{at}, {where}: check the guesses and bounds of the variables it uses"
            " there (e.g. a square root or log of a negative guess, a division by zero)"
        )

    for name, time in _named(transcription.rows, np.flatnonzero(~np.isfinite(g)), spans, limit):
        say(name, time, "is not finite (inf or NaN)")
    if not np.isfinite(f).all():
        messages.append(f"the objective is not finite (inf or NaN), {where}")
    if messages:
        return messages
    jacobian = casadi.Function("jacobian", [nlp.z], [casadi.jacobian(nlp.g, nlp.z)])
    matrix = casadi.DM(jacobian(z)).sparse().tocoo()
    bad = np.unique(matrix.row[~np.isfinite(matrix.data)])
    for name, time in _named(transcription.rows, bad, spans, limit):
        say(name, time, "has a derivative that is not finite")
    gradient = casadi.Function("gradient", [nlp.z], [casadi.gradient(nlp.f, nlp.z)])(z)
    if not np.isfinite(np.asarray(gradient, dtype=float)).all():
        messages.append(f"the objective has a derivative that is not finite, {where}")
    return messages


def worst_violations(
    transcription: Transcription,
    nlp: NLP,
    z: np.ndarray,
    g: np.ndarray,
    count: int = 5,
    tolerance: float = 1e-6,
) -> list[Violation]:
    """The ``count`` worst violated constraints (one per name, with its worst node) at ``z``.

    Variable bounds count as constraints too. Amounts are in the NLP's units: those of the
    dynamics and of bounds are relative to their variable's scale.
    """
    spans = transcription.spans(z)
    candidates = []
    for values, lower, upper, blocks in (
        (g, nlp.lbg, nlp.ubg, transcription.rows),
        (z, nlp.lbz, nlp.ubz, transcription.columns),
    ):
        with np.errstate(invalid="ignore"):
            excess = np.maximum(lower - values, values - upper)
        excess = np.where(np.isfinite(values), excess, np.inf)
        for index in np.flatnonzero(excess > tolerance):
            block = locate(blocks, int(index))
            if block is None:
                continue
            name, time = block.locate(int(index), spans)
            if blocks is transcription.columns:
                name = f"the bounds of {name}"
            candidates.append(Violation(name, time, float(excess[index]), block.scaled))
    worst: dict[str, Violation] = {}
    for violation in sorted(candidates, key=lambda v: -v.amount):
        worst.setdefault(violation.name, violation)
    return list(worst.values())[:count]
