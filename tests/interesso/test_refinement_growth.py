"""Refinement never settles for worse (issue 32, item 4): a refined mesh whose error grew is
refined again where its error is, not abandoned for an earlier, less accurate answer. Measured
on a singular fed-batch bioreactor (Park & Ramirez's protein production, 5 states, a feed that
is bang and singular), whose optimum comes from benchmarks/references/fed_batch_bioreactor.py
(hand-written LGR(4) collocation, 400 and 800 intervals agreeing to 1.2e-7)."""

from judo import DynModel, TerminationStatus, derivative, exp, final, initial
from judo.interesso import Optimizer, Radau

OPTIMUM = 32.695193042


def bioreactor(optimizer: Optimizer) -> DynModel:
    """max x1(15) x5(15) over the feed 0 <= u <= 2, x(0) = (0, 0, 1, 5, 1)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 15)
    x1, x2, x3 = (dop.variable(name, defined_on=t) for name in ("x1", "x2", "x3"))
    x4 = dop.variable("x4", defined_on=t, lower=0)
    x5 = dop.variable("x5", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=0, upper=2)
    g3 = 21.87 * x4 / ((x4 + 0.4) * (x4 + 62.5))
    g2 = x4 / (0.1 + x4) * exp(-5 * x4)
    g1 = 4.75 * g3 / (0.12 + g3)
    dilution = u / x5
    dop.constraint(derivative(x1) == g1 * (x2 - x1) - dilution * x1)
    dop.constraint(derivative(x2) == g2 * x3 - dilution * x2)
    dop.constraint(derivative(x3) == (g3 - dilution) * x3)
    dop.constraint(derivative(x4) == -7.3 * g3 * x3 + dilution * (20 - x4))
    dop.constraint(derivative(x5) == u)
    for variable, value in ((x1, 0), (x2, 0), (x3, 1), (x4, 5), (x5, 1)):
        dop.constraint(initial(variable) == value)
    dop.objective("max", final(x1) * final(x5))
    return dop


def test_an_error_that_grew_on_a_refined_mesh_is_refined_again() -> None:
    # On Radau(3) the error went 4.4e-3 -> 7.1e-3 on the fifth mesh, at an objective 1.9e-6
    # from the optimum; that was read as a stall: the NLP's tolerance tightened twice, the
    # error still 7.1e-3 on that mesh, then stop, and the answer fell back to the third
    # mesh's, 2.8e-3 off. The mesh is now refined again where its error is.
    dop = bioreactor(Optimizer(points=Radau(3)))
    dop.optimize()
    solution = dop.solution
    assert abs(solution.objective_value - OPTIMUM) <= 2e-6 * OPTIMUM
    assert solution.accuracy.max_error < 1e-4
    if solution.termination_status is TerminationStatus.LOCALLY_SOLVED:
        assert abs(solution.objective_value - OPTIMUM) <= 1e-6 * OPTIMUM


def test_the_defaults_reach_the_optimum() -> None:
    # Radau(4) x 20: on [1.35, 1.5] the feed swung from -1.8 to 3.8 between its nodes (its
    # bounds held at the nodes only); the error stayed at 0.1 however that interval was split,
    # and the answer (honestly OTHER_LIMIT) was 1.4 % above the optimum. The control's bounds
    # now hold between the nodes where its polynomial swung past them (Mesh.control_guards).
    dop = bioreactor(Optimizer())
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, dop.summary()
    assert abs(dop.solution.objective_value - OPTIMUM) <= 1e-5 * OPTIMUM
