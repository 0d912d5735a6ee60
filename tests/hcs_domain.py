"""Random mixtures from the documented HCS stress domain (docs/hcs.md, "Accuracy and speed"),
and an independent check of an HCS solution through the foundation's collision integrals.

Domain: masses log-uniform with ratios up to 1e6, diameters with ratios up to 1e3, Dirichlet
mole fractions (a tenth of the mixtures with one species at x from 1e-12 to 1e-3), alpha_ij
uniform in [0, 1] per pair (a third of the mixtures with one alpha for all pairs), phi uniform
up to 0.45 (d = 3) or 0.6 (d = 2), dilute for d > 3.
"""

from __future__ import annotations

import numpy as np

from granmix_sym import Mixture
from granmix_sym.integrals import collision_integrals

PHI_MAX = {2: 0.6, 3: 0.45}
ISSUE_14 = Mixture((1.0743624104274496, 768.5590691982899, 37.53409824740697),
                   (1.6428028820255793, 0.0755852167953171, 0.04850702373730152),
                   (0.290392288205052, 0.08252468860763919, 0.6270830231873088),
                   0.9, 0.2491644829623152)
"""Issue 14's ternary (Maxwellian): no progress in a batch and with the numba backend."""


def random_mixtures(n: int, s: int, d: int, seed: int) -> Mixture:
    """n random s-species mixtures of the domain in d dimensions (batch shape (n,))."""
    rng = np.random.default_rng([seed, s, d])
    masses = 10 ** rng.uniform(-3, 3, (n, s))
    diameters = 10 ** rng.uniform(-1.5, 1.5, (n, s))
    x = rng.dirichlet(np.ones(s), n)
    dilute = rng.random(n) < 0.1
    x[dilute, 0] = 10 ** rng.uniform(-12, -3, dilute.sum())
    x /= np.sum(x, axis=1, keepdims=True)
    upper = np.triu(rng.uniform(0, 1, (n, s, s)))
    alpha = upper + np.swapaxes(np.triu(upper, 1), 1, 2)
    scalar = rng.random(n) < 1 / 3
    alpha[scalar] = rng.uniform(0, 1, (scalar.sum(), 1, 1))
    phi = rng.uniform(0, PHI_MAX.get(d, 0.0), n)
    return Mixture(masses, diameters, x, alpha, phi, d)


def element(mixture: Mixture, k: int) -> Mixture:
    """Batch element k of a (n,)-batched mixture, unbatched."""
    return Mixture(mixture.masses[k], mixture.diameters[k], mixture.fractions[k],
                   mixture.alpha[k], mixture.phi[k], mixture.d)


def independent_residual(mixture: Mixture, result) -> np.ndarray:
    """max_i |zeta_i* - zeta*| / max(|zeta*|, max_i |zeta_i^(0)|) per element, with zeta_i* =
    zeta_i^(0) + sum_j zeta_ij^(1) a2_j from collision_integrals (not the solver's kernels)."""
    ci = collision_integrals(mixture, result.gamma)
    zeta_i = ci.zeta0 + np.einsum("...ij,...j->...i", ci.zeta1, result.a2)
    scale = np.maximum(np.abs(result.zeta), np.max(np.abs(ci.zeta0), axis=-1))
    return np.max(np.abs(zeta_i - result.zeta[..., None]), axis=-1) / scale
