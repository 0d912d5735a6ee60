"""First-order nonlocal terms of the Enskog operator: A_i (Eq. 7.12), zeta^(1,0) (Eq. 7.7) and
the collisional source of the kinetic shear viscosity.

Expanding f_j(r -/+ sigma_ij) to first order gives the operator K_ij of Eq. 7.8, whose weak form
(gain term mapped back to direct collisions) is
  ∫ psi K_ij[X_j] = sigma_ij^d chi_ij ∫∫∫ Theta(sigma.g)(sigma.g) sigma f_i(v1) X_j(v2)
                     [psi(v1) - psi(v1')],
and the cooling rate Eq. 2.22 at f_j(r + sigma_ij). With X_j = d f_jM/dV = -(m_j V/T_j) f_jM
(Maxwellians at T_j, Eq. 6.1) and w'_ij = x_j chi_ij (sigma_ij/sigma_bar)^d:
  A_i / (d^2 n_i T) = n sigma_bar^d gamma_i sum_j w'_ij A_pair,
     A_pair = (4/d^2) theta_i theta_j ∫..(sigma.g)(sigma.c2)[c1'^2 - c1^2]
  zeta^(1,0) = n sigma_bar^d sum_ij x_i w'_ij gamma_i zeta10_pair,
     zeta10_pair = (2/d^2) theta_i theta_j mu_ji (1 - alpha^2) ∫..(sigma.g)^3 (sigma.c2)
  source of the eta_i* equation: x_i gamma_i [1 - n sigma_bar^d sum_j w'_ij etak_pair],
     etak_pair = (4/((d-1)(d+2))) theta_i theta_j ∫..(sigma.g)[Q(c1') - Q(c1)],
     Q(c) = (sigma.c)(c.c2) - c^2 (sigma.c2)/d  (R_i contracted with sigma and V2).
"""

import sympy as sp

from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, alpha, d, mu, theta_i, theta_j
from granmix_sym.symbolic.vectors import coefficient, dot, sq
from granmix_sym.symbolic.weak_form import collision_integral


def _q_times_d(c, p):
    """d Q(c) = d (sigma.c)(c.c2) - c^2 (sigma.c2) for the pair p."""
    return coefficient(d) * dot(p.sigma, c) * dot(c, p.c2) - sq(c) * dot(p.sigma, p.c2)


def derive() -> Derivation:
    """Pair kernels of A_i, zeta^(1,0) and the dense shear source."""
    energy = collision_integral(
        lambda p: p.sigma_g * dot(p.sigma, p.c2) * (sq(p.c1p) - sq(p.c1)))
    cooling = collision_integral(lambda p: p.sigma_g**3 * dot(p.sigma, p.c2))
    shear = collision_integral(
        lambda p: p.sigma_g * (_q_times_d(p.c1p, p) - _q_times_d(p.c1, p))) / d
    outs = (
        Output("A_pair", sp.factor(4 * theta_i * theta_j * energy / d**2), r"A_{ij}",
               "pair term of A_i/(d^2 n_i T), Eq. 7.12 (times gamma_i)"),
        Output("zeta10_pair",
               sp.factor(2 * theta_i * theta_j * mu * (1 - alpha**2) * cooling / d**2),
               r"\zeta^{(1,0)}_{ij}", "pair term of zeta^(1,0), Eq. 7.7 (times gamma_i)"),
        Output("etak_pair", sp.factor(4 * theta_i * theta_j * shear / ((d - 1) * (d + 2))),
               r"\eta^{k,\mathcal{K}}_{ij}", "collisional source of the eta_i* equations"),
    )
    return Derivation(
        name="gradient_source",
        title="First-order nonlocal Enskog terms (A_i, zeta^(1,0), dense shear source)",
        equations=("7.5", "7.7", "7.8", "7.12"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=outs,
        doc=__doc__,
        sums=(
            SpeciesSum("zeta10", "total", ("zeta10_pair",),
                       weight=("x_i", "x_j", "gamma_i", "c_d"), prefactor=("density",),
                       doc="zeta^(1,0)", equation="7.7"),
            SpeciesSum("A", "vector", ("A_pair",), weight=("x_j", "c_d"),
                       prefactor=("density", "gamma"), doc="A_i / (d^2 n_i T)",
                       equation="7.12"),
            SpeciesSum("eta_source", "vector", ("etak_pair",), weight=("x_j", "c_d"),
                       prefactor=("density",),
                       doc="collisional part of the shear-viscosity source of species i",
                       equation="7.8"),
        ),
    )
