"""How many refined solves the loop may make: the user's number, a hard limit; or by default
``REFINEMENTS``, and up to ``EXTENSION`` more while the error falls towards the tolerance.

A refinement that ends within a few tolerances, its error still falling at a clear rate, is
most often one or two meshes short of meeting it: the sweep's triple_integrator_min_time at
Lobatto(3) x 20 ended at the tenth refinement at 1.09e-6 (tolerance 1e-6), its error cut 2.4
times by the last refinement, and met at the eleventh (2.7e-7). A refinement that is not
converging stops at ``REFINEMENTS`` as before: each extension is granted only while the last
refinement cut the error to at most ``CUT`` of the one before, the error is within ``NEAR``
tolerances, and that rate, kept for the extension's refinements left, projects the error
below the tolerance (:func:`extends`). The certificate's check still applies to every met
solve: an extension only makes more solves.

The nearness is what a single large cut does not tell: the 100-state heat problem of
``benchmarks/heat_growth.py`` was at 1.4e-6 on its seventh mesh, then the chattering remedy's
penalty took it to 1.1e-2, and its tenth refinement cut the error from 4.3e-3 to 1.6e-4 (26
times): projected met, but with ``max_refinements=15`` the next five went 3.6e-5, 2.5e-3,
5.1e-4, 1.3e-4 and a TIME_LIMIT, 1350 s of wall time for nothing.

>>> from judo.interesso.refinement.budget import budget
>>> budget(None), budget(4)
((10, 5), (4, 0))
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from judo.interesso.refinement.state import Entry

__all__ = ["CUT", "EXTENSION", "NEAR", "REFINEMENTS", "budget", "extends", "further"]

# The default number of refined solves, and how many more the default may add.
REFINEMENTS = 10
EXTENSION = 5
# An extension needs the last refinement to have cut the error to at most this fraction of
# the error before (the stall's test, ``policies.stalled``, is a fall by less than 10%).
CUT = 0.7
# Nor further than this many tolerances: a narrow miss.
NEAR = 10.0


def budget(max_refinements: int | None) -> tuple[int, int]:
    """The refined solves the loop makes, and the most it may add while the error falls
    towards the tolerance: ``REFINEMENTS`` and ``EXTENSION`` by default (None), the user's
    ``max_refinements`` and none added otherwise (see the module's example)."""
    if max_refinements is None:
        return REFINEMENTS, EXTENSION
    return max_refinements, 0


def extends(errors: Sequence[float], tolerance: float | None, left: int) -> bool:
    """Whether one more refined solve is granted: ``errors`` the largest errors of the solves
    so far, in order, ``left`` the extension's refinements left (this one included). The last
    refinement must have cut the error to at most ``CUT`` of the one before, to within
    ``NEAR`` tolerances, and that rate over the ``left`` refinements must take it below
    ``tolerance``.

    >>> from judo.interesso.refinement.budget import extends
    >>> extends([2.6e-6, 1.1e-6], 1e-6, 5)   # falling 2.4 times: one more refinement
    True
    >>> extends([1.03e-6, 1.03e-6], 1e-6, 5)  # stalled at the tolerance
    False
    >>> extends([2.4e-5, 8e-6], 1e-6, 5)  # falling 3 times: 5 more take it to 3.3e-8 ...
    True
    >>> extends([2.4e-5, 8e-6], 1e-6, 1)  # ... 1 more to 2.7e-6
    False
    >>> extends([4.3e-3, 1.6e-4], 1e-6, 5)  # falling fast, but 160 tolerances off
    False
    """
    if left <= 0 or tolerance is None or len(errors) < 2:
        return False
    before, last = errors[-2], errors[-1]
    if not (math.isfinite(before) and math.isfinite(last)) or before <= 0.0:
        return False
    rate = last / before
    return bool(rate <= CUT and last <= NEAR * tolerance and last * rate**left <= tolerance)


def further(
    entries: Sequence[Entry], tolerance: float | None, iteration: int, limits: tuple[int, int]
) -> tuple[bool, tuple[str, ...]]:
    """Whether the loop makes another refined solve after ``iteration`` with the budget
    ``limits`` (:func:`budget`), and the note of an extension granted.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.budget import further
    >>> entries = [SimpleNamespace(step=SimpleNamespace(max_error=e)) for e in (4e-6, 1.5e-6)]
    >>> further(entries, 1e-6, 3, (10, 5))
    (True, ())
    >>> further(entries, 1e-6, 10, (10, 5))[0], further(entries, 1e-6, 10, (10, 0))[0]
    (True, False)
    """
    refinements, extension = limits
    if iteration < refinements:
        return True, ()
    errors = [entry.step.max_error for entry in entries]
    left = refinements + extension - iteration
    if not extends(errors, tolerance, left):
        return False, ()
    note = (
        f"refinement {iteration + 1} past the default {refinements}: the last refinement cut "
        f"the error {errors[-2] / errors[-1]:.1f} times, to {errors[-1]:.1e} (up to "
        f"{extension} more while it falls towards the tolerance)"
    )
    return True, (note,)
