"""Banded symmetric matrices: storage, Cholesky factor and the per-step kernels.

The track's matrices are banded when DOFs are numbered along x (railedu.track), so a
solve costs O(n b) for n DOFs and half-bandwidth b, never O(n^2).  The factor is
computed once by LAPACK (scipy.linalg.cholesky_banded, upper form: ab[b + i - j, j] =
U[i, j] with S = U^T U); the forward and back substitutions and the sparse
matrix-vector product run every time step inside the compiled loop.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from railedu.jit import njit


def half_bandwidth(A: sp.spmatrix) -> int:
    coo = A.tocoo()
    return int(np.max(np.abs(coo.row - coo.col))) if coo.nnz else 0


def to_upper_band(A: sp.spmatrix, b: int) -> np.ndarray:
    """Upper banded storage ab (b + 1, n) of a symmetric sparse matrix."""
    coo = sp.triu(A).tocoo()
    n = A.shape[0]
    ab = np.zeros((b + 1, n))
    np.add.at(ab, (b + coo.row - coo.col, coo.col), coo.data)
    return ab


def cholesky_upper_band(A: sp.spmatrix) -> tuple[np.ndarray, int]:
    """Banded Cholesky factor U (upper storage) and half-bandwidth of an SPD sparse matrix."""
    b = half_bandwidth(A)
    return sla.cholesky_banded(to_upper_band(A, b), lower=False), b


@njit
def band_solve(ub, b, rhs, out):
    """Solve U^T U x = rhs with U in upper band storage; result in ``out`` (may alias rhs)."""
    n = rhs.shape[0]
    for j in range(n):                      # forward: U^T y = rhs
        s = rhs[j]
        i0 = j - b if j - b > 0 else 0
        for i in range(i0, j):
            s -= ub[b + i - j, j] * out[i]
        out[j] = s / ub[b, j]
    for i in range(n - 1, -1, -1):          # back: U x = y
        s = out[i]
        j1 = i + b if i + b < n - 1 else n - 1
        for j in range(i + 1, j1 + 1):
            s -= ub[b + i - j, j] * out[j]
        out[i] = s / ub[b, i]


@njit
def csr_two_matvec(indptr, indices, data_a, data_b, x, y, out):
    """out = A x + B y for two matrices sharing one CSR pattern."""
    n = indptr.shape[0] - 1
    for i in range(n):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            s += data_a[k] * x[j] + data_b[k] * y[j]
        out[i] = s


def shared_pattern(A: sp.spmatrix, B: sp.spmatrix):
    """CSR arrays of A and B on the union of their patterns: (indptr, indices, a, b)."""
    pattern = (abs(A) + abs(B)).tocsr()
    pattern.sort_indices()
    pattern.data[:] = 1.0
    a = _on_pattern(pattern, A)
    b = _on_pattern(pattern, B)
    return pattern.indptr.astype(np.int64), pattern.indices.astype(np.int64), a, b


def _on_pattern(pattern: sp.csr_matrix, A: sp.spmatrix) -> np.ndarray:
    rows = np.repeat(np.arange(pattern.shape[0]), np.diff(pattern.indptr))
    return np.asarray(A.tocsr()[rows, pattern.indices]).ravel().astype(float)
