"""Tests of the ph mesh refinement strategy."""

import numpy as np
import pytest

from judo.interesso.mesh import Mesh
from judo.interesso.refinement import PHRefinement, Refinement
from judo.interesso.refinement.ph import capped_misses, near_cap_raises
from judo.interface.errors import InvalidOption


def test_accurate_intervals_are_kept() -> None:
    mesh = Mesh.uniform(3, 4)
    assert PHRefinement().refine(mesh, np.array([1e-9, 1e-8, 1e-7]), tolerance=1e-6) == mesh


def test_degree_rises_by_the_predicted_amount() -> None:
    # e / tol = 1e3 with N = 4: P = ceil(log(1e3) / log(4)) = ceil(4.98) = 5.
    refined = PHRefinement(max_degree=10).refine(Mesh.uniform(1, 4), np.array([1e-3]), 1e-6)
    assert refined.degrees == (9,)
    assert refined.boundaries == (0.0, 1.0)


def test_interval_is_split_when_the_degree_would_exceed_the_maximum() -> None:
    # e / tol = 1e8 with N = 4: P = 14, N + P = 18 > 10, so ceil(18 / 3) = 6 pieces of degree 3.
    mesh = Mesh((0.0, 0.5, 1.0), (4, 4))
    refined = PHRefinement(min_degree=3, max_degree=10).refine(mesh, np.array([1e-10, 1e-2]), 1e-10)
    assert refined.degrees == (4,) + (3,) * 6
    assert np.allclose(refined.boundaries[1:], np.linspace(0.5, 1.0, 7))


def test_non_finite_error_still_refines() -> None:
    refined = PHRefinement().refine(Mesh.uniform(1, 3), np.array([np.inf]), 1e-6)
    assert refined.degrees == (4,)


@pytest.mark.parametrize("low, high", [(0, 5), (6, 5), (2.5, 5)])
def test_invalid_degrees_are_rejected(low, high) -> None:
    with pytest.raises(InvalidOption, match="PHRefinement"):
        PHRefinement(min_degree=low, max_degree=high)


def test_interval_whose_raised_degree_still_fails_is_split() -> None:
    # The previous mesh had degree 4 on [0, 0.5]; it was raised to 8 and still misses.
    previous = Mesh((0.0, 0.5, 1.0), (4, 4))
    current = Mesh((0.0, 0.5, 1.0), (8, 4))
    refined = PHRefinement().refine(current, np.array([1e-4, 1e-9]), 1e-6, previous)
    assert refined.boundaries == (0.0, 0.25, 0.5, 1.0)
    assert refined.degrees == (4, 4, 4)


def test_interval_refined_for_the_first_time_is_raised_not_split() -> None:
    previous = Mesh((0.0, 1.0), (4,))
    refined = PHRefinement().refine(previous, np.array([1e-4]), 1e-6, previous)
    assert refined.degrees == (8,)


def test_smooth_interval_at_the_largest_degree_is_halved_at_the_degree_its_rate_asks() -> None:
    # The shuttle's last interval: 2.2e-3 at degree 4, 1.6e-6 at degree 10 (the largest), a
    # fall of 1.2 per degree, near the log 4 predicted. Halves of degree 7 meet 1e-6 by that
    # rate (1.6e-6 * e^3.6 / 2^7 = 4.6e-7); degree 6 would not (3.1e-6).
    previous = Mesh((0.0, 0.5, 1.0), (4, 4))
    current = Mesh((0.0, 0.5, 1.0), (4, 10))
    errors_before = np.array([1e-9, 2.2e-3])
    refined = PHRefinement().refine(current, np.array([1e-9, 1.6e-6]), 1e-6, previous,
                                    errors_before)  # fmt: skip
    assert refined.boundaries == (0.0, 0.5, 0.75, 1.0)
    assert refined.degrees == (4, 7, 7)


def test_interval_whose_error_fell_slowly_is_halved_at_its_earlier_degree() -> None:
    # 1e-3 at degree 4, 1e-4 at degree 10: a fall of 0.38 per degree, under half of log 4,
    # as a jump inside the interval gives.
    previous = Mesh((0.0, 1.0), (4,))
    current = Mesh((0.0, 1.0), (10,))
    refined = PHRefinement().refine(current, np.array([1e-4]), 1e-6, previous, np.array([1e-3]))
    assert refined.degrees == (4, 4)


def test_a_smooth_raise_short_of_the_tolerance_is_raised_again_at_its_rate() -> None:
    # alp_rider's interval beside its junction: 9.5e-6 at degree 3, 1.7e-6 at degree 6, a
    # fall of 0.57 per degree (over half of log 3): one more degree at that rate meets 1e-6.
    previous = Mesh((0.0, 0.5, 1.0), (3, 4))
    current = Mesh((0.0, 0.5, 1.0), (6, 4))
    refined = PHRefinement().refine(current, np.array([1.7e-6, 1e-9]), 1e-6, previous,
                                    np.array([9.5e-6, 1e-9]))  # fmt: skip
    assert refined.boundaries == (0.0, 0.5, 1.0)
    assert refined.degrees == (7, 4)
    # At the degree cap the same fall is halved (as the shuttle's last interval).
    capped = PHRefinement(max_degree=6).refine(current, np.array([1.7e-6, 1e-9]), 1e-6,
                                               previous, np.array([9.5e-6, 1e-9]))  # fmt: skip
    assert capped.boundaries == (0.0, 0.25, 0.5, 1.0)


def test_a_raised_interval_with_a_non_finite_error_is_halved_at_its_earlier_degree() -> None:
    previous = Mesh((0.0, 1.0), (4,))
    current = Mesh((0.0, 1.0), (10,))
    refined = PHRefinement().refine(current, np.array([np.inf]), 1e-6, previous, np.array([1e-3]))
    assert refined.degrees == (4, 4)


def test_many_states_cap_the_degree_and_split_instead() -> None:
    # e / tol = 1e3 with N = 4: P = 5; on a phase of 30 states the degree 9 is over the
    # many-state cap of 5, so the interval is split into ceil(9 / 3) = 3 pieces of degree 3.
    refinement = PHRefinement().for_states(30)
    assert refinement.max_degree == 5
    refined = refinement.refine(Mesh.uniform(1, 4), np.array([1e-3]), 1e-6)
    assert refined.degrees == (3, 3, 3)
    # Few states: the degree is raised as before.
    few = PHRefinement().for_states(4).refine(Mesh.uniform(1, 4), np.array([1e-3]), 1e-6)
    assert few.degrees == (9,)


def test_many_states_keep_a_smaller_max_degree() -> None:
    assert PHRefinement(max_degree=4).for_states(30).max_degree == 4
    assert PHRefinement(many_states=50).for_states(30).max_degree == 10


@pytest.mark.parametrize("options", [{"many_states_degree": 2}, {"many_states": 2.5}])
def test_invalid_many_state_options_are_rejected(options) -> None:
    with pytest.raises(InvalidOption, match="PHRefinement"):
        PHRefinement(**options)


def test_a_narrow_miss_of_a_raise_to_the_degree_cap_counts_as_capped() -> None:
    # The space shuttle's last interval: degree 3 at 1.7e-3 raised to 10, then 2.03e-6 (a fall
    # of log(837) / 7 = 0.96 per degree, smooth: at least log(3) / 2); one degree more at that
    # rate would exceed the cap of 10.
    before, mesh = Mesh.uniform(2, 3), Mesh.uniform(2, 10)
    errors_before = np.array([1e-3, 1.7e-3])
    assert capped_misses(
        PHRefinement(), mesh, np.array([1e-8, 2.03e-6]), before, errors_before, 1e-6
    ) == (1, 1)


@pytest.mark.parametrize(
    "degree, error, cap",
    [
        (10, 2e-5, 10),  # a miss by more than NARROW_MISS tolerances
        (6, 2e-6, 10),  # the next degree at that rate is within the cap
        (10, 2e-6, 12),
        (3, 2e-6, 10),  # not raised: split or untouched
    ],
)
def test_other_misses_are_not_capped(degree, error, cap) -> None:
    before = Mesh.uniform(2, 3)
    mesh = Mesh.uniform(2, degree)
    refinement = PHRefinement(max_degree=cap)
    counted = capped_misses(
        refinement, mesh, np.array([1e-8, error]), before, np.array([1e-3, 1.7e-3]), 1e-6
    )
    assert counted == (0, 1)


def test_a_slow_fall_is_not_capped() -> None:
    # 1e-5 to 9.9e-6 over 7 degrees: log(1.01) / 7 = 0.0014 per degree, under log(3) / 2 =
    # 0.55: not smooth (a kink, a junction), so halved at its earlier degree, not counted.
    before, mesh = Mesh.uniform(2, 3), Mesh.uniform(2, 10)
    counted = capped_misses(
        PHRefinement(), mesh, np.array([1e-8, 9.9e-6]), before, np.array([1e-3, 1e-5]), 1e-6
    )
    assert counted == (0, 1)


def test_capped_misses_count_nothing_for_another_strategy() -> None:
    class Halving(Refinement):
        def refine(self, mesh, errors, tolerance, previous=None, previous_errors=None):
            return mesh

    before, mesh = Mesh.uniform(2, 3), Mesh.uniform(2, 10)
    counted = capped_misses(
        Halving(), mesh, np.array([1e-8, 2.03e-6]), before, np.array([1e-3, 1.7e-3]), 1e-6
    )
    assert counted == (0, 1)


def test_a_raise_to_the_degree_cap_predicted_near_the_tolerance_counts() -> None:
    # The space shuttle's end piece: degree 3 at 1.7e-3 raised to 10, predicted
    # 1.7e-3 / 3^7 = 7.8e-7, within NEAR_CAP (10) times under the tolerance 1e-6.
    mesh, errors = Mesh.uniform(2, 3), np.array([1e-8, 1.7e-3])
    planned = Mesh((0.0, 0.5, 1.0), (3, 10))
    assert near_cap_raises(PHRefinement(), mesh, errors, planned, None, None, 1e-6) == 1


@pytest.mark.parametrize(
    "errors, planned",
    [
        ((1e-8, 1.7e-5), (3, 10)),  # predicted 7.8e-9: far under the tolerance
        ((1e-8, 1.7e-3), (3, 9)),  # not raised to the cap
    ],
)
def test_raises_predicted_far_under_or_below_the_cap_count_nothing(errors, planned) -> None:
    mesh = Mesh.uniform(2, 3)
    refined = Mesh((0.0, 0.5, 1.0), planned)
    counted = near_cap_raises(PHRefinement(), mesh, np.array(errors), refined, None, None, 1e-6)
    assert counted == 0


def test_a_split_interval_over_the_tolerance_counts_nothing() -> None:
    # The next mesh is not likely the last where an interval over the tolerance is split.
    mesh, errors = Mesh((0.0, 0.5, 1.0), (3, 3)), np.array([3e-6, 1.7e-3])
    refined = Mesh((0.0, 0.25, 0.5, 1.0), (3, 3, 10))
    assert near_cap_raises(PHRefinement(), mesh, errors, refined, None, None, 1e-6) == 0


def test_a_second_raise_is_predicted_at_the_rate_the_first_fell_at() -> None:
    # 1e-2 at degree 3 to 1e-4 at 6: a fall of log(100) / 3 = 1.54 per degree, so 10 predicts
    # 1e-4 * exp(-4 * 1.54) = 2.2e-7 (near) where log(6) per degree would predict 7.7e-8.
    before, mesh = Mesh((0.0, 0.5, 1.0), (3, 3)), Mesh((0.0, 0.5, 1.0), (3, 6))
    errors, planned = np.array([1e-8, 1e-4]), Mesh((0.0, 0.5, 1.0), (3, 10))
    refinement = PHRefinement()
    assert near_cap_raises(refinement, mesh, errors, planned, None, None, 1e-6) == 0
    counted = near_cap_raises(
        refinement, mesh, errors, planned, before, np.array([1e-8, 1e-2]), 1e-6
    )
    assert counted == 1
