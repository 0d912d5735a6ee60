"""xi_i*: the response of the cooling rate to the first-order partial temperatures (Eq. 7.20).

zeta^(1,1) of Eq. 7.4 with D_j = f_jM W_j varpi_j / T_j is linear in the varpi_j*:
zeta^(1,1) = sum_i xi_i* varpi_i* (Eq. 7.26 for s = 2), with
  xi_i* = sum_j x_i w_ij xi_pair(i, j),   w_ij = x_j chi_ij (sigma_ij/sigma_bar)^(d-1),
  xi_pair = (2 pi^((d-1)/2) / (d Gamma((d+3)/2))) theta_i mu_ji (1 - alpha_ij^2)
            ∫dc1 dc2 |c1 - c2|^3 phi_i(c1) W_i(c1) phi_j(c2)
(m_ij/(m_bar gamma_i) = theta_i mu_ji).
"""

import sympy as sp

from granmix_sym.symbolic.polynomials import W
from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, alpha, d, mu, theta_i
from granmix_sym.symbolic.vectors import r
from granmix_sym.symbolic.weak_form import gaussian_integral


def derive() -> Derivation:
    """Pair kernel of xi_i*."""
    moment = gaussian_integral(lambda p: r**3 * W(theta_i)(p.c1))
    pre = 2 * sp.pi ** ((d - 1) / 2) / (d * sp.gamma((d + 3) / 2)) * theta_i * mu * (1 - alpha**2)
    return Derivation(
        name="xi",
        title="Cooling-rate response to the first-order partial temperatures",
        equations=("7.4", "7.20", "7.26"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=(Output("xi_pair", sp.gammasimp(pre * moment), r"\xi_{ij}",
                        "pair term of xi_i*, Eq. 7.20 (without x_i w_ij)"),),
        doc=__doc__,
        sums=(SpeciesSum("xi", "vector", ("xi_pair",), prefactor=("x",),
                         doc="xi_i* = x_i sum_j w_ij xi_pair(i, j), the coefficient of varpi_i* "
                             "in zeta^(1,1)", equation="7.20"),),
    )
