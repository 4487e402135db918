"""IPOPT's derivatives from per-node blocks: the phase function's Jacobian and Hessian as SX
Functions built once per problem, mapped over the nodes and put together with the rest of the
NLP by the chain rule.

The transcription calls each phase's packed function ``F`` on a matrix ``V`` of node inputs
(a column per node) and uses the result ``Y = F(V)`` in its rows (``NLP.node_calls``). With
``Y`` replaced by a symbol, the NLP is an outer graph ``g(z, Y)``, ``f(z, Y)`` without the
model; where ``V`` is affine in ``z`` (constant ``Vz = dV/dz``):

- ``jac_g = g_z + g_Y blockdiag(F'(v_n)) Vz``;
- the Lagrangian's Hessian is the outer graph's (in ``z`` and ``Y``, chained through
  ``Y_z = blockdiag(F'(v_n)) Vz``) plus ``Vz^T blockdiag(hess(mu_n . F)(v_n)) Vz``, with
  ``mu = dL/dY`` the outputs' multipliers.

The per-node blocks are SX (evaluated at SX speed, no MX graph through the model), and the
outer graph is small. A mesh's free boundaries move its node times, affine in them when both
ends are fixed (their slopes written down: ``node_inputs.knot_slopes``); where ``V`` is not
affine (free boundaries and a free end: ``t0 + (tf - t0) tau(b)``), the transcription records
no call, :func:`node_derivative_options` returns None and IPOPT gets the whole graph's
derivatives.

>>> import casadi
>>> import numpy as np
>>> from judo.interesso.solvers.node_derivatives import node_derivative_options
>>> from judo.interesso.transcription.node_inputs import NodeCall
>>> from judo.interesso.transcription.mapping import NLP
>>> v = casadi.SX.sym("v"); F = casadi.Function("F", [v], [casadi.vertcat(v**2, casadi.sin(v))])
>>> z = casadi.MX.sym("z", 3); V = 2 * z.T; Y = F.map(3)(V)
>>> g = casadi.vec(Y) - 1; ones = np.ones(3); linear = casadi.MX(6, 1)  # no linear part
>>> nlp = NLP(z, casadi.sumsqr(z), g, -ones, ones, -np.ones(6), np.ones(6), z0=ones,
...           linear=(linear, g), linear_jacobian=(linear, casadi.DM(6, 3)),
...           node_calls=[NodeCall(V, Y, F)])
>>> options = node_derivative_options(nlp)
>>> jacobian = options["jac_g"](np.array([1.0, 0.0, 0.5]), np.zeros(0))[1]
>>> print(np.round(np.array(jacobian)[:2], 4))  # 2 v dv/dz, cos(v) dv/dz at v = 2
[[ 8.      0.      0.    ]
 [-0.8323  0.      0.    ]]
"""

from __future__ import annotations

import functools
import threading
from collections import OrderedDict
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi
import numpy as np

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP
    from judo.interesso.transcription.node_inputs import NodeCall

__all__ = ["NodeBlocks", "node_blocks", "node_derivative_options"]


@dataclass(frozen=True)
class NodeBlocks:
    """A node function's derivatives as SX Functions (built once per function): its Jacobian
    ``v -> dF/dv`` and the Hessian ``(v, mu) -> hess(mu . F(v), v)``, whole."""

    jacobian: casadi.Function
    hessian: casadi.Function


_BLOCKS: OrderedDict[int, tuple[casadi.Function, NodeBlocks]] = OrderedDict()
_BLOCKS_KEPT = 16
_BLOCKS_LOCK = threading.Lock()


def node_blocks(function: casadi.Function) -> NodeBlocks:
    """The per-node derivative Functions of the one-input, one-output SX ``function``, built
    the first time and kept (the ``_BLOCKS_KEPT`` most recent).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solvers.node_derivatives import node_blocks
    >>> v = casadi.SX.sym("v", 2); F = casadi.Function("F", [v], [v[0] * v[1]])
    >>> blocks = node_blocks(F); print(np.array(blocks.hessian([1, 2], 3)))
    [[0. 3.]
     [3. 0.]]
    >>> node_blocks(F) is blocks
    True
    """
    with _BLOCKS_LOCK:
        kept = _BLOCKS.get(id(function))
        if kept is not None and kept[0] is function:
            _BLOCKS.move_to_end(id(function))
            return kept[1]
    v = casadi.SX.sym("v", function.numel_in(0))
    mu = casadi.SX.sym("mu", function.numel_out(0))
    outputs = function(v)
    jacobian = casadi.Function("node_jacobian", [v], [casadi.jacobian(outputs, v)])
    hessian = casadi.hessian(casadi.dot(mu, outputs), v)[0]
    blocks = NodeBlocks(jacobian, casadi.Function("node_hessian", [v, mu], [hessian]))
    with _BLOCKS_LOCK:
        _BLOCKS[id(function)] = (function, blocks)
        while len(_BLOCKS) > _BLOCKS_KEPT:
            _BLOCKS.popitem(last=False)
    return blocks


def node_derivative_options(
    nlp: NLP, parts: tuple[str, ...] = ("jac_g", "hess_lag", "grad_f")
) -> dict[str, casadi.Function] | None:
    """IPOPT's ``jac_g`` and ``hess_lag`` (the forms of
    :func:`~judo.interesso.solvers.functions.derivative_options`) and the objective's
    gradient ``grad_f`` (``(x, p) -> (f, grad_f_x)``) from per-node blocks, those of ``parts``,
    or None where this NLP is not of the form handled (no node calls, no linear split, rows
    not the transcription's own, or node inputs not affine in z): see the module's example."""
    lifted = _lift(nlp)
    if lifted is None:
        return None
    z, p = nlp.z, casadi.MX.sym("p", 0, 1)
    options: dict[str, casadi.Function] = {}
    if "grad_f" in parts:
        gradient_f = casadi.mtimes(lifted.chain.T, casadi.gradient(lifted.f, lifted.w))
        options["grad_f"] = lifted.function(
            "nlp_grad_f", [z, p], [casadi.densify(nlp.f), gradient_f], ["x", "p"], ["f", "grad_f_x"]
        )
    if "jac_g" in parts:
        from judo.interesso.solvers.functions import _linear_jacobian

        outer = casadi.jacobian(lifted.rest, lifted.w)
        jacobian = casadi.mtimes(outer, lifted.chain) + _linear_jacobian(nlp)
        options["jac_g"] = lifted.function(
            "nlp_jac_g", [z, p], [nlp.g, jacobian], ["x", "p"], ["g", "jac_g_x"]
        )
    if "hess_lag" in parts:
        lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
        hessian = _hessian(lifted, lam_f * lifted.f + casadi.dot(lam_g, lifted.rest))
        options["hess_lag"] = lifted.function(
            "nlp_hess_l",
            [z, p, lam_f, lam_g],
            [casadi.triu(hessian)],
            ["x", "p", "lam_f", "lam_g"],
            ["triu_hess_gamma_x_x"],
        )
    return options


@dataclass(frozen=True)
class _Lifted:
    """The NLP with its node calls' outputs as symbols: ``rest`` and ``f`` of ``w = (z, Y)``,
    the chain ``P = [I; Y_z]`` from w to z, and each call with its inputs' Jacobian Vz."""

    nlp: NLP
    calls: list[NodeCall]
    input_jacobians: list[casadi.DM]
    symbols: list[casadi.MX]
    w: casadi.MX
    rest: casadi.MX
    f: casadi.MX
    blocks: list[tuple[casadi.MX, bool]]

    @functools.cached_property
    def chain(self) -> casadi.MX:
        """``P = [I; Y_z]``, ``Y_z = blockdiag(F'(v_n)) Vz`` for each call: made when first
        asked (a Hessian whose outer part is zero does not need it)."""
        z = self.nlp.z
        return casadi.vertcat(
            casadi.MX(casadi.DM.eye(z.numel())),
            *[
                casadi.mtimes(_block_diagonal(node_blocks(call.function).jacobian, call), vz)
                for call, vz in zip(self.calls, self.input_jacobians)
            ],
        )

    def function(
        self,
        name: str,
        inputs: list[casadi.MX],
        outputs: list[casadi.MX],
        names_in: list[str],
        names_out: list[str],
    ) -> casadi.Function:
        """The Function of ``outputs``, where any symbol Y left in them is replaced by its
        call's outputs (at the NLP's point); where none is left, nothing is substituted. (The
        symbols' names, ``node_outputs_k``, are no name the transcription gives.)"""
        names = {symbol.name() for symbol in self.symbols}
        # Each output's own symbols (a vec of all of them would have n^2 rows for a Hessian).
        free = [symbol for output in outputs for symbol in casadi.symvar(output)]
        if any(symbol.name() in names for symbol in free):
            values = [casadi.vec(call.outputs) for call in self.calls]
            outputs = casadi.graph_substitute(outputs, self.symbols, values)
        return casadi.Function(name, inputs, outputs, names_in, names_out)


def _lift(nlp: NLP) -> _Lifted | None:
    """``nlp`` with its node calls lifted (see :class:`_Lifted`), or None where not handled."""
    calls = nlp.node_calls or []
    if not calls or nlp.linear is None or not _as_transcribed(nlp):
        return None
    z = nlp.z
    input_jacobians: list[casadi.DM] = []
    for call in calls:
        input_jacobian = _input_jacobian(call, z)
        if input_jacobian is None:
            return None
        input_jacobians.append(input_jacobian)
    symbols = [
        casadi.MX.sym(f"node_outputs_{k}", call.outputs.numel()) for k, call in enumerate(calls)
    ]
    shaped = [casadi.reshape(symbol, call.outputs.shape) for symbol, call in zip(symbols, calls)]
    rest, f = casadi.graph_substitute(
        [nlp.linear[1], casadi.densify(nlp.f)], [call.outputs for call in calls], shaped
    )
    blocks = [*(nlp.blocks or [(z, True)]), *[(symbol, True) for symbol in symbols]]
    w = casadi.vertcat(z, *symbols)
    return _Lifted(nlp, calls, input_jacobians, symbols, w, rest, f, blocks)


def _hessian(lifted: _Lifted, lagrangian: casadi.MX) -> casadi.MX:
    """The Hessian in z of ``lagrangian(z, Y(z))``: the outer graph's (in w, chained, P^T H P)
    plus each node's model Hessian weighted by its outputs' multipliers, Vz^T H_n Vz."""
    outer, gradient = _outer_hessian(lagrangian, lifted.blocks)
    hessian = casadi.MX(lifted.nlp.z.numel(), lifted.nlp.z.numel())
    if outer.nnz():  # zero where the rows are linear in Y with constant factors
        hessian = casadi.mtimes(lifted.chain.T, casadi.mtimes(outer, lifted.chain))
    start = gradient.numel() - sum(symbol.numel() for symbol in lifted.symbols)
    for call, vz in zip(lifted.calls, lifted.input_jacobians):
        n = call.outputs.numel()
        mu = casadi.reshape(gradient[start : start + n], call.outputs.shape)
        start += n
        inner = _block_diagonal(node_blocks(call.function).hessian, call, mu)
        hessian = hessian + casadi.mtimes(vz.T, casadi.mtimes(inner, vz))
    return hessian


def _as_transcribed(nlp: NLP) -> bool:
    """Whether ``nlp``'s rows are the transcription's own (its linear part's Jacobian written
    down for them), not rows taken apart by a receding horizon or another method's: only
    those are given per-node blocks; the rest keeps the whole graph's derivatives."""
    assert nlp.linear is not None
    return nlp.linear_jacobian is not None and nlp.linear_jacobian[0] is nlp.linear[0]


def _outer_hessian(
    lagrangian: casadi.MX, blocks: list[tuple[casadi.MX, bool]]
) -> tuple[casadi.MX, casadi.MX]:
    """The Hessian of ``lagrangian`` in the variables of ``blocks`` (in their order), taken in
    blocks as :func:`~judo.interesso.solvers.functions.block_hessian` does, and its gradient
    in the local variables (whose last entries are the node outputs' multipliers)."""
    from judo.interesso.solvers.functions import split_hessian

    return split_hessian(lagrangian, blocks)


def _block_diagonal(
    function: casadi.Function, call: NodeCall, mu: casadi.MX | None = None
) -> casadi.MX:
    """``function`` mapped over the call's nodes, its blocks (one a node, side by side) cast
    into the block-diagonal matrix they make in vec order (the nonzeros are in the same
    order)."""
    nodes = call.inputs.size2()
    arguments = [call.inputs] if mu is None else [call.inputs, mu]
    mapped = function.map(nodes, "serial")(*arguments)
    diagonal = casadi.kron(casadi.Sparsity.diag(nodes), function.sparsity_out(0))
    return casadi.sparsity_cast(mapped, diagonal)


def _input_jacobian(call: NodeCall, z: casadi.MX) -> casadi.DM | None:
    """The constant Jacobian of vec(the call's inputs) in z: the transcription's where it
    wrote it down, else CasADi's; None where it is not constant."""
    rows = call.inputs.numel()
    if call.sources is not None:
        r, c, v = call.sources.triplets()
        sparsity = casadi.Sparsity.triplet(rows, z.numel(), r.tolist(), c.tolist())
        return casadi.DM(sparsity, _in_order(r, c, v, rows))
    jacobian = casadi.jacobian(casadi.vec(call.inputs), z)
    if casadi.depends_on(jacobian, z):
        return None
    value = casadi.Function("input_jacobian", [z], [jacobian])(np.zeros(z.numel()))
    return casadi.DM(value)


def _in_order(rows: np.ndarray, columns: np.ndarray, values: np.ndarray, count: int) -> list[float]:
    """``values`` in CasADi's nonzero order (by column, then row) of the triplets."""
    return values[np.lexsort((rows, columns))].tolist()
