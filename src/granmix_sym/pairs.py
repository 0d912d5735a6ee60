"""The pair table: every per-pair constant of a mixture at given temperature ratios, built once.

The HCS solver, the transport solvers and the collision integrals read the same table. Its
layout is explicit: species fields have shape (..., s), pair fields (..., s, s) with
[..., i, j] the pair (i, j), and leading axes are batch axes. Pair fields are contiguous arrays
of the full batch shape, so the chunked kernel evaluation never copies them.

Pair weights of the reduced units (Eq. 3.13, frequencies in nu = n sigma_bar^(d-1) v_th):

    c_ij   = chi_ij (sigma_ij / sigma_bar)^(d-1)      (collision frequency factor)
    w_ij   = x_j c_ij                                   (the partner sums of Eqs. 3.17-3.20)
    c_d    = chi_ij (sigma_ij / sigma_bar)^d            (collisional transfer, Eq. 7.17)
    c_d1   = chi_ij (sigma_ij / sigma_bar)^(d+1)

Which pair kernels are summed with which weight is declared by each derivation (its
``SpeciesSum`` list) and emitted as the ``assemble`` function of its generated module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from granmix_sym.mixture import Mixture

KERNEL_INPUTS = ("theta_i", "theta_j", "mu_ji", "alpha_ij", "d")
"""The positional arguments of every foundation pair kernel, in order (symbolic/symbols.py)."""


@dataclass(frozen=True)
class PairTable:
    """A batch of mixtures at temperature ratios gamma (fields documented in the module).

    Species fields (..., s): x, gamma, theta (theta_i = m_i / (m_bar gamma_i), Eq. 3.15).
    Pair fields (..., s, s): theta_i, theta_j, mu_ji (= m_j / (m_i + m_j)), alpha_ij,
    sigma_ratio (sigma_ij / sigma_bar), chi, c, w, c_d, c_d1, gamma_ratio (gamma_i / gamma_j).
    Batch fields (...): density (n sigma_bar^d). d: the dimension.
    """

    d: int
    x: np.ndarray
    gamma: np.ndarray
    theta: np.ndarray
    theta_i: np.ndarray
    theta_j: np.ndarray
    mu_ji: np.ndarray
    alpha_ij: np.ndarray
    sigma_ratio: np.ndarray
    chi: np.ndarray
    c: np.ndarray
    w: np.ndarray
    c_d: np.ndarray
    c_d1: np.ndarray
    gamma_ratio: np.ndarray
    density: np.ndarray

    @property
    def s(self) -> int:
        """Number of species."""
        return self.x.shape[-1]

    def kernel_args(self) -> tuple:
        """(theta_i, theta_j, mu_ji, alpha_ij, d): the arguments of every foundation kernel."""
        return tuple(getattr(self, name) for name in KERNEL_INPUTS)


def pair_table(mixture: Mixture, gamma: np.ndarray) -> PairTable:
    """The pair table of ``mixture`` at temperature ratios gamma (..., s) (Eqs. 3.13, 3.15).

    gamma must be valid (``Mixture.check_gamma``, or the solver's own iterate).
    """
    gamma = np.asarray(gamma, dtype=float)
    m = mixture.masses
    theta = m / (mixture.m_bar[..., None] * gamma)
    shape = np.broadcast_shapes(mixture.alpha.shape, theta.shape[:-1] + theta.shape[-1:] * 2)

    def full(value: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(np.broadcast_to(value, shape), dtype=float)

    x = np.broadcast_to(mixture.fractions, theta.shape)
    ratio = full(mixture.sigma_ij / mixture.sigma_bar[..., None, None])
    chi = full(mixture.chi)
    c = chi * ratio ** (mixture.d - 1)
    c_d = c * ratio
    return PairTable(
        d=mixture.d,
        x=x,
        gamma=np.broadcast_to(gamma, theta.shape),
        theta=theta,
        theta_i=full(theta[..., :, None]),
        theta_j=full(theta[..., None, :]),
        mu_ji=full(m[..., None, :] / (m[..., :, None] + m[..., None, :])),
        alpha_ij=full(mixture.alpha),
        sigma_ratio=ratio,
        chi=chi,
        c=c,
        w=x[..., None, :] * c,
        c_d=c_d,
        c_d1=c_d * ratio,
        gamma_ratio=full(gamma[..., :, None] / gamma[..., None, :]),
        density=np.broadcast_to(mixture.number_density_sigma_d(), theta.shape[:-1]),
    )
