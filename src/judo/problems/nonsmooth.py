"""Library problems with a non-smooth optimal control: bang-bang and singular arcs.

Each builder makes the model on any optimizer, with a straight-line guess, unsolved:

>>> from judo.problems.nonsmooth import PROBLEMS, double_integrator_min_time
>>> from judo.interface.testing import MockOptimizer
>>> dop = double_integrator_min_time(MockOptimizer)
>>> sorted(problem.name for problem in PROBLEMS)[:2]
['catalyst_mixing', 'double_integrator_irrational_switch']
"""

from __future__ import annotations

import math

from judo.problems._library import LibraryProblem
from judo.problems._nonsmooth_models import (
    RAMP,
    catalyst_mixing,
    double_integrator_irrational_switch,
    double_integrator_min_time,
    goddard_single_phase,
    min_fuel_double_integrator,
    moon_lander,
    singular_arc,
    singular_arc_exponential,
    singular_second_order,
    singular_tracking,
    steep_ramp,
    triple_integrator_min_time,
)

__all__ = [
    "PROBLEMS",
    "double_integrator_min_time",
    "double_integrator_irrational_switch",
    "moon_lander",
    "min_fuel_double_integrator",
    "singular_arc",
    "singular_arc_exponential",
    "catalyst_mixing",
    "singular_tracking",
    "singular_second_order",
    "goddard_single_phase",
    "steep_ramp",
    "triple_integrator_min_time",
    "KNOWN_SWITCHES",
]


_TRACKING_SWITCH = 0.6840366566778294  # benchmarks/references/singular_tracking.py
_ARC = 0.1 ** (1 / 3)  # benchmarks/references/triple_integrator.py

# The switches of the library's non-smooth problems where they are known independently of
# judo: problem name -> ((time, control), ...): a control's jump (bang-bang, a singular arc's
# entry or exit) or kink (a bound, or a state constraint, that starts or stops being active).
KNOWN_SWITCHES: dict[str, tuple[tuple[float, str], ...]] = {
    "double_integrator_min_time": ((1.0, "u"),),
    "double_integrator_irrational_switch": ((math.sqrt(1.5) - 1, "u"),),
    "moon_lander": ((1.682819126833802, "T"),),  # benchmarks/references/moon_lander.py
    "min_fuel_double_integrator": (
        ((3 - math.sqrt(5)) / 2, "up"),
        (3 - (3 - math.sqrt(5)) / 2, "um"),
    ),
    "singular_arc": ((1.0, "u"),),
    "singular_arc_exponential": ((1.0, "u"),),
    # benchmarks/references/catalyst_mixing.py (the switch times as variables; 6 digits)
    "catalyst_mixing": ((0.136299, "u"), (0.725230, "u")),
    "singular_tracking": ((_TRACKING_SWITCH, "u"),),
    "triple_integrator_min_time": ((_ARC, "u"), (5 * _ARC, "u")),
    "goddard_single_phase": ((13.751270, "T"), (21.987363, "T")),  # Betts (2010)
    "steep_ramp": ((0.5 - RAMP, "u"), (0.5 + RAMP, "u")),
    # judo.problems.constrained (closed forms in their records)
    "bryson_denham_ninth": ((1 / 3, "u"), (2 / 3, "u")),
    "bryson_denham_sixth": ((0.5, "u"),),
    "speed_limited_transfer": ((0.25, "u"), (0.75, "u")),
    "saturated_min_energy": ((0.5 - math.sqrt(0.15), "u"), (0.5 + math.sqrt(0.15), "u")),
}


PROBLEMS: list[LibraryProblem] = [
    LibraryProblem(
        name="double_integrator_min_time",
        build=double_integrator_min_time,
        optimum=2.0,
        source="Bryson & Ho (1975), section 7.2: minimum-time control of x'' = u, |u| <= 1",
        reference="closed form: u = +1 then -1, switch at t = 1, tf = 2 (rest to rest, unit "
        "distance; derivation in tests/interesso/test_literature.py)",
        features=frozenset({"bang-bang", "free-time", "mayer"}),
        fast=True,
    ),
    LibraryProblem(
        name="double_integrator_irrational_switch",
        build=double_integrator_irrational_switch,
        optimum=2 * math.sqrt(1.5) - 1,
        source="Bryson & Ho (1975), section 7.2, from v(0) = 1",
        reference="closed form: switch speed sqrt(1 + v0^2/2), t_s = sqrt(3/2) - 1, "
        "tf = 2 sqrt(3/2) - 1 = 1.449489742783178",
        features=frozenset({"bang-bang", "free-time", "mayer"}),
        fast=True,
        held_out=True,
    ),
    LibraryProblem(
        name="moon_lander",
        build=moon_lander,
        # Closed-form arcs, the two landing conditions solved by Newton to 1e-15 residual.
        optimum=0.493866776885994,
        source="Meditch (1964), 'On the problem of optimal thrust programming for a lunar soft "
        "landing', IEEE TAC 9(4); here g = 1.5, E = 10, T_max = 3, (h, v, m)(0) = (10, -2, 1)",
        reference="closed form: benchmarks/references/moon_lander.py (free fall, then full "
        "thrust from t_s = 1.682819126833802 to tf = 3.369929870547157)",
        features=frozenset({"bang-bang", "free-time", "mayer", "maximise"}),
        fast=True,
    ),
    LibraryProblem(
        name="min_fuel_double_integrator",
        build=min_fuel_double_integrator,
        optimum=3 - math.sqrt(5),
        source="Athans & Falb (1966), Optimal Control, section 8.4 (fuel-optimal double "
        "integrator, fixed time)",
        reference="closed form: u = 1 on [0, t1], 0, -1 on [3 - t1, 3] with t1 tf - t1^2 = 1, "
        "t1 = (3 - sqrt 5) / 2; J = 2 t1 = 3 - sqrt 5",
        features=frozenset({"bang-bang", "lagrange", "path-constraint"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_arc",
        build=singular_arc,
        optimum=1 / 3,
        source="a classic singular arc (e.g. Bryson & Ho 1975, section 8.3): x' = u, |u| <= 1, "
        "min int_0^2 x^2, x(0) = 1",
        reference="closed form: x = max(1 - t, 0), J = int_0^1 (1 - t)^2 dt = 1/3",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_arc_exponential",
        build=singular_arc_exponential,
        optimum=1 / 3,
        source="singular_arc with y = exp(x): nonlinear dynamics, the same optimum",
        reference="closed form: y = exp(max(1 - t, 0)), J = 1/3",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
        held_out=True,
    ),
    LibraryProblem(
        name="catalyst_mixing",
        build=catalyst_mixing,
        # Three-arc Radau solve with the switch times as variables: 20 x Radau 4 and
        # 40 x Radau 5 agree to 5.4e-12 (-0.048055685860102 and -0.048055685865546).
        optimum=-0.048055685865546,
        source="Dolan, More & Munson (2004), COPS 3.0, problem 14 (catalyst mixing); their "
        "table 14.2 gives -4.8055e-02",
        reference="casadi: benchmarks/references/catalyst_mixing.py (switches at 0.136299, "
        "0.725230; published -4.8055e-02 agrees)",
        features=frozenset({"singular", "bang-bang", "mayer"}),
        fast=True,  # 0.4 s
    ),
    LibraryProblem(
        name="goddard_single_phase",
        build=goddard_single_phase,
        optimum=18550.872,
        source="Goddard rocket, Betts (2010) section 4.14, in one phase with 0 <= T <= T_max "
        "(his optimum h(tf) = 18550.872 ft; arcs ending at 13.751270, 21.987363, 42.887912 s)",
        reference="published: Betts (2010), 18550.872 ft",
        features=frozenset({"singular", "bang-bang", "free-time", "mayer"}),
        fast=False,
        held_out=True,
    ),
    LibraryProblem(
        name="steep_ramp",
        build=steep_ramp,
        optimum=RAMP / 2 - RAMP**2 / 3 - 0.25,
        source="a control saturated at both bounds with a steep continuous ramp between them "
        "(eps = 0.01): the pinned-switch trap of the switch point refinement",
        reference="closed form: u = clip((1/2 - t)/eps, -1, 1), J = eps/2 - eps^2/3 - 1/4 "
        "(agrees with a trapezoid rule on 2e5 points to 4e-11)",
        features=frozenset({"bang-bang", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_second_order",
        build=singular_second_order,
        optimum=0.0,
        source="a second-order singular arc (the tracking problem of singular_tracking with "
        "x'' = u): x(0) = 0, x'(0) = 1/2, |u| <= 1, min int_0^3 (x - sin(t)/2)^2",
        reference="closed form: x = sin(t)/2 is reachable with |u| = |sin(t)|/2 <= 1, so J = 0",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_tracking",
        build=singular_tracking,
        optimum=0.22391046527264558,
        source="a first-order singular arc with a time-varying singular control (the "
        "tracking form of Bryson & Ho 1975, section 8.3): x' = u, |u| <= 1, x(0) = 1, "
        "min int_0^3 (x - sin(t)/2)^2",
        reference="closed form: benchmarks/references/singular_tracking.py (u = -1 to the root "
        "t_s = 0.6840366566778294 of 1 - t = sin(t)/2, then x = sin(t)/2; J = int_0^t_s "
        "(1 - t - sin(t)/2)^2 dt, agrees with scipy quad to 6e-17)",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="triple_integrator_min_time",
        build=triple_integrator_min_time,
        optimum=6 * _ARC,
        source="minimum-time control of a triple integrator x''' = u, -1 <= u <= 2, rest to "
        "rest over unit distance (Athans & Falb 1966, section 7.3: bang-bang, two switches)",
        reference="closed form: benchmarks/references/triple_integrator.py (u = 2, -1, 2 on "
        "arcs h, 4 h, h with h = 10^(-1/3); tf = 6 h = 2.784953300167667, checked by Newton "
        "on the exact arcs)",
        features=frozenset({"bang-bang", "free-time", "mayer"}),
        fast=True,
    ),
]
