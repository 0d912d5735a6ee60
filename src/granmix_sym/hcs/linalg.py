"""Batched small dense linear algebra in species-first layout (the HCS Newton and Sonine systems).

A stack of n matrices is stored as an array of shape (k, k, n) (vectors as (k, n)), so that
every matrix entry is a contiguous batch vector and k is small: closed-form inverses
(adjugate / determinant) for k <= 3 and Gauss-Jordan elimination with partial pivoting above.
Singular matrices give non-finite entries, never an exception, so that the solver can flag the
batch elements concerned.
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
        return _gauss_jordan(a)


def _inverse_3(a: np.ndarray) -> np.ndarray:
    (p, q, r), (s, t, u), (v, w, x) = a
    adj = np.empty_like(a)
    adj[0, 0], adj[0, 1], adj[0, 2] = t * x - u * w, r * w - q * x, q * u - r * t
    adj[1, 0], adj[1, 1], adj[1, 2] = u * v - s * x, p * x - r * v, r * s - p * u
    adj[2, 0], adj[2, 1], adj[2, 2] = s * w - t * v, q * v - p * w, p * t - q * s
    adj /= p * adj[0, 0] + q * adj[1, 0] + r * adj[2, 0]
    return adj


def _gauss_jordan(a: np.ndarray) -> np.ndarray:
    k, n = a.shape[0], a.shape[2]
    work = np.concatenate([a, np.broadcast_to(np.eye(k)[:, :, None], (k, k, n))], axis=1)
    cols = np.arange(n)
    for col in range(k):
        pivot = col + np.argmax(np.abs(work[col:, col]), axis=0)
        row = work[pivot, :, cols].T
        work[pivot, :, cols] = work[col].T
        work[col] = row / row[col]
        factor = work[:, col].copy()
        factor[col] = 0.0
        work -= factor[:, None, :] * work[col][None]
    return work[:, k:]


def matvec(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """a[:, :, m] @ v[:, m] for a (k, l, n), v (l, n) -> (k, n)."""
    return np.sum(a * v[None], axis=1)


def matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a[:, :, m] @ b[:, :, m] for a (k, l, n), b (l, r, n) -> (k, r, n)."""
    return np.sum(a[:, :, None] * b[None], axis=1)
