"""Fixtures shared by the solver's tests."""

from __future__ import annotations

import pytest


@pytest.fixture
def solve_options(monkeypatch: pytest.MonkeyPatch) -> list[dict]:
    """The options of every NLP solve of the test, in order (``meshsolve.solve_nlp`` spied
    on, each solve still made)."""
    import judo.interesso.solving.meshsolve as meshsolve

    seen: list[dict] = []
    real = meshsolve.solve_nlp

    def spy(nlp, solver, options, *rest):  # noqa: ANN001, ANN202
        seen.append(dict(options))
        return real(nlp, solver, options, *rest)

    monkeypatch.setattr(meshsolve, "solve_nlp", spy)
    return seen
