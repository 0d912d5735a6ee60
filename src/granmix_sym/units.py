"""Reduced transport coefficients in SI units (docs/units.md).

The runtime returns dimensionless numbers in the reduced units of the review (Eq. 3.13,
docs/transport.md): with the mean mass m_bar = sum_i m_i / s, the mean diameter
sigma_bar = sum_i sigma_i / s, the thermal speed v_th = sqrt(2 k T / m_bar) and the collision
frequency nu = n sigma_bar^(d-1) v_th,

    eta = (n k T / nu) eta*,   D_ij = rho k T / (m_i m_j nu) D_ij* (Eq. 6.2),
    D_i^T = n k T / (rho nu) D_i^T*,   varpi_i = (T / nu) varpi_i*,   zeta = nu zeta*,
    A_i = n_i k T A_i*.

:func:`to_si` applies these factors for given masses (kg), diameters (m), mole fractions,
number density (m^-d) and temperature (K). ``"D_fick"`` is the number-flux form of Eq. 5.9,
J_i = j_i / m_i = -sum_j D^n_ij grad n_j with D^n_ij = m_j D_ij / rho = k T D_ij* / (m_i nu)
(m^2/s), whose tracer entry is the self-diffusion coefficient of the textbooks.
"""

from __future__ import annotations

import numpy as np

BOLTZMANN = 1.380649e-23
"""The Boltzmann constant k (J/K), exact in the 2019 SI."""

_VISCOSITIES = frozenset(
    {"eta", "eta_kinetic", "eta_collisional", "eta_b", "eta_b_prime", "eta_b_second"}
)
_DIMENSIONLESS = frozenset({"p_star", "zeta10", "zeta11", "zeta_U", "gamma", "a2"})
_SPECIES = frozenset({"eta_species", "varpi", "DT", "A"})
QUANTITIES = tuple(
    sorted(_VISCOSITIES | _DIMENSIONLESS | _SPECIES | {"D", "D_fick", "zeta"})
)
"""The quantity names :func:`to_si` accepts (attribute names of the transport results)."""


def _species_array(name: str, value, positive: bool = True) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        raise ValueError(f"{name} must be a sequence of one value per species, got a scalar")
    bad = arr <= 0.0 if positive else arr < 0.0
    if not np.all(np.isfinite(arr)) or np.any(bad):
        bound = "> 0 (allowed range (0, inf))" if positive else ">= 0 (allowed range [0, 1])"
        raise ValueError(f"{name} must be finite and {bound}, got {arr}")
    return arr


def _positive_scalar(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError(f"{name} must be finite and > 0 (allowed range (0, inf)), got {arr}")
    return arr


def collision_frequency(masses, diameters, number_density, temperature, d: int = 3):
    """The reference collision frequency nu = n sigma_bar^(d-1) sqrt(2 k T / m_bar) (1/s),
    Eq. 3.13, for masses (kg), diameters (m), number density (m^-d) and temperature (K)."""
    m = _species_array("masses", masses)
    sigma = _species_array("diameters", diameters)
    n = _positive_scalar("number_density", number_density)
    temp = _positive_scalar("temperature", temperature)
    if isinstance(d, bool) or int(d) != d or d < 1:
        raise ValueError(f"d must be an integer >= 1, got {d!r}")
    m_bar, sigma_bar = m.mean(axis=-1), sigma.mean(axis=-1)
    return n * sigma_bar ** (d - 1) * np.sqrt(2.0 * BOLTZMANN * temp / m_bar)


def to_si(
    quantity: str,
    value,
    *,
    masses,
    diameters,
    fractions,
    number_density,
    temperature,
    d: int = 3,
) -> np.ndarray:
    """The reduced coefficient ``value`` of ``quantity`` in SI units.

    Parameters
    ----------
    quantity : one of :data:`QUANTITIES`: ``"eta"`` and the other viscosities (Pa s),
        ``"D"`` (Eq. 5.9's D_ij, 1/(m s)), ``"D_fick"`` (D^n_ij = m_j D_ij / rho, m^2/s),
        ``"DT"`` (m^2/s), ``"varpi"`` (K s), ``"zeta"`` (1/s), ``"A"`` (Pa),
        ``"eta_species"`` (Pa s) and the dimensionless ``"p_star"``, ``"zeta10"``,
        ``"zeta11"``, ``"zeta_U"``, ``"gamma"``, ``"a2"`` (returned unchanged).
    value : the reduced value, shaped as the attribute of the transport result: (...) for
        the scalars, (..., s) for ``varpi``, ``DT``, ``A`` and ``eta_species``, (..., s, s) for
        ``D`` and ``D_fick`` (both take the reduced D_ij*).
    masses, diameters : (..., s) species masses (kg) and diameters (m), > 0.
    fractions : (..., s) mole fractions x_i = n_i / n, >= 0.
    number_density : total number density n (m^-d), > 0.
    temperature : granular temperature T (K), > 0 (k T is the energy of the review's T).
    d : the dimension (the reduced units of Eq. 3.13 use sigma_bar^(d-1)).

    Returns
    -------
    The coefficient in SI units, broadcast with the mixture's batch axes.
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {', '.join(QUANTITIES)}, got {quantity!r}")
    m = _species_array("masses", masses)
    x = _species_array("fractions", fractions, positive=False)
    reduced = np.asarray(value, dtype=float)
    if quantity in _DIMENSIONLESS:
        return reduced
    nu = collision_frequency(m, diameters, number_density, temperature, d)
    n = np.asarray(number_density, dtype=float)
    kT = BOLTZMANN * np.asarray(temperature, dtype=float)
    rho = n * np.sum(x * m, axis=-1)
    if quantity in _VISCOSITIES:
        return n * kT / nu * reduced
    if quantity == "zeta":
        return nu * reduced
    if quantity == "D":
        scale = (rho * kT / nu)[..., None, None] / (m[..., :, None] * m[..., None, :])
        return scale * reduced
    if quantity == "D_fick":
        return (kT / nu)[..., None, None] / m[..., :, None] * reduced
    per_species = {
        "eta_species": n * kT / nu,
        "DT": n * kT / (rho * nu),
        "varpi": np.asarray(temperature, dtype=float) / nu,
    }
    if quantity == "A":
        return (n * kT)[..., None] * x * reduced
    return per_species[quantity][..., None] * reduced
