"""`hcs(mixture, approximation)`: the homogeneous cooling state of any batch of mixtures.

The equal-cooling conditions Eq. 3.11 are solved for the temperature ratios gamma_i = T_i/T by
the safeguarded Newton iteration of newton.py, vectorised over the batch (processed in chunks
that fit the CPU cache). "maxwellian" uses zeta_i^(0) of Eq. 3.18 (a2 = 0); "sonine-3.21" and
"sonine-3.24" use zeta_i* of Eq. 3.17 with the a2 of the linear systems Eq. 3.21 / Eq. 3.24,
solved self-consistently (warm-started from the Maxwellian solution).
"""

from __future__ import annotations

import math

import numpy as np

from granmix_sym.hcs import newton
from granmix_sym.hcs.limits import divergent_tracers
from granmix_sym.hcs.problem import Problem, build
from granmix_sym.hcs.rates import MaxwellianRates, SonineRates
from granmix_sym.hcs.result import HCSResult
from granmix_sym.mixture import Mixture

APPROXIMATIONS = ("maxwellian", "sonine-3.21", "sonine-3.24")
PAIRS_PER_CHUNK = 16384
"""Batch elements per chunk times s^2 (about 128 KiB per pair array)."""
MAX_ITERATIONS = 60
WARM_START_TOL = 1e-3
"""Log-temperature step below which the Maxwellian warm start of a Sonine solve stops."""


def hcs(mixture: Mixture, approximation: str = "sonine-3.24") -> HCSResult:
    """Temperature ratios, Sonine coefficients and cooling rate of the HCS (Eqs. 3.11-3.24).

    mixture: a :class:`~granmix_sym.Mixture`, possibly with batch dimensions (...), solved in
    one vectorised call. approximation: "maxwellian" (a2 = 0, zeta_i^(0) of Eq. 3.18),
    "sonine-3.21" or "sonine-3.24" (a2 from Eq. 3.21 or Eq. 3.24 fed back into zeta_i* of
    Eq. 3.17). Returns an :class:`~granmix_sym.hcs.result.HCSResult`; every element has
    converged to a relative residual <= 1e-13 or is flagged converged=False with a reason.
    """
    if not isinstance(mixture, Mixture):
        raise ValueError(f"mixture must be a granmix_sym.Mixture, got {type(mixture).__name__}")
    if not isinstance(approximation, str) or approximation not in APPROXIMATIONS:
        raise ValueError(f"approximation must be one of {APPROXIMATIONS}, got {approximation!r}")
    batch, s = mixture.batch_shape, mixture.s
    n = math.prod(batch)
    flat = (
        mixture.masses.reshape(n, s),
        mixture.diameters.reshape(n, s),
        mixture.fractions.reshape(n, s),
        mixture.alpha.reshape(n, s, s),
        mixture.phi.reshape(n),
    )
    fields = {k: np.empty((n, s)) for k in ("gamma", "log_gamma", "a2", "theta")}
    fields |= {"zeta": np.empty(n), "residual": np.empty(n), "converged": np.empty(n, bool),
               "status": np.empty(n, np.int8), "iterations": np.empty(n, np.int32),
               "divergent": np.empty(n, bool)}
    chunk = max(1, PAIRS_PER_CHUNK // (s * s))
    for start in range(0, n, chunk):
        rows = slice(start, start + chunk)
        problem = build(*(a[rows] for a in flat), mixture.d)
        for name, value in _solve_chunk(problem, approximation).items():
            fields[name][rows] = value.T
    shaped = {k: v.reshape(batch + v.shape[1:]) for k, v in fields.items()}
    return HCSResult(mixture=mixture, approximation=approximation, **shaped)


def _solve_chunk(problem: Problem, approximation: str) -> dict[str, np.ndarray]:
    maxwellian = MaxwellianRates(problem)
    y0 = np.zeros((problem.s, problem.n))
    if approximation == "maxwellian":
        out = newton.solve(maxwellian, y0, MAX_ITERATIONS)
    else:
        warm = newton.solve(maxwellian, y0, MAX_ITERATIONS,
                            stop=lambda size, y_size: size <= WARM_START_TOL * (1.0 + y_size))
        start = np.where(np.isfinite(np.sum(warm.y, axis=0)), warm.y, 0.0)
        rates = SonineRates(problem, approximation.removeprefix("sonine-"), maxwellian)
        out = newton.solve(rates, start, MAX_ITERATIONS)
    with np.errstate(all="ignore"):
        # normalise: gamma = gamma~ / sum_k x_k gamma~_k (Eq. 2.9); zeta* scales as T^(1/2)
        log_norm = np.log1p(np.sum(problem.x * np.expm1(out.y), axis=0) + problem.excess)
        log_gamma = out.y - log_norm
        gamma = np.exp(log_gamma)
        zeta = np.sum(problem.x * gamma * out.state.zeta, axis=0) * np.exp(-0.5 * log_norm)
        theta = problem.mass / gamma
        residual = newton.relative_residual(out.state, out.y, problem.x)
    finite = (np.all(np.isfinite(log_gamma) & np.isfinite(gamma) & np.isfinite(out.state.a2),
                     axis=0) & np.isfinite(zeta) & np.isfinite(residual))
    status = np.where(finite, out.status, newton.Status.NON_FINITE)
    converged = (status == newton.Status.CONVERGED) & (residual <= newton.RESIDUAL_TOL)
    a2 = out.state.a2
    divergent = finite & divergent_tracers(problem, theta, zeta, a2)

    def species(values: np.ndarray) -> np.ndarray:
        return problem.unpermute(np.where(finite, values, np.nan))

    return {
        "gamma": species(gamma),
        "log_gamma": species(log_gamma),
        "a2": species(a2),
        "theta": species(theta),
        "zeta": np.where(finite, zeta, np.nan),
        "residual": np.where(finite, residual, np.inf),
        "converged": converged,
        "status": status,
        "iterations": out.iterations,
        "divergent": divergent,
    }
