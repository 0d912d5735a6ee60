"""Every derived pair integral against an independent numerical evaluation of its definition.

The reference (tests/reference_integrals.py) integrates the weak form straight from the
collision rule Eq. 2.4 by Gauss quadrature (d = 2, 3) or Monte Carlo (d = 4, 5), sharing no
algebra with the symbolic engine. Points have unequal temperatures, masses and alphas.
"""

from __future__ import annotations

import numpy as np
import pytest
import reference_integrals as ref
import sympy as sp

from granmix_sym.symbolic.symbols import alpha, d, mu, theta_i, theta_j

POINTS = [
    dict(theta_i=0.7, theta_j=1.9, mu_ji=0.35, alpha=0.6),
    dict(theta_i=2.3, theta_j=0.4, mu_ji=0.8, alpha=0.95),
    dict(theta_i=1.1, theta_j=1.0, mu_ji=0.5, alpha=0.0),
]


def _c2(c):
    return np.sum(c * c, axis=-1)


def _c4(c):
    return _c2(c) ** 2


def _one(c):
    return np.ones(c.shape[:-1])


# output name -> (derivation, prefactor(theta_i, d), psi, weight on c1, weight on c2)
WEAK_FORMS = {
    "zeta0_pair": ("zeta0", lambda t, dd: -2 * t / dd, _c2, None, None),
    "zeta1_self": ("zeta1", lambda t, dd: -2 * t / dd, _c2, "S2", None),
    "zeta1_partner": ("zeta1", lambda t, dd: -2 * t / dd, _c2, None, "S2"),
    "Lambda0_pair": ("Lambda", lambda t, dd: 1.0, _c4, None, None),
    "Lambda1_self": ("Lambda", lambda t, dd: 1.0, _c4, "S2", None),
    "Lambda1_partner": ("Lambda", lambda t, dd: 1.0, _c4, None, "S2"),
    "omega_self": ("omega", lambda t, dd: 2 * t / dd, _c2, "W", None),
    "omega_partner": ("omega", lambda t, dd: 2 * t / dd, _c2, None, "W"),
}


def _weight(kind, theta, dd):
    if kind is None:
        return _one
    return ref.sonine_S2(theta, dd) if kind == "S2" else ref.W(theta, dd)


def _symbolic(derivation, module, name, p, dd):
    expr = derivation(module).output(name).expr
    subs = {theta_i: p["theta_i"], theta_j: p["theta_j"], mu: p["mu_ji"], alpha: p["alpha"], d: dd}
    return float(sp.N(expr.subs(subs), 30))


def _reference(name, p, dd, **kw):
    _, pre, psi, wi, wj = WEAK_FORMS[name]
    value = ref.weak_form(psi, _weight(wi, p["theta_i"], dd), _weight(wj, p["theta_j"], dd),
                          p["theta_i"], p["theta_j"], p["mu_ji"], p["alpha"], dd, **kw)
    if isinstance(value, tuple):
        return pre(p["theta_i"], dd) * value[0], abs(pre(p["theta_i"], dd)) * value[1]
    return pre(p["theta_i"], dd) * value


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", sorted(WEAK_FORMS))
def test_weak_form_kernels_match_quadrature(derivation, name, dim):
    for p in POINTS:
        ours = _symbolic(derivation, WEAK_FORMS[name][0], name, p, dim)
        theirs = _reference(name, p, dim)
        assert ours == pytest.approx(theirs, rel=1e-10, abs=1e-12), (p, ours, theirs)


def _xi_reference(p, dd, **kw):
    """xi_pair from its definition: prefactor times ∫∫ |g|^3 phi_i W_i(c1) phi_j."""
    w_i = ref.W(p["theta_i"], dd)

    def F(c1, c2):
        return np.linalg.norm(c1 - c2, axis=-1) ** 3 * w_i(c1)

    value = ref.pair_integral_nosigma(F, p["theta_i"], p["theta_j"], dd, **kw)
    pre = (2 * np.pi ** ((dd - 1) / 2) / (dd * float(sp.gamma(sp.Rational(dd + 3, 2))))
           * p["theta_i"] * p["mu_ji"] * (1 - p["alpha"] ** 2))
    if isinstance(value, tuple):
        return pre * value[0], abs(pre) * value[1]
    return pre * value


@pytest.mark.parametrize("dim", [2, 3])
def test_xi_kernel_matches_quadrature(derivation, dim):
    for p in POINTS:
        ours = _symbolic(derivation, "xi", "xi_pair", p, dim)
        assert ours == pytest.approx(_xi_reference(p, dim), rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("name", ["zeta0_pair", "zeta1_partner", "Lambda1_self", "omega_self"])
def test_kernels_in_four_dimensions_match_quadrature(derivation, name):
    p = POINTS[0]
    ours = _symbolic(derivation, WEAK_FORMS[name][0], name, p, 4)
    assert ours == pytest.approx(_reference(name, p, 4, n=5), rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("name", ["zeta0_pair", "Lambda0_pair", "omega_self"])
def test_kernels_in_five_dimensions_match_monte_carlo(derivation, name):
    p = POINTS[0]
    ours = _symbolic(derivation, WEAK_FORMS[name][0], name, p, 5)
    mean, stderr = _reference(name, p, 5, method="montecarlo", n=2**20, seed=5)
    assert abs(ours - mean) <= 4 * stderr, (ours, mean, stderr)
    assert stderr < 0.02 * abs(ours)  # the check must be able to fail


def test_xi_kernel_in_five_dimensions_matches_monte_carlo(derivation):
    p = POINTS[0]
    ours = _symbolic(derivation, "xi", "xi_pair", p, 5)
    mean, stderr = _xi_reference(p, 5, method="montecarlo", n=2**20, seed=3)
    assert abs(ours - mean) <= 4 * stderr and stderr < 0.02 * abs(ours)
