"""omega_ij*: collision frequencies of the first-order partial temperatures (Eqs. 7.21-7.22).

The W_i moment of Eq. 7.3 with the Sonine form 7.18, D_i = f_iM W_i varpi_i / T_i, gives for
any s (reduced as varpi_i = T varpi_i* / (n sigma_bar^(d-1) v_th)):
  sum_j [omega_ij + delta_ij zeta0*/2 + gamma_i xi_j] varpi_j* = B_i     (see transport docs)
with w_ij = x_j chi_ij (sigma_ij/sigma_bar)^(d-1) and
  omega_ij = delta_ij sum_k w_ik omega_self(i, k) + w_ij (gamma_i/gamma_j) omega_partner(i, j),
  omega_self = (2 theta_i/d) I_ij[c^2; W_i, 1],  omega_partner = (2 theta_i/d) I_ij[c^2; 1, W_j].
For s = 2 these are the omega_11*, omega_12* of Eqs. 7.21-7.22 (sigma_bar = sigma_12).
"""

from granmix_sym.symbolic.polynomials import W, c2
from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, d, theta_i, theta_j
from granmix_sym.symbolic.weak_form import weak_form


def derive() -> Derivation:
    """Pair kernels of omega_ij*."""
    pre = 2 * theta_i / d
    return Derivation(
        name="omega",
        title="Collision frequencies of the first-order partial temperatures",
        equations=("7.3", "7.18", "7.21", "7.22"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=(
            Output("omega_self", pre * weak_form(c2, P_i=W(theta_i)),
                   r"\omega^{\mathrm{self}}_{ij}", "i-j collisions acting on D_i, Eq. 7.21"),
            Output("omega_partner", pre * weak_form(c2, P_j=W(theta_j)),
                   r"\omega^{\mathrm{partner}}_{ij}", "i-j collisions acting on D_j, Eq. 7.22"),
        ),
        doc=__doc__,
        sums=(SpeciesSum("omega", "matrix", ("omega_self", "omega_partner"),
                         partner_weight=("w", "gamma_ratio"),
                         doc="omega[i, j] = omega_ij*, the coefficient of varpi_j* in the W_i "
                             "moment of Eq. 7.3", equation="7.21-7.22"),),
    )
