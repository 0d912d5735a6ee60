"""DSMC collision stage: Eq. 2.4 conservation laws, impact-direction law, disjoint pairs."""

import math

import numpy as np
import pytest

from granmix_sym import Mixture
from granmix_sym.dsmc import accel
from granmix_sym.dsmc.collide import (
    PairTypes,
    collision_update,
    distinct_indices,
    energy_change,
    impact_directions,
    substep,
    unit_ball_volume,
)
from granmix_sym.dsmc.observables import flow_velocity, species_moments
from granmix_sym.dsmc.simulate import species_counts


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


@pytest.mark.parametrize("d", [2, 3])
def test_collision_rule_conserves_momentum_and_loses_energy_per_eq_2_4_2(d):
    rng = np.random.default_rng(0)
    k = 2000
    m1, m2 = rng.uniform(0.1, 10.0, k), rng.uniform(0.1, 10.0, k)
    v1, v2 = rng.normal(size=(k, d)) * 3, rng.normal(size=(k, d))
    sigma = _unit(rng.normal(size=(k, d)))
    alpha = rng.uniform(0.0, 1.0, k)
    mu12 = m1 / (m1 + m2)
    w1, w2 = collision_update(v1, v2, sigma, alpha, mu12)
    p_before = m1[:, None] * v1 + m2[:, None] * v2
    p_after = m1[:, None] * w1 + m2[:, None] * w2
    np.testing.assert_allclose(p_after, p_before, rtol=0, atol=1e-12 * np.abs(p_before).max())
    e_before = 0.5 * (m1 * np.sum(v1**2, -1) + m2 * np.sum(v2**2, -1))
    e_after = 0.5 * (m1 * np.sum(w1**2, -1) + m2 * np.sum(w2**2, -1))
    m_red = m1 * m2 / (m1 + m2)
    de = energy_change(v1 - v2, sigma, alpha, m_red)
    np.testing.assert_allclose(e_after - e_before, de, rtol=0, atol=1e-11 * e_before.max())
    # Eq. 2.4.1: the normal component of g is reversed and multiplied by alpha
    np.testing.assert_allclose(np.sum(sigma * (w1 - w2), -1),
                               -alpha * np.sum(sigma * (v1 - v2), -1), atol=1e-12 * 40)


@pytest.mark.parametrize("d", [2, 3])
def test_impact_directions_follow_the_hard_sphere_law(d):
    rng = np.random.default_rng(1)
    k = 200000
    g_hat = _unit(rng.normal(size=(k, d)))
    sigma = impact_directions(g_hat, rng)
    np.testing.assert_allclose(np.linalg.norm(sigma, axis=1), 1.0, atol=1e-12)
    c = np.sum(sigma * g_hat, axis=1)
    assert c.min() >= 0.0
    # density of c = sigma.g_hat proportional to c (1 - c^2)^((d-3)/2):
    # E[c] = 2/3 (d = 3), pi/4 (d = 2); E[c^2] = 1/2 (d = 3), 2/3 (d = 2)
    mean_c, mean_c2 = (2.0 / 3.0, 0.5) if d == 3 else (math.pi / 4.0, 2.0 / 3.0)
    assert abs(c.mean() - mean_c) < 5 * c.std() / math.sqrt(k)
    assert abs((c * c).mean() - mean_c2) < 5 * (c * c).std() / math.sqrt(k)
    # azimuthal isotropy around g_hat: the tangential part averages to zero
    tangential = sigma - c[:, None] * g_hat
    assert np.all(np.abs(tangential.mean(axis=0)) < 5 / math.sqrt(k))


def test_unit_ball_volume_gives_the_hard_sphere_cross_sections():
    assert unit_ball_volume(2) == pytest.approx(math.pi)  # pi sigma^2 (d = 3)
    assert unit_ball_volume(1) == pytest.approx(2.0)  # 2 sigma (d = 2)


@pytest.mark.parametrize("k", [1, 300, 2400, 9000])
def test_distinct_indices_are_distinct_uniform_and_leave_the_work_array_clean(k):
    rng = np.random.default_rng(2)
    lo, n = 500, 10000
    mark = np.full(20000, np.iinfo(np.int64).max, dtype=np.int64)
    hits = np.zeros(n)
    reps = 200
    for _ in range(reps):
        idx = distinct_indices(rng, lo, n, k, mark)
        assert idx.size == k and np.unique(idx).size == k
        assert idx.min() >= lo and idx.max() < lo + n
        hits[idx - lo] += 1
    assert np.all(mark == np.iinfo(np.int64).max)
    if k >= 300:  # every index equally likely: chi-square with n - 1 degrees of freedom
        expected = reps * k / n
        chi2 = np.sum((hits - expected) ** 2 / expected) / (1.0 - k / n)
        assert abs(chi2 - (n - 1)) < 6 * math.sqrt(2 * (n - 1))


def _cell(mixture, n, rng):
    counts = species_counts(mixture.fractions, n)
    u = rng.normal(size=(n, mixture.d)) / np.sqrt(np.repeat(mixture.masses, counts))[:, None]
    u -= flow_velocity(u, counts, mixture.masses)
    return counts, np.concatenate(([0], np.cumsum(counts)[:-1])), u


@pytest.mark.parametrize("d", [2, 3])
def test_substep_pairs_are_disjoint_and_conserve_momentum(d):
    rng = np.random.default_rng(3)
    mix = Mixture([4.0, 1.0, 0.5], [2.0, 1.0, 1.5], [0.2, 0.5, 0.3], 0.6, phi=0.1, d=d)
    counts, offsets, u = _cell(mix, 3000, rng)
    m_k = np.repeat(mix.masses, counts)
    types = PairTypes.build(mix, counts)
    omega = 3.0 * types.weight
    carry = np.zeros(types.i.size)
    mark = np.full(3000, np.iinfo(np.int64).max, dtype=np.int64)
    p0 = m_k @ u
    for _ in range(20):
        before = u.copy()
        e0 = 0.5 * np.sum(m_k * np.sum(u * u, axis=1))
        nc, de = substep(u, offsets, counts, types, omega, carry, 0.002, rng, mark)
        moved = np.any(u != before, axis=1)
        assert moved.sum() == 2 * nc  # each particle in at most one collision
        e1 = 0.5 * np.sum(m_k * np.sum(u * u, axis=1))
        assert e1 - e0 == pytest.approx(de, abs=1e-12 * e0)
    assert nc > 0
    np.testing.assert_allclose(m_k @ u, p0, atol=1e-12 * np.abs(m_k @ np.abs(u)).max())


def test_species_moments_of_a_maxwellian():
    rng = np.random.default_rng(4)
    mix = Mixture([2.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.9)
    counts, offsets, u = _cell(mix, 400000, rng)
    temps, a2 = species_moments(u, offsets, counts, mix.masses)
    np.testing.assert_allclose(temps, 1.0, atol=0.01)
    np.testing.assert_allclose(a2, 0.0, atol=0.01)


@pytest.mark.skipif(not accel.AVAILABLE, reason="numba not installed")
@pytest.mark.parametrize("d", [2, 3])
def test_numba_substeps_conserve_momentum_and_track_energy(d):
    rng = np.random.default_rng(5)
    mix = Mixture([4.0, 1.0], [2.0, 1.0], [0.3, 0.7], [[0.9, 0.7], [0.7, 0.5]], d=d)
    counts, offsets, u = _cell(mix, 5000, rng)
    u /= np.sqrt(np.sum(np.repeat(mix.masses, counts) * np.sum(u * u, axis=1)) / (d * 5000))
    m_k = np.repeat(mix.masses, counts)
    types = PairTypes.build(mix, counts)
    omega = 3.0 * types.weight
    p0, e0 = m_k @ u, 0.5 * np.sum(m_k * np.sum(u * u, axis=1))  # T = 2 e0 / (d N) = 1
    state = accel.seed_state(rng)
    mark = np.zeros(5000, dtype=np.uint8)
    nc, elapsed, loss, exposure = accel.advance(
        u, offsets, counts, types.i, types.j, types.weight, types.rate, types.alpha,
        types.mu_ij, types.m_red, omega, np.zeros(types.i.size), 0.01, 5000.0, 0, state, 1.0,
        mark, 1.0)
    assert nc >= 5000 and elapsed > 0 and 0 < exposure < elapsed
    np.testing.assert_allclose(m_k @ u, p0, atol=1e-12 * np.abs(m_k @ np.abs(u)).max())
    e1 = 0.5 * np.sum(m_k * np.sum(u * u, axis=1))
    assert 1.0 - e1 / e0 == pytest.approx(loss, rel=1e-10)  # bookkept loss = actual loss
    u += [0.3, -0.2, 0.1][:d]  # a flow velocity, for the raw-sum formulas of accel.moments
    flow, temps, a2 = accel.moments(u, offsets, counts, mix.masses)
    ref_temps, ref_a2 = species_moments(u, offsets, counts, mix.masses)
    np.testing.assert_allclose(temps, ref_temps, rtol=1e-12)
    np.testing.assert_allclose(a2, ref_a2, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(flow, flow_velocity(u, counts, mix.masses), atol=1e-14)
    with pytest.raises(ValueError, match="dtau too long"):  # more candidates than particles
        accel.advance(u, offsets, counts, types.i, types.j, types.weight, types.rate,
                      types.alpha, types.mu_ij, types.m_red, omega, np.zeros(types.i.size),
                      100.0, 1e9, 0, state, 1.0, mark, 1.0)
