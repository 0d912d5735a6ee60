"""Bulk viscosity, first-order partial temperatures and zeta_U (review Sec. 7).

The general-s solver (granmix_sym.bulk_viscosity) against the review's closed forms,
transcribed here in dimensional form (T = 1, n from phi), Eqs. 3.5, 7.7, 7.12 (corrected),
7.15, 7.17, 7.19, 7.23 and 7.26, and against the exact constraints of the theory.
"""

from __future__ import annotations

import math

import numpy as np
import paper_forms as paper
import pytest
import sympy as sp

from granmix_sym import Mixture, bulk_viscosity, diffusion, shear_viscosity
from granmix_sym.hcs import hcs
from granmix_sym.integrals import collision_integrals


def _mixture(rng, s, d=3, phi=0.2, alpha=None):
    m = rng.uniform(0.3, 4.0, s)
    sig = rng.uniform(0.5, 2.0, s)
    x = rng.uniform(0.2, 1.0, s)
    a = rng.uniform(0.4, 1.0, (s, s)) if alpha is None else np.full((s, s), alpha)
    return Mixture(m, sig, x / x.sum(), (a + a.T) / 2, phi=phi, d=d)


class Dimensional:
    """The review's quantities in dimensional form for one (unbatched) mixture, T = 1."""

    def __init__(self, mix: Mixture, gamma):
        self.mix, self.d = mix, mix.d
        self.g = np.asarray(gamma)
        self.m, self.x, self.sig = mix.masses, mix.fractions, mix.diameters
        self.mbar, self.sbar = self.m.mean(), self.sig.mean()
        self.n = float(mix.number_density_sigma_d()) / self.sbar**self.d
        self.vth = math.sqrt(2.0 / self.mbar)
        self.nu = self.n * self.sbar ** (self.d - 1) * self.vth
        self.chi, self.sij, self.al = mix.chi, mix.sigma_ij, mix.alpha
        self.mu = mix.mu  # mu[i, j] = m_i/(m_i + m_j)
        self.mij = self.m[:, None] * self.m[None, :] / (self.m[:, None] + self.m[None, :])
        self.theta = self.m / (self.mbar * self.g)
        self.r_half = math.pi ** (self.d / 2) / math.gamma(self.d / 2)

    def pairs(self):
        s = len(self.m)
        return [(i, j) for i in range(s) for j in range(s)]

    def p_star(self):  # Eq. 3.5
        total = sum(self.mu[j, i] * self.n * self.sij[i, j] ** self.d * self.chi[i, j]
                    * self.x[i] * self.x[j] * (1 + self.al[i, j]) * self.g[i]
                    for i, j in self.pairs())
        return 1 + self.r_half / self.d * total

    def zeta10(self):  # Eq. 7.7
        total = sum(self.x[i] * self.n * self.x[j] * self.mu[j, i] * self.sij[i, j] ** self.d
                    * self.chi[i, j] * self.g[i] * (1 - self.al[i, j] ** 2)
                    for i, j in self.pairs())
        return -3 * self.r_half / self.d**2 * total

    def A(self, i, printed=False):  # Eq. 7.12 / (n_i T); corrected with m_ij unless printed
        total = 0.0
        for j in range(len(self.m)):
            a = self.al[i, j]
            bracket = (3 * self.mu[j, i] * (1 + a) * (self.g[i] / self.m[i] + self.g[j] / self.m[j])
                       - 4 * self.g[i] / self.m[i])
            factor = 1.0 if printed else self.mij[i, j]
            total += (self.chi[i, j] * self.n * self.x[j] * self.sij[i, j] ** self.d * factor
                      * (1 + a) * bracket)
        return -self.r_half * total

    def eta_b_prime(self):  # Eq. 7.17, reduced by n T / nu
        th = self.theta
        total = sum(self.mij[i, j] * (1 + self.al[i, j]) * self.chi[i, j] * self.n**2
                    * self.x[i] * self.x[j] * self.sij[i, j] ** (self.d + 1)
                    * math.sqrt((th[i] + th[j]) / (th[i] * th[j])) for i, j in self.pairs())
        r0 = math.pi ** ((self.d - 1) / 2) / math.gamma(self.d / 2)
        return r0 / self.d**2 * self.vth * total * self.nu / self.n

    def eta_b_second(self, varpi_star):  # Eq. 7.15 with varpi_i = varpi_i* / nu
        total = sum(self.mu[j, i] * (1 + self.al[i, j]) * self.chi[i, j] * self.n**2
                    * self.x[i] * self.x[j] * self.sij[i, j] ** self.d * varpi_star[i] / self.nu
                    for i, j in self.pairs())
        return -self.r_half / self.d * total * self.nu / self.n


def _sympy_binary(dim: Dimensional):
    m, sig, x, chi, al = (dim.m, dim.sig, dim.x, dim.chi, dim.al)
    args = (list(x), list(sig), chi.tolist(), list(m), list(dim.theta), al.tolist(), list(dim.g))
    d = dim.d

    def ev(e):
        return float(sp.N(sp.sympify(e).subs(paper.d, d), 30))

    return (ev(paper.omega11_eq_7_21(*args)), ev(paper.omega12_eq_7_22(*args)),
            ev(paper.xi_eq_7_20(0, *args)), ev(paper.xi_eq_7_20(1, *args)))


@pytest.mark.parametrize("dim", [2, 3])
def test_closed_forms_3_5_7_7_7_12_7_15_7_17(dim):
    rng = np.random.default_rng(10 + dim)
    for s in (2, 3):
        mix = _mixture(rng, s, d=dim)
        b = bulk_viscosity(mix)
        ref = Dimensional(mix, b.gamma)
        assert b.p_star == pytest.approx(ref.p_star(), rel=1e-13)
        assert b.zeta10 == pytest.approx(ref.zeta10(), rel=1e-13)
        assert b.A == pytest.approx([ref.A(i) for i in range(s)], rel=1e-13)
        assert b.eta_b_prime == pytest.approx(ref.eta_b_prime(), rel=1e-13)
        assert b.eta_b_second == pytest.approx(ref.eta_b_second(b.varpi), rel=1e-12, abs=1e-15)
        assert b.eta_b == pytest.approx(b.eta_b_prime + b.eta_b_second, rel=1e-15)
        assert b.zeta_U == pytest.approx(b.zeta10 + b.zeta11, rel=1e-15)


def test_printed_eq_7_12_breaks_the_solubility_condition():
    """Solubility (Eqs. 7.10-7.12): sum_i A_i/(d^2 n T) = (2/d)(1 - p*) - zeta^(1,0).

    Holds for A_i with the factor m_ij (our derivation) and fails for Eq. 7.12 as printed,
    which is not even dimensionally consistent (it changes when all masses are scaled).
    """
    rng = np.random.default_rng(3)
    mix = _mixture(rng, 3)
    b = bulk_viscosity(mix)
    ref = Dimensional(mix, b.gamma)
    lhs = 2 / 3 * (1 - b.p_star) - b.zeta10
    ours = sum(mix.x[i] * ref.A(i) for i in range(3)) / 9
    printed = sum(mix.x[i] * ref.A(i, printed=True) for i in range(3)) / 9
    assert ours == pytest.approx(lhs, rel=1e-13)
    assert abs(printed - lhs) > 1e-3 * abs(lhs)


@pytest.mark.parametrize("dim", [2, 3])
def test_binary_varpi_is_eq_7_19_and_zeta11_is_eq_7_26(dim):
    rng = np.random.default_rng(20 + dim)
    for _ in range(3):
        mix = _mixture(rng, 2, d=dim, phi=0.25)
        b = bulk_viscosity(mix)
        ref = Dimensional(mix, b.gamma)
        om11, om12, xi1, xi2 = _sympy_binary(ref)
        x1, x2 = mix.x
        g1 = b.gamma[0]
        numerator = (2 / dim * g1 * (1 - ref.p_star()) - g1 * ref.zeta10()
                     - float(mix.phi) * b.dgamma_dphi[0] - ref.A(0) / dim**2)
        denominator = om11 - x1 / x2 * om12 + b.zeta / 2 + g1 * (xi1 - x1 / x2 * xi2)
        assert b.varpi[0] == pytest.approx(numerator / denominator, rel=1e-11)
        assert b.varpi[1] == pytest.approx(-x1 / x2 * b.varpi[0], rel=1e-12)
        assert b.zeta11 == pytest.approx((xi1 - x1 / x2 * xi2) * b.varpi[0], rel=1e-11)


@pytest.mark.parametrize("dim", [2, 3])
def test_elastic_binary_is_eq_7_23(dim):
    rng = np.random.default_rng(30 + dim)
    for phi in (0.1, 0.3):
        mix = _mixture(rng, 2, d=dim, phi=phi, alpha=1.0)
        b = bulk_viscosity(mix)
        assert b.gamma == pytest.approx([1.0, 1.0], abs=1e-14)
        ref = Dimensional(mix, np.ones(2))
        om11, om12, _, _ = _sympy_binary(ref)
        n1, n2 = ref.n * mix.x
        s1, s2 = mix.diameters
        chi, mu = mix.chi, mix.mu
        x1, x2 = mix.x
        numerator = (n2 * ref.sij[0, 1] ** dim * chi[0, 1] * (x2 * mu[1, 0] - x1 * mu[0, 1])
                     + 0.5 * x2 * (n1 * s1**dim * chi[0, 0] - n2 * s2**dim * chi[1, 1]))
        expected = 4 * ref.r_half / dim**2 * numerator / (om11 - x1 / x2 * om12)
        assert b.varpi[0] == pytest.approx(expected, rel=1e-12)


def test_varpi_and_eta_b_second_vanish_as_phi_goes_to_zero():
    rng = np.random.default_rng(4)
    base = _mixture(rng, 3)
    phis = np.array([0.0, 1e-7, 2e-7])
    mix = Mixture(base.masses, base.diameters, base.fractions, base.alpha, phi=phis, d=3)
    b = bulk_viscosity(mix)
    assert np.all(b.varpi[0] == 0.0) and b.eta_b_second[0] == 0.0 and b.eta_b_prime[0] == 0.0
    assert b.p_star[0] == 1.0 and b.zeta10[0] == 0.0 and b.zeta_U[0] == 0.0
    # linear in phi: varpi ~ phi, eta_b'' ~ phi^2
    assert b.varpi[2] == pytest.approx(2 * b.varpi[1], rel=1e-5)
    assert b.eta_b_second[2] == pytest.approx(4 * b.eta_b_second[1], rel=1e-5)
    assert np.all(np.abs(b.varpi[1]) > 0)


@pytest.mark.parametrize("s", [2, 3, 4])
def test_solubility_sum_x_varpi_is_zero_and_full_system_agrees(s):
    rng = np.random.default_rng(40 + s)
    mix = _mixture(rng, s, phi=0.3)
    b = bulk_viscosity(mix)
    assert abs(np.sum(mix.x * b.varpi)) <= 1e-15 * np.max(np.abs(b.varpi))
    ci = collision_integrals(mix, b.gamma)
    # energy conservation: sum_i x_i omega_ij + xi_j = 0, so the full s x s system (inelastic)
    # implies sum_i x_i varpi_i = 0 and has the same solution as the constrained one
    assert np.abs(mix.x @ ci.omega + ci.xi) == pytest.approx(np.zeros(s), abs=1e-13)
    matrix = ci.omega + b.zeta / 2 * np.eye(s) + b.gamma[:, None] * ci.xi[None, :]
    ref = Dimensional(mix, b.gamma)
    rhs = (b.gamma * (2 / 3 * (1 - b.p_star) - b.zeta10) - float(mix.phi) * b.dgamma_dphi
           - np.array([ref.A(i) for i in range(s)]) / 9)
    assert np.linalg.solve(matrix, rhs) == pytest.approx(b.varpi, rel=1e-9)


def test_dgamma_dphi_is_the_derivative_of_the_hcs_solution():
    rng = np.random.default_rng(5)
    base = _mixture(rng, 3, phi=0.2)
    h = 1e-5
    mix = Mixture(base.masses, base.diameters, base.fractions, base.alpha,
                  phi=np.array([0.2, 0.2 - h, 0.2 + h]), d=3)
    b = bulk_viscosity(mix)
    g = hcs(mix, approximation="maxwellian").gamma
    fd = (g[2] - g[1]) / (2 * h)
    assert b.dgamma_dphi[0] == pytest.approx(fd, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("approximation", ["sonine-3.21", "sonine-3.24"])
def test_sonine_dgamma_dphi_is_the_derivative_of_the_hcs_solution(approximation):
    rng = np.random.default_rng(6)
    base = _mixture(rng, 2, phi=0.3, alpha=0.6)
    h = 1e-5
    mix = Mixture(base.masses, base.diameters, base.fractions, base.alpha,
                  phi=np.array([0.3, 0.3 - h, 0.3 + h]), d=3)
    b = bulk_viscosity(mix, approximation=approximation)
    g = hcs(mix, approximation=approximation).gamma
    assert b.dgamma_dphi[0] == pytest.approx((g[2] - g[1]) / (2 * h), rel=1e-6, abs=1e-9)


def test_mechanically_equivalent_species_have_no_first_order_temperatures():
    for s in (2, 3):
        mix = Mixture([1.3] * s, [0.8] * s, np.full(s, 1 / s), 0.7, phi=0.3, d=3)
        one = Mixture([1.3], [0.8], [1.0], 0.7, phi=0.3, d=3)
        b, b1 = bulk_viscosity(mix), bulk_viscosity(one)
        assert b.varpi == pytest.approx(np.zeros(s), abs=1e-14)
        assert b.eta_b == pytest.approx(b1.eta_b, rel=1e-13)
        assert b.zeta_U == pytest.approx(b1.zeta_U, rel=1e-13)


@pytest.mark.parametrize("dim, phi", [(2, 0.4), (3, 0.3)])
def test_dchi_dphi_is_the_derivative_of_chi(dim, phi):
    from granmix_sym.transport.sensitivity import dchi_dphi

    h = 1e-6
    base = dict(masses=[1.0, 2.0, 3.0], diameters=[0.5, 1.0, 2.0], fractions=[0.2, 0.3, 0.5],
                alpha=0.9, d=dim)
    fd = (Mixture(phi=phi + h, **base).chi - Mixture(phi=phi - h, **base).chi) / (2 * h)
    assert dchi_dphi(Mixture(phi=phi, **base)) == pytest.approx(fd, rel=1e-8)


@pytest.mark.parametrize("phi", [0.0, 0.1])
def test_results_carry_the_hcs_convergence_flag(phi):
    """Element 1 is a mixture for which Eq. 3.21 has no HCS solution (heavy, nearly tracer
    species at alpha = 0.1, docs/hcs.md): its coefficients are flagged."""
    mix = Mixture([[2.0, 1.0], [1e3, 1.0]], [1.0, 1.0], [[0.5, 0.5], [1e-12, 1 - 1e-12]],
                  [0.5, 0.1], phi=phi)
    flags = [bulk_viscosity(mix, "sonine-3.21").converged,
             shear_viscosity(mix, approximation="sonine-3.21").converged]
    if phi == 0.0:
        flags.append(diffusion(mix, approximation="sonine-3.21").converged)
    for flag in flags:
        np.testing.assert_array_equal(flag, [True, False])
    np.testing.assert_array_equal(bulk_viscosity(mix).converged, [True, True])
