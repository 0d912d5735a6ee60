"""Collision stage of the homogeneous single-cell DSMC (review Sec. 4.1).

Storage layout: the velocities of one cell are an array ``u`` of shape (N, d), species stored
in contiguous blocks (species i occupies rows ``offsets[i]:offsets[i] + counts[i]``). Vector
arguments below have the vector axis last.

One sub-step (:func:`substep`) processes, for every unordered species pair (i, j), a number of
candidate pairs proportional to omega_max^(ij) (Bird's majorant, review Sec. 4.1), drawn so that
*all candidate pairs of the sub-step are disjoint*: no particle enters two collisions in the same
sub-step, so the pairs can be processed in one vectorised pass. A candidate (k, l) is accepted
with probability omega_kl / omega_max^(ij), omega_kl = chi_ij sigma_ij^(d-1) |g_kl|, and its
impact direction is drawn from the density proportional to Theta(g.sigma)(g.sigma) on the unit
sphere. This is the review's "sigma uniform on the sphere, accept with
Theta(g.sigma) omega_kl(sigma) / omega_max" split into its two exact factors; it accepts 4 (d = 3)
or pi (d = 2) times more candidates for the same Markov process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from granmix_sym.mixture import Mixture

SUPPORTED_DIMS = (2, 3)
_FREE = np.iinfo(np.int64).max


def unit_ball_volume(k: int) -> float:
    """Volume of the unit ball in k dimensions, pi^(k/2) / Gamma(k/2 + 1).

    With k = d - 1 it is the integral over the unit sphere of Theta(g.sigma)(g.sigma)/|g|,
    the factor that turns chi_ij sigma_ij^(d-1) |g| into the collision rate of Eq. 3.2
    (pi for spheres: the review's 4 pi sigma^2 <Theta |g.sigma|> = pi sigma^2 |g|).
    """
    return math.pi ** (k / 2) / math.gamma(k / 2 + 1)


def collision_update(
    v1: np.ndarray, v2: np.ndarray, sigma: np.ndarray, alpha, mu12
) -> tuple[np.ndarray, np.ndarray]:
    """Post-collisional velocities of a direct collision, Eq. 2.4.

    v1' = v1 - mu_21 (1 + alpha_12)(sigma.g12) sigma,
    v2' = v2 + mu_12 (1 + alpha_12)(sigma.g12) sigma,
    with g12 = v1 - v2 and mu_12 = m_1 / (m_1 + m_2) (so mu_21 = 1 - mu_12). Arrays have shape
    (..., d); alpha and mu12 broadcast against the leading axes.
    """
    g = v1 - v2
    impulse = ((1.0 + alpha) * np.einsum("...i,...i->...", sigma, g))[..., None] * sigma
    mu12 = np.asarray(mu12)[..., None]
    return v1 - (1.0 - mu12) * impulse, v2 + mu12 * impulse


def energy_change(g: np.ndarray, sigma: np.ndarray, alpha, m_red) -> np.ndarray:
    """Kinetic-energy change of a collision, Eq. 2.4.2: -(m_ij/2)(sigma.g12)^2 (1 - alpha_ij^2)."""
    sg = np.einsum("...i,...i->...", sigma, g)
    return -0.5 * m_red * sg * sg * (1.0 - alpha * alpha)


def impact_directions(g_hat: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Unit vectors sigma drawn with density proportional to Theta(g.sigma)(g.sigma), Eq. 3.2.

    g_hat: (k, d) unit relative velocities, d = 2 or 3. For spheres sigma = (g_hat - w)/|g_hat - w|
    with w uniform on the sphere (then (sigma.g_hat)^2 is uniform on [0, 1], the hard-sphere law);
    for disks sigma = sqrt(1 - s^2) g_hat + s g_hat_perp with s uniform on [-1, 1].
    """
    k, d = g_hat.shape
    if d == 3:
        c = rng.uniform(-1.0, 1.0, k)
        phi = rng.uniform(0.0, 2.0 * math.pi, k)
        r = np.sqrt(1.0 - c * c)
        sigma = g_hat - np.stack((r * np.cos(phi), r * np.sin(phi), c), axis=1)
        return sigma / np.sqrt(np.einsum("ij,ij->i", sigma, sigma))[:, None]
    if d == 2:
        s = rng.uniform(-1.0, 1.0, k)
        c = np.sqrt(1.0 - s * s)
        gx, gy = g_hat[:, 0], g_hat[:, 1]
        return np.stack((c * gx - s * gy, c * gy + s * gx), axis=1)
    raise ValueError(f"d must be one of {SUPPORTED_DIMS} for the DSMC, got {d}")


def distinct_indices(
    rng: np.random.Generator, lo: int, n: int, k: int, mark: np.ndarray
) -> np.ndarray:
    """k distinct indices drawn uniformly from [lo, lo + n), in uniformly random order.

    Sequential sampling without replacement done in bulk: i.i.d. draws, keeping the first
    occurrence of each value (np.minimum.at gives the first position of every drawn value).
    ``mark`` is a work array over all particles, filled with _FREE on entry and on return.
    Dense requests (k > n/4) use a permutation instead.
    """
    if k == 0:
        return np.empty(0, dtype=np.int64)
    if k > n // 4:
        return lo + rng.permutation(n)[:k]
    out = np.empty(0, dtype=np.int64)
    while out.size < k:
        need = k - out.size
        free = n - out.size
        m = int(math.ceil(-free * math.log1p(-need / free) * 1.05)) + 16
        draws = lo + rng.integers(0, n, m)
        pos = np.arange(m, dtype=np.int64)
        np.minimum.at(mark, draws, pos)
        out = np.concatenate((out, draws[mark[draws] == pos][:need]))
        mark[draws] = _FREE
        if out.size < k:  # rare top-up round: taken values (-1) are never first occurrences
            mark[out] = -1
    mark[out] = _FREE
    return out


@dataclass(frozen=True)
class PairTypes:
    """Per unordered species pair t = (i, j), i <= j, the constants of the collision stage.

    weight = chi_ij sigma_ij^(d-1) (so omega_kl = weight |g_kl|, the Enskog rate of Eq. 3.1 up to
    the common factor unit_ball_volume(d-1) n / N); rate = P_ij unit_ball_volume(d-1) / N with
    P_ij = N_i N_j (i != j) or N_i^2 / 2 (i = j): the expected number of candidates of type t per
    unit time and per unit omega_max is rate * omega_max (number density n = 1).
    """

    i: np.ndarray
    j: np.ndarray
    weight: np.ndarray
    rate: np.ndarray
    alpha: np.ndarray
    mu_ij: np.ndarray
    m_red: np.ndarray

    @classmethod
    def build(cls, mixture: Mixture, counts: np.ndarray) -> PairTypes:
        """Tabulate the s(s+1)/2 pair types of a non-batched mixture with species counts N_i."""
        s, d = mixture.s, mixture.d
        ii, jj = np.triu_indices(s)
        n_i, n_j = counts[ii].astype(float), counts[jj].astype(float)
        pairs = np.where(ii == jj, 0.5 * n_i * n_i, n_i * n_j)
        m = mixture.masses
        return cls(
            i=ii,
            j=jj,
            weight=(mixture.chi * mixture.sigma_ij ** (d - 1))[ii, jj],
            rate=pairs * unit_ball_volume(d - 1) / counts.sum(),
            alpha=mixture.alpha[ii, jj].astype(float),
            mu_ij=mixture.mu[ii, jj],
            m_red=(m[ii] * m[jj] / (m[ii] + m[jj])),
        )


def substep(
    u: np.ndarray,
    offsets: np.ndarray,
    counts: np.ndarray,
    types: PairTypes,
    omega_max: np.ndarray,
    carry: np.ndarray,
    dtau: float,
    rng: np.random.Generator,
    mark: np.ndarray,
) -> tuple[int, float]:
    """One DSMC collision sub-step of length dtau; updates u, omega_max and carry in place.

    The number of candidates of type t is rate_t omega_max_t dtau, rounded with the remainder
    carried to the next sub-step (Bird's no-time-counter bookkeeping). Each candidate is
    accepted with probability omega_kl / omega_max_t; when omega_kl exceeds omega_max_t the
    majorant is raised to it (review Sec. 4.1). Accepted pairs collide by Eq. 2.4.
    Returns (number of collisions, total energy change of Eq. 2.4.2).
    """
    expected = types.rate * omega_max * dtau + carry
    if not np.all(expected <= np.minimum(counts[types.i], counts[types.j])):  # also NaN
        raise ValueError("dtau too long: a sub-step would need more candidates than particles")
    m_t = np.floor(expected).astype(np.int64)
    carry[:] = expected - m_t
    s = counts.size
    need = np.zeros(s, dtype=np.int64)
    np.add.at(need, types.i, m_t)
    np.add.at(need, types.j, m_t)
    if np.any(need > counts):
        raise ValueError("dtau too long: a sub-step would need more candidates than particles")
    pools = [distinct_indices(rng, int(offsets[i]), int(counts[i]), int(need[i]), mark)
             for i in range(s)]
    used = np.zeros(s, dtype=np.int64)
    first, second = [], []
    for t in np.flatnonzero(m_t):
        i, j, m = types.i[t], types.j[t], m_t[t]
        first.append(pools[i][used[i]:used[i] + m])
        used[i] += m
        second.append(pools[j][used[j]:used[j] + m])
        used[j] += m
    if not first:
        return 0, 0.0
    a = np.concatenate(first)
    b = np.concatenate(second)
    tt = np.repeat(np.arange(m_t.size), m_t)
    va = np.take(u, a, axis=0)
    vb = np.take(u, b, axis=0)
    g = va - vb
    w = types.weight[tt] * np.sqrt(np.einsum("ij,ij->i", g, g))
    w_max = omega_max[tt]
    exceed = w > w_max
    if exceed.any():
        np.maximum.at(omega_max, tt[exceed], w[exceed])
    acc = np.flatnonzero(w > rng.random(w.size) * w_max)
    if acc.size == 0:
        return 0, 0.0
    tt, g = tt[acc], g[acc]
    sigma = impact_directions(g * (types.weight[tt] / w[acc])[:, None], rng)
    alpha = types.alpha[tt]
    v1, v2 = collision_update(va[acc], vb[acc], sigma, alpha, types.mu_ij[tt])
    flat = u.reshape(-1)
    d = u.shape[1]
    cols = np.arange(d)
    flat[(d * a[acc])[:, None] + cols] = v1
    flat[(d * b[acc])[:, None] + cols] = v2
    return acc.size, float(np.sum(energy_change(g, sigma, alpha, types.m_red[tt])))
