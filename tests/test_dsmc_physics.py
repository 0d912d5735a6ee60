"""DSMC against exact limits and kinetic theory (review Secs. 3, 4).

Statistical criteria only: a DSMC value passes when it lies within max(3 standard errors,
1 %) of theory (temperature ratios) or within 3 standard errors (a2, cooling rate). The seeds are
fixed, so the outcome is reproducible. The longer runs need the numba backend to stay fast.
"""

import functools
import math

import numpy as np
import pytest
from scipy.optimize import brentq, root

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


def a2_sonine(alpha: float, d: int) -> float:
    """Monocomponent a2 of Eq. 3.27."""
    a = alpha
    return 16 * (1 - a) * (1 - 2 * a * a) / (25 + 24 * d - (57 - 8 * d) * a - 2 * (1 - a) * a * a)


def zeta_mono(alpha: float, d: int, a2: float) -> float:
    """Monocomponent zeta* in the first Sonine approximation (Eq. 3.32 pattern)."""
    k = math.sqrt(2) * math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2))
    return k * (1 - alpha * alpha) * (1 + 3 * a2 / 16)


def test_maxwellian_theory_helpers():
    # mechanically equivalent species: equipartition and the monocomponent cooling rate
    mix = Mixture([1.0, 1.0], [1.0, 1.0], [0.3, 0.7], 0.7)
    np.testing.assert_allclose(gamma_maxwellian(mix), 1.0, atol=1e-12)
    np.testing.assert_allclose(zeta_maxwellian(mix, np.ones(2)), zeta_mono(0.7, 3, 0.0))
    # tracer limit with elastic host (Eq. 3.28)
    mix = Mixture([2.0, 1.0], [1.0, 1.0], [1e-9, 1 - 1e-9], [[1.0, 0.6], [0.6, 1.0]])
    g = gamma_maxwellian(mix)
    assert g[0] / g[1] == pytest.approx((1 + 0.6) / (2 + 0.4 * 0.5), rel=1e-6)


# --- exact limits --------------------------------------------------------------------------
def test_elastic_runs_keep_energy_and_relax_to_equipartition():
    mix = Mixture([5.0, 1.0], [2.0, 1.0], [0.3, 0.7], 1.0)
    res = simulate(mix, particles=3000, collisions_per_particle=30, replicas=3, seed=2,
                   T0=[4.0, 0.5], substep=0.02, backend="numpy")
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


@functools.cache
def _mono(d: int, alpha: float):
    return simulate(Mixture([1.0], [1.0], [1.0], alpha, d=d), particles=20000,
                    collisions_per_particle=60, replicas=4, seed=5)


@needs_numba
@pytest.mark.parametrize("d,alpha", [(3, 0.9), (3, 0.6), (2, 0.9), (2, 0.6)])
def test_monocomponent_haff_law_with_the_first_sonine_cooling_rate(d, alpha):
    res = _mono(d, alpha)
    theory = zeta_mono(alpha, d, a2_sonine(alpha, d))
    assert abs(res.zeta_mean - theory) < 3 * res.zeta_stderr
    # Haff's law, T(t) = T(t_c) / (1 + zeta(t_c)(t - t_c)/2)^2: T^(-1/2) grows linearly in t with
    # slope zeta* nu(T = 1)/2; in units of t0 = l_11/v_th(0) (n = sigma = m = T(0) = 1) the
    # slope is zeta*/(2 sqrt(2) B_(d-1)), B_(d-1) the unit-ball volume of the cross section.
    c = res.cut
    slopes = [np.polyfit(res.t_over_t0[r, c:], np.exp(-0.5 * res.log_temperature[r, c:]), 1)[0]
              for r in range(res.t_over_t0.shape[0])]
    slopes = np.array(slopes) * 2 * math.sqrt(2) * unit_ball_volume(d - 1)
    assert abs(slopes.mean() - theory) < 3 * slopes.std(ddof=1) / math.sqrt(slopes.size)
    # ... with a constant reduced cooling rate: no drift between the halves of the HCS part
    half = (res.zeta.shape[1] + c) // 2
    early, late = res.zeta[:, c:half].mean(axis=1), res.zeta[:, half:].mean(axis=1)
    drift = late.mean() - early.mean()
    assert abs(drift) < 3 * math.hypot(early.std(ddof=1), late.std(ddof=1)) / 2


A2_OFF = pytest.mark.xfail(strict=False, reason=(
    "Eq. 3.27 (first Sonine, linearised) is not exact: the DSMC a2 lies below it by "
    "0.0009-0.0049 (6-20 %) for alpha in [0.6, 0.95], d = 2 and 3 (N = 5e4, 4 replicas, 100 "
    "collisions per particle; an independent sequential DSMC with uniform sigma agrees); "
    "see docs/dsmc.md"))


@needs_numba
@pytest.mark.parametrize("d,alpha", [(3, 0.9), pytest.param(3, 0.6, marks=A2_OFF),
                                     pytest.param(2, 0.9, marks=A2_OFF),
                                     pytest.param(2, 0.6, marks=A2_OFF)])
def test_monocomponent_a2_agrees_with_eq_3_27(d, alpha):
    res = _mono(d, alpha)
    assert abs(res.a2_mean[0] - a2_sonine(alpha, d)) < 3 * res.a2_stderr[0]


@needs_numba
@pytest.mark.parametrize("d,alpha", [(3, 0.9), (3, 0.6), (2, 0.9), (2, 0.6)])
def test_monocomponent_a2_accuracy_of_eq_3_27(d, alpha):
    """How far the first Sonine approximation is from the DSMC a2 (not a statistical test):
    same sign, DSMC below Eq. 3.27 by less than a quarter of |a2|."""
    res = _mono(d, alpha)
    theory = a2_sonine(alpha, d)
    assert res.a2_mean[0] < theory + 3 * res.a2_stderr[0]
    assert abs(res.a2_mean[0] - theory) < 0.25 * abs(theory)


@needs_numba
@pytest.mark.parametrize("d,mass_ratio,size_ratio", [(3, 4.0, 1.0), (2, 0.25, 2.0)])
def test_tracer_in_an_elastic_host_follows_eq_3_28(d, mass_ratio, size_ratio):
    """Eq. 3.28 (Martin-Piasecki): a tracer in an elastic host is exactly Maxwellian with
    T_1/T_2 = (1 + alpha_12)/(2 + (1 - alpha_12) m_2/m_1), in any d and for any sizes. With a
    tracer fraction of 2 % the host cools slowly; the O(x_1) shift is taken from Eq. 3.18 (which
    reduces to Eq. 3.28 as x_1 -> 0), the remainder is the O(x_1) non-Gaussian part."""
    alpha = [[1.0, 0.5], [0.5, 1.0]]
    mix = Mixture([mass_ratio, 1.0], [size_ratio, 1.0], [0.02, 0.98], alpha, d=d)
    res = simulate(mix, particles=40000, collisions_per_particle=40, replicas=4, seed=12)
    ratio = res.ratio()
    limit = Mixture([mass_ratio, 1.0], [size_ratio, 1.0], [1e-9, 1 - 1e-9], alpha, d=d)
    g0 = gamma_maxwellian(limit)
    assert g0[0] / g0[1] == pytest.approx(1.5 / (2 + 0.5 / mass_ratio), rel=1e-6)
    g = gamma_maxwellian(Mixture([mass_ratio, 1.0], [size_ratio, 1.0], [0.02, 0.98], alpha, d=d))
    assert abs(ratio.mean - g[0] / g[1]) < max(3 * ratio.stderr, 0.01 * g[0] / g[1])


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


def _run_vs_maxwellian(params: dict, alpha: float, particles: int):
    mix = Mixture(alpha=alpha, **params)
    res = simulate(mix, particles=particles, collisions_per_particle=60, replicas=4, seed=7)
    actual = Mixture(params["masses"], params["diameters"], res.counts / res.counts.sum(),
                     alpha, params.get("phi", 0.0), params.get("d", 3))
    return res, gamma_maxwellian(actual)


def _agrees(res, theory):
    tol = np.maximum(3 * res.gamma_stderr, 0.01 * theory)
    return np.abs(res.gamma_mean - theory) <= tol


MAXWELLIAN_OFF = pytest.mark.xfail(strict=True, reason=(
    "the Maxwellian theory (a2 = 0) is not enough at alpha = 0.5 for sigma_1/sigma_2 = 2 at "
    "phi = 0.1: the DSMC T_1/T is 1.5 % above it (3 standard errors are 0.6 %); needs Sonine"))


@needs_numba
@pytest.mark.parametrize("name,alpha", [
    *[(n, a) for n in BINARIES for a in (0.5, 0.8) if (n, a) != (FIG6B, 0.5)],
    pytest.param(FIG6B, 0.5, marks=MAXWELLIAN_OFF)])
def test_binary_temperature_ratios_agree_with_theory(name, alpha):
    res, theory = _run_vs_maxwellian(BINARIES[name], alpha, 20000)
    assert res.stationary_ok
    assert np.all(_agrees(res, theory)), (res.gamma_mean, res.gamma_stderr, theory)


@needs_numba
@pytest.mark.parametrize("name,alpha", [(n, a) for n in TERNARIES for a in (0.5, 0.8)])
def test_ternary_temperature_ratios_agree_with_theory(name, alpha):
    res, theory = _run_vs_maxwellian(TERNARIES[name], alpha, 24000)
    assert res.stationary_ok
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


def _hcs_solver():
    """granmix_sym.hcs(mixture, approximation=...) if it exists (written in parallel)."""
    try:
        from granmix_sym import hcs
    except ImportError:
        pytest.skip("granmix_sym.hcs is not available yet")
    return getattr(hcs, "hcs", hcs)


SONINE_CASES = {  # fig. 3 (m1/m2 = 5) and fig. 4 (alpha_11 = 0.9, alpha_22 = 0.5, alpha_12 = 0.7)
    "fig3 m1/m2=5 alpha=0.5": (dict(masses=[5.0, 1.0], diameters=[1.0, 1.0],
                                    fractions=[0.5, 0.5]), 0.5),
    "fig3 m1/m2=5 alpha=0.8": (dict(masses=[5.0, 1.0], diameters=[1.0, 1.0],
                                    fractions=[0.5, 0.5]), 0.8),
    "fig4 alpha_12=0.7": (dict(masses=[1.0, 1.0], diameters=[1.0, 1.0], fractions=[0.5, 0.5]),
                          [[0.9, 0.7], [0.7, 0.5]]),
}


@needs_numba
@pytest.mark.parametrize("name", list(SONINE_CASES))
def test_temperature_ratios_agree_with_sonine_3_24(name):
    solver = _hcs_solver()
    params, alpha = SONINE_CASES[name]
    mix = Mixture(alpha=alpha, **params)
    res = simulate(mix, particles=20000, collisions_per_particle=60, replicas=4, seed=10)
    theory = np.asarray(solver(mix, approximation="sonine-3.24").gamma)
    assert np.all(_agrees(res, theory)), (res.gamma_mean, res.gamma_stderr, theory)
