"""Tests of the refinement loop's warm solves (refinement/driver.py, Loop's options for them)."""

from types import SimpleNamespace

import pytest

from judo import TerminationStatus
from judo.interesso import Optimizer
from judo.interesso.mesh import Mesh
from judo.interesso.refinement.context import Loop, guarded_intervals
from judo.interesso.solvers.ipopt import Ipopt
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings


def _loop(options: dict | None = None) -> SimpleNamespace:
    return SimpleNamespace(solver=MeshSolver(SolverSettings(options=options or {})))


def test_guarded_intervals_count_state_and_control_guards() -> None:
    meshes = [Mesh((0.0, 0.5, 1.0), (3, 3), guards=(0, 1)), Mesh.uniform(2, 3)]
    assert guarded_intervals(meshes) == 2
    assert guarded_intervals([Mesh((0.0, 0.5, 1.0), (3, 3), control_guards=(1,))]) == 1
    assert guarded_intervals([Mesh.uniform(4, 3)]) == 0


def test_only_a_mesh_with_more_guards_than_its_start_gets_the_probing_barrier() -> None:
    guarded = SimpleNamespace(meshes=(Mesh((0.0, 0.5, 1.0), (3, 3), guards=(1,)),))
    plain = [Mesh.uniform(2, 3)]
    assert Loop.new_guards_options(_loop(), guarded, plain) == {
        "mu_strategy": "adaptive",
        "mu_oracle": "probing",
    }
    assert Loop.new_guards_options(_loop(), guarded, guarded.meshes) == {}  # as many as before
    assert Loop.new_guards_options(_loop(), SimpleNamespace(meshes=tuple(plain)), plain) == {}


@pytest.mark.parametrize("user", [{"mu_strategy": "monotone"}, {"mu_oracle": "loqo"}])
def test_the_users_barrier_update_wins_over_the_new_guards_rule(user: dict) -> None:
    guarded = SimpleNamespace(meshes=(Mesh((0.0, 0.5, 1.0), (3, 3), guards=(1,)),))
    assert Ipopt().new_guards_options(user) == {}
    assert Loop.new_guards_options(_loop(user), guarded, [Mesh.uniform(2, 3)]) == {}


def test_bryson_denhams_refinement_onto_new_guards_takes_the_probing_barrier(
    solve_options: list[dict],
) -> None:
    # Bryson-Denham with l = 1/9: the first mesh's x overshoots l between the nodes, so the
    # refined mesh guards those intervals; its warm solve from carried multipliers, and only
    # it, runs IPOPT's adaptive barrier with the probing oracle; the check (no guards) keeps
    # the fixed barrier of a near start. The answer stays the closed form 4 / (9 l) = 4.
    from judo.problems import problem

    library = problem("bryson_denham_ninth")
    dop = library.build(Optimizer())
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert library.relative_error(dop.objective_value()) <= library.tolerance
    oracles = [options.get("mu_oracle") for options in solve_options]
    assert oracles.count("probing") == 1, oracles
    probed = solve_options[oracles.index("probing")]
    assert probed["warm_start_init_point"] == "yes" and probed["mu_strategy"] == "adaptive"
    first, check = solve_options[0], solve_options[-1]  # cold first, the check last
    assert "mu_oracle" not in first and "mu_oracle" not in check


def test_a_far_start_onto_new_guards_keeps_the_fixed_barrier() -> None:
    # moon_lander at Lobatto(4) x 20: its second refinement (from a solve 1286 tolerances off)
    # guards 5 intervals; with the probing barrier there it reached another point, which the
    # chattering remedy smoothed, and the row ended OTHER_LIMIT instead of PASS.
    from judo.problems import problem
    from judo.problems._runner import solve_row

    row = solve_row(problem("moon_lander"), "lobatto", 4)
    assert row.verdict == "PASS" and row.status == "LOCALLY_SOLVED", row
