"""zeta_i^(0): the partial cooling rates of Maxwellians at their own temperatures (Eq. 3.18).

zeta_i^(0) = sum_j x_j chi_ij (sigma_ij/sigma_bar)^(d-1) zeta0_pair(theta_i, theta_j, mu_ji,
alpha_ij, d), zeta0_pair = -(2 theta_i/d) I_ij[c^2; 1, 1] (weak form of Eq. 3.7 in the reduced
units of Eq. 3.13).
"""

from granmix_sym.symbolic.kernels import with_theta_derivatives
from granmix_sym.symbolic.polynomials import c2
from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, d, theta_i
from granmix_sym.symbolic.weak_form import weak_form


def derive() -> Derivation:
    """Pair kernel of Eq. 3.18 and its theta-derivatives."""
    expr = -2 * theta_i / d * weak_form(c2)
    pair = Output("zeta0_pair", expr, r"\zeta^{(0)}_{ij}",
                  "pair term of zeta_i^(0), Eq. 3.18 "
                  "(without x_j chi_ij (sigma_ij/sigma_bar)^(d-1))")
    return Derivation(
        name="zeta0",
        title="Maxwellian partial cooling rates",
        equations=("3.7", "3.18"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=with_theta_derivatives(pair),
        doc=__doc__,
        sums=(SpeciesSum("zeta0", "vector", ("zeta0_pair",), jacobian=True,
                         doc="zeta_i^(0) = sum_j w_ij zeta0_pair(i, j)", equation="3.18"),),
    )
