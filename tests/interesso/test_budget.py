"""Tests of the refinement budget (refinement/budget.py): the default's extension while the
error falls towards the tolerance, and the user's max_refinements as a hard limit."""

from types import SimpleNamespace

import pytest

from judo import TerminationStatus
from judo.interesso import Optimizer
from judo.interesso.refinement.budget import EXTENSION, REFINEMENTS, budget, extends, further
from judo.problems import problem
from judo.problems._runner import optimizer_options


def _entries(*errors: float) -> list[SimpleNamespace]:
    return [SimpleNamespace(step=SimpleNamespace(max_error=error)) for error in errors]


def test_the_default_budget_is_ten_and_five_more_and_a_users_number_is_exact() -> None:
    assert budget(None) == (REFINEMENTS, EXTENSION) == (10, 5)
    assert budget(10) == (10, 0) and budget(0) == (0, 0) and budget(3) == (3, 0)


def test_a_falling_error_near_the_tolerance_extends_the_default() -> None:
    # triple_integrator_min_time at Lobatto(3) x 20: 2.59e-6 then 1.09e-6 at the tenth.
    assert extends([2.59e-6, 1.09e-6], 1e-6, 5)
    assert extends([2.59e-6, 1.09e-6], 1e-6, 1)  # one more at that rate: 4.6e-7
    more, notes = further(_entries(2.59e-6, 1.09e-6), 1e-6, 10, (10, 5))
    assert more and len(notes) == 1 and "past the default 10" in notes[0]


@pytest.mark.parametrize(
    "errors",
    [
        (1.028e-6, 1.028e-6),  # stalled at the tolerance (catalyst_mixing at Lobatto(3) x 10)
        (1.11e-6, 4.73e-6),  # rising (catalyst_mixing at Lobatto(4) x 10)
        (1.5e-6, 1.2e-6),  # falling, but by less than a clear factor
        (3e-2, 1e-2),  # falling three times, but 5 more leave it at 4e-5
        (4.3e-3, 1.6e-4),  # falling 26 times, but 160 tolerances off (heat, 100 states)
        (float("nan"), 1e-6),
        (0.0, 1e-6),
    ],
)
def test_a_stalling_rising_or_far_error_does_not_extend(errors: tuple[float, float]) -> None:
    assert not extends(list(errors), 1e-6, EXTENSION)
    assert further(_entries(*errors), 1e-6, 10, (10, 5)) == (False, ())


def test_the_extension_projects_over_the_refinements_it_has_left() -> None:
    # Falling 3 times a mesh to 8e-6: five more reach 3.3e-8, two only 8.9e-7, one 2.7e-6.
    assert extends([2.4e-5, 8e-6], 1e-6, 5) and extends([2.4e-5, 8e-6], 1e-6, 2)
    assert not extends([2.4e-5, 8e-6], 1e-6, 1)
    entries = _entries(2.4e-5, 8e-6)
    assert further(entries, 1e-6, 10, (10, 5))[0]  # 5 left
    assert further(entries, 1e-6, 13, (10, 5))[0]  # 2 left
    assert not further(entries, 1e-6, 14, (10, 5))[0]  # 1 left
    assert not further(_entries(2e-6, 1e-7), 1e-6, 15, (10, 5))[0]  # none left


def test_an_explicit_max_refinements_is_a_hard_limit() -> None:
    entries = _entries(2.59e-6, 1.09e-6)
    assert further(entries, 1e-6, 9, (10, 0)) == (True, ())
    assert further(entries, 1e-6, 10, (10, 0)) == (False, ())
    assert not further(entries, None, 10, (10, 5))[0]  # no tolerance: no refinement
    assert Optimizer().max_refinements is None
    assert Optimizer(max_refinements=10).max_refinements == 10


def _triple_integrator(**extra: int) -> tuple:
    library = problem("triple_integrator_min_time")
    options = {**optimizer_options(library, "lobatto", 3, 20), **extra}
    dop = library.build(Optimizer(**options))
    dop.optimize()
    return library, dop


def test_a_narrow_miss_at_the_tenth_refinement_is_met_by_the_default() -> None:
    # Lobatto(3) x 20: the tenth refinement ends at 1.09e-6 (tolerance 1e-6), its error cut
    # 2.4 times; the eleventh meets it, and the check confirms it. The objective is judged
    # against the library's closed form.
    library, dop = _triple_integrator()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert summary.accuracy.met and len(summary.refinement) == 12
    assert library.relative_error(dop.objective_value()) <= library.tolerance
    assert any("past the default 10" in note for note in summary.notes)


def test_the_same_miss_with_max_refinements_10_stops_at_ten() -> None:
    _, dop = _triple_integrator(max_refinements=10)
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.OTHER_LIMIT
    assert len(summary.refinement) == 11
    assert not any("past the default" in note for note in summary.notes)


def test_a_rising_error_at_the_tenth_refinement_stops_there() -> None:
    # catalyst_mixing at Lobatto(4) x 10: 1.11e-6 at the ninth, 4.73e-6 at the tenth.
    library = problem("catalyst_mixing")
    dop = library.build(Optimizer(**optimizer_options(library, "lobatto", 4, 10)))
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.OTHER_LIMIT
    assert len(summary.refinement) == 11
