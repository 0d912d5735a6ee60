"""zeta_ij^(1): first-Sonine corrections to the partial cooling rates (Eq. 3.17).

zeta_i* = zeta_i^(0) + sum_j zeta_ij^(1) a2^(j), linear in a2. With the weights
w_ij = x_j chi_ij (sigma_ij/sigma_bar)^(d-1):
  zeta_ij^(1) = delta_ij sum_k w_ik zeta1_self(i, k) + w_ij zeta1_partner(i, j),
zeta1_self = -(2 theta_i/d) I_ij[c^2; S2(theta_i c1^2), 1] (the a2 of species i itself),
zeta1_partner = -(2 theta_i/d) I_ij[c^2; 1, S2(theta_j c2^2)] (the a2 of the partner).
"""

from granmix_sym.symbolic.kernels import with_theta_derivatives
from granmix_sym.symbolic.polynomials import S2, c2
from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, d, theta_i, theta_j
from granmix_sym.symbolic.weak_form import weak_form


def derive() -> Derivation:
    """Pair kernels of zeta_ij^(1) and their theta-derivatives."""
    pre = -2 * theta_i / d
    self_ = Output("zeta1_self", pre * weak_form(c2, P_i=S2(theta_i)),
                   r"\zeta^{(1),\mathrm{self}}_{ij}",
                   "coefficient of a2^(i) from i-j collisions, Eq. 3.17")
    partner = Output("zeta1_partner", pre * weak_form(c2, P_j=S2(theta_j)),
                     r"\zeta^{(1),\mathrm{partner}}_{ij}",
                     "coefficient of a2^(j) from i-j collisions, Eq. 3.17")
    return Derivation(
        name="zeta1",
        title="First-Sonine corrections to the partial cooling rates",
        equations=("3.17",),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=with_theta_derivatives(self_) + with_theta_derivatives(partner),
        doc=__doc__,
        sums=(SpeciesSum("zeta1", "matrix", ("zeta1_self", "zeta1_partner"), jacobian=True,
                         doc="zeta1[i, j] = zeta_ij^(1), the coefficient of a2^(j) in zeta_i*",
                         equation="3.17"),),
    )
