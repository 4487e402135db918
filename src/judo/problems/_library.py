"""The record of one conformance problem: how to build it, its verified optimum, its source.

>>> from judo.problems import LibraryProblem
>>> problem = LibraryProblem(
...     name="example", build=lambda optimizer: None, optimum=1.0, source="a textbook",
...     reference="closed form: J* = 1", features=frozenset({"smooth"}))
>>> problem.relative_error(1.0 + 1e-7) < 1e-6
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["LibraryProblem", "FEATURES"]

# The features a problem may exercise; every problem names at least one.
FEATURES = frozenset(
    {
        "smooth",
        "bang-bang",
        "singular",
        "state-constrained",
        "free-time",
        "multi-phase",
        "parameter",
        "integral-constraint",
        "stiff",
        "many-state",
        "path-constraint",
        "mayer",
        "lagrange",
        "bolza",
        "maximise",
        "nonsmooth",  # dynamics or integrands with kinks in the states (fmax, abs, if_else)
    }
)


@dataclass(frozen=True)
class LibraryProblem:
    """One literature problem of the conformance library.

    Attributes:
        name: a short identifier (``"hanging_chain"``).
        build: ``build(optimizer) -> DynModel``: the model on any optimizer (a class or an
            instance, as ``DynModel`` takes), with the literature's guess, not yet solved.
        optimum: the verified optimal objective, in the sense the model states (a maximised
            objective's optimum is its largest value).
        source: where the problem is stated (author, year, section or problem number).
        reference: how ``optimum`` was verified independently of judo: ``"closed form: ..."``,
            ``"published: ..."`` (with enough digits), or ``"casadi: benchmarks/references/x.py"``
            (a hand-written CasADi solve on a fine mesh that imports nothing from judo).
        features: what it exercises, from :data:`FEATURES`.
        tolerance: the accuracy to solve it to; its objective must be within 10 times this,
            relative to ``max(1, |optimum|)``.
        fast: whether it belongs to the subset run in CI (a default solve of a few seconds).
        held_out: kept aside while the solver's defaults are tuned, run only to measure them.
        options: extra ``interesso.Optimizer`` options the problem needs (normally none).
    """

    name: str
    build: Callable[[Any], Any]
    optimum: float
    source: str
    reference: str
    features: frozenset[str]
    tolerance: float = 1e-6
    fast: bool = True
    held_out: bool = False
    options: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        unknown = set(self.features) - FEATURES
        if unknown or not self.features:
            raise ValueError(f"LibraryProblem {self.name!r}: unknown or no features {unknown}")

    def relative_error(self, objective: float) -> float:
        """The objective's error relative to ``max(1, |optimum|)``.

        >>> from judo.problems import LibraryProblem
        >>> LibraryProblem("p", lambda o: None, -200.0, "s", "r", frozenset({"smooth"})
        ...                ).relative_error(-200.002)
        1e-05
        """
        return round(abs(objective - self.optimum) / max(1.0, abs(self.optimum)), 15)
