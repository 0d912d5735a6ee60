"""The derived pair kernels against the review's printed closed forms (symbolic, general d)."""

from __future__ import annotations

import random

import paper_forms as paper
import pytest
import sympy as sp

from granmix_sym.symbolic.polynomials import c2
from granmix_sym.symbolic.symbols import alpha, d, mu, theta_i, theta_j
from granmix_sym.symbolic.weak_form import collision_integral, weak_form


def at(expr, ti, tj, m, a):
    """A pair kernel evaluated for a given pair (substitution, still symbolic in d)."""
    return expr.subs({theta_i: ti, theta_j: tj, mu: m, alpha: a}, simultaneous=True)


def test_zeta0_is_eq_3_18_for_general_d(derivation):
    expr = derivation("zeta0").output("zeta0_pair").expr
    assert sp.simplify(expr - paper.zeta0_pair_eq_3_18()) == 0


def _monocomponent(derivation):
    """zeta0, zeta1, Lambda0, Lambda1 of one species (theta = 1, mu = 1/2)."""
    z0 = derivation("zeta0").output("zeta0_pair").expr
    z1 = derivation("zeta1")
    lam = derivation("Lambda")
    half = sp.Rational(1, 2)

    def one(e):
        return at(e, 1, 1, half, alpha)

    zeta0 = one(z0)
    zeta1 = one(z1.output("zeta1_self").expr) + one(z1.output("zeta1_partner").expr)
    lam0 = one(lam.output("Lambda0_pair").expr)
    lam1 = one(lam.output("Lambda1_self").expr) + one(lam.output("Lambda1_partner").expr)
    return zeta0, zeta1, lam0, lam1


def test_monocomponent_a2_from_eq_3_21_is_eq_3_26(derivation):
    zeta0, zeta1, lam0, lam1 = _monocomponent(derivation)
    k = d * (d + 2) / 2
    a2 = (-k * zeta0 - lam0) / (lam1 + k * (zeta0 + zeta1))
    assert sp.simplify(sp.gammasimp(a2 - paper.a2_eq_3_26())) == 0


def test_monocomponent_a2_from_eq_3_24_is_eq_3_27(derivation):
    zeta0, zeta1, lam0, lam1 = _monocomponent(derivation)
    k = d * (d + 2) / 2
    a2 = (-k * zeta0 - lam0) / (lam1 + k * zeta1 - lam0)
    assert sp.simplify(sp.gammasimp(a2 - paper.a2_eq_3_27())) == 0


def test_pair_energy_balance_eq_2_4_2():
    """m_i I_ij[c^2] + m_j I_ji[c^2] = -m_ij (1 - alpha^2) ∫...Theta (sigma.g)^3 (Eq. 2.4.2)."""
    i_ij = weak_form(c2)
    i_ji = at(i_ij, theta_j, theta_i, 1 - mu, alpha)
    loss = collision_integral(lambda p: p.sigma_g**3)
    # divide by m_j: m_i/m_j = (1 - mu_ji)/mu_ji, m_ij/m_j = 1 - mu_ji
    lhs = (1 - mu) / mu * i_ij + i_ji
    rhs = -(1 - mu) * (1 - alpha**2) * loss
    assert sp.simplify(lhs - rhs) == 0


def _binary_point(rng: random.Random):
    """A random binary mixture in exact rationals (masses, diameters, x, alphas, chi, gamma)."""
    def q(lo, hi):
        return sp.Rational(rng.randint(int(lo * 100), int(hi * 100)), 100)

    m = [q(0.2, 5), q(0.2, 5)]
    sigma = [q(0.5, 2), q(0.5, 2)]
    x1 = q(0.1, 0.9)
    x = [x1, 1 - x1]
    a12 = q(0.3, 1)
    al = [[q(0.3, 1), a12], [a12, q(0.3, 1)]]
    c12 = q(1, 2)
    chi = [[q(1, 2), c12], [c12, q(1, 2)]]
    g1 = q(0.6, 1.4)
    gamma = [g1, (1 - x[0] * g1) / x[1]]
    mbar = (m[0] + m[1]) / 2
    th = [m[k] / (mbar * gamma[k]) for k in range(2)]
    return m, sigma, x, al, chi, gamma, th


def _composed(derivation, point):
    """omega_11*, omega_12*, xi_1*, xi_2* of a binary composed from the general-s pair kernels."""
    om = derivation("omega")
    o_self, o_part = om.output("omega_self").expr, om.output("omega_partner").expr
    xi_pair = derivation("xi").output("xi_pair").expr
    m, sigma, x, al, chi, gamma, th = point
    s12 = (sigma[0] + sigma[1]) / 2

    def w(i, j):
        return x[j] * chi[i][j] * ((sigma[i] + sigma[j]) / 2 / s12) ** (d - 1)

    def k(expr, i, j):
        return at(expr, th[i], th[j], m[j] / (m[i] + m[j]), al[i][j])

    omega11 = w(0, 0) * (k(o_self, 0, 0) + k(o_part, 0, 0)) + w(0, 1) * k(o_self, 0, 1)
    omega12 = w(0, 1) * gamma[0] / gamma[1] * k(o_part, 0, 1)
    xi = [x[i] * sum(w(i, j) * k(xi_pair, i, j) for j in range(2)) for i in range(2)]
    return omega11, omega12, xi[0], xi[1]


@pytest.mark.parametrize("dim", [2, 3])
def test_binary_omega_and_xi_are_eqs_7_20_to_7_22(derivation, dim):
    """General-s composition of the omega/xi pair kernels equals Eqs. 7.20-7.22 for s = 2."""
    rng = random.Random(7 + dim)
    for _ in range(5):
        point = _binary_point(rng)
        m, sigma, x, al, chi, gamma, th = point
        args = (x, sigma, chi, m, th, al, gamma)
        theirs = (paper.omega11_eq_7_21(*args), paper.omega12_eq_7_22(*args),
                  paper.xi_eq_7_20(0, *args), paper.xi_eq_7_20(1, *args))
        for ours, ref in zip(_composed(derivation, point), theirs, strict=True):
            a, b = (sp.N(e.subs(d, dim), 40) for e in (ours, ref))
            assert abs(a - b) <= sp.Float("1e-30", 40) * abs(b), (a, b)
