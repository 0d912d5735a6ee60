"""The compiled HCS backend (granmix_sym.hcs.compiled) against the NumPy one.

Same algorithm, different machine code: on the whole stress grid of tests/hcs_reference.py
(which test_hcs_stress.py checks against 50 digits for the NumPy backend) and on random
batches, both backends must flag the same elements and agree to rounding. Also: every
generated kernel's evaluate_scalar (what the backend compiles) equals its evaluate.
"""

from __future__ import annotations

import importlib
import threading

import granmix_sym.generated as generated
import hcs_domain as dom
import hcs_reference as ref
import numpy as np
import pytest

from granmix_sym import Mixture, hcs
from granmix_sym.hcs import APPROXIMATIONS, globalise, solve

pytest.importorskip("numba")
compiled = importlib.import_module("granmix_sym.hcs.compiled")

GAMMA_RTOL = 1e-13
A2_ATOL = 1e-13
A2_ACCURACY = 2e-12
"""The a2 accuracy docs/hcs.md claims (normwise, against 50 digits). Over the whole stress
domain a residual at the tolerance 1e-13 leaves a2 less well determined than gamma: e.g. an
Eq. 3.21 quaternary (tests/hcs_domain.py seed 21, element 830) that both backends' Newton
iteration solves on its own has a2 within 1.1e-13 (NumPy, residual 8.6e-14) and 8e-15
(compiled) of 50 digits, gamma within 2e-14 for both."""


def _both(mixture: Mixture, approximation: str):
    return (hcs(mixture, approximation, backend="numpy"),
            hcs(mixture, approximation, backend="compiled"))


A2_ILL_POSED = 10.0
"""|a2| beyond which a first-Sonine solution is meaningless and ill-conditioned (Eq. 3.21 for
a heavy, dilute, very inelastic species): there the two backends may end differently."""


def _assert_agree(a, b, a2_atol: float = A2_ATOL) -> None:
    """Same converged flags and, where converged, the same solution to rounding.

    Where an element has no solution (Eq. 3.21 deep in the divergent region) the wandering
    iterates depend on rounding and may leave for another of the non-converged reasons; where
    one backend finds a solution with |a2| > A2_ILL_POSED, the other may fail to (measured:
    2 of 60000 random Eq. 3.21 mixtures with s = 2..4, both with |a2| > 50).
    """
    differ = a.converged != b.converged
    found = np.where(a.converged[..., None], a.a2, b.a2)
    assert np.all(np.max(np.abs(found[differ]), axis=-1) > A2_ILL_POSED)
    ok = a.converged & b.converged
    np.testing.assert_array_equal(a.status[ok], b.status[ok])
    np.testing.assert_allclose(b.gamma[ok], a.gamma[ok], rtol=GAMMA_RTOL, atol=0)
    np.testing.assert_allclose(b.zeta[ok], a.zeta[ok], rtol=GAMMA_RTOL, atol=0)
    scale = np.max(np.abs(a.a2[ok]), axis=-1, keepdims=True, initial=1e-300)
    assert np.all(np.abs(b.a2[ok] - a.a2[ok]) <= a2_atol * np.maximum(scale, 1.0))
    assert np.all(b.residual[ok] <= 1e-13)
    np.testing.assert_array_equal(a.divergent, b.divergent)


def _grid_mixture(cases: list[ref.Case]) -> Mixture:
    s, d = len(cases[0].masses), cases[0].d
    alpha = np.array([np.full((s, s), c.alpha) for c in cases])
    return Mixture([c.masses for c in cases], [c.diameters for c in cases],
                   [c.fractions for c in cases], alpha, [c.phi for c in cases], d)


GRID = {
    "binary d=3": ref.binary_cases(3),
    "binary d=2": ref.binary_cases(2),
    "binary d=4": ref.binary_cases(4),
    "binary d=5": ref.binary_cases(5),
    "s=3": ref.multicomponent_cases(3, 15),
    "s=5": ref.multicomponent_cases(5, 6),
    "s=10": ref.multicomponent_cases(10, 2),
    "s=4 d=2": ref.multicomponent_cases(4, 6, d=2),
}


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
@pytest.mark.parametrize("group", GRID)
def test_stress_grid_same_as_numpy_backend(group, approximation):
    _assert_agree(*_both(_grid_mixture(GRID[group]), approximation))


def _random(n: int, s: int, d: int, seed: int, phi: float = 0.1) -> Mixture:
    rng = np.random.default_rng(seed)
    alpha = rng.uniform(0.05, 1.0, (n, s, s))
    alpha = 0.5 * (alpha + np.swapaxes(alpha, -1, -2))
    return Mixture(10 ** rng.uniform(-1, 1, (n, s)), 10 ** rng.uniform(-0.3, 0.3, (n, s)),
                   rng.dirichlet(np.ones(s), n), alpha, phi, d)


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
@pytest.mark.parametrize(("s", "d"), [(1, 3), (2, 3), (3, 3), (4, 3), (3, 2), (2, 6)])
def test_random_batches_same_as_numpy_backend(s, d, approximation):
    _assert_agree(*_both(_random(600, s, d, seed=s + 10 * d, phi=0.1 if d < 4 else 0.0),
                         approximation))


def test_tracer_and_elastic_elements():
    """x_1 = 0 exactly (its own balance), alpha = 1 equipartition, one species."""
    mix = Mixture([[5.0, 1.0], [2.0, 1.0]], [1.0, 2.0], [[0.0, 1.0], [0.5, 0.5]],
                  np.array([0.7, 1.0])[:, None, None] * np.ones((2, 2)), 0.2)
    for approximation in APPROXIMATIONS:
        a, b = _both(mix, approximation)
        _assert_agree(a, b)
        assert b.gamma[1].tolist() == [1.0, 1.0]
    one = Mixture([[2.0], [3.0]], [1.0], [[1.0], [1.0]], [[[0.8]], [[0.5]]], 0.1)
    _assert_agree(*_both(one, "sonine-3.24"))


def test_threads_split_the_batch_without_changing_results(monkeypatch):
    """9000 ternaries are two chunks (PAIRS_PER_CHUNK): in this thread with one worker, in
    pool threads with three, with the same numbers."""
    mix = _random(9000, 3, 3, seed=7)
    threads_of_chunks = []
    original = solve._solve_chunk

    def spy(problem, *args):
        threads_of_chunks.append(threading.get_ident())
        return original(problem, *args)

    monkeypatch.setattr(solve, "_solve_chunk", spy)
    monkeypatch.setenv("GRANMIX_THREADS", "1")
    one = hcs(mix, "sonine-3.24", backend="compiled")
    assert threads_of_chunks == [threading.get_ident()] * 2
    threads_of_chunks.clear()
    monkeypatch.setenv("GRANMIX_THREADS", "3")
    three = hcs(mix, "sonine-3.24", backend="compiled")
    assert len(threads_of_chunks) == 2 and threading.get_ident() not in threads_of_chunks
    np.testing.assert_array_equal(one.gamma, three.gamma)
    np.testing.assert_array_equal(one.a2, three.a2)


def test_auto_backend_threshold(monkeypatch):
    calls = []
    original = compiled.solve
    monkeypatch.setattr(compiled, "solve", lambda *a: calls.append(a[0].n) or original(*a))
    hcs(_random(10, 2, 3, seed=1), "maxwellian")
    assert calls == []
    hcs(_random(5000, 2, 3, seed=1), "maxwellian")
    assert calls == [5000]


@pytest.mark.parametrize("value", ["0", "two", "-1"])
def test_bad_thread_count(monkeypatch, value):
    monkeypatch.setenv("GRANMIX_THREADS", value)
    with pytest.raises(ValueError, match="GRANMIX_THREADS"):
        hcs(_random(10, 2, 3, seed=1), "maxwellian", backend="compiled")


def test_bad_backend():
    with pytest.raises(ValueError, match="backend must be one of"):
        hcs(_random(3, 2, 3, seed=1), "maxwellian", backend="fortran")


def _kernel_modules():
    names = list(generated.KERNELS)
    names += [f"{n}_d{d}" for n in generated.KERNELS for d in (2, 3)
              if importlib.util.find_spec(f"granmix_sym.generated.{n}_d{d}")]
    return [importlib.import_module(f"granmix_sym.generated.{n}") for n in names]


@pytest.mark.parametrize("module", _kernel_modules(), ids=lambda m: m.__name__.rsplit(".")[-1])
def test_evaluate_scalar_equals_evaluate(module):
    rng = np.random.default_rng(3)
    for _ in range(5):
        args = [3.0 if name == "d" else float(rng.uniform(0.2, 2.0)) for name in module.INPUTS]
        generic = getattr(module, "evaluate_generic", module.evaluate)
        arrays = generic(*args)
        point = module.evaluate_scalar(*args)
        assert len(point) == len(module.OUTPUTS)
        for name, value in zip(module.OUTPUTS, point, strict=True):
            assert isinstance(value, float)
            np.testing.assert_allclose(value, float(arrays[name]), rtol=1e-14, atol=1e-300)


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
def test_compiled_batch_equals_element_by_element_bit_for_bit(approximation):
    """The compiled backend solves each mixture on its own: a batch gives exactly the
    numbers of one call per mixture (the two backends together agree to ~1e-14)."""
    mix = _random(40, 3, 3, seed=5)
    batch = hcs(mix, approximation, backend="compiled")
    for k in range(40):
        one = Mixture(mix.masses[k], mix.diameters[k], mix.fractions[k], mix.alpha[k],
                      mix.phi[k], mix.d)
        single = hcs(one, approximation, backend="compiled")
        assert single.gamma.tolist() == batch.gamma[k].tolist()
        assert single.a2.tolist() == batch.a2[k].tolist()
        assert float(single.zeta) == float(batch.zeta[k])


@pytest.mark.parametrize("approximation", APPROXIMATIONS)
def test_domain_batches_same_flags_and_results_on_both_backends(monkeypatch, approximation):
    """Issue 14: random mixtures of the documented stress domain (tests/hcs_domain.py), where
    the Newton iteration of either backend alone leaves ~1% unconverged: with the rescue of
    globalise.py both backends flag the same elements and agree to 1e-13 (a2 to
    A2_ACCURACY); the compiled batch
    gives every element (rescued, unconverged and a sample of the others) bit for bit what
    it gives alone."""
    for s, d in ((2, 2), (3, 3), (4, 3)):
        mix = dom.random_mixtures(1500, s, d, seed=21)
        a, b = _both(mix, approximation)
        np.testing.assert_array_equal(a.converged, b.converged)
        _assert_agree(a, b, A2_ACCURACY)
        with monkeypatch.context() as patch:
            patch.setattr(globalise, "rescue", lambda *args: [])
            primary = hcs(mix, approximation, backend="compiled")
        rescued = np.flatnonzero(b.converged & ~primary.converged)
        assert len(rescued) or approximation == "sonine-3.24" or s == 2
        rows = np.concatenate([rescued[:6], np.flatnonzero(~b.converged)[:3],
                               np.arange(0, 1500, 97)])
        for k in rows:
            single = hcs(dom.element(mix, k), approximation, backend="compiled")
            assert int(single.status) == int(b.status[k])
            assert np.array_equal(single.gamma, b.gamma[k], equal_nan=True)
            assert np.array_equal(single.a2, b.a2[k], equal_nan=True)


def test_issue_14_ternary_in_an_auto_batch():
    """The issue's mixture made no progress with the compiled backend (alone, or in a batch
    of >= 4096 under "auto"); now it converges there to the NumPy backend's solution."""
    numpy_result = hcs(dom.ISSUE_14, "maxwellian", backend="numpy")
    alone = hcs(dom.ISSUE_14, "maxwellian", backend="compiled")
    assert alone.converged
    np.testing.assert_allclose(alone.gamma, numpy_result.gamma, rtol=GAMMA_RTOL, atol=0)
    pool = _random(4095, 3, 3, seed=14)
    mix = Mixture(np.concatenate([pool.masses, dom.ISSUE_14.masses[None]]),
                  np.concatenate([pool.diameters, dom.ISSUE_14.diameters[None]]),
                  np.concatenate([pool.fractions, dom.ISSUE_14.fractions[None]]),
                  np.concatenate([pool.alpha, dom.ISSUE_14.alpha[None]]),
                  np.append(pool.phi, dom.ISSUE_14.phi), 3)
    batch = hcs(mix, "maxwellian")
    assert batch.converged.all()
    assert batch.gamma[-1].tolist() == alone.gamma.tolist()
