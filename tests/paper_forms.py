"""The review's printed closed forms, transcribed literally (SymPy), for comparison tests.

Each function names its equation. Nothing here is used by the library.
"""

from __future__ import annotations

import sympy as sp

from granmix_sym.symbolic.symbols import alpha, d, mu, theta_i, theta_j

R0 = sp.pi ** ((d - 1) / 2) / sp.gamma(d / 2)


def zeta0_pair_eq_3_18() -> sp.Expr:
    """Eq. 3.18 per partner j, without x_j chi_ij (sigma_ij/sigma_bar)^(d-1)."""
    return (4 * R0 / d * mu * (1 + alpha) * sp.sqrt((theta_i + theta_j) / (theta_i * theta_j))
            * (1 - sp.Rational(1, 2) * mu * (1 + alpha) * (theta_i + theta_j) / theta_j))


def a2_eq_3_26(a: sp.Expr = alpha) -> sp.Expr:
    """Monocomponent a2 from the linear system 3.21 (Eq. 3.26)."""
    return 16 * (1 - a) * (1 - 2 * a**2) / (9 + 24 * d - (41 - 8 * d) * a + 30 * (1 - a) * a**2)


def a2_eq_3_27(a: sp.Expr = alpha) -> sp.Expr:
    """Monocomponent a2 from the linear system 3.24 (Eq. 3.27)."""
    return 16 * (1 - a) * (1 - 2 * a**2) / (25 + 24 * d - (57 - 8 * d) * a - 2 * (1 - a) * a**2)


def xi_eq_7_20(i, x, sigma, chi, m, th, al, gamma):
    """xi_i* of Eq. 7.20 for a binary (index i in {0, 1}); sigma_12 = sigma_bar for s = 2."""
    mbar = (m[0] + m[1]) / 2
    s12 = (sigma[0] + sigma[1]) / 2
    total = 0
    for j in range(2):
        sij = (sigma[i] + sigma[j]) / 2
        mij = m[i] * m[j] / (m[i] + m[j])
        total += (x[i] * x[j] * (sij / s12) ** (d - 1) * chi[i][j] * mij / mbar
                  * (1 - al[i][j] ** 2) * sp.sqrt(th[i] + th[j]) * th[i] ** sp.Rational(-3, 2)
                  * th[j] ** sp.Rational(-1, 2))
    return 3 * R0 / (d * gamma[i]) * total


def omega11_eq_7_21(x, sigma, chi, m, th, al, gamma):
    """omega_11* of Eq. 7.21 (binary)."""
    mu12, mu21 = m[0] / (m[0] + m[1]), m[1] / (m[0] + m[1])
    s12 = (sigma[0] + sigma[1]) / 2
    t1, t2 = th
    a11, a12 = al[0][0], al[0][1]
    brace = (3 * sp.sqrt(2) * x[0] * (sigma[0] / s12) ** (d - 1) * mu12 * chi[0][0]
             * t1 ** sp.Rational(-3, 2) * (1 - a11**2)
             - 2 * x[1] * mu12 * mu21 * chi[0][1] * (1 + a12) * (t1 + t2) ** sp.Rational(-1, 2)
             * t1 ** sp.Rational(-3, 2) * t2 ** sp.Rational(-1, 2)
             * (3 * mu21 * (1 + a12) * (t1 + t2) - 2 * (2 * t1 + 3 * t2)))
    return -R0 / (d * gamma[0]) * brace


def omega12_eq_7_22(x, sigma, chi, m, th, al, gamma):
    """omega_12* of Eq. 7.22 (binary)."""
    mu12, mu21 = m[0] / (m[0] + m[1]), m[1] / (m[0] + m[1])
    t1, t2 = th
    a12 = al[0][1]
    return (2 * R0 / (d * gamma[1]) * x[1] * mu12 * mu21 * chi[0][1] * (1 + a12)
            * (t1 + t2) ** sp.Rational(-1, 2) * t1 ** sp.Rational(-1, 2) * t2 ** sp.Rational(-3, 2)
            * (3 * mu21 * (1 + a12) * (t1 + t2) - 2 * t2))
