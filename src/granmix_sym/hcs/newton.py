"""Safeguarded Newton iteration for the equal-cooling conditions Eq. 3.11, batched.

Unknowns: y_i = ln gamma_i, unnormalised, with y_ref = 0 for a reference species of non-zero
mole fraction (the last species after the reordering of problem.py): all cooling rates are
homogeneous in the temperatures, so Eq. 3.11 fixes ratios only, and the normalisation
sum_i x_i gamma_i = 1 is applied afterwards. Equations: F_i = zeta_i* - zeta_ref* = 0 for
i != ref; a tracer species (x_i = 0) enters only through its own row, so its temperature is
fixed by its own balance.

Safeguards, per batch element: steps capped at STEP_MAX in every y_i, and Armijo backtracking
on the merit function sum_i (F_i / weight_i)^2 (weights frozen at the current iterate; the Newton
direction is a descent direction for it). Elements leave the iteration when the step is
negligible (relative STEP_RTOL), when rounding noise stalls a converged iterate, when their
rates become non-finite, when the line search fails or keeps damping the steps, or after
max_iterations.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from granmix_sym.hcs.rates import State, put_columns
from granmix_sym.linalg import inverse, matvec

RESIDUAL_TOL = 1e-13
"""Relative residual of Eq. 3.11 (see :func:`relative_residual`) required for convergence."""
STEP_RTOL = 1e-14
STEP_MAX = 2.0
ARMIJO = 1e-4
MAX_HALVINGS = 30
DAMPED = 0.1
MAX_DAMPED = 8
"""An element with MAX_DAMPED successive steps backtracked below DAMPED of the Newton step is
making no progress (typically: no solution nearby) and leaves with Status.NO_PROGRESS."""


class Status(IntEnum):
    """Why an element left the iteration."""

    CONVERGED = 0
    MAX_ITERATIONS = 1
    LINE_SEARCH = 2
    NON_FINITE = 3
    NO_PROGRESS = 4


@dataclass
class Outcome:
    """Per mixture: final y (s, n), its state, status (n,), Newton iterations used (n,), and
    the relative_residual at y when the solver computed it already (else None)."""

    y: np.ndarray
    state: State
    status: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray | None = None


def relative_residual(state: State, y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Backward error of Eq. 3.11 at unnormalised log-temperatures y (s, n), per mixture (n,):

      max_i |zeta_i* - zeta*| / (terms_i + |zeta*| + sum_k |d zeta_i*/d y_k| |y_k|),

    zeta* = sum_k x_k gamma_k zeta_k* / sum_k x_k gamma_k (Eq. 3.8): the residual measured
    against the size of the pair terms of zeta_i* and against its change under relative
    perturbations of the temperatures (the resolution of the unknowns themselves), together
    with the relative residual of the a2 system; 0 where every term vanishes (elastic
    equipartition).
    """
    g = x * np.exp(y)
    mean = np.sum(g * state.zeta, axis=0) / np.sum(g, axis=0)
    scale = state.terms + np.abs(mean) + np.sum(np.abs(state.jac) * np.abs(y)[None], axis=1)
    dev = np.abs(state.zeta - mean)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(scale > 0.0, dev / scale, np.where(dev == 0.0, 0.0, np.inf))
    return np.maximum(np.max(rel, axis=0), state.a2_residual)


def reduced(state: State) -> tuple[np.ndarray, np.ndarray]:
    """Residual F_i = zeta_i* - zeta_ref* (s-1, n) and its Jacobian in y_0..y_{s-2}
    (s-1, s-1, n); the reference species is the last (problem.py)."""
    f = state.zeta[:-1] - state.zeta[-1]
    return f, state.jac[:-1, :-1] - state.jac[-1, :-1]


def _merit(state: State, weight: np.ndarray) -> np.ndarray:
    f = (state.zeta[:-1] - state.zeta[-1]) / weight[:-1]
    return np.sum(f * f, axis=0)


def max_abs(a: np.ndarray) -> np.ndarray:
    """max_i |a_i| over the species axis (0 for no species)."""
    return np.max(np.abs(a), axis=0, initial=0.0)


def solve(rates, y0: np.ndarray, max_iterations: int,
          stop: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None) -> Outcome:
    """Newton iteration from y0 (s, n) with rates(y) -> State, where rates.problem is the
    :class:`~granmix_sym.hcs.problem.Problem` and rates.take(cols) restricts to mixtures.

    stop(step_size, y_size) -> bool mask ends an element early (a loose tolerance for warm
    starts); such elements count as converged.
    """
    n = y0.shape[1]
    pieces: list[tuple[np.ndarray, Outcome]] = []

    def retire(mask: np.ndarray, status: np.ndarray, iterations: int) -> None:
        cols = np.flatnonzero(mask)
        pieces.append((active[cols], Outcome(np.take(y, cols, axis=1), state.take(cols),
                                             status[cols].astype(np.int8),
                                             np.full(len(cols), iterations, np.int32))))

    active = np.arange(n)
    y = y0.copy()
    state = rates(y)
    previous = np.full(n, np.inf)
    damped = np.zeros(n, np.int32)
    for iteration in range(max_iterations + 1):
        f, jac = reduced(state)
        with np.errstate(invalid="ignore", over="ignore"):
            step = -matvec(inverse(jac), f) if len(f) else f
        size, y_size = max_abs(step), max_abs(y)
        finite = np.isfinite(size)
        tiny = size <= STEP_RTOL * y_size
        stalled = size > 0.5 * previous
        if stalled.any():
            cols = np.flatnonzero(stalled)
            stalled[cols] = relative_residual(state.take(cols), np.take(y, cols, axis=1),
                                              np.take(rates.problem.x, cols, axis=1)
                                              ) <= RESIDUAL_TOL
        done = tiny | stalled | (stop(size, y_size) if stop is not None else False)
        finish = ~finite | done | (iteration == max_iterations)
        if finish.any():
            retire(finish, np.where(~finite, Status.NON_FINITE,
                                    np.where(done, Status.CONVERGED, Status.MAX_ITERATIONS)),
                   iteration)
            if finish.all():
                break
            keep = np.flatnonzero(~finish)
            active, rates, state = active[keep], rates.take(keep), state.take(keep)
            y, step, size = np.take(y, keep, axis=1), np.take(step, keep, axis=1), size[keep]
            damped = damped[keep]
        y, state, fraction = _line_search(rates, y, step, size, state)
        previous = size
        damped = np.where(fraction < DAMPED, damped + 1, 0)
        failed = (fraction == 0.0) | (damped >= MAX_DAMPED)
        if failed.any():
            retire(failed, np.where(fraction == 0.0, Status.LINE_SEARCH, Status.NO_PROGRESS),
                   iteration + 1)
            if failed.all():
                break
            keep = np.flatnonzero(~failed)
            active, rates, state = active[keep], rates.take(keep), state.take(keep)
            y, previous, damped = np.take(y, keep, axis=1), previous[keep], damped[keep]
    return _assemble(pieces, n)


def _assemble(pieces: list[tuple[np.ndarray, Outcome]], n: int) -> Outcome:
    """The outcomes of retired elements, back in their original order."""
    if len(pieces) == 1 and len(pieces[0][0]) == n:
        return pieces[0][1]
    order = np.argsort(np.concatenate([cols for cols, _ in pieces]), kind="stable")
    parts = [piece for _, piece in pieces]
    return Outcome(
        y=np.take(np.concatenate([p.y for p in parts], axis=1), order, axis=1),
        state=State.concatenate([p.state for p in parts]).take(order),
        status=np.concatenate([p.status for p in parts])[order],
        iterations=np.concatenate([p.iterations for p in parts])[order],
    )


def _line_search(rates, y: np.ndarray, step: np.ndarray, size: np.ndarray,
                 state: State) -> tuple[np.ndarray, State, np.ndarray]:
    """Capped, backtracked Newton steps: (new y, new state, accepted fraction of the Newton
    step; 0 where no trial was accepted and y, state are unchanged).

    A trial is accepted when its rates are finite and the merit decreases by the Armijo
    factor, or when its relative residual already meets RESIDUAL_TOL (rounding noise near a
    converged solution may then increase the merit slightly).
    """
    weight = state.weight
    merit0 = _merit(state, weight)
    t = np.minimum(1.0, STEP_MAX / np.where(size > 0.0, size, 1.0))
    full = t.copy()
    new_y = y.copy()
    new_y[:-1] += t * step
    with np.errstate(all="ignore"):
        new_state = rates(new_y)
    pending = np.arange(y.shape[1])
    trial_y, trial, sub = new_y, new_state, rates
    for halving in range(MAX_HALVINGS):
        with np.errstate(all="ignore"):
            merit = _merit(trial, np.take(weight, pending, axis=1))
            ok = (np.isfinite(merit) & np.isfinite(np.sum(trial.a2, axis=0))
                  & (merit <= (1.0 - 2.0 * ARMIJO * t[pending]) * merit0[pending]))
            if not ok.all():
                bad = np.flatnonzero(~ok)
                ok[bad] = relative_residual(trial.take(bad), np.take(trial_y, bad, axis=1),
                                            np.take(sub.problem.x, bad, axis=1)) <= RESIDUAL_TOL
        if halving:
            # trials after the first are separate arrays (the first was written in place)
            good = np.flatnonzero(ok)
            put_columns(new_y, pending[good], np.take(trial_y, good, axis=1))
            new_state.put(pending[good], trial.take(good))
        if ok.all():
            return new_y, new_state, t / full
        bad = np.flatnonzero(~ok)
        pending, sub = pending[bad], sub.take(bad)
        t[pending] *= 0.5
        trial_y = np.take(y, pending, axis=1)
        trial_y[:-1] += t[pending] * np.take(step, pending, axis=1)
        with np.errstate(all="ignore"):
            trial = sub(trial_y)
    t[pending] = 0.0
    put_columns(new_y, pending, np.take(y, pending, axis=1))
    new_state.put(pending, state.take(pending))
    return new_y, new_state, t / full
