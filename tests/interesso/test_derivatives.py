"""The derivatives judo gives IPOPT (the defects' linear part apart, the Hessian in blocks) are
CasADi's own derivatives of the same NLP, to rounding, wherever the transcription can put them.
"""

import casadi
import numpy as np
import pytest

from judo import DynModel, derivative, final, initial, integral, interesso, sin
from judo.interesso.mesh import Mesh
from judo.interesso.points import Gauss, Lobatto, Radau, RadauIIA
from judo.interesso.solvers.nlp import _derivative_options
from judo.interesso.transcription.transcribe import transcribe
from judo.interface.testing import MockOptimizer


def model():
    """A free final time, a static, a path constraint, an integral and a nonlinear rate: every
    kind of variable the Hessian's blocks sort, and rows beside the defects."""
    dop = DynModel(MockOptimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t, lower=-100, upper=100)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-2, upper=2)
    p = dop.variable("p", lower=0, upper=4, start=1.0)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == p * u - 0.1 * v * v + sin(x))
    dop.constraint(initial(x) == 3)
    dop.constraint(final(x) == 0)
    dop.constraint(u**2 + v**2 <= 4)
    dop.constraint(final(t) + p >= 1)
    dop.objective("min", integral(u**2 * x) + final(t) * p)
    return dop.problem


def own_derivatives(nlp):  # noqa: ANN001, ANN201
    """CasADi's Jacobian of g and Hessian of the Lagrangian (upper triangle), as functions."""
    lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
    jacobian = casadi.Function("J", [nlp.z], [casadi.jacobian(nlp.g, nlp.z)])
    lagrangian = lam_f * nlp.f + casadi.dot(lam_g, nlp.g)
    hessian = casadi.Function(
        "H", [nlp.z, lam_f, lam_g], [casadi.triu(casadi.hessian(lagrangian, nlp.z)[0])]
    )
    return jacobian, hessian


@pytest.mark.parametrize("family", [RadauIIA, Radau, Lobatto, Gauss])
@pytest.mark.parametrize("free", [(), (2,)])
def test_jacobian_and_hessian_equal_casadis_own(family, free) -> None:  # noqa: ANN001
    mesh = Mesh((0.0, 0.2, 0.5, 0.7, 1.0), (3, 4, 5, 3), free=free)
    nlp, _ = transcribe(model(), [mesh], scaling=True, family=family)
    assert nlp.linear is not None and nlp.blocks is not None
    assert any(not local for _, local in nlp.blocks)  # the final time, the static, the knots
    options = _derivative_options(nlp)
    jacobian, hessian = own_derivatives(nlp)
    rng = np.random.default_rng(4)
    for _ in range(3):
        z = nlp.z0 + rng.normal(scale=0.3, size=nlp.z.numel())
        lam_f, lam_g = rng.normal(), rng.normal(size=nlp.g.numel())
        g, ours = options["jac_g"](z, np.zeros(0))
        assert np.allclose(np.asarray(g).ravel(), np.asarray(casadi.Function(
            "g", [nlp.z], [nlp.g])(z)).ravel(), rtol=1e-12, atol=1e-12)  # fmt: skip
        theirs = jacobian(z)
        assert np.allclose(ours.full(), theirs.full(), rtol=1e-10, atol=1e-10)
        ours_h = options["hess_lag"](z, np.zeros(0), lam_f, lam_g)
        theirs_h = hessian(z, lam_f, lam_g)
        assert np.allclose(ours_h.full(), theirs_h.full(), rtol=1e-10, atol=1e-10)
        # The structure IPOPT is told covers every nonzero of CasADi's own.
        pattern = set(zip(*ours.sparsity().get_triplet()))
        assert set(zip(*theirs.sparsity().get_triplet())) <= pattern


def test_linear_part_is_constant_in_z() -> None:
    nlp, _ = transcribe(model(), [Mesh.uniform(3, 4)], scaling=True)
    linear, _ = nlp.linear
    assert not casadi.depends_on(casadi.jacobian(linear, nlp.z), nlp.z)


def test_integrated_residuals_keep_casadis_derivatives() -> None:
    method = interesso.IntegratedResiduals()
    nlp, _ = transcribe(model(), [Mesh.uniform(3, 4)], scaling=True, method=method)
    assert nlp.linear is None and _derivative_options(nlp) == {}


def test_a_linear_part_that_is_not_linear_is_refused() -> None:
    nlp, _ = transcribe(model(), [Mesh.uniform(3, 4)], scaling=True)
    linear, rest = nlp.linear
    nlp.linear = (linear * linear, rest)
    with pytest.raises(ValueError, match="not linear"):
        _derivative_options(nlp)


@pytest.mark.parametrize("order", [(0, 1, 2), (1, 0, 2), (1, 2, 0)])
def test_block_hessian_in_any_order_of_the_blocks_is_the_whole_hessian(order) -> None:  # noqa: ANN001
    # The globals first (no permutation), between the locals, and last.
    from judo.interesso.solvers.functions import block_hessian

    d, x, y = casadi.MX.sym("d", 2), casadi.MX.sym("x", 3), casadi.MX.sym("y", 2)
    kinds = [(d, False), (x, True), (y, True)]
    blocks = [kinds[k] for k in order]
    z = casadi.vertcat(*[symbol for symbol, _ in blocks])
    lagrangian = d[0] * casadi.sumsqr(x) + d[1] * casadi.sin(y[0]) * x[2] + d[0] * d[1] * y[1]
    ours = casadi.Function("ours", [z], [block_hessian(lagrangian, z, blocks)])
    whole = casadi.Function("whole", [z], [casadi.hessian(lagrangian, z)[0]])
    point = np.random.default_rng(2).normal(size=z.numel())
    assert np.allclose(ours(point).full(), whole(point).full(), rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("family", [Radau, Lobatto, Gauss])
def test_the_written_down_linear_jacobian_is_casadis_bitwise(family) -> None:  # noqa: ANN001
    # transcription.linear writes kron(A, I) for the defects' Zx A^T; CasADi's own Jacobian
    # of the same rows has the same pattern and the same values, exactly.
    nlp, _ = transcribe(
        model(), [Mesh((0.0, 0.3, 0.55, 1.0), (3, 5, 4))], scaling=True, family=family
    )
    assert nlp.linear_jacobian is not None and nlp.linear_jacobian[0] is nlp.linear[0]
    ours = nlp.linear_jacobian[1]
    theirs = casadi.evalf(casadi.jacobian(nlp.linear[0], nlp.z))
    assert ours.sparsity() == theirs.sparsity()
    assert np.array_equal(np.array(ours.nonzeros()), np.array(theirs.nonzeros()))


def test_rows_taken_apart_fall_back_to_casadis_linear_jacobian() -> None:
    # A copy of the NLP with other linear rows (a receding horizon keeps a subset) does not
    # take the transcription's Jacobian, which belongs to the rows it was written for.
    import dataclasses

    nlp, _ = transcribe(model(), [Mesh.uniform(3, 4)], scaling=True)
    rows = list(range(0, nlp.g.numel(), 2))
    linear = (nlp.linear[0][rows], nlp.linear[1][rows])
    kept = dataclasses.replace(nlp, g=nlp.g[rows], linear=linear)
    jacobian = _derivative_options(kept)["jac_g"](nlp.z0, np.zeros(0))[1]
    theirs = casadi.Function("J", [nlp.z], [casadi.jacobian(nlp.g[rows], nlp.z)])(nlp.z0)
    assert jacobian.shape == (len(rows), nlp.z.numel())
    assert np.allclose(jacobian.full(), theirs.full(), rtol=1e-12, atol=1e-12)
