"""Collisional transfer of momentum, Eq. 2.19: pressure, bulk and shear viscosity pair kernels.

P^c of Eq. 2.19 with f_ij = chi_ij f_i(r - x sigma_ij) f_j(r + (1-x) sigma_ij), expanded to
first order in the gradients, with Maxwellians at T_i (Eq. 6.1). In reduced units
(n sigma_bar^d, eta* = eta nu / (n T), varpi_i = T varpi_i* / nu) and with
c_ij^(k) = chi_ij (sigma_ij/sigma_bar)^k:
  p* - 1      = n sigma_bar^d sum_ij x_i x_j c_ij^(d) gamma_i p_pair                (Eq. 3.5)
  eta_b'*     = (n sigma_bar^d)^2 sum_ij x_i x_j c_ij^(d+1) gamma_i etab1_pair      (Eq. 7.14)
  eta_b''*    = n sigma_bar^d sum_ij x_i x_j c_ij^(d) [etab2_self varpi_i* + etab2_partner varpi_j*]
                                                                                    (Eq. 7.15)
  eta_c*      = (d/(d+2)) eta_b'* + n sigma_bar^d sum_ij c_ij^(d) [x_j etac_self eta_i*
                + x_i etac_partner eta_j*]                                           (shear)
The first-order nonlocal term gives the isotropic tensor ∫ sigma sigma sigma [m_j V2/T_j -
m_i V1/T_i], whose trace part is eta_b' and whose traceless part is (d/(d+2)) eta_b'; the
local first-order parts use D_i = f_iM W_i varpi_i/T_i (Eq. 7.18) and C_i = -f_iM R_i eta_i /
(n_i T_i^2) (Garzó, Hrenya and Dufty, PRE 76, 031304 (2007)).
"""

import sympy as sp

from granmix_sym.symbolic.polynomials import W
from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, alpha, d, mu, theta_i, theta_j
from granmix_sym.symbolic.vectors import coefficient, dot, sq
from granmix_sym.symbolic.weak_form import collision_integral


def _sigma_projection_times_d(c):
    """d [(sigma.c)^2 - c^2/d] as a function of the pair."""
    return lambda p: coefficient(d) * dot(p.sigma, c(p)) ** 2 - sq(c(p))


def derive() -> Derivation:
    """Pair kernels of p*, eta_b', eta_b'' and the collisional shear viscosity."""
    ti, tj = coefficient(theta_i), coefficient(theta_j)
    pressure = collision_integral(lambda p: p.sigma_g**2)
    bulk = collision_integral(
        lambda p: p.sigma_g**2 * (dot(p.sigma, p.c2) * tj - dot(p.sigma, p.c1) * ti))
    second_self = collision_integral(lambda p: p.sigma_g**2 * W(theta_i)(p.c1))
    second_partner = collision_integral(lambda p: p.sigma_g**2 * W(theta_j)(p.c2))
    shear_self = collision_integral(
        lambda p: p.sigma_g**2 * _sigma_projection_times_d(lambda q: q.c1)(p)) / d
    shear_partner = collision_integral(
        lambda p: p.sigma_g**2 * _sigma_projection_times_d(lambda q: q.c2)(p)) / d
    shear_pre = 2 * (1 + alpha) / ((d - 1) * (d + 2))
    outs = (
        Output("p_pair", sp.factor((1 + alpha) * mu * theta_i * pressure / d), r"p_{ij}",
               "pair term of the collisional pressure p* - 1, Eq. 3.5 (times gamma_i)"),
        Output("etab1_pair", sp.factor(-(1 + alpha) * mu * theta_i * bulk / d**2),
               r"\eta'_{\mathrm{b},ij}", "pair term of eta_b', Eqs. 7.14, 7.17 (times gamma_i)"),
        Output("etab2_self", sp.factor(-(1 + alpha) * mu * theta_i * second_self / d),
               r"\eta''^{\mathrm{self}}_{\mathrm{b},ij}", "coefficient of varpi_i*, Eq. 7.15"),
        Output("etab2_partner", sp.factor(-(1 + alpha) * (1 - mu) * theta_j * second_partner / d),
               r"\eta''^{\mathrm{partner}}_{\mathrm{b},ij}", "coefficient of varpi_j*, Eq. 7.15"),
        Output("etac_self", sp.factor(shear_pre * mu * theta_i**2 * shear_self),
               r"\eta^{c,\mathrm{self}}_{ij}", "coefficient of x_j eta_i*, collisional shear"),
        Output("etac_partner", sp.factor(shear_pre * (1 - mu) * theta_j**2 * shear_partner),
               r"\eta^{c,\mathrm{partner}}_{ij}", "coefficient of x_i eta_j*, collisional shear"),
    )
    return Derivation(
        name="transfer",
        title="Collisional transfer of momentum (pressure, bulk and shear viscosity)",
        equations=("2.19", "3.5", "7.14", "7.15", "7.17"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=outs,
        doc=__doc__,
        sums=(
            SpeciesSum("p_transfer", "total", ("p_pair",),
                       weight=("x_i", "x_j", "gamma_i", "c_d"), prefactor=("density",),
                       doc="p* - 1, the collisional transfer of the pressure", equation="3.5"),
            SpeciesSum("eta_b_prime", "total", ("etab1_pair",),
                       weight=("x_i", "x_j", "c_d1", "gamma_i"),
                       prefactor=("density", "density"), doc="eta_b'*", equation="7.17"),
            SpeciesSum("eta_b_second", "linear", ("etab2_self", "etab2_partner"),
                       weight=("x_i", "x_j", "c_d"), prefactor=("density",),
                       doc="eta_b''* for u = varpi*", equation="7.15"),
            SpeciesSum("eta_collisional", "linear", ("etac_self", "etac_partner"),
                       weight=("x_j", "c_d"), partner_weight=("x_i", "c_d"),
                       prefactor=("density",),
                       doc="the collisional transfer of eta* - (d/(d+2)) eta_b'* for u = eta_k*",
                       equation="2.19"),
        ),
    )
