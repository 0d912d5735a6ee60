"""Species sums of the generated pair kernels: the collision integrals of a mixture.

Every kernel in granmix_sym.generated is a function of one colliding pair (i, j),
f(theta_i, theta_j, mu_ji, alpha_ij, d). Here the pair arrays are built with shape (..., s, s)
and summed over partners with the weights of the reduced units of Eq. 3.13,

    w_ij = x_j chi_ij (sigma_ij / sigma_bar)^(d-1),

so that any number of species s works without re-deriving anything. All frequencies are in
units of nu = n sigma_bar^(d-1) v_th, v_th = sqrt(2T/m_bar) (Eq. 3.13).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from granmix_sym.config import RuntimeConfig
from granmix_sym.generated import Lambda as _Lambda
from granmix_sym.generated import omega as _omega
from granmix_sym.generated import xi as _xi
from granmix_sym.generated import zeta0 as _zeta0
from granmix_sym.generated import zeta1 as _zeta1
from granmix_sym.kernels import evaluate
from granmix_sym.mixture import Mixture


@dataclass(frozen=True)
class PairArgs:
    """Pair-kernel arguments broadcast to (..., s, s), and the partner weights w_ij."""

    theta_i: np.ndarray
    theta_j: np.ndarray
    mu_ji: np.ndarray
    alpha: np.ndarray
    d: int
    weight: np.ndarray

    def args(self) -> tuple:
        """Positional arguments of every pair kernel."""
        return (self.theta_i, self.theta_j, self.mu_ji, self.alpha, self.d)


def pair_args(mixture: Mixture, theta: np.ndarray) -> PairArgs:
    """Pair arguments for Maxwellian parameters theta (..., s) (Eq. 3.15)."""
    d = mixture.d
    sigma_ratio = mixture.sigma_ij / mixture.sigma_bar[..., None, None]
    weight = mixture.fractions[..., None, :] * mixture.chi * sigma_ratio ** (d - 1)
    return PairArgs(
        theta_i=theta[..., :, None],
        theta_j=theta[..., None, :],
        mu_ji=np.swapaxes(mixture.mu, -1, -2),
        alpha=mixture.alpha,
        d=d,
        weight=weight,
    )


def _diag(values: np.ndarray) -> np.ndarray:
    """(..., s) -> (..., s, s) diagonal matrices."""
    s = values.shape[-1]
    return values[..., :, None] * np.eye(s)


def _sonine_matrix(p: PairArgs, self_: np.ndarray, partner: np.ndarray) -> np.ndarray:
    """delta_ij sum_k w_ik self_ik + w_ij partner_ij: coefficient of a2^(j) in species i."""
    return _diag(np.sum(p.weight * self_, axis=-1)) + p.weight * partner


@dataclass(frozen=True)
class CollisionIntegrals:
    """Reduced collision integrals of a mixture at temperature ratios gamma.

    zeta0   (..., s)    zeta_i^(0), Eq. 3.18
    zeta1   (..., s, s) zeta1[i, j] = zeta_ij^(1), coefficient of a2^(j) in zeta_i*, Eq. 3.17
    Lambda0 (..., s)    Lambda_i^(0), Eq. 3.20
    Lambda1 (..., s, s) Lambda1[i, j] = Lambda_ij^(1), coefficient of a2^(j) in Lambda_i
    omega   (..., s, s) omega[i, j] = omega_ij*, coefficient of varpi_j* in the W_i moment of
                        Eq. 7.3 (Eqs. 7.21-7.22 for s = 2: omega[0, 0] = omega_11*,
                        omega[0, 1] = omega_12*); see derivations/omega.py
    xi      (..., s)    xi_i*, coefficient of varpi_i* in zeta^(1,1) (Eqs. 7.20, 7.26)
    """

    zeta0: np.ndarray
    zeta1: np.ndarray
    Lambda0: np.ndarray
    Lambda1: np.ndarray
    omega: np.ndarray
    xi: np.ndarray


def collision_integrals(mixture: Mixture, gamma, *,
                        config: RuntimeConfig | None = None) -> CollisionIntegrals:
    """All Maxwellian and first-Sonine collision integrals at temperature ratios gamma_i = T_i/T.

    gamma has shape (..., s), > 0, with sum_i x_i gamma_i = 1 (Eq. 2.9). chi_ij is included
    as in Eqs. 3.13 and 3.19; frequencies are in units of nu = n sigma_bar^(d-1) v_th.
    config: the runtime configuration (granmix_sym.config; None: the default).
    """
    g = mixture.check_gamma(gamma)
    p = pair_args(mixture, mixture.theta(g))
    z0 = evaluate(_zeta0, *p.args(), config=config)
    z1 = evaluate(_zeta1, *p.args(), config=config)
    lam = evaluate(_Lambda, *p.args(), config=config)
    om = evaluate(_omega, *p.args(), config=config)
    xi = evaluate(_xi, *p.args(), config=config)
    ratio = g[..., :, None] / g[..., None, :]
    return CollisionIntegrals(
        zeta0=np.sum(p.weight * z0["zeta0_pair"], axis=-1),
        zeta1=_sonine_matrix(p, z1["zeta1_self"], z1["zeta1_partner"]),
        Lambda0=np.sum(p.weight * lam["Lambda0_pair"], axis=-1),
        Lambda1=_sonine_matrix(p, lam["Lambda1_self"], lam["Lambda1_partner"]),
        omega=_sonine_matrix(p, om["omega_self"], ratio * om["omega_partner"]),
        xi=mixture.fractions * np.sum(p.weight * xi["xi_pair"], axis=-1),
    )
