"""Tests of the independent numerical reference for the collision integrals (reference_integrals).

Closed forms used here are derived by hand from Gaussian integrals, or are the review's own
results (Eqs. 2.4.2, 3.18, 3.26, 3.27); none comes from the symbolic engine.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from reference_integrals import (
    MCResult,
    W,
    collide,
    half_range_gauss,
    pair_integral,
    pair_integral_nosigma,
    sonine_S2,
    sphere_area,
    sphere_rule,
    weak_form,
)
from scipy.special import gamma

A = np.ndarray
VelocityFn = Callable[[A], A | float]

# (theta_i, theta_j, mu_ji, alpha): unequal temperatures and masses, and an elastic symmetric case
PARAMS = [(0.7, 1.9, 0.35, 0.6), (2.5, 0.4, 0.8, 0.9), (1.0, 1.0, 0.5, 1.0)]


def sq(c: A) -> A:
    return np.sum(c**2, axis=-1)


def c4(c: A) -> A:
    return sq(c) ** 2


def one(c: A) -> float:
    return 1.0


def dot(a: A, b: A) -> A:
    return np.sum(a * b, axis=-1)


def mean_abs_g_power(p: int, theta_i: float, theta_j: float, d: int) -> float:
    """<|g|^p> over phi_i phi_j, by hand: g is Gaussian with density (B/pi)^(d/2) exp(-B g^2),
    B = theta_i theta_j / (theta_i + theta_j), so
    <|g|^p> = |S^(d-1)| (B/pi)^(d/2) int_0^oo r^(d-1+p) e^(-B r^2) dr
            = Gamma((d+p)/2) / Gamma(d/2) B^(-p/2)."""
    b = theta_i * theta_j / (theta_i + theta_j)
    return math.gamma((d + p) / 2) / math.gamma(d / 2) * b ** (-p / 2)


def hemisphere_moment(k: int, d: int) -> float:
    """int dsigma Theta(u) u^k, u = sigma.e: the sphere measure is |S^(d-2)| (1-u^2)^((d-3)/2) du,
    and t = u^2 turns the u-integral into a Beta function: (1/2) B((k+1)/2, (d-1)/2)."""
    beta = math.gamma((k + 1) / 2) * math.gamma((d - 1) / 2) / math.gamma((k + d) / 2)
    return sphere_area(d - 1) * 0.5 * beta


def cooling_rate_318(theta_i: float, theta_j: float, mu_ji: float, alpha: float, d: int) -> float:
    """Eq. 3.18 for one partner j, without x_j chi_ij (sigma_ij / sigma_bar)^(d-1)."""
    pref = 4.0 * math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))
    ratio = (theta_i + theta_j) / (theta_i * theta_j)
    bracket = 1.0 - 0.5 * mu_ji * (1.0 + alpha) * (theta_i + theta_j) / theta_j
    return pref * mu_ji * (1.0 + alpha) * math.sqrt(ratio) * bracket


# ---------------------------------------------------------------------------------------------
# building blocks


@pytest.mark.parametrize("d", [2, 3, 4, 5])
def test_collide_conserves_momentum_and_dissipates_energy(d: int) -> None:
    rng = np.random.default_rng(1)
    c1, c2 = rng.normal(size=(2, 4, 5, d))
    sigma = rng.normal(size=(4, 5, d))
    sigma /= np.linalg.norm(sigma, axis=-1, keepdims=True)
    mu_ji, alpha = 0.3, 0.7
    mu_ij = 1.0 - mu_ji
    c1p, c2p = collide(c1, c2, sigma, mu_ji, alpha)
    assert c1p.shape == c2p.shape == (4, 5, d)
    np.testing.assert_allclose(mu_ij * c1p + mu_ji * c2p, mu_ij * c1 + mu_ji * c2, atol=1e-14)
    sg = dot(sigma, c1 - c2)
    np.testing.assert_allclose(dot(sigma, c1p - c2p), -alpha * sg, atol=1e-14)
    # Eq. 2.4.2 divided by m_i + m_j: m_ij / (m_i + m_j) = mu_ij mu_ji
    de = mu_ij * sq(c1p) + mu_ji * sq(c2p) - mu_ij * sq(c1) - mu_ji * sq(c2)
    np.testing.assert_allclose(de, -mu_ij * mu_ji * (1.0 - alpha**2) * sg**2, atol=1e-13)
    # broadcasting a single sigma over the leading axes
    b1, _ = collide(c1, c2, sigma[0, 0], mu_ji, alpha)
    e1, _ = collide(c1, c2, np.broadcast_to(sigma[0, 0], c1.shape), mu_ji, alpha)
    np.testing.assert_array_equal(b1, e1)


@pytest.mark.parametrize("m", [0, 1, 2, 3, 4])
@pytest.mark.parametrize("n", [1, 2, 5, 8, 16, 24])
def test_half_range_gauss_is_exact_to_degree_2n_minus_1(n: int, m: int) -> None:
    x, w = half_range_gauss(n, m)
    assert np.all(x > 0) and np.all(w > 0) and np.all(np.diff(x) > 0)
    for k in range(2 * n):
        exact = 0.5 * gamma((k + m + 1) / 2)  # int_0^oo x^(k+m) e^(-x^2) dx
        assert np.sum(w * x**k) == pytest.approx(exact, rel=1e-13)


def sphere_monomial(powers: tuple[int, ...]) -> float:
    """int_{S^(d-1)} prod x_k^(p_k) dsigma, by hand from int d^d x e^(-x^2) prod x_k^(p_k) in polar
    coordinates: 2 prod Gamma((p_k+1)/2) / Gamma((sum p_k + d)/2) if every p_k is even, else 0."""
    if any(p % 2 for p in powers):
        return 0.0
    num = math.prod(math.gamma((p + 1) / 2) for p in powers)
    return 2.0 * num / math.gamma((sum(powers) + len(powers)) / 2)


@pytest.mark.parametrize("d", [2, 3])
def test_sphere_rule(d: int) -> None:
    n = 5
    points, weights, frames = sphere_rule(d, n)
    assert weights.sum() == pytest.approx(sphere_area(d), rel=1e-14)
    basis = np.concatenate([points[:, None, :], frames], axis=1)  # (N, d, d) orthonormal rows
    np.testing.assert_allclose(
        basis @ basis.transpose(0, 2, 1), np.broadcast_to(np.eye(d), basis.shape), atol=1e-14
    )
    for powers in np.ndindex(*([2 * n] * d)):
        if sum(powers) <= 2 * n - 1:
            approx = np.sum(weights * np.prod(points ** np.array(powers), axis=-1))
            assert approx == pytest.approx(sphere_monomial(powers), rel=1e-13, abs=1e-13)
    with pytest.raises(ValueError, match="d = 2, 3 only, got d=4"):
        sphere_rule(4, n)


@pytest.mark.parametrize("d", [2, 3, 5])
def test_sonine_polynomials(d: int) -> None:
    """<S2> = <S2 c^2> = <W> = 0 and <S2^2> = d(d+2)/8, which with Eq. 3.14 reproduces Eq. 3.16."""
    theta = 1.7
    s2, w = sonine_S2(theta, d), W(theta, d)

    def mean(f: VelocityFn) -> float:
        return pair_integral_nosigma(lambda c1, c2: f(c1), theta, 0.9, d, n=5)

    assert abs(mean(s2)) < 1e-13
    assert abs(mean(lambda c: s2(c) * sq(c))) < 1e-13
    assert abs(mean(w)) < 1e-13
    assert mean(lambda c: s2(c) ** 2) == pytest.approx(d * (d + 2) / 8, rel=1e-13)
    assert mean(lambda c: w(c) ** 2) == pytest.approx(d / 2, rel=1e-13)


# ---------------------------------------------------------------------------------------------
# normalisation and sanity


@pytest.mark.parametrize("d", [2, 3, 4, 5])
@pytest.mark.parametrize("p", [0, 1, 2, 3, 4])
def test_relative_velocity_moments(d: int, p: int) -> None:
    ti, tj = 0.7, 1.9
    exact = mean_abs_g_power(p, ti, tj, d)

    def F2(c1: np.ndarray, c2: np.ndarray) -> np.ndarray:
        return np.linalg.norm(c1 - c2, axis=-1) ** p

    assert pair_integral_nosigma(F2, ti, tj, d, n=4) == pytest.approx(exact, rel=1e-13)
    if d <= 3:
        general = pair_integral_nosigma(F2, ti, tj, d, n=4, rotation_invariant=False, n_sphere=3)
        assert general == pytest.approx(exact, rel=1e-13)
    mc = pair_integral_nosigma(F2, ti, tj, d, method="montecarlo", n=2**18, seed=p + 10 * d)
    assert isinstance(mc, MCResult)
    if p == 0:  # constant integrand: no sampling error
        assert mc == (pytest.approx(exact, rel=1e-14), 0.0)
    else:
        assert abs(mc.mean - exact) < 4 * mc.stderr
        assert 0 < mc.stderr < 1e-2 * exact


@pytest.mark.parametrize("d", [2, 3, 4, 5])
@pytest.mark.parametrize("k", [0, 1, 3])
def test_hemisphere_factor(d: int, k: int) -> None:
    """int dc1 dc2 phi_i phi_j int dsigma Theta(sigma.g) (sigma.g)^k = hemisphere * <|g|^k>."""
    ti, tj, mu, alpha = 2.5, 0.4, 0.8, 0.9
    exact = hemisphere_moment(k, d) * mean_abs_g_power(k, ti, tj, d)

    def F(c1: A, c2: A, c1p: A, c2p: A, s: A) -> A:
        return dot(s, c1 - c2) ** k

    assert pair_integral(F, ti, tj, mu, alpha, d, n=3) == pytest.approx(exact, rel=1e-13)
    mc = pair_integral(F, ti, tj, mu, alpha, d, method="montecarlo", n=2**18, seed=k + 10 * d)
    assert isinstance(mc, MCResult)
    if k == 0:  # F = 1: sigma reflected into the hemisphere leaves no sampling error
        assert mc == (pytest.approx(exact, rel=1e-14), 0.0)
    else:
        assert abs(mc.mean - exact) < 4 * mc.stderr
        assert 0 < mc.stderr < 1e-2 * exact


# ---------------------------------------------------------------------------------------------
# the review's closed forms


@pytest.mark.parametrize("params", PARAMS)
@pytest.mark.parametrize("d", [2, 3, 4, 5])
def test_cooling_rate_eq_3_18_quadrature(d: int, params: tuple[float, float, float, float]) -> None:
    ti, tj, mu, alpha = params
    exact = cooling_rate_318(ti, tj, mu, alpha, d)
    for n in (2, 4) if d > 3 else (3, 6):  # the integrand has degree 3: n >= 2 is exact
        zeta = -(2 * ti / d) * weak_form(sq, one, one, ti, tj, mu, alpha, d, n=n)
        assert zeta == pytest.approx(exact, rel=1e-10)
    if d <= 3:
        general = weak_form(sq, one, one, ti, tj, mu, alpha, d, n=3, rotation_invariant=False)
        assert -(2 * ti / d) * general == pytest.approx(exact, rel=1e-10)


@pytest.mark.parametrize("d", [2, 3, 4, 5])
def test_cooling_rate_eq_3_18_montecarlo(d: int) -> None:
    ti, tj, mu, alpha = PARAMS[0]
    exact = cooling_rate_318(ti, tj, mu, alpha, d)
    res = weak_form(sq, one, one, ti, tj, mu, alpha, d, method="montecarlo", seed=d)
    assert isinstance(res, MCResult)
    zeta, err = -(2 * ti / d) * res.mean, (2 * ti / d) * res.stderr
    assert abs(zeta - exact) < 4 * err
    assert err < 5e-3 * exact  # the comparison is not vacuous


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("alpha", [0.5, 0.8])
def test_monocomponent_a2_eqs_3_26_3_27(d: int, alpha: float) -> None:
    """Mechanically equivalent species (theta = 1, mu = 1/2): Eqs. 3.21 and 3.24 built from weak
    forms reproduce a2 of Eqs. 3.26 and 3.27."""
    s2 = sonine_S2(1.0, d)

    def i_ij(psi: VelocityFn, p_i: VelocityFn, p_j: VelocityFn) -> float:
        return weak_form(psi, p_i, p_j, 1.0, 1.0, 0.5, alpha, d, n=5)

    zeta0 = -(2 / d) * i_ij(sq, one, one)
    zeta1 = -(2 / d) * (i_ij(sq, s2, one) + i_ij(sq, one, s2))
    lam0 = i_ij(c4, one, one)
    lam1 = i_ij(c4, s2, one) + i_ij(c4, one, s2)
    k = d * (d + 2) / 2
    lhs = -k * zeta0 - lam0
    a2_321 = lhs / (lam1 + k * (zeta0 + zeta1))
    a2_324 = lhs / (lam1 + k * zeta1 - lam0)
    num = 16 * (1 - alpha) * (1 - 2 * alpha**2)
    assert a2_321 == pytest.approx(
        num / (9 + 24 * d - (41 - 8 * d) * alpha + 30 * (1 - alpha) * alpha**2), rel=1e-12
    )
    assert a2_324 == pytest.approx(
        num / (25 + 24 * d - (57 - 8 * d) * alpha - 2 * (1 - alpha) * alpha**2), rel=1e-12
    )


# ---------------------------------------------------------------------------------------------
# conservation laws of the pair


@pytest.mark.parametrize("params", PARAMS[:2])
@pytest.mark.parametrize("d", [2, 3])
def test_pair_momentum_conservation(d: int, params: tuple[float, float, float, float]) -> None:
    """mu_ij I_ij[c.e; P_i, P_j] + mu_ji I_ji[c.e; P_j, P_i] = 0 for vector weights along e.

    With a fixed direction e the integrand is not rotation invariant: the general quadrature
    (sigma over the sphere) is used, and the invariance trick on the contracted integrand
    (c.e)(c'.e) -> (c.c')/d must give the same I_ij.
    """
    ti, tj, mu_ji, alpha = params
    mu_ij = 1.0 - mu_ji
    e = np.ones(d) / math.sqrt(d)

    def along_e(c: A) -> A:
        return dot(c, e)

    s2j = sonine_S2(tj, d)

    def p_j(c: A) -> A:
        return s2j(c) + 0.3

    kw = {"n": 5, "rotation_invariant": False, "n_sphere": 5}
    i_ij = weak_form(along_e, along_e, p_j, ti, tj, mu_ji, alpha, d, **kw)
    i_ji = weak_form(along_e, p_j, along_e, tj, ti, mu_ij, alpha, d, **kw)
    assert abs(i_ij) > 1e-2
    assert abs(mu_ij * i_ij + mu_ji * i_ji) < 1e-12 * abs(mu_ij * i_ij)

    def contracted(c1: A, c2: A, c1p: A, c2p: A, s: A) -> A:
        return dot(s, c1 - c2) * p_j(c2) * dot(c1, c1p - c1) / d

    trick = pair_integral(contracted, ti, tj, mu_ji, alpha, d, n=5)
    assert trick == pytest.approx(i_ij, rel=1e-12)


@pytest.mark.parametrize("params", PARAMS[:2])
@pytest.mark.parametrize("d", [2, 3])
def test_pair_energy_balance_eq_2_4_2(d: int, params: tuple[float, float, float, float]) -> None:
    """mu_ij I_ij[c^2; P_i, P_j] + mu_ji I_ji[c^2; P_j, P_i]
    = -mu_ij mu_ji (1 - alpha^2) int phi_i P_i phi_j P_j int dsigma Theta(sigma.g)(sigma.g)^3."""
    ti, tj, mu_ji, alpha = params
    mu_ij = 1.0 - mu_ji
    weights = [(one, one), (sonine_S2(ti, d), one), (W(ti, d), sonine_S2(tj, d))]
    for p_i, p_j in weights:
        i_ij = weak_form(sq, p_i, p_j, ti, tj, mu_ji, alpha, d, n=6)
        i_ji = weak_form(sq, p_j, p_i, tj, ti, mu_ij, alpha, d, n=6)

        def loss(
            c1: A, c2: A, c1p: A, c2p: A, s: A, pi: VelocityFn = p_i, pj: VelocityFn = p_j
        ) -> A:
            return dot(s, c1 - c2) ** 3 * pi(c1) * pj(c2)

        rhs = -mu_ij * mu_ji * (1.0 - alpha**2) * pair_integral(loss, ti, tj, mu_ji, alpha, d, n=6)
        scale = abs(mu_ij * i_ij) + abs(mu_ji * i_ji)
        assert abs(mu_ij * i_ij + mu_ji * i_ji - rhs) < 1e-12 * scale


# ---------------------------------------------------------------------------------------------
# quadrature convergence and the invariance trick


@pytest.mark.parametrize("d", [2, 3])
def test_doubling_nodes_degree_8_weights(d: int) -> None:
    """psi = c^4, P_i = S2: the integrand has degree 9, exact from n = 5 on."""
    ti, tj, mu, alpha = PARAMS[0]
    s2 = sonine_S2(ti, d)
    coarse = weak_form(c4, s2, one, ti, tj, mu, alpha, d, n=6)
    fine = weak_form(c4, s2, one, ti, tj, mu, alpha, d, n=12)
    assert abs(fine - coarse) < 1e-12 * abs(fine)


@pytest.mark.parametrize("d", [2, 3])
def test_default_nodes_exact_for_degree_15(d: int) -> None:
    """psi = c^6, P_i = P_j = c^4 (degree 15 with the sigma.g factor): the default n = 8 equals
    n = 16, while n = 7 (exact only to degree 13) visibly differs."""
    ti, tj, mu, alpha = PARAMS[1]

    def c6(c: A) -> A:
        return sq(c) ** 3

    default = weak_form(c6, c4, c4, ti, tj, mu, alpha, d)
    doubled = weak_form(c6, c4, c4, ti, tj, mu, alpha, d, n=16)
    too_few = weak_form(c6, c4, c4, ti, tj, mu, alpha, d, n=7)
    assert abs(doubled - default) < 1e-12 * abs(doubled)
    assert abs(too_few - default) > 1e-6 * abs(doubled)


def invariant_integrand(c1: A, c2: A, c1p: A, c2p: A, s: A) -> A:
    """(sigma.g)(c1.c1')^2 c2^2: rotation invariant, depends on sigma beyond sigma.g."""
    return dot(s, c1 - c2) * dot(c1, c1p) ** 2 * sq(c2)


def directional_integrand(c1: A, c2: A, c1p: A, c2p: A, s: A) -> A:
    """(sigma.g) c1_0^2 c2p_0^2: singles out the first axis, so not rotation invariant."""
    return dot(s, c1 - c2) * c1[..., 0] ** 2 * c2p[..., 0] ** 2


@pytest.mark.parametrize("d", [2, 3])
def test_invariance_trick_equals_general_quadrature(d: int) -> None:
    ti, tj, mu, alpha = PARAMS[0]
    trick = pair_integral(invariant_integrand, ti, tj, mu, alpha, d, n=5)
    general = pair_integral(
        invariant_integrand, ti, tj, mu, alpha, d, n=5, rotation_invariant=False, n_sphere=5
    )
    assert general == pytest.approx(trick, rel=1e-12)


@pytest.mark.parametrize("d", [2, 3])
def test_general_quadrature_for_directional_integrand(d: int) -> None:
    """The general quadrature is right for a non-invariant F (Monte Carlo agrees), the trick is
    not (so the requirement documented in pair_integral is real)."""
    ti, tj, mu, alpha = PARAMS[0]
    general = pair_integral(
        directional_integrand, ti, tj, mu, alpha, d, n=4, rotation_invariant=False, n_sphere=4
    )
    assert general == pytest.approx(
        pair_integral(
            directional_integrand, ti, tj, mu, alpha, d, n=6, rotation_invariant=False, n_sphere=6
        ),
        rel=1e-12,
    )
    mc = pair_integral(directional_integrand, ti, tj, mu, alpha, d, method="montecarlo", seed=7)
    assert isinstance(mc, MCResult)
    assert abs(mc.mean - general) < 4 * mc.stderr
    assert mc.stderr < 1e-2 * abs(general)
    trick = pair_integral(directional_integrand, ti, tj, mu, alpha, d, n=4)
    assert abs(trick - general) > 1e-3 * abs(general)


def test_argument_checks() -> None:
    with pytest.raises(ValueError, match="d = 2, 3 only, got d=4"):
        pair_integral(invariant_integrand, 1.0, 1.0, 0.5, 1.0, 4, rotation_invariant=False)
    with pytest.raises(ValueError, match="unknown method 'simpson'"):
        pair_integral(invariant_integrand, 1.0, 1.0, 0.5, 1.0, 3, method="simpson")
    with pytest.raises(ValueError, match="theta_i, theta_j must be positive"):
        pair_integral_nosigma(lambda c1, c2: 1.0, -1.0, 1.0, 3)
    with pytest.raises(ValueError, match="d must be >= 2, got 1"):
        pair_integral_nosigma(lambda c1, c2: 1.0, 1.0, 1.0, 1)
