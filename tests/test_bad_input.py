"""Issue 14, classes 2 and 5 in the API: every bad argument is a ValueError naming the
parameter and its allowed range; transport results are flagged per element; the dimensions
the transport functions accept (d >= 2; d > 3 dilute, the d-dimensional theory)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from granmix_sym import Mixture, bulk_viscosity, diffusion, hcs, shear_viscosity
from granmix_sym.integrals import THETA_RANGE, collision_integrals
from granmix_sym.mixture import D_MAX
from granmix_sym.transport import tracer_diffusion, transport_coefficients

GOOD = dict(masses=[2.0, 1.0], diameters=[1.0, 1.0], fractions=[0.5, 0.5], alpha=0.8)
WRONG_TYPES = {"string": "heavy", "complex": [1 + 2j, 1.0], "dict": {"a": 1}, "None": None,
               "bool": [True, True], "ragged": [[1.0, 2.0], [1.0]]}


@pytest.mark.parametrize("kind", sorted(WRONG_TYPES))
@pytest.mark.parametrize("name", ["masses", "diameters", "fractions", "alpha", "phi"])
def test_mixture_parameter_of_a_wrong_type_names_it(name, kind):
    with pytest.raises(ValueError, match=rf"^{name} must be real numbers"):
        Mixture(**(GOOD | {name: WRONG_TYPES[kind]}))


@pytest.mark.parametrize("d", ["3", 3j, None, {"d": 3}, True, 2.5, 0, D_MAX + 1, 344, 10**6])
def test_dimension_of_a_wrong_type_or_range_names_the_range(d):
    with pytest.raises(ValueError, match=rf"^d must be an integer >= 1 and <= {D_MAX}, got"):
        Mixture(**GOOD, d=d)


def test_largest_dimension_solves_and_has_finite_transport():
    mix = Mixture(**GOOD, d=D_MAX)
    for approximation in ("maxwellian", "sonine-3.24"):
        assert hcs(mix, approximation).converged
    assert np.isfinite(shear_viscosity(mix).eta) and np.all(np.isfinite(diffusion(mix).D))


def test_empty_species_lists_are_named_not_blamed_on_fractions():
    with pytest.raises(ValueError, match=r"^masses must have one value per species \(s >= 1\)"):
        Mixture([], [], [], 0.8)


class NotAMixture:
    d, s, batch_shape, dilute = 3, 2, (), True


@pytest.mark.parametrize("call", [
    lambda m: shear_viscosity(m), lambda m: bulk_viscosity(m), lambda m: diffusion(m),
    lambda m: tracer_diffusion(m), lambda m: transport_coefficients(m), lambda m: hcs(m),
    lambda m: collision_integrals(m, [1.0, 1.0]),
])
@pytest.mark.parametrize("thing", [NotAMixture(), GOOD, None, "mixture"])
def test_a_non_mixture_is_named(call, thing):
    with pytest.raises(ValueError, match=r"^mixture must be a granmix_sym.Mixture, got"):
        call(thing)


@pytest.mark.parametrize("call, name", [
    (lambda m, v: shear_viscosity(m, approximation=v), "approximation"),
    (lambda m, v: bulk_viscosity(m, approximation=v), "approximation"),
    (lambda m, v: diffusion(m, approximation=v), "approximation"),
    (lambda m, v: transport_coefficients(m, approximation=v), "approximation"),
    (lambda m, v: hcs(m, approximation=v), "approximation"),
    (lambda m, v: hcs(m, backend=v), "backend"),
    (lambda m, v: shear_viscosity(m, equipartition=v), "equipartition"),
    (lambda m, v: diffusion(m, equipartition=v), "equipartition"),
    (lambda m, v: tracer_diffusion(m, equipartition=v), "equipartition"),
])
@pytest.mark.parametrize("value", [None, 1j, {"a": 1}, "yes", 3])
def test_hcs_and_transport_arguments_of_a_wrong_type_are_named(call, name, value):
    if name == "backend" and value is None:  # None: the backend of the RuntimeConfig
        assert call(Mixture(**GOOD), value).converged
        return
    with pytest.raises(ValueError, match=rf"^{name} must be"):
        call(Mixture(**GOOD), value)


@pytest.mark.parametrize("gamma, message", [
    ("one", "gamma must be real numbers"), (None, "gamma must be real numbers"),
    ([1 + 1j, 1.0], "gamma must be real numbers"), (1.0, "one value per species"),
    ([1.0, 1.0, 1.0], "one value per species"), ([[1.0, 1.0]] * 3, "does not broadcast"),
])
def test_gamma_of_a_wrong_shape_or_type_is_named(gamma, message):
    batch = Mixture([[2.0, 1.0]] * 2, [1.0, 1.0], [0.5, 0.5], 0.8)
    with pytest.raises(ValueError, match=rf"^{message}|^gamma .*{message}"):
        collision_integrals(batch, gamma)


@pytest.mark.parametrize("gamma", [(2 - 1e-300, 1e-300), (2 - 1e-120, 1e-120), (2 - 1e-51, 1e-51)])
def test_collision_integrals_outside_the_theta_range_are_refused(gamma):
    mix = Mixture([1.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8)
    with pytest.raises(ValueError, match=r"^gamma gives theta_i .* outside \[1e-50, 1e\+50\]"):
        collision_integrals(mix, gamma)


@pytest.mark.parametrize("d", [2, 3, 12, D_MAX])
def test_collision_integrals_inside_the_theta_range_are_finite_and_reach_their_limit(d):
    """theta_2 -> inf (species 2 cold): every integral finite, and those of the hot species 1
    tend to their limit (no loss of accuracy up to the end of THETA_RANGE)."""
    mix = Mixture([1.0, 1.0], [1.0, 3.0], [0.5, 0.5], 0.8, d=d)
    values = []
    for e in (1e-30, 2 / THETA_RANGE[1]):
        ci = collision_integrals(mix, (2 - e, e))
        for name in ("zeta0", "zeta1", "Lambda0", "Lambda1", "omega", "xi"):
            assert np.all(np.isfinite(getattr(ci, name))), name
        values.append((ci.zeta0[0], ci.Lambda0[0], ci.xi[0]))
    np.testing.assert_allclose(values[1], values[0], rtol=1e-13)


def test_transport_results_are_flagged_per_element():
    batch = Mixture([[1e300, 1.0], [2.0, 1.0]], [1.0, 1.0], [0.5, 0.5], 0.8)
    want = [False, True]
    for result in (shear_viscosity(batch), bulk_viscosity(batch), diffusion(batch),
                   transport_coefficients(batch)):
        np.testing.assert_array_equal(result.converged, want)
    dense = Mixture([[1e300, 1.0], [2.0, 1.0]], [1.0, 1.0], [0.5, 0.5], 0.8, phi=0.2)
    np.testing.assert_array_equal(transport_coefficients(dense).converged, want)
    np.testing.assert_array_equal(hcs(batch).converged, want)


@pytest.mark.parametrize("call", [
    lambda m: shear_viscosity(m), lambda m: shear_viscosity(m, equipartition=True),
    lambda m: bulk_viscosity(m), lambda m: diffusion(m), lambda m: tracer_diffusion(m),
    lambda m: transport_coefficients(m),
])
def test_transport_refuses_one_dimension(call):
    with pytest.raises(ValueError, match=r"^d must be >= 2 for transport coefficients, got d=1"):
        call(Mixture(**GOOD, d=1))


def _gd99_dilute(alpha: float, d: int) -> float:
    """eta* of one dilute species, first Sonine (Garzó and Dufty, PRE 59, 5895 (1999)), any d."""
    to_nu = 8 * math.pi ** ((d - 1) / 2) / math.gamma(d / 2) / (math.sqrt(2) * (d + 2))
    nu_eta = 3 / (4 * d) * (1 - alpha + 2 * d / 3) * (1 + alpha) * to_nu
    zeta = (d + 2) / (4 * d) * (1 - alpha**2) * to_nu
    return 1 / (nu_eta - zeta / 2)


@pytest.mark.parametrize("d", [4, 5, 9])
@pytest.mark.parametrize("alpha", [1.0, 0.7])
def test_above_three_dimensions_transport_is_the_dilute_d_dimensional_theory(d, alpha):
    one = shear_viscosity(Mixture([1.0], [1.0], [1.0], alpha, d=d))
    assert one.eta == pytest.approx(_gd99_dilute(alpha, d), rel=1e-13)
    equivalent = shear_viscosity(Mixture([1.0] * 3, [1.0] * 3, [0.2, 0.3, 0.5], alpha, d=d))
    assert equivalent.eta == pytest.approx(one.eta, rel=1e-12)
    with pytest.raises(ValueError, match=rf"^phi must be 0 for d={d}"):
        Mixture([1.0], [1.0], [1.0], alpha, phi=0.1, d=d)
