"""Observables of the homogeneous DSMC and their stationary statistics (review Secs. 3, 4.1).

* Per-species moments of a cell: T_i, gamma_i = T_i/T and the second Sonine coefficient
  a2_i = (d/(d+2)) <V^4>_i / <V^2>_i^2 - 1 (Eq. 3.16 with theta_i of Eq. 3.15).
* Transient cut: MSER-5 (White 1997, the Marginal Standard Error Rule on batch means of 5
  samples), applied to the replica-averaged series of every gamma_i, a2_i and of the reduced
  cooling rate, searched in the first half of the run. Since the MSER statistic of a stationary
  stretch is flat up to noise (relative scatter ~ sqrt(2/k) for k batches), each series is cut
  at the earliest batch whose MSER is within sqrt(2/k) of the minimum; the run's cut is the
  latest of these.
* Error bars: for every replica the time average of the stationary part and its block-averaging
  error (Flyvbjerg-Petersen: the largest error over block sizes that leave >= 8 blocks); the
  reported standard error of the replica mean is the larger of the replica-to-replica estimate
  std/sqrt(R) and the pooled block estimate sqrt(sum_r err_r^2)/R.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MSER_BATCH = 5
MIN_BLOCKS = 8


def species_moments(
    u: np.ndarray, offsets: np.ndarray, counts: np.ndarray, masses: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Partial temperatures T_i (Eq. 2.8 per species) and Sonine coefficients a2_i (Eq. 3.16).

    u: (N, d) velocities with species in contiguous blocks; peculiar velocities are taken
    relative to the mixture flow velocity U = sum_k m_k v_k / sum_k m_k.
    Returns (T_i, a2_i), both (s,).
    """
    d = u.shape[1]
    flow = flow_velocity(u, counts, masses)
    v2 = np.einsum("ij,ij->i", u, u) - 2.0 * (u @ flow) + flow @ flow  # |v_k - U|^2
    s2 = np.add.reduceat(v2, offsets)
    s4 = np.add.reduceat(v2 * v2, offsets)
    temps = masses * s2 / (d * counts)
    a2 = d / (d + 2.0) * (s4 / counts) / (s2 / counts) ** 2 - 1.0
    return temps, a2


def flow_velocity(u: np.ndarray, counts: np.ndarray, masses: np.ndarray) -> np.ndarray:
    """Mixture flow velocity U = sum_k m_k v_k / sum_k m_k of u (N, d), (d,)."""
    return np.repeat(masses, counts) @ u / np.dot(masses, counts)


def mser_cut(x: np.ndarray, batch: int = MSER_BATCH) -> int:
    """MSER-b truncation index of a series x (n,), in samples: the earliest start (first half of
    the series) whose squared standard error of the remaining mean is within its noise,
    sqrt(2/k), of the minimum (k = batches kept)."""
    nb = x.size // batch
    if nb < 4:
        return 0
    y = x[: nb * batch].reshape(nb, batch).mean(axis=1)
    tail = y[::-1]
    k = np.arange(1, nb + 1)
    csum = np.cumsum(tail)
    csum2 = np.cumsum(tail * tail)
    var_sum = csum2 - csum * csum / k  # sum of squared deviations of the last k batches
    mser = (var_sum / (k * k))[::-1][: nb // 2 + 1]  # index c: batches c..nb-1 kept
    kept = nb - np.arange(mser.size)
    c = int(np.argmax(mser <= mser.min() * (1.0 + np.sqrt(2.0 / kept))))
    return c * batch


def transient_cut(series: list[np.ndarray]) -> int:
    """Latest MSER-5 cut over a list of (n,) replica-averaged series."""
    return max(mser_cut(x) for x in series if np.all(np.isfinite(x)))


def block_stderr(x: np.ndarray, min_blocks: int = MIN_BLOCKS) -> float:
    """Standard error of the mean of a correlated series by block averaging (Flyvbjerg-Petersen):
    the maximum over block sizes 1, 2, 4, ... (at least min_blocks blocks) of
    std(blocks)/sqrt(nb)."""
    best = 0.0
    size = 1
    while x.size // size >= min_blocks:
        nb = x.size // size
        y = x[: nb * size].reshape(nb, size).mean(axis=1)
        best = max(best, float(np.std(y, ddof=1) / np.sqrt(nb)))
        size *= 2
    return best


@dataclass(frozen=True)
class Stationary:
    """Replica mean of a stationary average and its standard error (see module docstring)."""

    mean: np.ndarray
    stderr: np.ndarray
    replica_means: np.ndarray


def stationary(values: np.ndarray, cut: int) -> Stationary:
    """Stationary statistics of values (R, n, ...) using samples cut: of every replica."""
    part = values[:, cut:]
    per_replica = part.mean(axis=1)
    r = values.shape[0]
    flat = part.reshape(r, part.shape[1], -1)
    blocks = np.array([[block_stderr(flat[k, :, c]) for c in range(flat.shape[2])]
                       for k in range(r)]).reshape((r,) + part.shape[2:])
    pooled = np.sqrt(np.sum(blocks**2, axis=0)) / r
    spread = per_replica.std(axis=0, ddof=1) / np.sqrt(r) if r > 1 else np.zeros_like(pooled)
    return Stationary(per_replica.mean(axis=0), np.maximum(pooled, spread), per_replica)
