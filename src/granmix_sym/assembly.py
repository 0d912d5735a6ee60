"""Species-sum primitives of the generated ``assemble`` functions (and of the solvers).

Sums over the short species axes are written as loops of batch-vectorised additions, in a
fixed order: NumPy reductions over tiny trailing axes cost 10-30x more per element. Which
kernels are summed with which weights is never written here: the derivations declare it and
the generator emits it (codegen/assembly.py).
"""

from __future__ import annotations

import numpy as np


def rowsum(a: np.ndarray) -> np.ndarray:
    """sum_j a[..., j] (the last axis)."""
    out = a[..., 0].copy()
    for j in range(1, a.shape[-1]):
        out += a[..., j]
    return out


def colsum(a: np.ndarray) -> np.ndarray:
    """sum_i a[..., i, j] (the second-to-last axis), (..., s)."""
    out = a[..., 0, :].copy()
    for i in range(1, a.shape[-2]):
        out += a[..., i, :]
    return out


def partner_sum(a: np.ndarray) -> np.ndarray:
    """sum_j a[..., i, j, k] for a (..., s, s, k): (..., s, k)."""
    out = a[..., :, 0, :].copy()
    for j in range(1, a.shape[-2]):
        out += a[..., :, j, :]
    return out


def total(a: np.ndarray) -> np.ndarray:
    """sum_ij a[..., i, j]."""
    return rowsum(rowsum(a))


def diag(values: np.ndarray) -> np.ndarray:
    """(..., s) -> (..., s, s) diagonal matrices."""
    n = values.shape[-1]
    out = np.zeros(values.shape + (n,))
    for i in range(n):
        out[..., i, i] = values[..., i]
    return out
