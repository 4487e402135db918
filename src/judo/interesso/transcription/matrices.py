"""SciPy sparse matrices as CasADi ``DM`` constants, fast.

``casadi.DM(matrix)`` of a SciPy sparse matrix goes through a generic conversion that costs
about 1 ms for a 40-interval mesh's defect matrix (800 nonzeros), twice per mesh; built from
its compressed columns as lists it costs a fifth of that, with the same pattern and values
(stored zeros kept as structural nonzeros, as ``casadi.DM(matrix)`` keeps them).

>>> import numpy as np
>>> import scipy.sparse as sparse
>>> from judo.interesso.transcription.matrices import sparse_dm
>>> dm = sparse_dm(sparse.csr_matrix(np.array([[1.0, 0.0], [0.0, 2.0]])))
>>> dm.nnz(), dm.full().tolist()
(2, [[1.0, 0.0], [0.0, 2.0]])
"""

from __future__ import annotations

import casadi
import numpy as np
import scipy.sparse as sparse

__all__ = ["sparse_dm"]


def sparse_dm(matrix: sparse.spmatrix | sparse.sparray) -> casadi.DM:
    """``matrix`` as a CasADi ``DM`` with its sparsity pattern (see the module's example)."""
    if matrix.format == "csr" and matrix.has_canonical_format:
        # A CSR matrix's arrays are the compressed columns of its transpose: that DM,
        # transposed by CasADi, has the same pattern and values at 60 % of the cost of SciPy's
        # conversion to CSC (a 20-interval defect matrix: 154 -> 91 us).
        rows, cols = matrix.shape
        pattern = casadi.Sparsity(cols, rows, matrix.indptr.tolist(), matrix.indices.tolist())
        return casadi.DM(pattern, np.asarray(matrix.data, dtype=float).tolist()).T
    columns = sparse.csc_matrix(matrix, dtype=float, copy=True)
    columns.sum_duplicates()  # also sorts each column's rows, as CasADi's pattern needs
    rows, cols = columns.shape
    pattern = casadi.Sparsity(rows, cols, columns.indptr.tolist(), columns.indices.tolist())
    return casadi.DM(pattern, columns.data.tolist())
