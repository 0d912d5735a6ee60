"""The runtime collision integrals: generated kernels vs 50-digit mpmath, species sums, shapes."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from granmix_sym.generated import Lambda, omega, xi, zeta0, zeta1
from hypothesis import given, settings
from hypothesis import strategies as st
from kernel_checks import compare_kernel_to_mpmath, random_points

from granmix_sym import Mixture, collision_integrals

KERNELS = {"zeta0": zeta0, "zeta1": zeta1, "Lambda": Lambda, "omega": omega, "xi": xi}
FIELDS = ("zeta0", "zeta1", "Lambda0", "Lambda1", "omega", "xi")


def _derivative_scales(derivation):
    """X__dtheta_k crosses zero inside the domain; its natural size is |X| / theta_k."""
    scales = {}
    for out in derivation.outputs:
        base, sep, var = out.name.partition("__d")
        if sep:
            scales[out.name] = lambda point, refs, base=base, var=var: abs(refs[base]) / point[var]
    return scales


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_generated_kernels_match_mpmath_at_50_digits(derivation, name):
    """Values to 1e-12 relative; theta-derivatives to 1e-12 of max(|dX|, |X|/theta)."""
    d = derivation(name)
    compare_kernel_to_mpmath(d, KERNELS[name], random_points(d, 24, seed=11), rtol=1e-12,
                             scales=_derivative_scales(d))


def test_monocomponent_values():
    """One species: zeta* = sqrt(2) pi^((d-1)/2)/(d Gamma(d/2)) (1 - alpha^2) (cf. Eq. 3.32)."""
    from math import gamma, pi, sqrt

    for d in (2, 3, 4):
        for a in (0.0, 0.5, 0.9, 1.0):
            ci = collision_integrals(Mixture([2.0], [1.5], [1.0], a, d=d), [1.0])
            expected = sqrt(2) * pi ** ((d - 1) / 2) / (d * gamma(d / 2)) * (1 - a * a)
            assert ci.zeta0[0] == pytest.approx(expected, rel=1e-14, abs=1e-16)


def _split(mix: Mixture, k: int, share: float) -> Mixture:
    """The same mixture with species k split into two mechanically identical species."""
    def dup(v):
        return np.insert(v, k + 1, v[k])

    x = dup(mix.fractions.copy())
    x[k], x[k + 1] = share * mix.fractions[k], (1 - share) * mix.fractions[k]
    a = np.insert(np.insert(mix.alpha, k + 1, mix.alpha[k], axis=0), k + 1,
                  np.insert(mix.alpha, k + 1, mix.alpha[k], axis=0)[:, k], axis=1)
    return Mixture(dup(mix.masses), dup(mix.diameters), x, a, phi=mix.phi, d=mix.d)


@settings(max_examples=25, deadline=None)
@given(
    s=st.integers(1, 4),
    seed=st.integers(0, 2**31),
    share=st.floats(0.05, 0.95),
    d=st.sampled_from([2, 3]),
)
def test_splitting_a_species_changes_nothing(s, seed, share, d):
    """Any s works without re-derivation: a species split in two mechanically equivalent
    halves gives the same physical zeta_i and Lambda_i for every species, and the zeta1 /
    Lambda1 columns of the two halves add up to the original column (equal a2 in both).

    The reduced units change with the split (m_bar and sigma_bar are species averages):
    zeta = nu zeta*, nu ∝ sigma_bar^(d-1) m_bar^(-1/2), and Lambda nu v_th^4 is invariant.
    """
    rng = np.random.default_rng(seed)
    m, sig = rng.uniform(0.2, 5, s), rng.uniform(0.5, 2, s)
    x = rng.dirichlet(np.ones(s))
    a = rng.uniform(0.3, 1, (s, s))
    a = (a + a.T) / 2
    phi = 0.2 if d == 3 else 0.3
    mix = Mixture(m, sig, x, a, phi=phi, d=d)
    g = rng.uniform(0.6, 1.4, s)
    g /= np.sum(x * g)
    k = int(rng.integers(s))
    big = _split(mix, k, share)
    ci, cb = collision_integrals(mix, g), collision_integrals(big, np.insert(g, k + 1, g[k]))
    keep = np.delete(np.arange(s + 1), k + 1)

    def unit(m: Mixture, power: float) -> float:
        return float(m.sigma_bar ** (d - 1) * m.m_bar**power)

    for field, power in (("zeta0", -0.5), ("Lambda0", -2.5), ("zeta1", -0.5), ("Lambda1", -2.5)):
        ours = getattr(cb, field)[keep] * unit(big, power)
        ref = getattr(ci, field) * unit(mix, power)
        if ours.ndim == 2:
            ours = ours[:, keep].copy()
            ours[:, k] += getattr(cb, field)[keep, k + 1] * unit(big, power)
        np.testing.assert_allclose(ours, ref, rtol=1e-12, atol=1e-13 * np.max(np.abs(ref)))


def test_batches_broadcast_and_equal_elementwise():
    alphas = np.array([0.3, 0.7, 1.0])
    masses = np.array([[1.0, 3.0], [2.0, 1.0]])
    mix = Mixture(masses[:, None, :], [1.0, 2.0], [0.4, 0.6],
                  alphas[None, :, None, None] * np.ones((2, 2)), phi=0.1)
    gamma = np.array([1.1, (1 - 0.4 * 1.1) / 0.6])
    ci = collision_integrals(mix, gamma)
    assert ci.zeta0.shape == ci.xi.shape == (2, 3, 2)
    assert ci.omega.shape == (2, 3, 2, 2)
    for b in range(2):
        for c in range(3):
            one = collision_integrals(Mixture(masses[b], [1.0, 2.0], [0.4, 0.6], alphas[c],
                                              phi=0.1), gamma)
            for field in FIELDS:
                np.testing.assert_allclose(getattr(ci, field)[b, c], getattr(one, field),
                                           rtol=1e-15, atol=0)


def test_bad_gamma_is_rejected():
    mix = Mixture([1.0, 2.0], [1.0, 1.0], [0.5, 0.5], 0.9)
    with pytest.raises(ValueError, match="sum_i x_i gamma_i = 1"):
        collision_integrals(mix, [1.0, 1.2])
    with pytest.raises(ValueError, match="one value per species"):
        collision_integrals(mix, [1.0, 1.0, 1.0])


def test_top_level_import_is_free_of_sympy_and_numba():
    """``from granmix_sym import collision_integrals`` (the foundation issue's name) loads
    neither SymPy, numba nor SciPy: the runtime import stays at NumPy's cost."""
    code = ("import json, sys; from granmix_sym import collision_integrals; "
            "import granmix_sym, granmix_sym.integrals as m; "
            "print(json.dumps([collision_integrals is m.collision_integrals, "
            "'collision_integrals' in granmix_sym.__all__, "
            "sorted(n for n in sys.modules if n.split('.')[0] in ('sympy', 'numba', 'scipy'))]))")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert json.loads(out.stdout) == [True, True, []]


def test_chunked_evaluation_is_bit_for_bit():
    from granmix_sym import RuntimeConfig
    from granmix_sym.kernels import call, evaluate

    rng = np.random.default_rng(3)
    args = [rng.uniform(0.2, 5, (3, 7001)), rng.uniform(0.2, 5, 7001),
            rng.uniform(0.1, 0.9, (3, 1)), 0.8]
    for config in (None, RuntimeConfig(kernels="generic")):
        whole = call(Lambda, *args, 3, config=config)
        parts = evaluate(Lambda, *args, 3, chunk=1000, config=config)
        for name in Lambda.OUTPUTS:
            np.testing.assert_array_equal(parts[name], whole[name])
