"""Closed-form limits of the HCS (review Sec. 3.3, Eqs. 3.26-3.33) and the Brownian transition.

Brownian limit (heavy tracer 1, m_2/m_1 -> 0, T_1/T_2 finite), in the Sonine theory of
Eq. 3.17: the tracer's cooling rate tends to

  zeta_1 = (1 + alpha_12) gamma_e [1 - (1 + alpha_12) r / 2 - a2 (2 + 3 (1 + alpha_12) r) / 16],

r = T_2/T_1, gamma_e of Eq. 3.30 and a2 the host's second Sonine coefficient. For a2 = 0 this
is Eq. 3.29; the a2 term is the Brownian limit of the partner kernel zeta_12^(1) (the tracer's
own a2 drops out), of the same order as the a2 that Eq. 3.32 keeps in zeta_2 (docs/errata.md).
zeta_1 = zeta_2 gives Eq. 3.31 (generalised by the a2 term). The ratio stays finite only while
xi = zeta_2 / ((1 + alpha_12) gamma_e) < 1 - a2/8; beyond, T_1/T_2 grows with m_1/m_2 without
bound (the nonequilibrium phase transition after Eq. 3.33). With several host species,
(1 + alpha_12) gamma_e (1 - a2/8) becomes sum_j (1 + alpha_1j) gamma_e,1j (1 - a2_j/8).
"""

from __future__ import annotations

import math

import numpy as np

from granmix_sym.hcs.approximation import MAXWELLIAN, SONINE_3_21, check_approximation
from granmix_sym.hcs.problem import Problem, cross_pairs


def a2_monocomponent(alpha, d: int, approximation: str) -> np.ndarray:
    """a2 of mechanically equivalent species: Eq. 3.26 ("sonine-3.21"), Eq. 3.27
    ("sonine-3.24"), 0 ("maxwellian")."""
    check_approximation(approximation)
    a = np.asarray(alpha, dtype=float)
    if approximation == MAXWELLIAN:
        return np.zeros_like(a)
    num = 16.0 * (1.0 - a) * (1.0 - 2.0 * a**2)
    if approximation == SONINE_3_21:
        return num / (9.0 + 24.0 * d - (41.0 - 8.0 * d) * a + 30.0 * (1.0 - a) * a**2)
    return num / (25.0 + 24.0 * d - (57.0 - 8.0 * d) * a - 2.0 * (1.0 - a) * a**2)


def tracer_ratio_elastic_host(alpha_12, mass_ratio_21) -> np.ndarray:
    """T_1/T_2 of a tracer 1 in an elastic host 2 (alpha_22 = 1), Eq. 3.28; mass_ratio_21 =
    m_2/m_1."""
    a = np.asarray(alpha_12, dtype=float)
    return (1.0 + a) / (2.0 + (1.0 - a) * np.asarray(mass_ratio_21, dtype=float))


def brownian_ratio(alpha_12, xi, a2_host=0.0) -> np.ndarray:
    """T_1/T_2 of a Brownian tracer, Eq. 3.31 with the host-a2 term of the module docstring;
    xi = zeta_2 / ((1 + alpha_12) gamma_e). Meaningful only for xi < 1 - a2_host / 8."""
    a, a2 = np.asarray(alpha_12, dtype=float), np.asarray(a2_host, dtype=float)
    return (1.0 + a) * (0.5 + 3.0 * a2 / 16.0) / (1.0 - a2 / 8.0 - np.asarray(xi, dtype=float))


def brownian_prefactor(d: int) -> float:
    """4 pi^((d-1)/2) / (d Gamma(d/2)), the prefactor of Eqs. 3.18 and 3.30."""
    return 4.0 * math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))


def divergent_tracers(problem: Problem, theta: np.ndarray, zeta: np.ndarray,
                      a2: np.ndarray) -> np.ndarray:
    """Per mixture (n,), whether a heavy tracer i (x_i = 0, m_i > m_j for all j != i) has
    zeta* >= sum_j (1 + alpha_ij) gamma_e,ij (1 - a2_j/8): its Brownian-limit temperature ratio
    diverges. theta (s, n), zeta (n,) and a2 (s, n) are those of the normalised solution;
    gamma_e,ij / nu = 4 pi^((d-1)/2)/(d Gamma(d/2)) w_ij (m_j/m_i) theta_j^(-1/2) (Eq. 3.30)."""
    s, n = problem.s, problem.n
    i, j = cross_pairs(s)
    mi, mj = problem.mass[i], problem.mass[j]
    # (1 + alpha_ij) = q_ij / mu_ji, mu_ji = m_j / (m_i + m_j)
    rate = (brownian_prefactor(problem.d) * problem.w * problem.q * (1.0 + mj / mi)
            / np.sqrt(theta[j]) * (1.0 - a2[j] / 8.0))
    limit = rate.reshape(s, s - 1, n).sum(axis=1)
    heaviest = np.all((mi > mj).reshape(s, s - 1, n), axis=1)
    tracer = (problem.x == 0.0) & heaviest
    return np.any(tracer & (zeta >= limit), axis=0)
