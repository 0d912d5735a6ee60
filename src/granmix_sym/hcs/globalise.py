"""Per-element rescue of the HCS elements the backends' Newton iteration left unconverged.

The backends (newton.py, and the C library of c_backend.py) run one fast globalisation: Newton
steps capped at STEP_MAX, Armijo backtracking on a weighted residual. That merit function is
scaled by frequency weights that change with the iterate, and for strongly disparate mixtures
(mass and size ratios of 1e2..1e3, a heavy species far hotter than the others) its descent
direction leads the iterate into a valley where every step is damped (Status.NO_PROGRESS)
although a solution exists. This module takes the elements that ended unconverged, whatever the
backend, and tries, per element and in this order (each stage only on the elements the previous
ones did not solve):

1. affine-covariant damped Newton (Deuflhard's NLEQ-ERR: a damping factor accepted by the
   natural monotonicity test ||J(y)^-1 F(y + lambda dy)|| < (1 - lambda/4) ||dy||, which is
   invariant under any scaling of the equations, so no merit weights) from the start point
   of the backends (y = 0 for "maxwellian"; the Maxwellian solution, itself rescued where
   needed, for the Sonine approximations);
2. continuation in the inelasticity: alpha_ij(t) = 1 - t (1 - alpha_ij) from t = 0, where the
   elastic mixture has the exact solution gamma_i = 1 (and a2 = 0), to t = 1, with adaptive
   steps in t and stage 1 as the corrector;
3. stage 1 from restarts: equipartition (y = 0) and the temperatures of the Brownian scaling
   gamma_i proportional to m_i (y_i = ln(m_i / m_ref)) and to its square root.

Every candidate is then polished by newton.solve on the original equations (the backends'
stopping tests), and counts only if that converges to the residual tolerance. Everything is
deterministic and per element (vectorised over the elements with per-element step sizes,
damping factors and decisions), so an element gets the same result whatever batch it is in,
and the same whichever backend left it unconverged.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from granmix_sym.config import RuntimeConfig
from granmix_sym.hcs import newton
from granmix_sym.hcs.approximation import MAXWELLIAN
from granmix_sym.hcs.problem import Problem
from granmix_sym.hcs.rates import MaxwellianRates, SonineRates
from granmix_sym.linalg import inverse, matvec

LAMBDA_MIN = 1e-8
"""Smallest damping factor of the affine-covariant Newton iteration before it gives up."""
MAX_ROUNDS = 100
"""Rates evaluations (trial points) per element of one affine-covariant Newton run."""
HANDOFF = 1e-9
"""Relative Newton correction at which a rescue hands its iterate to newton.solve."""
STEP0 = 0.25
"""First continuation step in t."""
STEP_MIN = 1e-3
"""Smallest continuation step before the continuation gives up."""
CORRECTOR_ROUNDS = 15
"""Rates evaluations per continuation step (the corrector)."""
MAX_STEPS = 200
"""Continuation steps (accepted or not) per element."""

Pieces = list[tuple[np.ndarray, newton.Outcome]]
"""Solved elements: (their indices in the problem, their newton.solve outcome), per stage."""


def make_rates(problem: Problem, approximation: str, config: RuntimeConfig | None = None):
    """The rates object of ``approximation`` for ``problem`` (rates.py)."""
    maxwellian = MaxwellianRates(problem, config=config)
    if approximation == MAXWELLIAN:
        return maxwellian
    return SonineRates(problem, approximation, maxwellian, config=config)


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum(v * v, axis=0))


def _correction(state) -> tuple[np.ndarray, np.ndarray]:
    """(inverse reduced Jacobian, Newton correction) at a state (newton.reduced)."""
    f, jac = newton.reduced(state)
    inv = inverse(jac)
    return inv, -matvec(inv, f)


def affine_newton(rates, y0: np.ndarray, max_rounds: int = MAX_ROUNDS,
                  tol: float = HANDOFF) -> tuple[np.ndarray, np.ndarray]:
    """Affine-covariant damped Newton (NLEQ-ERR, Deuflhard 2004, Sec. 3.3) from y0 (s, n):
    (last accepted y (s, n), mask (n,) where the Newton correction fell below tol (1 + |y|)).

    Per element: the damping factor lambda (capped so that no y_i moves by more than
    newton.STEP_MAX) is accepted when the simplified correction -J(y)^-1 F(y + lambda dy) is
    shorter than (1 - lambda/4) |dy|; otherwise it is reduced to min(lambda/2, the estimate
    lambda^2 |dy| / (2 |dy_bar - (1 - lambda) dy|)) (also when the trial is not finite); the
    first trial of the next iteration is predicted from the contraction observed. An element
    fails when lambda drops below LAMBDA_MIN or after max_rounds trials.
    """
    s, n = y0.shape
    y_out, found = y0.copy(), np.zeros(n, bool)
    if s == 1 or n == 0:
        found[:] = True
        return y_out, found
    active = np.arange(n)
    y = y0.copy()
    with np.errstate(all="ignore"):
        inv, dy = _correction(rates(y))
    size = _norm(dy)
    lam = _capped(np.ones(n), dy)
    done = size <= tol * (1.0 + newton.max_abs(y))
    for rounds in range(max_rounds + 1):
        keep = ~done & np.isfinite(size) & (lam >= LAMBDA_MIN)
        finished = np.flatnonzero(done)
        y_out[:, active[finished]] = y[:, finished]
        found[active[finished]] = True
        if not keep.any() or rounds == max_rounds:
            break
        cols = np.flatnonzero(keep)
        active, rates = active[cols], rates.take(cols)
        y, inv, dy, size, lam = y[:, cols], inv[:, :, cols], dy[:, cols], size[cols], lam[cols]
        y_out[:, active] = y
        trial = y.copy()
        trial[:-1] += lam * dy
        with np.errstate(all="ignore"):
            state = rates(trial)
            f, _ = newton.reduced(state)
            bar = -matvec(inv, f)
            bar_size = _norm(bar)
            ok = np.isfinite(bar_size) & np.isfinite(np.sum(state.a2, axis=0))
            accept = ok & (bar_size <= (1.0 - 0.25 * lam) * size)
            estimate = 0.5 * size * lam**2 / _norm(bar - (1.0 - lam) * dy)
            reduced = np.where(ok & (estimate > 0.0), np.minimum(estimate, 0.5 * lam), 0.5 * lam)
            new_inv, new_dy = _correction(state)
            new_size = _norm(new_dy)
            # prediction of the next damping factor from the contraction just observed
            predicted = lam * size * bar_size / (_norm(bar - new_dy) * new_size)
            predicted = np.where(np.isfinite(predicted), np.minimum(predicted, 1.0), 1.0)
        y = np.where(accept, trial, y)
        inv = np.where(accept, new_inv, inv)
        dy = np.where(accept, new_dy, dy)
        size = np.where(accept, new_size, size)
        lam = np.where(accept, _capped(predicted, new_dy), reduced)
        done = accept & (new_size <= tol * (1.0 + newton.max_abs(y)))
    return y_out, found


def _capped(lam: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """lam, reduced where lam * dy would move some y_i by more than newton.STEP_MAX."""
    big = newton.max_abs(dy)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(lam * big > newton.STEP_MAX, newton.STEP_MAX / big, lam)


def inelasticity_scaled(problem: Problem, t: np.ndarray) -> Problem:
    """The problem with every alpha_ij replaced by 1 - t (1 - alpha_ij), t (n,) in [0, 1]:
    elastic at t = 0, the original at t = 1 (up to rounding of alpha_ii)."""
    return dataclasses.replace(problem, alpha_self=1.0 - t * (1.0 - problem.alpha_self),
                               q=problem.q + (1.0 - t) * problem.e, e=t * problem.e)


def continuation(problem: Problem, approximation: str, config: RuntimeConfig | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Continuation in the inelasticity (module docstring, stage 2): (y at t = 1, mask of
    the elements that reached t = 1). Per element: from t = 0, y = 0 (exact), steps h in t
    (first STEP0) with the previous solution as predictor and affine_newton as corrector
    (CORRECTOR_ROUNDS trials); a step that converges is taken and h doubled, otherwise h
    halved; the element fails when h < STEP_MIN or after MAX_STEPS steps."""
    s, n = problem.s, problem.n
    y_out, found = np.zeros((s, n)), np.zeros(n, bool)
    active = np.arange(n)
    t, h, y = np.zeros(n), np.full(n, STEP0), np.zeros((s, n))
    for _ in range(MAX_STEPS):
        target = np.minimum(1.0, t + h)
        scaled = inelasticity_scaled(problem.take(active), target)
        new_y, ok = affine_newton(make_rates(scaled, approximation, config), y,
                                  CORRECTOR_ROUNDS)
        t = np.where(ok, target, t)
        y = np.where(ok, new_y, y)
        h = np.where(ok, 2.0 * h, 0.5 * h)
        reached = ok & (t == 1.0)
        y_out[:, active[reached]] = y[:, reached]
        found[active[reached]] = True
        keep = np.flatnonzero(~reached & (h >= STEP_MIN))
        if not len(keep):
            break
        active, t, h, y = active[keep], t[keep], h[keep], y[:, keep]
    return y_out, found


def restarts(problem: Problem) -> list[np.ndarray]:
    """Start points (s, n) of stage 3: equipartition, gamma_i ~ m_i, gamma_i ~ m_i^(1/2)
    (the reference species, last, at y = 0)."""
    log_mass = np.log(problem.mass) - np.log(problem.mass[-1])
    return [np.zeros((problem.s, problem.n)), log_mass, 0.5 * log_mass]


def _solved(out: newton.Outcome, x: np.ndarray) -> np.ndarray:
    """Where a newton.solve outcome converged to the residual tolerance."""
    with np.errstate(all="ignore"):
        residual = newton.relative_residual(out.state, out.y, x)
    out.residual = residual
    finite = np.all(np.isfinite(out.y), axis=0) & np.all(np.isfinite(out.state.a2), axis=0)
    return (out.status == newton.Status.CONVERGED) & (residual <= newton.RESIDUAL_TOL) & finite


def _polish(rates, y: np.ndarray, x: np.ndarray, max_iterations: int
            ) -> tuple[newton.Outcome, np.ndarray]:
    with np.errstate(all="ignore"):
        out = newton.solve(rates, y, max_iterations)
    return out, _solved(out, x)


def rescue(problem: Problem, approximation: str, max_iterations: int,
           config: RuntimeConfig | None = None) -> Pieces:
    """The elements of ``problem`` that some stage of the module docstring solves, as pieces
    (indices into the problem, newton.solve outcome from the stage's candidate); config: the
    runtime configuration of the kernels (granmix_sym.config)."""
    rates = make_rates(problem, approximation, config)
    pieces: Pieces = []
    left = np.arange(problem.n)

    def attempt(candidates: Callable[[Problem, np.ndarray], tuple[np.ndarray, np.ndarray]]
                ) -> None:
        nonlocal left
        if not len(left):
            return
        guess, ok = candidates(problem.take(left), left)
        cols = np.flatnonzero(ok)
        if len(cols):
            out, solved = _polish(rates.take(left[cols]), guess[:, cols],
                                  np.take(problem.x, left[cols], axis=1), max_iterations)
            hit = np.flatnonzero(solved)
            if len(hit):
                pieces.append((left[cols[hit]], _take(out, hit)))
                keep = np.ones(len(left), bool)
                keep[cols[hit]] = False
                left = left[keep]

    start = (np.zeros((problem.s, problem.n)) if approximation == MAXWELLIAN
             else maxwellian_solution(problem, max_iterations, config))
    attempt(lambda sub, cols: affine_newton(rates.take(cols), start[:, cols]))
    attempt(lambda sub, cols: continuation(sub, approximation, config))
    # y = 0 is already stage 1's start for "maxwellian"
    for k in range(1 if approximation == MAXWELLIAN else 0, 3):
        attempt(lambda sub, cols, k=k: affine_newton(rates.take(cols), restarts(sub)[k]))
    return pieces


def maxwellian_solution(problem: Problem, max_iterations: int,
                        config: RuntimeConfig | None = None) -> np.ndarray:
    """Unnormalised log-temperatures (s, n) of the Maxwellian HCS (newton.solve from y = 0,
    rescued where it fails; 0 where nothing converges): the start of the Sonine rescue."""
    y0 = np.zeros((problem.s, problem.n))
    out, solved = _polish(MaxwellianRates(problem, config=config), y0, problem.x,
                          max_iterations)
    y = np.where(solved, out.y, 0.0)
    rest = np.flatnonzero(~solved)
    if len(rest):
        for cols, piece in rescue(problem.take(rest), MAXWELLIAN, max_iterations, config):
            y[:, rest[cols]] = piece.y
    return y


def _take(out: newton.Outcome, cols: np.ndarray) -> newton.Outcome:
    return newton.Outcome(np.take(out.y, cols, axis=1), out.state.take(cols), out.status[cols],
                          out.iterations[cols], out.residual[cols])
