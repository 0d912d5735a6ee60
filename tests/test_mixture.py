"""Mixture validation, broadcasting and the pair correlation chi_ij (Eqs. 3.25, 7.25)."""

from __future__ import annotations

import numpy as np
import pytest

from granmix_sym import Mixture
from granmix_sym.chi import PHI_MAX


def binary(**kw):
    args = dict(masses=[1.0, 2.0], diameters=[1.0, 1.5], fractions=[0.3, 0.7], alpha=0.8)
    args.update(kw)
    return Mixture(**args)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(alpha=1.2), "alpha must lie in \\[0, 1\\]"),
        (dict(alpha=-0.1), "alpha must lie in \\[0, 1\\]"),
        (dict(alpha=[[0.9, 0.8], [0.7, 0.9]]), "alpha must be symmetric"),
        (dict(alpha=[[0.9, 0.8, 0.1]]), "alpha must be a scalar or"),
        (dict(fractions=[0.3, 0.6]), "fractions must sum to 1"),
        (dict(fractions=[-0.1, 1.1]), "fractions must be finite and >= 0"),
        (dict(masses=[1.0, 0.0]), "masses must be finite and > 0"),
        (dict(masses=[1.0, np.inf]), "masses must be finite and > 0"),
        (dict(diameters=[1.0, -1.0]), "diameters must be finite and > 0"),
        (dict(diameters=[1.0, np.nan]), "diameters must be finite and > 0"),
        (dict(phi=-0.1), "phi must be finite and >= 0"),
        (dict(phi=0.75), "phi must lie in \\[0, 0.74"),
        (dict(phi=0.95, d=2), "phi must lie in \\[0, 0.90"),
        (dict(phi=0.1, d=4), "phi must be 0 for d=4"),
        (dict(d=0), "d must be an integer >= 1"),
        (dict(d=2.5), "d must be an integer >= 1"),
        (dict(masses=[1.0, 2.0, 3.0]), "same number of species"),
    ],
)
def test_bad_input_names_the_parameter_and_range(kw, match):
    with pytest.raises(ValueError, match=match):
        binary(**kw)


def test_fraction_tolerance_is_1e_12():
    binary(fractions=[0.3, 0.7 + 5e-13])
    with pytest.raises(ValueError, match="sum to 1"):
        binary(fractions=[0.3, 0.7 + 5e-12])


def test_batch_dimensions_broadcast():
    alphas = np.linspace(0.5, 1.0, 7)
    mix = binary(alpha=alphas[:, None, None] * np.ones((2, 2)), phi=np.array([[0.0], [0.1]]))
    assert mix.batch_shape == (2, 7)
    assert mix.alpha.shape == (2, 7, 2, 2)
    assert mix.chi.shape == (2, 7, 2, 2)
    np.testing.assert_array_equal(mix.chi[0], 1.0)


def test_chi_monocomponent_limits():
    phi = 0.3
    mix3 = Mixture([1.0], [1.0], [1.0], 0.9, phi=phi, d=3)
    assert mix3.chi[0, 0] == pytest.approx((1 - phi / 2) / (1 - phi) ** 3, rel=1e-15)  # CS
    mix2 = Mixture([1.0], [1.0], [1.0], 0.9, phi=phi, d=2)
    assert mix2.chi[0, 0] == pytest.approx((1 - 7 * phi / 16) / (1 - phi) ** 2, rel=1e-15)


def test_chi_eq_3_25_binary_value():
    mix = binary(phi=0.2)
    sig, x = np.array([1.0, 1.5]), np.array([0.3, 0.7])
    m2, m3 = np.sum(x * sig**2), np.sum(x * sig**3)
    s12 = 1.25
    xi = sig[0] * sig[1] * m2 / (s12 * m3)
    expected = 1 / 0.8 + 1.5 * 0.2 / 0.8**2 * xi + 0.5 * 0.2**2 / 0.8**3 * xi**2
    assert mix.chi[0, 1] == pytest.approx(expected, rel=1e-15)
    assert mix.chi[0, 1] == mix.chi[1, 0]


def test_tracer_fraction_zero_is_allowed():
    mix = binary(fractions=[0.0, 1.0])
    assert mix.fractions[0] == 0.0


def test_phi_max_are_the_densest_packings():
    assert PHI_MAX[3] == pytest.approx(0.74048, abs=1e-5)
    assert PHI_MAX[2] == pytest.approx(0.90690, abs=1e-5)


def test_check_gamma():
    mix = binary()
    mix.check_gamma([1.0, 1.0])
    with pytest.raises(ValueError, match="sum_i x_i gamma_i = 1"):
        mix.check_gamma([1.0, 1.1])
    with pytest.raises(ValueError, match="gamma must be finite and > 0"):
        mix.check_gamma([-1.0, 1.0])
