"""Library problems: smooth."""

from __future__ import annotations

from judo.problems._library import LibraryProblem

PROBLEMS: list[LibraryProblem] = []
