"""The constant Jacobian of the NLP's linear rows (``NLP.linear``), written down from the
products that make them instead of differentiated by CasADi on every mesh.

Collocation's linear part of a phase's defects is ``Zx A^T``: the state node values (one NLP
symbol) times the transposed differentiation matrix. In ``vec(Zx)`` (column-major) its
Jacobian is ``kron(A, I)``, with A's pattern. CasADi's ``jacobian`` of the stacked linear
rows, and the evaluation of that constant, cost 0.8 ms per mesh on the brachistochrone's 324
variables and 3.6 ms on the space shuttle's 647; a part that is not such a product leaves the
Jacobian to CasADi (``product_factors`` gives None).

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

Factors = tuple[casadi.MX, np.ndarray, np.ndarray, np.ndarray, int]  # see product_factors


def product_factors(linear: casadi.MX) -> Factors | None:
    """``linear`` as ``X @ M`` with ``M`` a constant and X a dense symbol (or a symbol
    reshaped): the symbol, M's stored entries (rows, columns, values: CasADi's pattern, its
    stored zeros kept) and X's row count; None when ``linear`` is not such a product (see the
    module's example).

    >>> import casadi
    >>> from judo.interesso.transcription.linear import product_factors
    >>> x = casadi.MX.sym("x", 2, 2)
    >>> product = casadi.mtimes(x, casadi.DM([[1.0, 2.0], [0.0, 3.0]]))
    >>> product_factors(x + 1) is None, product_factors(product)[4]  # x has 2 rows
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
    constant = casadi.evalf(matrix)
    rows, columns = constant.sparsity().get_triplet()
    values = np.array(constant.nonzeros(), dtype=float)
    return symbol, np.array(rows, dtype=int), np.array(columns, dtype=int), values, left.size1()


def linear_jacobian(
    blocks: list[tuple[int, Factors | None]], variables: list[casadi.MX]
) -> casadi.DM | None:
    """The Jacobian, in ``vertcat(*variables)``, of the stacked row blocks ``blocks`` (each its
    row count and its linear part's :func:`product_factors`, or None where it has none);
    None when a block's part is not a product of one of ``variables`` and a constant.

    ``vec(X M)`` is ``kron(M^T, I) vec(X)``: M's entry ``(j, i)`` is the Jacobian's at
    ``(i r + k, j r + k)`` for each of X's ``r`` rows k (see the module's example).
    """
    offsets = np.cumsum([0] + [symbol.numel() for symbol in variables])
    entries: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    first_row = 0
    for count, factors in blocks:
        if factors is not None:
            symbol, m_rows, m_columns, values, r = factors
            found = [k for k, v in enumerate(variables) if casadi.is_equal(v, symbol, 0)]
            if len(found) != 1:
                return None
            k = np.arange(r)
            rows = first_row + (m_columns[:, None] * r + k[None, :]).ravel()
            columns = offsets[found[0]] + (m_rows[:, None] * r + k[None, :]).ravel()
            entries.append((rows, columns, np.repeat(values, r)))
        first_row += count
    if not entries:
        return None
    rows, columns, values = (np.concatenate(part) for part in zip(*entries))
    order = np.lexsort((rows, columns))  # column-major, as CasADi's compressed columns
    pattern = casadi.Sparsity.triplet(
        first_row, int(offsets[-1]), rows[order].tolist(), columns[order].tolist()
    )
    return casadi.DM(pattern, values[order].tolist())
