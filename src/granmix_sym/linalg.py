"""Small dense linear algebra over batches: the one implementation of the solvers' solves.

Two layouts share one elimination (:func:`_eliminate`, Gaussian elimination with partial
pivoting on rows of batch arrays, the algorithm of LAPACK's gesv without its per-matrix call
overhead):
  * batch first, (..., n, n) (the transport systems): :func:`solve`, :func:`solve_constrained`;
  * batch last, (k, k, n) (the HCS Newton and Sonine systems, species-first layout, every matrix
    entry a contiguous batch vector): :func:`inverse` (closed-form adjugates for k <= 3),
    :func:`matvec`, :func:`matmul`.
Singular matrices give non-finite entries, never an exception, so that the solvers can flag
the batch elements concerned.
"""

from __future__ import annotations

import numpy as np


def inverse(a: np.ndarray) -> np.ndarray:
    """Inverses of the matrices a[:, :, m] of a (k, k, n); non-finite where singular."""
    k = a.shape[0]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if k == 1:
            return 1.0 / a
        if k == 2:
            out = np.empty_like(a)
            out[0, 0], out[0, 1], out[1, 0], out[1, 1] = a[1, 1], -a[0, 1], -a[1, 0], a[0, 0]
            return out / (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])
        if k == 3:
            return _inverse_3(a)
        return _inverse_by_elimination(a)


def _inverse_3(a: np.ndarray) -> np.ndarray:
    (p, q, r), (s, t, u), (v, w, x) = a
    adj = np.empty_like(a)
    adj[0, 0], adj[0, 1], adj[0, 2] = t * x - u * w, r * w - q * x, q * u - r * t
    adj[1, 0], adj[1, 1], adj[1, 2] = u * v - s * x, p * x - r * v, r * s - p * u
    adj[2, 0], adj[2, 1], adj[2, 2] = s * w - t * v, q * v - p * w, p * t - q * s
    adj /= p * adj[0, 0] + q * adj[1, 0] + r * adj[2, 0]
    return adj


def _inverse_by_elimination(a: np.ndarray) -> np.ndarray:
    """Inverses of a (k, k, n) by :func:`_eliminate` against the identity."""
    k = a.shape[0]
    one, zero = np.ones(a.shape[2]), np.zeros(a.shape[2])
    rows = [[a[i, j] for j in range(k)] + [one if q == i else zero for q in range(k)]
            for i in range(k)]
    return np.moveaxis(_eliminate(rows, k), 0, -1)


def matvec(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """a[:, :, m] @ v[:, m] for a (k, l, n), v (l, n) -> (k, n)."""
    return np.sum(a * v[None], axis=1)


def matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a[:, :, m] @ b[:, :, m] for a (k, l, n), b (l, r, n) -> (k, r, n)."""
    return np.sum(a[:, :, None] * b[None], axis=1)


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a y = b for batches of small systems, a (..., n, n), b (..., n) or (..., n, k).

    Gaussian elimination with partial pivoting, vectorised over the batch (the same algorithm
    as LAPACK's gesv, without its per-matrix call overhead).
    """
    n = a.shape[-1]
    vector = b.ndim == a.ndim - 1
    bb = b[..., None] if vector else b
    rows = [[a[..., i, j] for j in range(n)] + [bb[..., i, q] for q in range(bb.shape[-1])]
            for i in range(n)]
    out = _eliminate(rows, n)
    return out[..., 0] if vector else out


def _eliminate(rows: list[list[np.ndarray]], n: int) -> np.ndarray:
    """Solve the augmented system given as rows of batch arrays [a_i0 .. a_i(n-1), b_i0 ..]."""
    k = len(rows[0]) - n
    for col in range(n):
        for i in range(col + 1, n):
            flip = np.abs(rows[i][col]) > np.abs(rows[col][col])
            if np.any(flip):
                top, low = rows[col], rows[i]
                rows[col] = [np.where(flip, lo, hi) for hi, lo in zip(top, low, strict=True)]
                rows[i] = [np.where(flip, hi, lo) for hi, lo in zip(top, low, strict=True)]
        pivot = rows[col][col]
        for i in range(col + 1, n):
            f = rows[i][col] / pivot
            rows[i] = rows[i][:col + 1] + [rows[i][j] - f * rows[col][j]
                                           for j in range(col + 1, n + k)]
    y = [None] * n
    for i in reversed(range(n)):
        y[i] = [rows[i][n + q] for q in range(k)]
        for j in range(i + 1, n):
            y[i] = [yq - rows[i][j] * yj for yq, yj in zip(y[i], y[j], strict=True)]
        y[i] = [yq / rows[i][i] for yq in y[i]]
    return np.stack([np.stack(np.broadcast_arrays(*yi), axis=-1) for yi in y], axis=-2)


def solve_constrained(matrix: np.ndarray, rhs: np.ndarray, weights: np.ndarray,
                      row: np.ndarray) -> np.ndarray:
    """Solve matrix y = rhs with equation ``row`` replaced by sum_i weights_i y_i = 0.

    matrix (..., s, s); rhs (..., s) or (..., s, k); weights (..., s); row (...) integer.
    The replaced equation must be implied by the others and the constraint (solubility); the
    replacement keeps the system regular for elastic collisions and well conditioned near them.
    """
    s = matrix.shape[-1]
    vector = rhs.ndim == matrix.ndim - 1
    b = rhs[..., None] if vector else rhs
    rows = []
    for i in range(s):
        here = row == i
        rows.append([np.where(here, weights[..., j], matrix[..., i, j]) for j in range(s)]
                    + [np.where(here, 0.0, b[..., i, q]) for q in range(b.shape[-1])])
    out = _eliminate(rows, s)
    return out[..., 0] if vector else out
