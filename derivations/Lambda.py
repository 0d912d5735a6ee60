"""Lambda_i: the fourth-moment collision integrals (Eqs. 3.19-3.20).

Lambda_i = sum_j chi_ij ∫dc c^4 J*_ij[phi_i, phi_j] = Lambda_i^(0) + sum_j Lambda_ij^(1) a2^(j);
with w_ij = x_j chi_ij (sigma_ij/sigma_bar)^(d-1):
  Lambda_i^(0) = sum_j w_ij Lambda0_pair(i, j),            Lambda0_pair = I_ij[c^4; 1, 1],
  Lambda_ij^(1) = delta_ij sum_k w_ik Lambda1_self(i, k) + w_ij Lambda1_partner(i, j),
  Lambda1_self = I_ij[c^4; S2(theta_i c1^2), 1],  Lambda1_partner = I_ij[c^4; 1, S2(theta_j c2^2)].
"""

from granmix_sym.symbolic.kernels import with_theta_derivatives
from granmix_sym.symbolic.polynomials import S2, c4
from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, d, theta_i, theta_j
from granmix_sym.symbolic.weak_form import weak_form


def derive() -> Derivation:
    """Pair kernels of Lambda_i^(0), Lambda_ij^(1) and their theta-derivatives."""
    outs = (
        Output("Lambda0_pair", weak_form(c4), r"\Lambda^{(0)}_{ij}",
               "pair term of Lambda_i^(0), Eq. 3.20"),
        Output("Lambda1_self", weak_form(c4, P_i=S2(theta_i)), r"\Lambda^{(1),\mathrm{self}}_{ij}",
               "coefficient of a2^(i) from i-j collisions, Eq. 3.20"),
        Output("Lambda1_partner", weak_form(c4, P_j=S2(theta_j)),
               r"\Lambda^{(1),\mathrm{partner}}_{ij}",
               "coefficient of a2^(j) from i-j collisions, Eq. 3.20"),
    )
    return Derivation(
        name="Lambda",
        title="Fourth-moment collision integrals",
        equations=("3.19", "3.20"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=sum((with_theta_derivatives(o) for o in outs), ()),
        doc=__doc__,
        sums=(
            SpeciesSum("Lambda0", "vector", ("Lambda0_pair",), jacobian=True,
                       doc="Lambda_i^(0) = sum_j w_ij Lambda0_pair(i, j)", equation="3.20"),
            SpeciesSum("Lambda1", "matrix", ("Lambda1_self", "Lambda1_partner"), jacobian=True,
                       doc="Lambda1[i, j] = Lambda_ij^(1), the coefficient of a2^(j) in Lambda_i",
                       equation="3.20"),
        ),
    )
