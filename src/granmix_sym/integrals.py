"""The collision integrals of a mixture: the generated species sums of the pair kernels.

Every kernel in granmix_sym.generated is a function of one colliding pair (i, j),
f(theta_i, theta_j, mu_ji, alpha_ij, d), and its derivation declares how it is summed over
partners (its ``sums``, emitted as the generated ``assemble``), with the weights of the reduced
units of Eq. 3.13 from the pair table (granmix_sym.pairs), so that any number of species s
works without re-deriving anything. All frequencies are in units of
nu = n sigma_bar^(d-1) v_th, v_th = sqrt(2T/m_bar) (Eq. 3.13).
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
from granmix_sym.pairs import PairTable, pair_table

THETA_RANGE = (1e-50, 1e50)
"""Allowed theta_i = m_i/(m_bar gamma_i) of collision_integrals: inside it every integral is
finite for d <= D_MAX (tests/test_bad_input.py); outside, Lambda_i ~ theta_i^(-5/2) and its
Sonine parts overflow (NaN from theta ~ 1e-100 or 1e110 on)."""


def species_sums(module, table: PairTable, config: RuntimeConfig | None = None,
                 **kwargs) -> dict[str, np.ndarray]:
    """The species sums a generated module declares (its ``assemble``), at the pair table,
    with its kernels evaluated as ``config`` says (None: the default)."""
    return module.assemble(table, evaluate(module, *table.kernel_args(), config=config),
                           **kwargs)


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

    gamma has shape (..., s), > 0, with sum_i x_i gamma_i = 1 (Eq. 2.9), and theta_i =
    m_i/(m_bar gamma_i) in THETA_RANGE (else ValueError naming gamma). chi_ij is included
    as in Eqs. 3.13 and 3.19; frequencies are in units of nu = n sigma_bar^(d-1) v_th
    (Eqs. 3.17-3.20, 7.20-7.22). config: the runtime configuration (granmix_sym.config;
    None: the default).
    """
    if not isinstance(mixture, Mixture):
        raise ValueError(f"mixture must be a granmix_sym.Mixture, got {type(mixture).__name__}")
    g = mixture.check_gamma(gamma)
    table = pair_table(mixture, g)
    theta = table.theta
    if not np.all((theta >= THETA_RANGE[0]) & (theta <= THETA_RANGE[1])):
        raise ValueError(
            f"gamma gives theta_i = m_i/(m_bar gamma_i) (Eq. 3.15) outside [{THETA_RANGE[0]:g}, "
            f"{THETA_RANGE[1]:g}], where the collision integrals (powers of theta up to "
            f"theta^-5) leave the floating-point range; got gamma = {g}, theta = {theta}")

    def sums(module) -> dict[str, np.ndarray]:
        return species_sums(module, table, config=config)

    lam = sums(_Lambda)
    return CollisionIntegrals(
        zeta0=sums(_zeta0)["zeta0"],
        zeta1=sums(_zeta1)["zeta1"],
        Lambda0=lam["Lambda0"],
        Lambda1=lam["Lambda1"],
        omega=sums(_omega)["omega"],
        xi=sums(_xi)["xi"],
    )
