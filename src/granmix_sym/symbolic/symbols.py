"""Canonical SymPy symbols of the pair kernels (review notation).

A pair kernel is a function of the colliding pair (i, j) only:
  theta_i, theta_j : reduced inverse temperatures m_i T / (m_bar T_i) (Eq. 3.15)
  mu               : mu_ji = m_j / (m_i + m_j), the mass ratio in the collision rule (Eq. 2.4)
  alpha            : alpha_ij, coefficient of normal restitution
  d                : dimension (symbolic; a Python scalar at run time)
"""

import sympy as sp

theta_i, theta_j = sp.symbols("theta_i theta_j", positive=True)
mu = sp.Symbol("mu_ji", positive=True)
alpha = sp.Symbol("alpha_ij", nonnegative=True)
d = sp.Symbol("d", positive=True)

PAIR_INPUTS = (theta_i, theta_j, mu, alpha, d)
