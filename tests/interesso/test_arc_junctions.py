"""A state constraint's junctions as free boundaries (issue 32): the control pinned at its
bound on the bang side, the state (or the state constraint) at its bound on the arc's side.

The reference is the closed form of the speed-limited double integrator (issue 32, item 1):
x' = v, v' = u, |u| <= 1, v <= vmax, rest to rest over 1, min final(t): full thrust until
v = vmax at t = vmax, cruise, full braking from 1/vmax; T* = vmax + 1/vmax.
"""

from __future__ import annotations

import pytest

from judo import DynModel, TerminationStatus, derivative, final, initial, phase_final
from judo.interesso import Optimizer
from judo.interface.switches import ConstraintSource, SwitchKind, VariableSource
from judo.problems.random import draw
from judo.problems.random._runner import solve_instance


def _speed_limited(vmax: float, upper: float, path: bool) -> tuple[DynModel, object]:
    dop = DynModel(Optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= upper)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t, upper=None if path else vmax)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    if path:
        dop.constraint(v <= vmax)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for state, first, last in ((x, 0, 1), (v, 0, 0)):
        dop.constraint(initial(state) == first)
        dop.constraint(final(state) == last)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    return dop, t


@pytest.mark.parametrize("vmax, upper", [(0.6, 10.0), (0.3, 20.0)])
@pytest.mark.parametrize("path", [False, True], ids=["bound", "path constraint"])
def test_a_speed_limit_is_met_at_its_closed_form(vmax: float, upper: float, path: bool) -> None:
    # Before: vmax = 0.6 was certified 3.1e-5 off (the arc's entry at 0.690, exit at 1.587),
    # vmax = 0.3 1.6e-5 off; after the certificate's checks, half of the random instances of
    # this family ended honest OTHER_LIMIT, the control chattering along the arc.
    dop, t = _speed_limited(vmax, upper, path)
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, summary
    assert summary.accuracy.met, summary
    assert phase_final(t) == pytest.approx(vmax + 1 / vmax, rel=1e-6)
    junctions = [s for s in dop.solution.switches if s.kind is SwitchKind.ARC_JUNCTION]
    assert [round(s.time, 5) for s in junctions] == [round(vmax, 5), round(1 / vmax, 5)]
    kind = ConstraintSource if path else VariableSource
    assert all(s.arc is not None and isinstance(s.arc[0], kind) for s in junctions)


@pytest.mark.parametrize("units", [0, -3, 3])
@pytest.mark.parametrize("seed", [270, 990])
def test_a_jump_onto_an_arc_is_an_arc_junction_in_every_unit(seed: int, units: int) -> None:
    # The random families' two honest failures at f8e17a6 (5.1e-6 and 5.7e-6 off): #270's
    # discrete arc rippled 1.3e-5 to 3.6e-5 of its scale below the speed limit, more than the
    # 1e-5 that typed a jump an arc junction; #990's jump was estimated on the boundary before
    # the interval where the speed reaches its limit. The thrust chattered along the arc and
    # the smoothing penalty's effect stayed above the tolerance. The same in time and state
    # units 10^-3 and 10^3 (the typing measures a state against its own scale). The optimum is
    # the closed form T* = d / vmax + vmax / a.
    instance = draw("speed_limited_min_time", seed)
    instance = instance.scaled(units) if units else instance
    row = solve_instance(instance, max_wall_time=30.0)
    assert row.verdict == "PASS", row
    assert row.error <= instance.tolerance, row
