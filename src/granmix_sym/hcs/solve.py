"""`hcs(mixture, approximation)`: the homogeneous cooling state of any batch of mixtures.

The equal-cooling conditions Eq. 3.11 are solved for the temperature ratios gamma_i = T_i/T by
the safeguarded Newton iteration of newton.py, vectorised over the batch (processed in chunks
that fit the CPU cache). "maxwellian" uses zeta_i^(0) of Eq. 3.18 (a2 = 0); "sonine-3.21" and
"sonine-3.24" use zeta_i* of Eq. 3.17 with the a2 of the linear systems Eq. 3.21 / Eq. 3.24,
solved self-consistently (warm-started from the Maxwellian solution).

Backends: "numpy" (newton.py, vectorised over the batch) and "compiled" (compiled.py, the same
iteration per mixture in machine code, needs numba); "auto" takes the compiled one for batches
of at least COMPILED_MIN_BATCH mixtures when numba is installed. Both converge to the same
tolerance and agree to rounding (tests/test_hcs_compiled.py). The elements a backend leaves
unconverged are retried per element by globalise.rescue (affine-covariant Newton, continuation
in the inelasticity, restarts), the same for every backend: an element is flagged only when no
method finds a root.
"""

from __future__ import annotations

import importlib
import importlib.util
import math
from concurrent.futures import ThreadPoolExecutor
from types import ModuleType

import numpy as np

from granmix_sym.hcs import globalise, newton
from granmix_sym.hcs.approximation import MAXWELLIAN, SONINE_3_24, check_approximation
from granmix_sym.hcs.limits import divergent_tracers
from granmix_sym.hcs.problem import Problem, build
from granmix_sym.hcs.rates import MaxwellianRates, SonineRates
from granmix_sym.hcs.result import HCSResult
from granmix_sym.mixture import Mixture
from granmix_sym.parallel import threads

BACKENDS = ("auto", "numpy", "compiled")
COMPILED_MIN_BATCH = 4096
"""Smallest batch "auto" solves with the compiled backend (below it, loading the machine code
costs more than it saves)."""
PAIRS_PER_CHUNK = 65536
"""Batch elements per chunk times s^2 (about 512 KiB per pair array: the NumPy operations stay
in the CPU caches; 2^16 was the fastest of 2^12..2^18 for binaries on this machine)."""
COMPILED_AVAILABLE = importlib.util.find_spec("numba") is not None
"""Whether numba is installed (hcs.compiled imports it, ~0.4 s, only when first used)."""
MAX_ITERATIONS = 60
WARM_START_TOL = 1e-3
"""Log-temperature step below which the Maxwellian warm start of a Sonine solve stops."""


def auto_backend(n: int) -> str:
    """The backend "auto" takes for a batch of n mixtures: "compiled" for n >=
    COMPILED_MIN_BATCH when numba is installed, else "numpy"."""
    return "compiled" if COMPILED_AVAILABLE and n >= COMPILED_MIN_BATCH else "numpy"


def hcs(mixture: Mixture, approximation: str = SONINE_3_24, *,
        backend: str = "auto") -> HCSResult:
    """Temperature ratios, Sonine coefficients and cooling rate of the HCS (Eqs. 3.11-3.24).

    mixture: a :class:`~granmix_sym.Mixture`, possibly with batch dimensions (...), solved in
    one vectorised call. approximation: "maxwellian" (a2 = 0, zeta_i^(0) of Eq. 3.18),
    "sonine-3.21" or "sonine-3.24" (a2 from Eq. 3.21 or Eq. 3.24 fed back into zeta_i* of
    Eq. 3.17). backend: "auto", "numpy" or "compiled" (module docstring). Returns an
    :class:`~granmix_sym.hcs.result.HCSResult`; every element has converged to a relative
    residual <= 1e-13 or is flagged converged=False with a reason.
    """
    if not isinstance(mixture, Mixture):
        raise ValueError(f"mixture must be a granmix_sym.Mixture, got {type(mixture).__name__}")
    check_approximation(approximation)
    if not isinstance(backend, str) or backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "compiled" and not COMPILED_AVAILABLE:
        raise ValueError("backend 'compiled' needs numba: pip install granmix_sym[fast]")
    batch, s = mixture.batch_shape, mixture.s
    n = math.prod(batch)
    use_compiled = (auto_backend(n) if backend == "auto" else backend) == "compiled"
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

    def solve_rows(start: int) -> None:
        rows = slice(start, start + chunk)
        problem = build(*(a[rows] for a in flat), mixture.d)
        for name, value in _solve_chunk(problem, approximation, use_compiled).items():
            fields[name][rows] = value.T

    starts = range(0, n, chunk)
    workers = threads() if use_compiled else 1
    if workers > 1 and len(starts) > 1:
        # the compiled loop releases the GIL: chunks in parallel (disjoint rows of fields)
        with ThreadPoolExecutor(min(workers, len(starts))) as pool:
            list(pool.map(solve_rows, starts))
    else:
        for start in starts:
            solve_rows(start)
    shaped = {k: v.reshape(batch + v.shape[1:]) for k, v in fields.items()}
    return HCSResult(mixture=mixture, approximation=approximation, **shaped)


def _compiled() -> ModuleType:
    """granmix_sym.hcs.compiled, imported on first use (it imports numba)."""
    return importlib.import_module("granmix_sym.hcs.compiled")


def _solve_chunk(problem: Problem, approximation: str,
                 use_compiled: bool) -> dict[str, np.ndarray]:
    """The backend's Newton iteration on every element, then the per-element rescue
    (globalise.py) of those it left unconverged."""
    if use_compiled:
        out = _compiled().solve(problem, approximation, MAX_ITERATIONS, WARM_START_TOL)
    else:
        out = _newton(problem, approximation)
    fields = _finish(problem, out)
    failed = np.flatnonzero(~fields["converged"])
    if len(failed):
        sub = problem.take(failed)
        for cols, piece in globalise.rescue(sub, approximation, MAX_ITERATIONS):
            rows = failed[cols]
            for name, value in _finish(sub.take(cols), piece).items():
                fields[name][..., rows] = value
    return fields


def _newton(problem: Problem, approximation: str) -> newton.Outcome:
    """The NumPy backend: newton.solve, for Sonine approximations warm-started from the
    Maxwellian iteration stopped at WARM_START_TOL."""
    maxwellian = MaxwellianRates(problem)
    y0 = np.zeros((problem.s, problem.n))
    if approximation == MAXWELLIAN:
        return newton.solve(maxwellian, y0, MAX_ITERATIONS)
    warm = newton.solve(maxwellian, y0, MAX_ITERATIONS,
                        stop=lambda size, y_size: size <= WARM_START_TOL * (1.0 + y_size))
    start = np.where(np.isfinite(np.sum(warm.y, axis=0)), warm.y, 0.0)
    rates = SonineRates(problem, approximation, maxwellian)
    return newton.solve(rates, start, MAX_ITERATIONS)


def _finish(problem: Problem, out: newton.Outcome) -> dict[str, np.ndarray]:
    """Normalised temperatures, cooling rate, residual and status from a Newton outcome."""
    with np.errstate(all="ignore"):
        # normalise: gamma = gamma~ / sum_k x_k gamma~_k (Eq. 2.9); zeta* scales as T^(1/2)
        log_norm = np.log1p(np.sum(problem.x * np.expm1(out.y), axis=0) + problem.excess)
        log_gamma = out.y - log_norm
        gamma = np.exp(log_gamma)
        zeta = np.sum(problem.x * gamma * out.state.zeta, axis=0) * np.exp(-0.5 * log_norm)
        theta = problem.mass / gamma
        residual = (newton.relative_residual(out.state, out.y, problem.x)
                    if out.residual is None else out.residual)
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
