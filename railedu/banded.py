"""Banded symmetric matrices: storage, Cholesky factor and the per-step kernels.

The track's matrices are banded when DOFs are numbered along x (railedu.track), so a
solve costs O(n b) for n DOFs and half-bandwidth b, never O(n^2).  The factor is
computed once by LAPACK (scipy.linalg.cholesky_banded, upper form: ab[b + i - j, j] =
U[i, j] with S = U^T U); the forward and back substitutions and the sparse
matrix-vector product run every time step inside the compiled loop.

The substitutions are chains: row j needs the result of row j - 1, so their speed is set
by the latency of that chain, not by the number of operations.  Two things shorten it:
the factor is read from copies laid out row by row in the order each sweep walks
(``factor_layouts``), and the division by U_jj is a multiplication by a precomputed
1 / U_jj (a division takes several times longer than a multiplication).  The results
differ from dividing only in the last bit of each operation.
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


@njit
def factor_layouts(ub, b):
    """The Cholesky factor U (upper band storage ab, see above) in the layouts the sweeps read.

    Returns (U_col, U_row, inv_diag), each row contiguous in memory:
    U_col[j, k] = U[j - b + k, j]: column j, diagonal at k = b (forward sweep U^T y = r);
    U_row[i, k] = U[i, i + k]: row i, diagonal at k = 0 (back sweep U x = y);
    inv_diag[i] = 1 / U[i, i]: the sweeps multiply instead of dividing.
    Entries outside the matrix are 0.
    """
    n = ub.shape[1]
    U_col = np.zeros((n, b + 1))
    U_row = np.zeros((n, b + 1))
    inv_diag = np.empty(n)
    for j in range(n):
        for k in range(b + 1):
            U_col[j, k] = ub[k, j]                  # U[j - b + k, j] = ab[k, j]
            if j + k < n:
                U_row[j, k] = ub[b - k, j + k]      # U[j, j + k] = ab[b - k, j + k]
        inv_diag[j] = 1.0 / ub[b, j]
    return U_col, U_row, inv_diag


@njit
def band_forward_substitution(U_col, b, inv_diag, r):
    """Solve U^T y = r in place (y overwrites r); U upper triangular, half-bandwidth b.

    y_j = (r_j - sum_{i = j-b}^{j-1} U_ij y_i) / U_jj, from the first row down.
    """
    n = r.shape[0]
    for j in range(n):
        s = r[j]
        k0 = b - j if j < b else 0
        for k in range(k0, b):
            s -= U_col[j, k] * r[j - b + k]
        r[j] = s * inv_diag[j]


@njit
def band_back_substitution(U_row, b, inv_diag, y):
    """Solve U x = y in place (x overwrites y); U upper triangular, half-bandwidth b.

    x_i = (y_i - sum_{j = i+1}^{i+b} U_ij x_j) / U_ii, from the last row up.
    """
    n = y.shape[0]
    for i in range(n - 1, -1, -1):
        s = y[i]
        k1 = b if i + b < n else n - 1 - i
        for k in range(1, k1 + 1):
            s -= U_row[i, k] * y[i + k]
        y[i] = s * inv_diag[i]
