"""DSMC against exact limits and kinetic theory (review Secs. 3, 4).

Statistical criteria: a temperature ratio passes within max(3 standard errors, 1 %) of
theory (issue 4); a2 and zeta* within 3 standard errors plus the stated error of the theory
(the truncation error of a Sonine expansion, estimated from the next lower order). The
reference for a2 and zeta* of identical particles is the Sonine expansion carried to K = 5 with
exact collision moments (sonine_hcs below), independent of the DSMC and of the project's
symbolic engine. The seeds are fixed, so the outcome is reproducible. The longer runs need the
numba backend to stay fast.
"""

import functools
import math

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve, root
from scipy.special import eval_genlaguerre, roots_genlaguerre, roots_hermite, roots_legendre

from granmix_sym import Mixture
from granmix_sym.dsmc import accel, simulate
from granmix_sym.dsmc.collide import unit_ball_volume

needs_numba = pytest.mark.skipif(
    not accel.AVAILABLE, reason="long DSMC runs need the numba backend (pip install numba)")


# --- independent theory ------------------------------------------------------------------
def zeta_maxwellian(mix: Mixture, gamma: np.ndarray) -> np.ndarray:
    """Partial cooling rates zeta_i^(0) of Eq. 3.18 (a2 = 0), units n sigma_bar^(d-1) v_th."""
    d = mix.d
    theta = mix.masses / (mix.m_bar * gamma)
    ti, tj = theta[:, None], theta[None, :]
    mu_ji = mix.mu.T
    one_a = 1.0 + mix.alpha
    bracket = 1.0 - 0.5 * mu_ji * one_a * (ti + tj) / tj
    terms = (mix.fractions[None, :] * mix.chi * (mix.sigma_ij / mix.sigma_bar) ** (d - 1) * mu_ji
             * one_a * np.sqrt((ti + tj) / (ti * tj)) * bracket)
    return 4.0 * math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2)) * terms.sum(axis=1)


def gamma_maxwellian(mix: Mixture) -> np.ndarray:
    """T_i/T from zeta_1 = ... = zeta_s (Eq. 3.11) with Eq. 3.18 and sum_i x_i gamma_i = 1."""
    x = mix.fractions
    if mix.s == 2:
        def diff(g1):
            g = np.array([g1, (1.0 - x[0] * g1) / x[1]])
            z = zeta_maxwellian(mix, g)
            return z[0] - z[1]
        g1 = brentq(diff, 1e-6, (1.0 - 1e-9) / x[0], xtol=1e-14)
        return np.array([g1, (1.0 - x[0] * g1) / x[1]])

    def full(gs):
        g = np.append(gs, (1.0 - x[:-1] @ gs) / x[-1])
        return g

    sol = root(lambda gs: (z := zeta_maxwellian(mix, full(gs)))[:-1] - z[-1], np.ones(mix.s - 1))
    g = full(sol.x)
    z = zeta_maxwellian(mix, g)
    assert np.max(np.abs(z - z[-1])) < 1e-9 * z[-1]
    return g


def a2_eq_3_26(alpha: float, d: int) -> float:
    """Monocomponent a2 of Eq. 3.26 (linearised Eq. 3.21)."""
    a = alpha
    return 16 * (1 - a) * (1 - 2 * a * a) / (9 + 24 * d - (41 - 8 * d) * a + 30 * (1 - a) * a * a)


def a2_eq_3_27(alpha: float, d: int) -> float:
    """Monocomponent a2 of Eq. 3.27 (linearised Eq. 3.24)."""
    a = alpha
    return 16 * (1 - a) * (1 - 2 * a * a) / (25 + 24 * d - (57 - 8 * d) * a - 2 * (1 - a) * a * a)


def zeta_mono(alpha: float, d: int, a2: float) -> float:
    """Monocomponent zeta* in the first Sonine approximation (Eq. 3.32 pattern)."""
    k = math.sqrt(2) * math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))
    return k * (1 - alpha * alpha) * (1 + 3 * a2 / 16)


# --- converged Sonine expansion of the monocomponent HCS (independent reference) -----------
def sonine_collision_moments(d: int, alpha: float, K: int) -> np.ndarray:
    """I[p, k, l] = ∫dc1 dc2 ∫dsigma Theta(sigma.g)(sigma.g) phi_M(c1) phi_M(c2) S_k(c1^2)
    S_l(c2^2) [c1'^(2p) - c1^(2p)], p, k, l = 0..K, for identical particles (theta = 1,
    phi_M = pi^(-d/2) exp(-c^2), S_k = L_k^(d/2-1), Eq. 2.4 with mu = 1/2), in units of nu.

    Exact tensor Gauss quadrature: with G = (c1 + c2)/2, g = c1 - c2 = r e_d and sigma in the
    (e_1, e_d) plane, the integrand is a polynomial in (G, r) of degree <= 6K times
    exp(-2 G^2 - r^2/2); G-odd terms vanish, so only even powers of r and of sin(theta) remain.
    Gauss-Hermite (G), generalised Gauss-Laguerre in s = r^2/2 and Gauss-Legendre in cos(theta)
    (d = 3) or sin(theta) (d = 2) integrate it exactly.
    """
    n_g, n_s, n_a = 3 * K + 1, 3 * K // 2 + 1, 2 * K + 2
    y, wy = roots_hermite(n_g)
    gx, wg = y / math.sqrt(2.0), wy / math.sqrt(2.0)  # weight exp(-2 x^2)
    s, ws = roots_genlaguerre(n_s, (d - 1) / 2)
    r, wr = np.sqrt(2.0 * s), ws * 2.0 ** ((d - 1) / 2)  # weight r^d exp(-r^2/2) on [0, inf)
    t, wt = roots_legendre(n_a)
    if d == 3:  # ∫dsigma Theta (sigma.g_hat) = 2 pi ∫_0^1 c dc (azimuth by symmetry)
        c, wc = 0.5 * (t + 1.0), 0.25 * wt * (t + 1.0)
        grid = np.meshgrid(gx, gx, gx, r, c, indexing="ij")
        w = np.einsum("a,b,c,e,f->abcef", wg, wg, wg, wr, wc) * 8.0 / math.pi
        G, R, C = grid[:3], grid[3], grid[4]
        sig = [np.sqrt(1.0 - C * C), 0.0, C]
    else:  # ∫_{-pi/2}^{pi/2} dtheta cos(theta) = ∫_{-1}^{1} d sin(theta)
        grid = np.meshgrid(gx, gx, r, t, indexing="ij")
        w = np.einsum("a,b,e,f->abef", wg, wg, wr, wt) * 2.0 / math.pi
        G, R, SN = grid[:2], grid[2], grid[3]
        C = np.sqrt(1.0 - SN * SN)
        sig = [SN, C]
    c1 = [G[i] + (0.5 * R if i == d - 1 else 0.0) for i in range(d)]
    c2 = [G[i] - (0.5 * R if i == d - 1 else 0.0) for i in range(d)]
    c1p = [c1[i] - 0.5 * (1.0 + alpha) * R * C * sig[i] for i in range(d)]
    x1, x2, x1p = (sum(v * v for v in c) for c in (c1, c2, c1p))
    a = d / 2 - 1
    flat = w.size
    s1 = np.stack([eval_genlaguerre(k, a, x1) for k in range(K + 1)]).reshape(K + 1, flat)
    s2 = np.stack([eval_genlaguerre(k, a, x2) for k in range(K + 1)]).reshape(K + 1, flat)
    psi = np.stack([x1p**p - x1**p for p in range(K + 1)]).reshape(K + 1, flat)
    return np.einsum("pn,kn,ln,n->pkl", psi, s1, s2, w.reshape(flat), optimize=True)


def sonine_maxwell_moments(d: int, K: int) -> np.ndarray:
    """M[p, k] = <c^(2p) S_k(c^2)> over phi_M."""
    a = d / 2 - 1
    x, w = roots_genlaguerre(K + 2, a)
    w = w / math.gamma(a + 1)
    return np.array([[np.sum(w * x**p * eval_genlaguerre(k, a, x)) for k in range(K + 1)]
                     for p in range(K + 1)])


@functools.cache
def sonine_hcs(d: int, alpha: float, K: int) -> tuple[np.ndarray, float]:
    """HCS of identical particles with phi = phi_M (1 + sum_{k=2..K} a_k S_k), all nonlinear
    terms kept: the moments c^(2p), p = 2..K, of Eq. 3.13, -p zeta* <c^(2p)> = ∫c^(2p) J*
    (Eq. 3.19 for p = 2), with zeta* = -(2/d) ∫c^2 J*. Returns ((a_2, ..., a_K), zeta*)."""
    moments = sonine_collision_moments(d, alpha, K)
    maxwell = sonine_maxwell_moments(d, K)

    def full(a):
        return np.concatenate(([1.0, 0.0], a))

    def equations(a):
        j = np.einsum("pkl,k,l->p", moments, full(a), full(a))
        return (j - np.arange(K + 1) * (2 / d) * j[1] * (maxwell @ full(a)))[2:]

    a = fsolve(equations, np.zeros(K - 1), xtol=1e-13)
    return a, float(-(2 / d) * np.einsum("kl,k,l->", moments[1], full(a), full(a)))


SONINE_ORDER = 5  # converged reference: K = 5, truncation error estimated by |K=5 - K=4|


def a2_reference(d: int, alpha: float) -> tuple[float, float, float]:
    """(a2, its truncation error |a2(K) - a2(K-1)|, a3) of the converged Sonine expansion."""
    a, _ = sonine_hcs(d, alpha, SONINE_ORDER)
    lower, _ = sonine_hcs(d, alpha, SONINE_ORDER - 1)
    return float(a[0]), abs(float(a[0] - lower[0])), float(a[1])


@pytest.mark.parametrize("d", [2, 3])
def test_sonine_reference_reproduces_eqs_3_18_3_26_and_3_27(d):
    """First Sonine, linearised, from the exact quadrature moments: Eqs. 3.26 and 3.27."""
    for alpha in (0.3, 0.6, 0.9):
        m = sonine_collision_moments(d, alpha, 2)
        c4 = sonine_maxwell_moments(d, 2)[2, 0]  # <c^4> = d(d+2)/4
        zeta0, zeta1 = -(2 / d) * m[1, 0, 0], -(2 / d) * (m[1, 2, 0] + m[1, 0, 2])
        lam0, lam1 = m[2, 0, 0], m[2, 2, 0] + m[2, 0, 2]
        assert zeta0 == pytest.approx(zeta_mono(alpha, d, 0.0), rel=1e-12)  # Eq. 3.18
        # Eq. 3.21 -> 3.26: -2 <c^4> (zeta0 + zeta1 a2)(1 + a2) = lam0 + lam1 a2, linearised
        a2_21 = -(2 * c4 * zeta0 + lam0) / (lam1 + 2 * c4 * (zeta0 + zeta1))
        # Eq. 3.24 -> 3.27: -2 <c^4> (zeta0 + zeta1 a2) = lam0 + (lam1 - lam0) a2
        a2_24 = -(2 * c4 * zeta0 + lam0) / (lam1 - lam0 + 2 * c4 * zeta1)
        assert a2_21 == pytest.approx(a2_eq_3_26(alpha, d), rel=1e-10, abs=1e-14)
        assert a2_24 == pytest.approx(a2_eq_3_27(alpha, d), rel=1e-10, abs=1e-14)


# --- exact limits --------------------------------------------------------------------------
def test_elastic_runs_keep_energy_and_relax_to_equipartition():
    """The heavy species (m = 5, sigma = 2) relaxes over ~10 collisions per particle; 60 are
    run so that the MSER cut can drop the transient without a residual bias."""
    mix = Mixture([5.0, 1.0], [2.0, 1.0], [0.3, 0.7], 1.0)
    res = simulate(mix, particles=3000, collisions_per_particle=60, replicas=3, seed=2,
                   T0=[4.0, 0.5])
    assert np.max(np.abs(res.log_temperature)) < 1e-12  # total energy conserved
    assert np.max(np.abs(res.zeta)) < 1e-12
    assert np.all(res.gamma[:, 0, 0] > 1.5)  # started far from equipartition ...
    assert res.cut_collisions_per_particle > 0.5  # ... so the transient cut is not zero
    assert np.all(np.abs(res.gamma_mean - 1.0) < 3 * res.gamma_stderr)
    assert np.all(np.abs(res.a2_mean) < 3 * res.a2_stderr)


@needs_numba
@pytest.mark.parametrize("d", [2, 3])
def test_elastic_monocomponent_is_maxwellian(d):
    res = simulate(Mixture([1.0], [1.0], [1.0], 1.0, d=d), particles=20000,
                   collisions_per_particle=40, replicas=4, seed=4)
    assert abs(res.a2_mean[0]) < 3 * res.a2_stderr[0]
    assert res.a2_stderr[0] < 2e-3


MONO_CASES = [(3, 0.6), (3, 0.9), (2, 0.7), (2, 0.9)]


@functools.cache
def _mono(d: int, alpha: float):
    return simulate(Mixture([1.0], [1.0], [1.0], alpha, d=d), particles=50000,
                    collisions_per_particle=100, replicas=4, seed=5)


@needs_numba
@pytest.mark.parametrize("d,alpha", MONO_CASES)
def test_monocomponent_haff_law_with_the_first_sonine_cooling_rate(d, alpha):
    """Haff's law T(t) = T(t_c)/(1 + zeta(t_c)(t - t_c)/2)^2 with zeta* of the first Sonine
    approximation (Eq. 3.32 pattern, a2 of Eq. 3.27), up to the error that zeta* inherits from
    that a2: delta zeta*/zeta_M = (3/16) delta a2 (a few 1e-4 relative)."""
    res = _mono(d, alpha)
    c = res.cut
    # (1) T^(-1/2) grows linearly in t, slope zeta* nu(T = 1)/2; in units of t0 = l_11/v_th(0)
    # (n = sigma = m = T(0) = 1) the slope is zeta*/(2 sqrt(2) B_(d-1)). Over the HCS part of
    # every replica the chord slope of T^(-1/2) against t/t0 must equal the time average of the
    # energy-loss estimate (1 - T_end)/sum T nu dtau of the same intervals: this checks the
    # time axis (Lambda bookkeeping, t0 of l_11) against the energy balance. The two weight the
    # O(1 %) fluctuations of zeta* inside an interval differently (uniformly in time vs with
    # T^(3/2), T falling by up to 10 % per interval), hence rtol = 5e-4; a time-axis error
    # (Lambda taken at the wrong end of an interval: 5 %) or a wrong t0 is far larger.
    y = np.exp(-0.5 * res.log_temperature[:, c:])
    t = res.t_over_t0[:, c:]
    chord = (y[:, -1] - y[:, 0]) / (t[:, -1] - t[:, 0]) * 2 * math.sqrt(2) * unit_ball_volume(d - 1)
    dt = np.diff(t, axis=1)
    weighted = np.sum(res.zeta[:, c:] * dt, axis=1) / np.sum(dt, axis=1)
    np.testing.assert_allclose(chord, weighted, rtol=5e-4)
    # ... and T^(-1/2) is a straight line: the least-squares slope agrees within the scatter
    fit = np.array([np.polyfit(t[r], y[r], 1)[0] for r in range(t.shape[0])])
    fit *= 2 * math.sqrt(2) * unit_ball_volume(d - 1)
    assert abs(fit.mean() - chord.mean()) < 3 * res.zeta_stderr
    # (2) the value: first Sonine theory within 3 SE + the a2 error it inherits ...
    a2_ref, a2_trunc, _ = a2_reference(d, alpha)
    zeta_m = zeta_mono(alpha, d, 0.0)
    inherited = 3 / 16 * zeta_m * (abs(a2_ref - a2_eq_3_27(alpha, d)) + a2_trunc)
    first_sonine = zeta_mono(alpha, d, a2_eq_3_27(alpha, d))
    assert abs(res.zeta_mean - first_sonine) < 3 * res.zeta_stderr + inherited
    # ... and the converged Sonine expansion within 3 SE + its truncation error
    _, zeta_ref = sonine_hcs(d, alpha, SONINE_ORDER)
    _, zeta_lower = sonine_hcs(d, alpha, SONINE_ORDER - 1)
    assert abs(res.zeta_mean - zeta_ref) < 3 * res.zeta_stderr + abs(zeta_ref - zeta_lower)
    # (3) a constant reduced cooling rate: no drift between the halves of the HCS part
    half = (res.zeta.shape[1] + c) // 2
    early, late = res.zeta[:, c:half].mean(axis=1), res.zeta[:, half:].mean(axis=1)
    drift = late.mean() - early.mean()
    assert abs(drift) < 3 * math.hypot(early.std(ddof=1), late.std(ddof=1)) / 2


@needs_numba
@pytest.mark.parametrize("d,alpha", MONO_CASES)
def test_monocomponent_a2_agrees_with_the_converged_sonine_expansion(d, alpha):
    """DSMC a2 vs the Sonine expansion carried to K = 5 (nonlinear, exact moments): within
    3 SE + the truncation error |a2(K=5) - a2(K=4)|. A DSMC bias of the size of the first
    Sonine error (1e-3 .. 5e-3, next test) fails here."""
    res = _mono(d, alpha)
    a2_ref, trunc, _ = a2_reference(d, alpha)
    assert abs(res.a2_mean[0] - a2_ref) < 3 * res.a2_stderr[0] + trunc


@needs_numba
@pytest.mark.parametrize("d,alpha", MONO_CASES)
def test_monocomponent_a2_accuracy_of_eqs_3_26_and_3_27(d, alpha):
    """Eqs. 3.26/3.27 (first Sonine, linearised) neglect a3 (and a2^2): the DSMC a2 lies below
    them by 1e-3 .. 5e-3 for alpha in [0.6, 0.9] (6-20 %; docs/dsmc.md). Stated bound: the
    feedback of the neglected a3 on a2, |delta a2| < |a3|/2 (it is 0.24-0.31 |a3| in the
    converged expansion), plus 3 SE."""
    res = _mono(d, alpha)
    _, _, a3 = a2_reference(d, alpha)
    for first_sonine in (a2_eq_3_26(alpha, d), a2_eq_3_27(alpha, d)):
        assert abs(res.a2_mean[0] - first_sonine) < 3 * res.a2_stderr[0] + abs(a3) / 2
        assert res.a2_mean[0] < first_sonine  # the sign of the deviation (a3 < 0)


TRACER_ALPHA = [[1.0, 0.5], [0.5, 1.0]]
TRACER_X1 = 0.02


def _hcs():
    """granmix_sym.hcs.hcs (the HCS solver, written in parallel) or skip."""
    try:
        from granmix_sym.hcs import hcs
    except ImportError:
        pytest.skip("granmix_sym.hcs is not available yet")
    return hcs


@needs_numba
@pytest.mark.parametrize("d,mass_ratio,size_ratio", [(3, 4.0, 1.0), (2, 0.25, 2.0)])
def test_tracer_in_an_elastic_host_follows_eq_3_28(d, mass_ratio, size_ratio):
    """Eq. 3.28 (Martin-Piasecki): a tracer in an elastic host is exactly Maxwellian with
    T_1/T_2 = (1 + alpha_12)/(2 + (1 - alpha_12) m_2/m_1). The DSMC needs x_1 > 0: the host
    then cools at a rate O(x_1) and T_1/T_2 moves by O(x_1) (+2.9 % for m_1/m_2 = 4, d = 3 at
    x_1 = 0.02, about twice the 1 % tolerance), so the DSMC is compared with the theory at the
    same x_1, whose x_1 -> 0 limit is Eq. 3.28; x_1 = 0.02 with N = 1e5 keeps 2000 tracers (the
    statistical error is set by N x_1)."""
    hcs = _hcs()
    params = ([mass_ratio, 1.0], [size_ratio, 1.0])
    limit = hcs(Mixture(*params, [0.0, 1.0], TRACER_ALPHA, d=d), "sonine-3.24")
    eq_3_28 = 1.5 / (2 + 0.5 / mass_ratio)
    assert float(limit.temperature_ratio(0, 1)) == pytest.approx(eq_3_28, rel=1e-10)
    np.testing.assert_allclose(limit.a2, 0.0, atol=1e-12)  # the tracer is Maxwellian
    mix = Mixture(*params, [TRACER_X1, 1 - TRACER_X1], TRACER_ALPHA, d=d)
    res = simulate(mix, particles=100000, collisions_per_particle=60, replicas=4, seed=12)
    theory = hcs(mix, "sonine-3.24")
    ratio, expected = res.ratio(), float(theory.temperature_ratio(0, 1))
    assert abs(ratio.mean - expected) < max(3 * ratio.stderr, 0.01 * expected)
    assert abs(res.a2_mean[0] - theory.a2[0]) < 3 * res.a2_stderr[0] + 1e-3


# --- temperature ratios of mixtures vs theory ------------------------------------------------
BINARIES = {  # fig. 3 mixtures (sigma_1 = sigma_2, x_1 = 1/2, phi = 0) and a 2D one
    "m1/m2=0.5": dict(masses=[0.5, 1.0], diameters=[1.0, 1.0], fractions=[0.5, 0.5]),
    "m1/m2=3": dict(masses=[3.0, 1.0], diameters=[1.0, 1.0], fractions=[0.5, 0.5]),
    "m1/m2=5": dict(masses=[5.0, 1.0], diameters=[1.0, 1.0], fractions=[0.5, 0.5]),
    "fig6b sigma1/sigma2=2 phi=0.1": dict(masses=[1.0, 1.0], diameters=[2.0, 1.0],
                                          fractions=[1 / 9, 8 / 9], phi=0.1),
}
FIG6B = "fig6b sigma1/sigma2=2 phi=0.1"
TERNARIES = {  # figs. ternary_dilute and ternary_dense
    "dilute": dict(masses=[5.0, 2.0, 1.0], diameters=[1.0, 1.0, 1.0], fractions=[1 / 3] * 3),
    "dense phi=0.1": dict(masses=[5.0, 2.0, 1.0], diameters=[5 ** (1 / 3), 2 ** (1 / 3), 1.0],
                          fractions=[1 / 3] * 3, phi=0.1),
}


_ALL = BINARIES | {f"ternary {k}": v for k, v in TERNARIES.items()}
MIXTURES = {f"{name} alpha={a}": (params, a) for name, params in _ALL.items() for a in (0.5, 0.8)}
MIXTURES["fig4 alpha_12=0.7"] = (dict(masses=[1.0, 1.0], diameters=[1.0, 1.0],
                                      fractions=[0.5, 0.5]), [[0.9, 0.7], [0.7, 0.5]])


@functools.cache
def _mixture_run(name: str):
    """DSMC of MIXTURES[name] and the mixture with the realised fractions N_i/N."""
    params, alpha = MIXTURES[name]
    res = simulate(Mixture(alpha=alpha, **params), particles=24000, collisions_per_particle=60,
                   replicas=4, seed=7)
    actual = Mixture(params["masses"], params["diameters"], res.counts / res.counts.sum(),
                     alpha, params.get("phi", 0.0))
    return res, actual


def _agrees(res, theory):
    tol = np.maximum(3 * res.gamma_stderr, 0.01 * theory)
    return np.abs(res.gamma_mean - theory) <= tol


@needs_numba
@pytest.mark.parametrize("name", list(MIXTURES))
def test_temperature_ratios_agree_with_sonine_3_24(name):
    """Stationary T_i/T of three dilute binaries (fig. 3), a dense one (fig. 6b type), the
    ternaries of figs. ternary_dilute/ternary_dense and fig. 4's unequal alpha_ij: within
    max(3 SE, 1 %) of the HCS solver with a2 of Eq. 3.24 (issue 4)."""
    res, actual = _mixture_run(name)
    assert res.stationary_ok
    theory = _hcs()(actual, approximation="sonine-3.24").gamma
    assert np.all(_agrees(res, theory)), (res.gamma_mean, res.gamma_stderr, theory)


MAXWELLIAN_OFF = {  # measured: report, do not hide
    f"{FIG6B} alpha=0.5": "sigma_1/sigma_2 = 2 at phi = 0.1, alpha = 0.5: the DSMC T_1/T is "
                          "1.4 % above the Maxwellian theory (3 SE = 0.4 %); sonine-3.24 is "
                          "within 0.16 %",
}


@needs_numba
@pytest.mark.parametrize("name", [
    pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=MAXWELLIAN_OFF[n]))
    if n in MAXWELLIAN_OFF else n for n in MIXTURES])
def test_temperature_ratios_agree_with_the_maxwellian_theory(name):
    """The same runs against the Maxwellian theory (Eq. 3.18 in Eq. 3.11, independent helper
    above): the review finds it 'practically indistinguishable' from Sonine for T_i/T."""
    res, actual = _mixture_run(name)
    theory = gamma_maxwellian(actual)
    assert np.all(_agrees(res, theory)), (res.gamma_mean, res.gamma_stderr, theory)


@needs_numba
@pytest.mark.parametrize("mass_ratio", [3.0, 10.0])
def test_same_mass_spheres_are_density_independent_in_enskog(mass_ratio):
    """Fig. 6(a): sigma_1 = sigma_2, x_1 = 1/2 gives chi_11 = chi_12 = chi_22, so the Enskog
    T_1/T_2 does not depend on phi (DSMC confirms it, review Sec. 4.2)."""
    base = dict(masses=[mass_ratio, 1.0], diameters=[1.0, 1.0], fractions=[0.5, 0.5], alpha=0.8)
    dilute = simulate(Mixture(**base), particles=20000, collisions_per_particle=60, replicas=4,
                      seed=8).ratio()
    dense = simulate(Mixture(**base, phi=0.2), particles=20000, collisions_per_particle=60,
                     replicas=4, seed=9).ratio()
    assert abs(dilute.mean - dense.mean) < 3 * math.hypot(dilute.stderr, dense.stderr)
