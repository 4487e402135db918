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
import scipy.sparse as sparse

__all__ = ["sparse_dm"]


def sparse_dm(matrix: sparse.spmatrix | sparse.sparray) -> casadi.DM:
    """``matrix`` as a CasADi ``DM`` with its sparsity pattern (see the module's example)."""
    columns = sparse.csc_matrix(matrix, dtype=float, copy=True)
    columns.sum_duplicates()  # also sorts each column's rows, as CasADi's pattern needs
    rows, cols = columns.shape
    pattern = casadi.Sparsity(rows, cols, columns.indptr.tolist(), columns.indices.tolist())
    return casadi.DM(pattern, columns.data.tolist())
