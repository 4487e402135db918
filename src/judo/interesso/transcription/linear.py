"""The constant Jacobian of the NLP's linear rows (``NLP.linear``), written down from the
products that make them instead of differentiated by CasADi on every mesh.

Collocation's linear part of a phase's defects is ``Zx A^T``: the state node values (one NLP
symbol) times the transposed differentiation matrix. In ``vec(Zx)`` (column-major) its
Jacobian is ``kron(A, I)``, with A's pattern. CasADi's ``jacobian`` of the stacked linear
rows, and the evaluation of that constant, cost 0.7 ms per mesh on the brachistochrone's 324
variables, 1.0 ms on the space shuttle's 647 and 3.2 ms on its 2567; written down, 0.1, 0.16
and 0.5 ms. A part that is not such a product leaves the Jacobian to CasADi
(``product_factors`` gives None).

>>> import casadi
>>> import numpy as np
>>> from judo.interesso.transcription.linear import linear_jacobian, product_factors
>>> X, p = casadi.MX.sym("X", 2, 3), casadi.MX.sym("p")
>>> A = casadi.DM([[1.0, -1.0, 0.0], [0.0, 2.0, 1.0]])
>>> linear = casadi.mtimes(X, A.T)  # 2 x 2: the rows X A^T
>>> jacobian = linear_jacobian([(4, product_factors(linear)), (1, None)], [p, X])
>>> z = casadi.vertcat(p, casadi.vec(X))
>>> theirs = casadi.evalf(casadi.jacobian(casadi.vertcat(casadi.vec(linear), 0), z))
>>> bool(np.array_equal(jacobian.full(), theirs.full())), jacobian.sparsity() == theirs.sparsity()
(True, True)
"""

from __future__ import annotations

import casadi
import numpy as np

__all__ = ["linear_jacobian", "product_factors"]

Factors = tuple[casadi.MX, casadi.DM, int]  # see product_factors


def product_factors(linear: casadi.MX) -> Factors | None:
    """``linear`` as ``X @ M`` with ``M`` a constant and X a dense symbol (or a symbol
    reshaped): the symbol, M (a DM, its stored zeros structural as in CasADi's pattern) and
    X's row count; None when ``linear`` is not such a product (see the module's example).

    >>> import casadi
    >>> from judo.interesso.transcription.linear import product_factors
    >>> x = casadi.MX.sym("x", 2, 2)
    >>> product = casadi.mtimes(x, casadi.DM([[1.0, 2.0], [0.0, 3.0]]))
    >>> product_factors(x + 1) is None, product_factors(product)[2]  # x has 2 rows
    (True, 2)
    """
    if not linear.is_op(casadi.OP_MTIMES) or linear.n_dep() != 3:
        return None
    accumulator, left, matrix = (linear.dep(k) for k in range(3))
    # The transcription's node values are a column of symbols reshaped into a matrix: in
    # column-major order the matrix's entries are the column's.
    symbol = left.dep(0) if left.is_op(casadi.OP_RESHAPE) else left
    if not (symbol.is_symbolic() and matrix.is_constant() and accumulator.is_zero()):
        return None
    if not left.sparsity().is_dense():
        return None
    return symbol, matrix.to_DM(), left.size1()


def linear_jacobian(
    blocks: list[tuple[int, Factors | None]], variables: list[casadi.MX]
) -> casadi.DM | None:
    """The Jacobian, in ``vertcat(*variables)``, of the stacked row blocks ``blocks`` (each its
    row count and its linear part's :func:`product_factors`, or None where it has none);
    None when a block's part is not a product of one of ``variables`` and a constant.

    ``vec(X M)`` is ``kron(M^T, I) vec(X)``, with X's rows for I (see the module's example).
    The matrices stay CasADi's: a Python list of the entries through SWIG cost more than
    CasADi's own differentiation on the shuttle's meshes.
    """
    sizes = [symbol.numel() for symbol in variables]
    offsets = np.cumsum([0] + sizes)
    # An MX's hash is its node's: a symbol's handles share it (casadi.is_equal, the same
    # test, costs 40 us a call through SWIG).
    place = {hash(symbol): k for k, symbol in enumerate(variables)}
    if len(place) != len(variables):
        return None
    width = int(offsets[-1])
    parts: list[casadi.DM] = []
    for count, factors in blocks:
        if factors is None:
            parts.append(casadi.DM(count, width))
            continue
        symbol, matrix, rows = factors
        found = place.get(hash(symbol))
        if found is None:
            return None
        before, after = int(offsets[found]), width - int(offsets[found + 1])
        block = casadi.kron(matrix.T, casadi.DM.eye(rows))
        parts.append(casadi.horzcat(casadi.DM(count, before), block, casadi.DM(count, after)))
    if all(factors is None for _, factors in blocks):
        return None
    return casadi.vertcat(*parts)
