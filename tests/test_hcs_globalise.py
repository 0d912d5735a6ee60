"""Per-element globalisation of the HCS solver (issue 14, class 1: a result must not depend
on the batch it was solved in; an element is unconverged only when no method finds a root).

The NumPy backend here; tests/test_hcs_c.py compares the C one. Elements the
backends' Newton iteration leaves unconverged are found with the rescue disabled
(globalise.rescue patched to find nothing), and every element the rescue solves is checked
against the 50-digit reference solver of tests/hcs_reference.py.
"""

from __future__ import annotations

import dataclasses

import hcs_domain as dom
import hcs_reference as ref
import numpy as np
import pytest
from scipy.optimize import root

from granmix_sym import Mixture, hcs
from granmix_sym.hcs import APPROXIMATIONS, Status, globalise, newton
from granmix_sym.hcs.problem import build
from granmix_sym.hcs.rates import MaxwellianRates
from granmix_sym.integrals import collision_integrals
from granmix_sym.linalg import inverse, matvec

ISSUE_14 = dom.ISSUE_14
GAMMA_TOL, A2_TOL = 2e-13, 3e-12
"""The accuracy docs/hcs.md claims on the stress grid (as tests/test_hcs_stress.py)."""
A2_ILL_POSED = 10.0
"""|a2| beyond which a first-Sonine solution is outside the validity of the expansion."""


@pytest.fixture(scope="module")
def reference():
    return ref.Reference()


def _problem(mix: Mixture):
    """The hcs.problem.Problem of a mixture (any batch shape)."""
    n, s = int(np.prod(mix.batch_shape)), mix.s
    return build(mix.masses.reshape(n, s), mix.diameters.reshape(n, s),
                 mix.fractions.reshape(n, s), mix.alpha.reshape(n, s, s), mix.phi.reshape(n),
                 mix.d)


def _stack(mixtures: list[Mixture]) -> Mixture:
    return Mixture([m.masses for m in mixtures], [m.diameters for m in mixtures],
                   [m.fractions for m in mixtures], [m.alpha for m in mixtures],
                   [m.phi for m in mixtures], mixtures[0].d)


def _without_rescue(monkeypatch, mix: Mixture, approximation: str):
    """The result of the backend's Newton iteration alone."""
    with monkeypatch.context() as patch:
        patch.setattr(globalise, "rescue", lambda *args: [])
        return hcs(mix, approximation, backend="numpy")


def _check_against_reference(reference, mix: Mixture, result) -> None:
    """gamma within GAMMA_TOL and a2 within A2_TOL (normwise) of the 50-digit solution
    started from it, which must itself be a root (docs/hcs.md, Accuracy)."""
    for k in range(mix.batch_shape[0]):
        solution = reference.solve(mix.masses[k].tolist(), mix.diameters[k].tolist(),
                                   mix.fractions[k].tolist(), mix.alpha[k].tolist(),
                                   float(mix.phi[k]), mix.d, result.approximation,
                                   result.gamma[k].tolist())
        assert solution.residual < 1e-40
        errors = ref.errors(_Row(result, k), solution)
        assert errors["gamma"] < GAMMA_TOL and errors["a2"] < A2_TOL, (k, errors)


class _Row:
    def __init__(self, result, k: int) -> None:
        self.gamma, self.a2 = result.gamma[k], result.a2[k]
        self.gamma_minus_one = result.gamma_minus_one[k]


# --- the issue's mixture and the batch coupling ---------------------------------------------


def test_line_search_keeps_the_accepted_trial_of_a_lone_element():
    """The coupling bug: when every element of a call was still pending after the first trial
    (always for one mixture), the line search returned that rejected first trial with the
    fraction of the accepted one, so a mixture alone took other steps than in a batch."""
    problem = _problem(ISSUE_14)
    rates = MaxwellianRates(problem)
    y = np.zeros((3, 1))
    state = rates(y)
    f, jac = newton.reduced(state)
    step = -matvec(inverse(jac), f)
    size = newton.max_abs(step)
    new_y, new_state, fraction = newton._line_search(rates, y, step, size, state)
    assert 0.0 < fraction[0] < 1.0  # backtracked
    t = fraction * min(1.0, newton.STEP_MAX / size[0])
    np.testing.assert_array_equal(new_y[:-1], t * step)
    assert (newton._merit(new_state, state.weight)
            <= (1 - 2 * newton.ARMIJO * t) * newton._merit(state, state.weight))


def test_issue_14_ternary_alone_and_in_batches(reference):
    alone = hcs(ISSUE_14, "maxwellian", backend="numpy")
    assert alone.converged and alone.reason == "converged"
    easy = Mixture([1.0, 2.0, 3.0], [1.0, 1.0, 1.0], [0.3, 0.3, 0.4], 0.9, 0.1)
    batch = hcs(_stack([easy, ISSUE_14, easy, ISSUE_14]), "maxwellian", backend="numpy")
    assert batch.converged.all()
    for k in (1, 3):
        assert batch.gamma[k].tolist() == alone.gamma.tolist()
        assert float(batch.zeta[k]) == float(alone.zeta)
    _check_against_reference(reference, _stack([ISSUE_14]), _stack_result(alone))
    # a per-mixture root finder on the independent collision integrals, from equipartition
    gamma = _scipy_gamma(ISSUE_14, np.zeros(2))
    np.testing.assert_allclose(alone.gamma, gamma, rtol=1e-12)
    for approximation in ("sonine-3.21", "sonine-3.24"):
        assert hcs(ISSUE_14, approximation, backend="numpy").converged


def _stack_result(result):
    """An unbatched HCSResult as a batch of one (the attributes _check_against_reference
    reads)."""

    class Stacked:
        approximation = result.approximation
        gamma, a2 = result.gamma[None], result.a2[None]
        gamma_minus_one = result.gamma_minus_one[None]

    return Stacked


def _scipy_gamma(mix: Mixture, start: np.ndarray) -> np.ndarray:
    """Maxwellian gamma from scipy.optimize.root on zeta_i^(0) = zeta_s^(0) (Eq. 3.11, with
    the rates of integrals.collision_integrals), unknowns ln(gamma_i / gamma_s)."""
    x = mix.fractions

    def gamma_of(z):
        g = np.exp(np.append(z, 0.0))
        return g / np.sum(x * g)

    def equations(z):
        zeta = collision_integrals(mix, gamma_of(z)).zeta0
        return zeta[:-1] - zeta[-1]

    solution = root(equations, start, method="hybr", options={"xtol": 1e-13})
    assert solution.success
    return gamma_of(solution.x)


# --- random search over the documented domain -----------------------------------------------


def _sweep(monkeypatch, reference, approximation: str, s: int, n: int, seed: int,
           checked: int) -> None:
    """n random mixtures per d = 2, 3: Maxwellian and Eq. 3.24 find a root everywhere; Eq. 3.21
    fails only where no root with |a2| <= A2_ILL_POSED lies near the Maxwellian and Eq. 3.24
    solutions; every rescued element passes the independent residual check, ``checked`` of
    them (per d) match the 50-digit reference."""
    for d in (2, 3):
        mix = dom.random_mixtures(n, s, d, seed)
        result = hcs(mix, approximation, backend="numpy")
        primary = _without_rescue(monkeypatch, mix, approximation)
        assert not np.any(primary.converged & ~result.converged)
        rescued = np.flatnonzero(result.converged & ~primary.converged)
        if len(rescued):
            # every rescued element: as accurate in the independent collision integrals as
            # those the Newton iteration converged on by itself
            independent = dom.independent_residual(mix, result)
            assert np.max(independent[rescued]) <= np.max(independent[primary.converged])
        sample = _subset(mix, rescued[:checked])
        if len(sample.batch_shape) and sample.batch_shape[0]:
            _check_against_reference(reference, sample,
                                     hcs(sample, approximation, backend="numpy"))
        if approximation != "sonine-3.21":
            # no root missed; at most a rare stall of the 4x4 a2 system (docs/hcs.md)
            stalled = np.flatnonzero(~result.converged)
            assert len(stalled) <= 1e-3 * n
            assert np.all(result.status[stalled] == Status.CONVERGED)
            for k in stalled:
                assert _cooling_rate_residual(dom.element(mix, k), approximation) <= 1e-13
            continue
        failed = np.flatnonzero(~result.converged)
        assert len(failed) <= 0.03 * n
        for k in failed[::max(1, len(failed) // 5)]:
            _assert_no_valid_root_nearby(dom.element(mix, k))


def _cooling_rate_residual(mix: Mixture, approximation: str) -> float:
    """The Eq. 3.11 part of the solver's residual (without that of the a2 system) at the
    solution hcs() returns for one mixture."""
    problem = _problem(mix)
    log_gamma = hcs(mix, approximation, backend="numpy").log_gamma[problem.perm[:, 0]]
    y = (log_gamma - log_gamma[-1])[:, None]
    state = globalise.make_rates(problem, approximation)(y)
    state = dataclasses.replace(state, a2_residual=np.zeros(1))
    return float(newton.relative_residual(state, y, problem.x)[0])


def _subset(mix: Mixture, rows: np.ndarray) -> Mixture:
    return Mixture(mix.masses[rows], mix.diameters[rows], mix.fractions[rows], mix.alpha[rows],
                   mix.phi[rows], mix.d)


def _assert_no_valid_root_nearby(mix: Mixture) -> None:
    """scipy's hybrid Powell method from the Maxwellian and the Eq. 3.24 solutions finds no
    root of Eq. 3.21 with |a2| <= A2_ILL_POSED (the solver's own rates)."""
    problem = _problem(mix)
    rates = globalise.make_rates(problem, "sonine-3.21")

    def equations(z):
        state = rates(np.append(z, 0.0)[:, None])
        f, _ = newton.reduced(state)
        return (f / state.weight[:-1]).ravel()

    for start in ("maxwellian", "sonine-3.24"):
        log_gamma = hcs(mix, start, backend="numpy").log_gamma[problem.perm[:, 0]]
        with np.errstate(all="ignore"):
            z = root(equations, (log_gamma - log_gamma[-1])[:-1], method="hybr",
                     options={"xtol": 1e-15}).x
            y = np.append(z, 0.0)[:, None]
            state = rates(y)
            residual = newton.relative_residual(state, y, problem.x)[0]
        assert not residual <= 1e-10 or np.max(np.abs(state.a2)) > A2_ILL_POSED


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
@pytest.mark.parametrize("s", [2, 3, 4])
def test_random_domain_sweep(monkeypatch, reference, approximation, s):
    _sweep(monkeypatch, reference, approximation, s, n=600, seed=1, checked=2)


@pytest.mark.slow
@pytest.mark.parametrize("approximation", APPROXIMATIONS)
@pytest.mark.parametrize("s", [2, 3, 4])
def test_random_domain_sweep_large(monkeypatch, reference, approximation, s):
    _sweep(monkeypatch, reference, approximation, s, n=10000, seed=2, checked=6)


# --- property: a batch is its elements ------------------------------------------------------


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
def test_batch_equals_its_elements_bit_for_bit(monkeypatch, approximation):
    """Random batches (random s, d, size, order and repetitions, with elements the Newton
    iteration alone leaves unconverged) give each element exactly what it gives alone."""
    rng = np.random.default_rng(14)
    for trial in range(3):
        s, d = int(rng.integers(2, 5)), int(rng.choice([2, 3]))
        pool = dom.random_mixtures(300, s, d, seed=100 + trial)
        hard = np.flatnonzero(~_without_rescue(monkeypatch, pool, approximation).converged)
        rows = np.concatenate([rng.integers(0, 300, int(rng.integers(5, 25))), hard[:5]])
        rows = rng.permutation(np.concatenate([rows, rows[:3]]))
        mix = _subset(pool, rows)
        batch = hcs(mix, approximation, backend="numpy")
        for k in range(len(rows)):
            one = hcs(dom.element(mix, k), approximation, backend="numpy")
            assert bool(one.converged) == bool(batch.converged[k])
            assert int(one.status) == int(batch.status[k])
            for name in ("gamma", "a2", "zeta", "residual"):
                assert np.array_equal(getattr(one, name), getattr(batch, name)[k],
                                      equal_nan=True), (trial, k, name)


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
def test_continuation_starts_from_an_exact_elastic_solution(approximation):
    """At t = 0 (every alpha_ij = 1) equipartition is exact: zeta_i* = 0 and a2 = 0 at y = 0
    for any masses, sizes and density; at t = 1 the scaled problem is the original one."""
    mix = dom.random_mixtures(50, 3, 3, seed=3)
    problem = _problem(mix)
    elastic = globalise.inelasticity_scaled(problem, np.zeros(problem.n))
    state = globalise.make_rates(elastic, approximation)(np.zeros((3, problem.n)))
    assert np.all(state.zeta == 0.0) and np.all(state.a2 == 0.0)
    full = globalise.inelasticity_scaled(problem, np.ones(problem.n))
    np.testing.assert_array_equal(full.q, problem.q)
    np.testing.assert_array_equal(full.e, problem.e)
    np.testing.assert_allclose(full.alpha_self, problem.alpha_self, rtol=0, atol=2e-16)
