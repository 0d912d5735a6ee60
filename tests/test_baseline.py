"""Today's results equal those recorded before the one-source rewrite (issue 10) to 1e-14.

tests/data/baseline_round2.npz was written by tests/baseline.py at commit d29c471: the HCS in
every approximation on the stress grid and on random batches, and the collision integrals and
every transport coefficient on the random batches. Values are compared where the recorded
solve converged; there the solve must still converge. The comparison is relative to the
largest magnitude of the quantity within its batch element (quantities such as a2 and the
off-diagonal diffusion coefficients cross zero). One exception: d gamma_i / d phi, an implicit
derivative that is often 1e-3 of gamma_i, is compared relative to max(|d gamma/d phi|,
max_i gamma_i): phi is at most O(1), so an error in it counts against the gamma_i it moves,
and relative to itself it is only as accurate as the rounding of the Jacobian it solves with
allows (measured: a rounding-level change of the 4 x 4 HCS inverses moves it by 6e-14 of
itself, 3e-16 of gamma).
"""

from __future__ import annotations

import baseline
import numpy as np
import pytest

RTOL = 1e-14


@pytest.fixture(scope="module")
def values():
    return baseline.compute()


@pytest.fixture(scope="module")
def recorded():
    with np.load(baseline.PATH) as data:
        return dict(data)


def _converged(key: str, recorded: dict) -> np.ndarray:
    """The recorded convergence flags of the batch that ``key`` belongs to."""
    group = key.split(".")[0]
    return recorded[f"{group}.maxwellian.converged"] if ".ci." in key else next(
        recorded[f"{group}.{a}.converged"] for a in baseline.APPROXIMATIONS
        if key.startswith(f"{group}.{a}."))


def test_every_recorded_quantity_is_computed(values, recorded):
    assert set(recorded) <= set(values)


def test_converged_elements_still_converge(values, recorded):
    for key in (k for k in recorded if k.endswith(".converged")):
        assert np.all(values[key][recorded[key]]), key


def test_values_equal_the_recorded_ones(values, recorded):
    worst = {}
    for key, old in recorded.items():
        if old.dtype == bool:
            continue
        new = values[key]
        ok = _converged(key, recorded)
        batch = ok.ndim
        axes = tuple(range(batch, old.ndim))
        scale = np.max(np.abs(old), axis=axes, keepdims=True) if axes else np.abs(old)
        if key.endswith(".dgamma_dphi"):
            gamma = recorded[key.removesuffix("dgamma_dphi") + "gamma"]
            scale = np.maximum(scale, np.max(gamma, axis=-1, keepdims=True))
        scale = np.broadcast_to(scale, old.shape)
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.where(scale > 0, np.abs(new - old) / scale, np.abs(new - old))
        rel = rel[ok]
        worst[key] = float(np.max(rel, initial=0.0))
    bad = {k: v for k, v in worst.items() if not v <= RTOL}
    assert not bad, sorted(bad.items(), key=lambda kv: -kv[1])[:10]
