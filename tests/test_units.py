"""granmix_sym.units.to_si against the dilute hard-sphere textbook values (Chapman-Enskog)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from granmix_sym import Mixture, shear_viscosity, tracer_diffusion
from granmix_sym.units import BOLTZMANN, QUANTITIES, collision_frequency, to_si

# argon-like: m = 6.63e-26 kg, sigma = 3.4e-10 m, n = 2.5e25 m^-3, T = 300 K
GAS = {"m": 6.6335209e-26, "sigma": 3.405e-10, "n": 2.5e25, "T": 300.0}


def test_shear_viscosity_is_the_chapman_enskog_first_approximation():
    """eta = (5 / (16 sigma^2)) sqrt(m k T / pi) for elastic dilute hard spheres (d = 3)."""
    m, sigma, n, T = GAS["m"], GAS["sigma"], GAS["n"], GAS["T"]
    eta_star = shear_viscosity(Mixture([1.0], [1.0], [1.0], 1.0)).eta
    eta = to_si("eta", eta_star, masses=[m], diameters=[sigma], fractions=[1.0],
                number_density=n, temperature=T)
    textbook = 5.0 / (16.0 * sigma**2) * math.sqrt(m * BOLTZMANN * T / math.pi)
    assert eta == pytest.approx(textbook, rel=1e-12, abs=0.0)


def test_tracer_diffusion_is_the_textbook_self_diffusion_coefficient():
    """D = (3 / (8 n sigma^2)) sqrt(k T / (pi m)): a tracer mechanically equal to the gas."""
    m, sigma, n, T = GAS["m"], GAS["sigma"], GAS["n"], GAS["T"]
    masses, diameters, fractions = [m, m], [sigma, sigma], [0.0, 1.0]
    d_star = tracer_diffusion(Mixture([1.0, 1.0], [1.0, 1.0], [0.5, 0.5], 1.0)).D
    fick = to_si("D_fick", d_star, masses=masses, diameters=diameters, fractions=fractions,
                 number_density=n, temperature=T)
    textbook = 3.0 / (8.0 * n * sigma**2) * math.sqrt(BOLTZMANN * T / (math.pi * m))
    assert fick[0, 0] == pytest.approx(textbook, rel=1e-12, abs=0.0)
    # Eq. 5.9's D_11 (1/(m s)) is rho / m_1 = n m / m = n times the number-flux coefficient
    d_eq59 = to_si("D", d_star, masses=masses, diameters=diameters, fractions=fractions,
                   number_density=n, temperature=T)
    assert d_eq59[0, 0] == pytest.approx(n * textbook, rel=1e-12, abs=0.0)


def test_the_reduced_units_scale_as_the_review_says():
    """Only the reference units change: eta* is the same for the same gas in other units, and
    eta / (n k T / nu) recovers eta* for a binary with a batch axis."""
    masses = np.array([[2e-26, 5e-26], [3e-26, 1e-26]])
    diameters = np.array([[3e-10, 4e-10], [2e-10, 5e-10]])
    fractions = np.array([[0.3, 0.7], [0.6, 0.4]])
    n, T = np.array([1e25, 3e25]), np.array([250.0, 400.0])
    reduced = np.array([0.4, 0.7])
    eta = to_si("eta", reduced, masses=masses, diameters=diameters, fractions=fractions,
                number_density=n, temperature=T)
    nu = n * diameters.mean(-1) ** 2 * np.sqrt(2 * BOLTZMANN * T / masses.mean(-1))
    np.testing.assert_allclose(eta * nu / (n * BOLTZMANN * T), reduced, rtol=1e-14)
    assert collision_frequency(masses, diameters, n, T) == pytest.approx(nu, rel=1e-14)
    zeta = to_si("zeta", reduced, masses=masses, diameters=diameters, fractions=fractions,
                 number_density=n, temperature=T)
    np.testing.assert_allclose(zeta, nu * reduced, rtol=1e-14)
    varpi = to_si("varpi", np.ones((2, 2)), masses=masses, diameters=diameters,
                  fractions=fractions, number_density=n, temperature=T)
    np.testing.assert_allclose(varpi, np.broadcast_to((T / nu)[:, None], (2, 2)), rtol=1e-14)
    assert to_si("p_star", 1.25, masses=masses, diameters=diameters, fractions=fractions,
                 number_density=n, temperature=T) == 1.25


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"quantity": "viscosity"}, "quantity must be one of"),
        ({"masses": [-1.0]}, "masses must be finite and > 0"),
        ({"diameters": [0.0]}, "diameters must be finite and > 0"),
        ({"fractions": [-0.5]}, "fractions must be finite and >= 0"),
        ({"number_density": 0.0}, "number_density must be finite and > 0"),
        ({"temperature": float("nan")}, "temperature must be finite and > 0"),
        ({"d": 0}, "d must be an integer >= 1"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, message):
    args = {"quantity": "eta", "value": 0.25, "masses": [1e-26], "diameters": [3e-10],
            "fractions": [1.0], "number_density": 1e25, "temperature": 300.0, **kwargs}
    quantity, value = args.pop("quantity"), args.pop("value")
    with pytest.raises(ValueError, match=message):
        to_si(quantity, value, **args)


def test_every_quantity_converts():
    for quantity in QUANTITIES:
        shape = {"D": (1, 1), "D_fick": (1, 1)}.get(quantity, (1,))
        out = to_si(quantity, np.ones(shape), masses=[1e-26], diameters=[3e-10],
                    fractions=[1.0], number_density=1e25, temperature=300.0)
        assert out.shape == shape and np.all(np.isfinite(out)) and np.all(out > 0), quantity
