"""tau_ij*: collision frequencies of the first-Sonine shear viscosity (tensor moments).

With C_i = -f_iM R_i eta_i / (n_i T_i^2), R_i = m_i (V V - V^2 I/d) (Eq. 5.8, Garzó, Dufty and
Hrenya, PRE 76, 031303 (2007)), the R_i moment of the Chapman-Enskog equation gives
sum_j (tau_ij - delta_ij zeta0/2) eta_j = n_i T_i (collision-integrals.md sec. 5). Reduced
(eta_j* = eta_j nu / (n T)), with w_ij = x_j chi_ij (sigma_ij/sigma_bar)^(d-1),
  tau_ij* = delta_ij sum_k w_ik tau_self(i, k) + x_i c_ij tau_partner(i, j),
  c_ij = chi_ij (sigma_ij/sigma_bar)^(d-1) (so x_i c_ij = (x_i/x_j) w_ij, finite for tracers),
  tau_self = -(4 theta_i^2/((d-1)(d+2))) ∫..(sigma.g) phi_i phi_j [Pi(c1'):Pi(c1) - Pi(c1):Pi(c1)],
  tau_partner = -(gamma_i/gamma_j)(4 theta_i theta_j/((d-1)(d+2)))
                ∫..(sigma.g) phi_i phi_j [Pi(c1'):Pi(c2) - Pi(c1):Pi(c2)],
Pi(a):Pi(b) = (a.b)^2 - a^2 b^2/d, and gamma_i/gamma_j = (m_i/m_j)(theta_j/theta_i)
= ((1 - mu_ji)/mu_ji)(theta_j/theta_i) is a function of the pair.
"""

import sympy as sp

from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, d, mu, theta_i, theta_j
from granmix_sym.symbolic.vectors import coefficient, dot, sq
from granmix_sym.symbolic.weak_form import weak_form_contracted


def _traceless_times_d(a, b):
    """d Pi(a):Pi(b) for the traceless tensors Pi(c) = c c - c^2 I/d (kept polynomial in d)."""
    return coefficient(d) * dot(a, b) ** 2 - sq(a) * sq(b)


def derive() -> Derivation:
    """Pair kernels of tau_ij*."""
    pre = -4 / (d * (d - 1) * (d + 2))
    self_ = pre * theta_i**2 * weak_form_contracted(_traceless_times_d, weight_on_1=True)
    ratio = (1 - mu) / mu * theta_j / theta_i  # gamma_i / gamma_j
    partner = pre * theta_i * theta_j * ratio * weak_form_contracted(_traceless_times_d,
                                                                      weight_on_1=False)
    return Derivation(
        name="tau",
        title="Shear-viscosity collision frequencies",
        equations=("5.8", "5.14"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=(
            Output("tau_self", sp.factor(self_), r"\tau^{\mathrm{self}}_{ij}",
                   "i-j collisions acting on C_i (first Sonine, Eq. 5.8)"),
            Output("tau_partner", sp.factor(partner), r"\tau^{\mathrm{partner}}_{ij}",
                   "i-j collisions acting on C_j (first Sonine, Eq. 5.8)"),
        ),
        doc=__doc__,
        sums=(SpeciesSum("tau", "matrix", ("tau_self", "tau_partner"),
                         partner_weight=("x_i", "c"),
                         doc="tau[i, j]: collision frequencies of the shear-viscosity moments "
                             "(delta_ij sum_k w_ik tau_self + x_i c_ij tau_partner)",
                         equation="5.14"),),
    )
