"""Shared pieces of the transport solvers: the pair context, species sums and small solves.

Index convention (as in granmix_sym.integrals): species vectors (..., s), species pairs
(..., s, s) with [..., i, j] = (i, j); leading axes are batch axes. Reduced units: frequencies
in nu = n sigma_bar^(d-1) v_th, viscosities in n T / nu, varpi_i in T / nu (Eq. 7.19).
Sums over the (short) species axes and the s x s solves are written as loops over species
with batch-vectorised operations: NumPy reductions and LAPACK calls over tiny trailing axes
cost 10-30x more per element.
"""

from __future__ import annotations

import math
from types import ModuleType

import numpy as np

from granmix_sym.hcs.solve import auto_backend
from granmix_sym.kernels import evaluate
from granmix_sym.mixture import Mixture

CHUNK = 16384
"""Mixtures per chunk of the public transport functions (parallel.by_chunks): their
(..., s, s) temporaries then stay in the CPU caches, and chunks run in parallel threads.
The HCS backend is chosen once for the whole batch (whole_batch_backend), so that chunking
never changes a number."""


def whole_batch_backend(mixture: Mixture) -> str:
    """The HCS backend hcs(mixture) would take for the whole batch ("auto")."""
    return auto_backend(math.prod(mixture.batch_shape), mixture.s)


class Context:
    """A mixture at temperature ratios gamma: pair-kernel arguments, weights, kernel cache.

    theta (..., s)   theta_i = m_i / (m_bar gamma_i) (Eq. 3.15)
    args             (theta_i, theta_j, mu_ji, alpha_ij, d), the pair-kernel arguments
    ratio_dm1        (sigma_ij/sigma_bar)^(d-1), (..., s, s)
    c (..., s, s)    chi_ij (sigma_ij/sigma_bar)^(d-1); w = x_j c_ij (Eq. 3.13)
    c_d, c_d1        chi_ij (sigma_ij/sigma_bar)^d and ^(d+1) (collisional transfer, Eq. 7.17)
    density (...)    n sigma_bar^d
    """

    def __init__(self, mixture: Mixture, gamma: np.ndarray):
        self.mixture, self.gamma = mixture, gamma
        self.s, self.d, self.x = mixture.s, mixture.d, mixture.fractions
        m = mixture.masses
        self.theta = m / (mixture.m_bar[..., None] * gamma)
        mu_ji = m[..., None, :] / (m[..., :, None] + m[..., None, :])
        # contiguous full-shape arrays: the chunked kernel evaluation then never copies them
        shape = mixture.alpha.shape
        full = [np.ascontiguousarray(np.broadcast_to(v, shape), dtype=float)
                for v in (self.theta[..., :, None], self.theta[..., None, :], mu_ji, mixture.alpha)]
        self.args = (*full, self.d)
        ratio = mixture.sigma_ij / mixture.sigma_bar[..., None, None]
        self.ratio_dm1 = ratio ** (self.d - 1)
        self.c = mixture.chi * self.ratio_dm1
        self.w = self.x[..., None, :] * self.c
        self.c_d = self.c * ratio
        self.c_d1 = self.c_d * ratio
        self.density = mixture.number_density_sigma_d()
        self._kernels: dict[str, dict[str, np.ndarray]] = {}
        self.memo: dict[str, np.ndarray] = {}
        """Results shared by the solvers at this context (e.g. eta_b', used by bulk and shear)."""

    def kernel(self, module: ModuleType) -> dict[str, np.ndarray]:
        """The outputs of a generated pair kernel at this context (evaluated once)."""
        if module.__name__ not in self._kernels:
            self._kernels[module.__name__] = evaluate(module, *self.args)
        return self._kernels[module.__name__]


def rowsum(a: np.ndarray) -> np.ndarray:
    """sum_j a[..., j] (the last axis), as a loop of batch-vectorised additions."""
    out = a[..., 0].copy()
    for j in range(1, a.shape[-1]):
        out += a[..., j]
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


def swap(pair: np.ndarray) -> np.ndarray:
    """X[..., j, i]: a kernel of the (j, i) pair seen from species i."""
    return np.swapaxes(pair, -1, -2)


def largest(x: np.ndarray) -> np.ndarray:
    """Index (...) of the species with the largest mole fraction."""
    return np.argmax(x, axis=-1)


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
