"""Optional numba backend: the same disjoint-pair sub-step as collide.substep, compiled.

One call runs all sub-steps up to the next sample, so the per-sub-step cost is a few
nanoseconds instead of the ~40 NumPy calls of the vectorised path. Random numbers come from a
xoshiro256** generator (Blackman-Vigna) whose 4-word state is part of the replica state and the
checkpoint; it is seeded from the replica's NumPy generator. The Markov process is the one of
collide.substep (same candidate counts, same disjointness, same acceptance and Eq. 2.4), but the
random stream differs, so the numbers depend on the backend (recorded in the run config).
"""

from __future__ import annotations

import math

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover - exercised when numba is absent
    numba = None

AVAILABLE = numba is not None


def seed_state(rng: np.random.Generator) -> np.ndarray:
    """A non-zero xoshiro256** state (4 uint64) drawn from a NumPy generator."""
    while True:
        state = rng.integers(0, 2**64, size=4, dtype=np.uint64)
        if state.any():
            return state


if AVAILABLE:
    _jit = numba.njit(cache=True, nogil=True)
    _inline = numba.njit(cache=True, nogil=True, inline="always")

    @_inline
    def _rotl(x, k):
        return (x << np.uint64(k)) | (x >> np.uint64(64 - k))

    @_inline
    def _uniform(s):
        """Uniform double in [0, 1) from xoshiro256** (53 high bits)."""
        result = _rotl(s[1] * np.uint64(5), 7) * np.uint64(9)
        t = s[1] << np.uint64(17)
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 45)
        return (result >> np.uint64(11)) * (1.0 / 9007199254740992.0)

    @_inline
    def _draw_free(s, lo, n, mark, stamp):
        while True:
            k = lo + int(_uniform(s) * n)
            if mark[k] != stamp:
                mark[k] = stamp
                return k

    @_jit
    def advance(u, offsets, counts, ti, tj, weight, rate, alpha, mu_ij, m_red,
                omega_max, carry, dtau, target, collisions, mark, state, nu_factor, lam):
        """Sub-steps of collide.substep until `collisions` >= target (or the majorant moved).

        Returns (collisions, physical time elapsed, integral of nu dtau)."""
        n, d = u.shape
        ntypes = ti.size
        scale = 2.0 / (n * d)
        temp = 1.0
        nu_dt = 0.0
        elapsed = 0.0
        mark[:] = 0
        stamp = 0
        m_t = np.empty(ntypes, dtype=np.int64)
        new_max = omega_max.copy()
        g = np.empty(d)
        sig = np.empty(d)
        while collisions < target:
            stamp += 1
            for t in range(ntypes):
                expected = rate[t] * omega_max[t] * dtau + carry[t]
                m_t[t] = int(math.floor(expected))
                carry[t] = expected - m_t[t]
            de = 0.0
            for t in range(ntypes):
                lo_i, n_i = offsets[ti[t]], counts[ti[t]]
                lo_j, n_j = offsets[tj[t]], counts[tj[t]]
                for _ in range(m_t[t]):
                    a = _draw_free(state, lo_i, n_i, mark, stamp)
                    b = _draw_free(state, lo_j, n_j, mark, stamp)
                    g2 = 0.0
                    for c in range(d):
                        g[c] = u[a, c] - u[b, c]
                        g2 += g[c] * g[c]
                    gn = math.sqrt(g2)
                    w = weight[t] * gn
                    if w > new_max[t]:
                        new_max[t] = w
                    if not w > _uniform(state) * omega_max[t]:
                        continue
                    # impact direction with density ~ Theta(g.sigma)(g.sigma) (collide.py)
                    if d == 3:
                        cz = 2.0 * _uniform(state) - 1.0
                        phi = 2.0 * math.pi * _uniform(state)
                        r = math.sqrt(1.0 - cz * cz)
                        sig[0] = g[0] / gn - r * math.cos(phi)
                        sig[1] = g[1] / gn - r * math.sin(phi)
                        sig[2] = g[2] / gn - cz
                        norm = math.sqrt(sig[0] * sig[0] + sig[1] * sig[1] + sig[2] * sig[2])
                        for c in range(3):
                            sig[c] /= norm
                    else:
                        sn = 2.0 * _uniform(state) - 1.0
                        cs = math.sqrt(1.0 - sn * sn)
                        sig[0] = (cs * g[0] - sn * g[1]) / gn
                        sig[1] = (cs * g[1] + sn * g[0]) / gn
                    sg = 0.0
                    for c in range(d):
                        sg += sig[c] * g[c]
                    imp = (1.0 + alpha[t]) * sg  # Eq. 2.4
                    for c in range(d):
                        u[a, c] -= (1.0 - mu_ij[t]) * imp * sig[c]
                        u[b, c] += mu_ij[t] * imp * sig[c]
                    de -= 0.5 * m_red[t] * sg * sg * (1.0 - alpha[t] * alpha[t])  # Eq. 2.4.2
                    collisions += 1
            for t in range(ntypes):
                omega_max[t] = new_max[t]
            new_temp = temp + scale * de
            nu_dt += dtau * nu_factor * 0.5 * (math.sqrt(temp) + math.sqrt(max(new_temp, 0.0)))
            temp = new_temp
            elapsed += dtau / lam
        return collisions, elapsed, nu_dt
