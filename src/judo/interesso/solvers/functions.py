"""The NLP's functions and derivatives as CasADi Functions, for any backend.

:func:`nlp_functions` gives a backend outside CasADi what it evaluates (f, its gradient, g,
its Jacobian and the Hessian of the Lagrangian, sparse); :func:`derivative_options` gives
CasADi's ``nlpsol`` the Jacobian and Hessian split into the NLP's linear part and the rest.

>>> import casadi
>>> import numpy as np
>>> from judo.interesso.solvers.functions import nlp_functions
>>> from judo.interesso.transcription.mapping import NLP
>>> z = casadi.MX.sym("z", 2); ones = np.ones(2)
>>> nlp = NLP(z, z[0] ** 2, z[0] * z[1], -ones, ones, -ones[:1], ones[:1], z0=ones)
>>> functions = nlp_functions(nlp)
>>> functions.f(ones), functions.g(ones), functions.jac_g(ones).toarray()
(1.0, array([1.]), array([[1., 1.]]))
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi
import numpy as np
import scipy.sparse

# Imported with the package, not in the first solve: a fresh process's first optimize() paid
# for it (1.2 ms, 2.9 ms where no bytecode is cached) inside the harness's clock.
from judo.interesso.solvers import node_derivatives

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP

__all__ = [
    "NLPFunctions",
    "block_hessian",
    "derivative_options",
    "graph_derivative_options",
    "in_blocks_order",
    "split_hessian",
    "nlp_functions",
]


@dataclass(frozen=True)
class NLPFunctions:
    """The NLP's functions of ``z`` as NumPy and SciPy values, evaluated by CasADi.

    See the module's example; ``hess_lag(z, lam_f, lam_g)`` is the Hessian of
    ``lam_f f + lam_g . g``:

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.functions import nlp_functions
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z"); ones = np.ones(1)
    >>> nlp = NLP(z, z**2, z**3, -ones, ones, -ones, ones, z0=ones)
    >>> nlp_functions(nlp).hess_lag(ones, 1.0, ones).toarray()  # 2 + 6 z
    array([[8.]])
    """

    objective: casadi.Function  # z -> (f, grad f)
    constraints: casadi.Function  # z -> (g, jac g)
    hessian: casadi.Function  # (z, lam_f, lam_g) -> the Lagrangian's Hessian

    def f(self, z: np.ndarray) -> float:
        """The objective at ``z``."""
        return float(self.objective(z)[0])

    def grad_f(self, z: np.ndarray) -> np.ndarray:
        """The objective's gradient at ``z``."""
        return np.asarray(self.objective(z)[1], dtype=float).ravel()

    def g(self, z: np.ndarray) -> np.ndarray:
        """The constraints' values at ``z``."""
        return np.asarray(self.constraints(z)[0], dtype=float).ravel()

    def jac_g(self, z: np.ndarray) -> scipy.sparse.csr_matrix:
        """The constraints' Jacobian at ``z``, sparse."""
        return scipy.sparse.csr_matrix(self.constraints(z)[1].sparse())

    def hess_lag(self, z: np.ndarray, lam_f: float, lam_g: np.ndarray) -> scipy.sparse.csr_matrix:
        """The Hessian of ``lam_f f + lam_g . g`` at ``z``, sparse and whole (symmetric)."""
        return scipy.sparse.csr_matrix(self.hessian(z, lam_f, lam_g).sparse())


def nlp_functions(nlp: NLP) -> NLPFunctions:
    """The NLP's objective, constraints and Lagrangian Hessian with exact sparse derivatives
    (the Hessian taken in the NLP's blocks, as for IPOPT); see the module's example."""
    z = nlp.z
    f = casadi.densify(nlp.f)
    lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
    lagrangian = lam_f * f + casadi.dot(lam_g, nlp.g)
    return NLPFunctions(
        casadi.Function("nlp_f", [z], [f, casadi.gradient(f, z)]),
        casadi.Function("nlp_g", [z], [nlp.g, casadi.jacobian(nlp.g, z)]),
        casadi.Function(
            "nlp_hess_l", [z, lam_f, lam_g], [block_hessian(lagrangian, z, nlp.blocks)]
        ),
    )


def derivative_options(nlp: NLP) -> dict[str, casadi.Function]:
    """IPOPT's constraint Jacobian ``(x, p) -> (g, jac_g_x)`` and Hessian of the Lagrangian
    ``(x, p, lam_f, lam_g) -> triu_hess_gamma_x_x``, where the rows are split into a linear
    part and the rest (``NLP.linear``): the linear part's Jacobian evaluated once, as a
    constant, plus CasADi's Jacobian of the rest; the Hessian of the rest alone (the linear
    part has none). Empty when there is no split. Where the NLP records its model's calls
    over the nodes and a model is heavy (:data:`NODE_HESSIAN_MIN_INSTRUCTIONS`), the Hessian
    from per-node blocks
    (:func:`~judo.interesso.solvers.node_derivatives.node_derivative_options`), else from the
    whole graph (:func:`graph_derivative_options`).

    CasADi colours the Jacobian's columns and pushes one direction per colour through the
    whole graph. The collocation defects' differentiation matrix couples every node of an
    interval, which takes as many colours as an interval has node values (62 on the refined
    shuttle) through the mapped model functions; without it, each node's own values and the
    free times (nine there).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.functions import derivative_options
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z", 2); ones = np.ones(2)
    >>> nlp = NLP(z, z[0], z[1] ** 2 + 3 * z[0], -ones, ones, -ones[:1], ones[:1], z0=ones,
    ...           linear=(3 * z[0], z[1] ** 2))
    >>> options = derivative_options(nlp)
    >>> print(options["jac_g"](np.array([1.0, 2.0]), np.zeros(0))[1])
    [[3, 4]]
    """
    if nlp.linear is None:
        return {}
    # The Hessian from per-node blocks; the Jacobian stays the graph's. The per-node one is
    # faster on heavy models (the shuttle's solve 0.87 of the CPU) but its rounding, in
    # another order, sends the bioreactor's default solve (tests/interesso/
    # test_refinement_growth.py) to OTHER_LIMIT: its first NLP's IPOPT run (regularised in
    # 96 of 113 iterations) carries a last-bit difference into another local optimum of the
    # 20-interval NLP (32.79 instead of 33.81), from which the refinement ends at 3.5e-6
    # (benchmarks/rounding_paths.py).
    heavy = _heavy_model(nlp)
    options = node_derivatives.node_derivative_options(nlp, ("hess_lag",)) if heavy else None
    if options is None:
        return graph_derivative_options(nlp)
    return {"jac_g": _graph_jacobian(nlp), **options}


# The per-node Hessian pays where the model is heavy enough that the graph's passes through
# it, one per colour, cost more than the blocks' construction: the shuttle's model (91 SX
# instructions a node) 0.80 of its solve's CPU, the cart-pole's (50) 0.94 (branch sx6's
# in-process pairs); on the models of Bryson-Denham (8), hypersensitive (12) and the
# brachistochrone (14) it was 1.01 to 1.04, 1.02 to 1.03 and 0.96 to 0.98, within noise, and
# its rounding in another order moved refinements' paths (hanging_chain 359 to 189
# iterations), so light models keep the graph's Hessian.
NODE_HESSIAN_MIN_INSTRUCTIONS = 32


def _heavy_model(nlp: NLP) -> bool:
    """Whether a model function called over the nodes has at least
    :data:`NODE_HESSIAN_MIN_INSTRUCTIONS` SX instructions (a node's evaluation)."""
    calls = nlp.node_calls or []
    return any(call.function.n_instructions() >= NODE_HESSIAN_MIN_INSTRUCTIONS for call in calls)


def graph_derivative_options(nlp: NLP) -> dict[str, casadi.Function]:
    """:func:`derivative_options` by CasADi's differentiation of the whole MX graph (the
    model mapped over the nodes inside it): what IPOPT gets where the derivatives from
    per-node blocks (:mod:`~judo.interesso.solvers.node_derivatives`) do not apply.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.functions import graph_derivative_options
    >>> from judo.interesso.transcription.mapping import NLP
    >>> z = casadi.MX.sym("z", 2); ones = np.ones(2)
    >>> nlp = NLP(z, z[0], z[1] ** 2 + 3 * z[0], -ones, ones, -ones[:1], ones[:1], z0=ones,
    ...           linear=(3 * z[0], z[1] ** 2))
    >>> print(graph_derivative_options(nlp)["jac_g"](np.array([1.0, 2.0]), np.zeros(0))[1])
    [[3, 4]]
    """
    if nlp.linear is None:
        return {}
    return {"jac_g": _graph_jacobian(nlp), "hess_lag": _graph_hessian(nlp)}


def _graph_jacobian(nlp: NLP) -> casadi.Function:
    """``(x, p) -> (g, jac_g_x)``: CasADi's Jacobian of the rest plus the linear part's."""
    assert nlp.linear is not None
    z, p = nlp.z, casadi.MX.sym("p", 0, 1)
    jacobian = casadi.jacobian(nlp.linear[1], z) + _linear_jacobian(nlp)
    return casadi.Function("nlp_jac_g", [z, p], [nlp.g, jacobian], ["x", "p"], ["g", "jac_g_x"])


def _graph_hessian(nlp: NLP) -> casadi.Function:
    """``(x, p, lam_f, lam_g) -> triu_hess_gamma_x_x``: the rest's Lagrangian's Hessian by
    :func:`block_hessian` on the whole graph."""
    assert nlp.linear is not None
    z, p = nlp.z, casadi.MX.sym("p", 0, 1)
    lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
    lagrangian = lam_f * casadi.densify(nlp.f) + casadi.dot(lam_g, nlp.linear[1])
    hessian = casadi.triu(block_hessian(lagrangian, z, nlp.blocks))
    return casadi.Function(
        "nlp_hess_l",
        [z, p, lam_f, lam_g],
        [hessian],
        ["x", "p", "lam_f", "lam_g"],
        ["triu_hess_gamma_x_x"],
    )


def _linear_jacobian(nlp: NLP) -> casadi.DM:
    """The constant Jacobian of ``nlp``'s linear rows: the transcription's, when it wrote it
    down for these rows (``NLP.linear_jacobian``), else CasADi's, checked to be constant."""
    assert nlp.linear is not None
    linear, z = nlp.linear[0], nlp.z
    if nlp.linear_jacobian is not None and nlp.linear_jacobian[0] is linear:
        return nlp.linear_jacobian[1]
    jacobian = casadi.jacobian(linear, z)
    if casadi.depends_on(jacobian, z):
        raise ValueError(
            "a method's add_constraint(..., linear=...) part is not linear in the NLP's "
            "variables: pass it in the expression instead"
        )
    return casadi.Function("linear_jacobian", [z], [jacobian])(np.zeros(z.numel()))


def block_hessian(
    lagrangian: casadi.MX, z: casadi.MX, blocks: list[tuple[casadi.MX, bool]] | None
) -> casadi.MX:
    """The Hessian of ``lagrangian`` in ``z``, in blocks: local variables w against w
    (star-coloured: each couples its neighbours only), against the global ones d (a few
    forward directions), and d against d.

    A free final time multiplies every node's rates, so taken whole the Hessian has a dense
    row and column, and CasADi's sparsity sweeps and star colouring of it grow as the square
    of the variables (10.6 s of the shuttle's solver build on 2000 intervals).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.functions import block_hessian
    >>> x, d, y = casadi.MX.sym("x"), casadi.MX.sym("d"), casadi.MX.sym("y")
    >>> z, blocks = casadi.vertcat(x, d, y), [(x, True), (d, False), (y, True)]
    >>> H = block_hessian(d * (x**2 + y**2), z, blocks)  # at (x, d, y) = (1, 2, 3):
    >>> print(np.array(casadi.evalf(casadi.substitute(H, z, casadi.DM([1, 2, 3])))))
    [[4. 2. 0.]
     [2. 0. 6.]
     [0. 6. 4.]]
    """
    blocks = blocks or []
    sizes = [(symbol.numel(), local) for symbol, local in blocks]
    if not any(n and local for n, local in sizes) or not any(n and not l for n, l in sizes):
        return casadi.hessian(lagrangian, z)[0]  # one kind of variables only: nothing to split
    return split_hessian(lagrangian, blocks)[0]


def split_hessian(
    lagrangian: casadi.MX, blocks: list[tuple[casadi.MX, bool]]
) -> tuple[casadi.MX, casadi.MX]:
    """The Hessian of ``lagrangian`` in the variables of ``blocks`` (in their order), taken in
    the blocks of :func:`block_hessian` (w against w, against d, and d against d; w alone
    where there is no d), and its gradient in the local variables w.

    >>> import casadi
    >>> from judo.interesso.solvers.functions import split_hessian
    >>> x, d = casadi.MX.sym("x"), casadi.MX.sym("d")
    >>> H, g = split_hessian(d * x**2, [(x, True), (d, False)])  # at (x, d) = (1, 2):
    >>> print(casadi.evalf(casadi.substitute(H, casadi.vertcat(x, d), casadi.DM([1, 2]))))
    [[4, 2],
     [2, 00]]
    """
    w = casadi.vertcat(*[symbol for symbol, local in blocks if local])
    d = casadi.vertcat(*[symbol for symbol, local in blocks if not local])
    gradient = casadi.gradient(lagrangian, w)
    ww = casadi.jacobian(gradient, w, {"symmetric": True})
    if not d.numel():
        return ww, gradient
    wd = casadi.jacobian(gradient, d)
    dd = casadi.hessian(lagrangian, d)[0]
    kinds = [local for symbol, local in blocks if symbol.numel()]
    # The globals before the locals (a phase's times and the statics come first): the
    # blocks are in z's order already, and CasADi's indexing of the whole Hessian by a
    # permutation (a tenth of the Hessian's build on a small mesh) is not needed.
    if kinds == sorted(kinds):
        return casadi.blockcat([[dd, wd.T], [wd, ww]]), gradient
    return in_blocks_order(casadi.blockcat([[ww, wd], [wd.T, dd]]), blocks), gradient


def in_blocks_order(whole: casadi.MX, blocks: list[tuple[casadi.MX, bool]]) -> casadi.MX:
    """A Hessian ``whole`` in the order (w, d) (the local variables of ``blocks``, then the
    global ones) put back in the blocks' own order.

    >>> import casadi
    >>> from judo.interesso.solvers.functions import in_blocks_order
    >>> d, w = casadi.MX.sym("d"), casadi.MX.sym("w")
    >>> print(casadi.evalf(in_blocks_order(casadi.DM([[1, 2], [2, 3]]), [(d, False), (w, True)])))
    [[3, 2],
     [2, 1]]
    """
    # Each variable's place in (w, d), in the blocks' order.
    starts = np.cumsum([0] + [symbol.numel() for symbol, _ in blocks])
    order = np.concatenate(
        [np.arange(starts[k], starts[k + 1]) for k, (_, local) in enumerate(blocks) if local]
        + [np.arange(starts[k], starts[k + 1]) for k, (_, local) in enumerate(blocks) if not local]
    )
    place = np.empty(order.size, dtype=int)
    place[order] = np.arange(order.size)
    return whole[place.tolist(), place.tolist()]
