"""Pair correlation function at contact, chi_ij, for hard spheres (d = 3) and disks (d = 2).

Index convention: the last two axes of every returned array are the species pair (i, j);
leading axes are batch axes. chi is dimensionless.
"""

from __future__ import annotations

import numpy as np

# Densest packings: beyond these no configuration of hard spheres/disks exists, so chi of
# Eqs. 3.25 / 7.25 is meaningless (it stays finite up to phi -> 1, which would hide the error).
PHI_MAX = {2: np.pi / (2.0 * np.sqrt(3.0)), 3: np.pi / (3.0 * np.sqrt(2.0))}


def sigma_pair(diameters: np.ndarray) -> np.ndarray:
    """sigma_ij = (sigma_i + sigma_j)/2 (after Eq. 2.2), shape (..., s, s)."""
    sig = np.asarray(diameters, dtype=float)
    return 0.5 * (sig[..., :, None] + sig[..., None, :])


def moment(fractions: np.ndarray, diameters: np.ndarray, ell: int) -> np.ndarray:
    """M_ell = sum_i x_i sigma_i^ell (after Eq. 3.25), shape (...)."""
    return np.sum(fractions * diameters**ell, axis=-1)


def chi_hard_spheres(phi, fractions, diameters) -> np.ndarray:
    """chi_ij of Eq. 3.25 (d = 3; Boublik-Grundke-Henderson-Lee-Levesque form).

    phi is the solid volume fraction sum_i n_i pi sigma_i^3 / 6, shape (...);
    fractions and diameters have shape (..., s). Returns (..., s, s).
    """
    phi = np.asarray(phi, dtype=float)[..., None, None]
    sig = np.asarray(diameters, dtype=float)
    m2 = moment(fractions, sig, 2)[..., None, None]
    m3 = moment(fractions, sig, 3)[..., None, None]
    xi = sig[..., :, None] * sig[..., None, :] * m2 / (sigma_pair(sig) * m3)
    one_m = 1.0 - phi
    return 1.0 / one_m + 1.5 * phi / one_m**2 * xi + 0.5 * phi**2 / one_m**3 * xi**2


def chi_hard_disks(phi, fractions, diameters) -> np.ndarray:
    """chi_ij of Eq. 7.25 (d = 2, Jenkins-Mancini form).

    phi is the area fraction sum_i n_i pi sigma_i^2 / 4, shape (...);
    fractions and diameters have shape (..., s). Returns (..., s, s).
    """
    phi = np.asarray(phi, dtype=float)[..., None, None]
    sig = np.asarray(diameters, dtype=float)
    m1 = moment(fractions, sig, 1)[..., None, None]
    m2 = moment(fractions, sig, 2)[..., None, None]
    xi = sig[..., :, None] * sig[..., None, :] * m1 / (sigma_pair(sig) * m2)
    one_m = 1.0 - phi
    return 1.0 / one_m + 9.0 / 16.0 * phi / one_m**2 * xi


def chi(phi, fractions, diameters, d: int) -> np.ndarray:
    """chi_ij for dimension d: Eq. 3.25 (d = 3), Eq. 7.25 (d = 2), 1 for a dilute gas (phi = 0)."""
    phi = np.asarray(phi, dtype=float)
    sig = np.asarray(diameters, dtype=float)
    shape = np.broadcast_shapes(phi.shape + (1, 1), sig.shape[:-1] + (sig.shape[-1],) * 2)
    if d == 3:
        out = chi_hard_spheres(phi, fractions, sig)
    elif d == 2:
        out = chi_hard_disks(phi, fractions, sig)
    else:
        if np.any(phi != 0.0):
            raise ValueError(f"phi must be 0 for d={d}: chi_ij is only known for d = 2 and 3")
        return np.ones(shape)
    # chi = 1 exactly at phi = 0 (the formulas give it, this guards rounding in xi)
    return np.where(phi[..., None, None] == 0.0, 1.0, np.broadcast_to(out, shape))
