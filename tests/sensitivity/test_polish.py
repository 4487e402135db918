"""The polish: from an interior point's approximate solution to the NLP's exact one, its
active set corrected, on small NLPs whose solutions are known by hand."""

from __future__ import annotations

import casadi
import numpy as np
import pytest

from judo.interesso.sensitivity.kkt import Point, classified
from judo.interesso.sensitivity.polish import Derivatives, Polished, polish

INF = np.inf


def _polished(f, g, point: Point) -> Polished | None:  # noqa: ANN001
    z = casadi.MX.sym("z", point.z.size)
    derivatives = Derivatives.of(casadi.Function("f", [z], [f(z)]), g(z), z)
    return polish(point, derivatives, *classified(point))


def _distance(z):  # noqa: ANN001, ANN202
    return (z[0] - 2) ** 2 + (z[1] - 1) ** 2  # least at (2, 1)


def _no_rows(z):  # noqa: ANN001, ANN202
    return casadi.MX(0, 1)


def _columns_only(z: list[float], lam_z: list[float], upper: float) -> Point:
    empty = np.zeros(0)
    bounds = np.array([-INF, -INF]), np.array([upper, INF])
    return Point(np.array(z), empty, np.array(lam_z), *bounds, empty, empty, empty)


def test_a_released_bound_the_solution_leaves_through_is_held() -> None:
    # z0 <= 1 is active (multiplier 2), but the point left it 1e-3 inside with a multiplier
    # of 1e-6: released at first, Newton's step takes z0 to 2, and the correction holds it.
    exact = _polished(_distance, _no_rows, _columns_only([0.999, 1.0], [1e-6, 0.0], 1.0))
    assert exact is not None
    assert exact.point.z == pytest.approx([1.0, 1.0], abs=1e-14)
    assert exact.point.lam_z == pytest.approx([2.0, 0.0], abs=1e-12)
    assert exact.columns.held.tolist() == [True, False]


def test_a_held_bound_whose_multiplier_has_the_wrong_sign_is_released() -> None:
    # z0 <= 3 is not active (z0* = 2), but the point sits 1e-5 from it with a multiplier of
    # 0.5: held at first, its multiplier at z0 = 3 is -2, and the correction releases it.
    exact = _polished(_distance, _no_rows, _columns_only([3 - 1e-5, 1.0], [0.5, 0.0], 3.0))
    assert exact is not None
    assert exact.point.z == pytest.approx([2.0, 1.0], abs=1e-14)
    assert exact.point.lam_z == pytest.approx([0.0, 0.0], abs=1e-14)
    assert exact.columns.held.tolist() == [False, False]
    assert exact.columns.slack[0] == pytest.approx(1.0, abs=1e-14)


def test_an_inequality_row_is_put_on_its_bound_with_its_multiplier() -> None:
    # min z0^2 + z1^2 with z0 + z1 >= 1: z* = (1/2, 1/2), and the row's multiplier is -1
    # (CasADi's sign at a lower bound), from a point 1e-6 off with a barrier's multiplier.
    empty, free = np.zeros(0), (np.array([-INF, -INF]), np.array([INF, INF]))
    point = Point(
        np.array([0.5 + 5e-7, 0.5 + 5e-7]),
        np.array([-0.999]),
        np.zeros(2),
        *free,
        np.array([1.0]),
        np.array([INF]),
        np.array([1.0 + 1e-6]),
    )
    exact = _polished(lambda z: z[0] ** 2 + z[1] ** 2, lambda z: z[0] + z[1], point)
    assert exact is not None and empty.size == 0
    assert exact.point.z == pytest.approx([0.5, 0.5], abs=1e-14)
    assert exact.point.lam_g == pytest.approx([-1.0], abs=1e-12)
    assert exact.rows.held.tolist() == [True]


def test_a_singular_kkt_matrix_leaves_the_solvers_point() -> None:
    # (z0 - z1)^2 has no curvature along z0 + z1: no unique solution to polish to.
    point = _columns_only([1.0, 1.0 + 1e-6], [0.0, 0.0], INF)
    assert _polished(lambda z: (z[0] - z[1]) ** 2, _no_rows, point) is None
