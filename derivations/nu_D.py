"""nu_D: collision frequencies of the first-Sonine mass fluxes (vector moments; Eq. 6.6).

With the first Sonine trial function X_i = f_iM (m_i V / (n_i T_i)) . Phi_i / m_i for a flux
Phi_i = ∫ m_i V X_i, the momentum moment of the linearised collision operator is
  -sum_j ∫ m_i V (J_ij[X_i, f_j] + J_ij[f_i, X_j])
     = nu x_i m_i sum_j [delta_ij sum_k w_ik nuD_self(i, k) + w_ij nuD_partner(i, j)] Psi_j,
Psi_j = Phi_j / (x_j m_j), w_ij = x_j chi_ij (sigma_ij/sigma_bar)^(d-1) and (vector moments
contracted with a.b and divided by d, collision-integrals.md sec. 4)
  nuD_self = -(2 theta_i/d) ∫..(sigma.g) phi_i phi_j [c1'.c1 - c1.c1],
  nuD_partner = -(2 theta_j/d) ∫..(sigma.g) phi_i phi_j [c1'.c2 - c1.c2].
Momentum conservation makes nuD_partner = -nuD_self (checked here), so one kernel
nuD_pair = nuD_self is emitted; for s = 2 the matrix gives nu_D* of Eq. 6.6.
"""

import sympy as sp

from granmix_sym.symbolic.store import Derivation, Output, SpeciesSum
from granmix_sym.symbolic.symbols import PAIR_INPUTS, d, theta_i, theta_j
from granmix_sym.symbolic.vectors import dot
from granmix_sym.symbolic.weak_form import weak_form_contracted


def derive() -> Derivation:
    """Pair kernel of the diffusion collision frequencies."""
    self_ = -2 * theta_i / d * weak_form_contracted(dot, weight_on_1=True)
    partner = -2 * theta_j / d * weak_form_contracted(dot, weight_on_1=False)
    if sp.simplify(self_ + partner) != 0:
        raise AssertionError("momentum conservation: nuD_partner must equal -nuD_self")
    return Derivation(
        name="nu_D",
        title="Diffusion collision frequencies",
        equations=("5.12", "5.13", "6.6"),
        inputs=PAIR_INPUTS,
        scalar_inputs=(d,),
        outputs=(Output("nuD_pair", sp.factor(self_), r"\nu^{D}_{ij}",
                        "pair term of the momentum-moment collision matrix, Eq. 6.6"),),
        doc=__doc__,
        sums=(SpeciesSum("nu", "pair", ("nuD_pair",), weight=("c",),
                         doc="chi_ij (sigma_ij/sigma_bar)^(d-1) nuD_pair(i, j)",
                         equation="6.6"),),
    )
