"""Chunked, threaded evaluation of batches (granmix_sym.parallel) and Mixture.rows."""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest

from granmix_sym import Mixture, parallel
from granmix_sym.transport import (
    bulk_viscosity,
    coefficients,
    diffusion,
    shear_viscosity,
    transport_coefficients,
)


def _batch(shape, phi: bool, seed: int = 0) -> Mixture:
    rng = np.random.default_rng(seed)
    s = 2
    alpha = rng.uniform(0.5, 1.0, shape + (s, s))
    return Mixture(rng.uniform(0.2, 5.0, shape + (s,)), rng.uniform(0.5, 2.0, shape + (s,)),
                   rng.dirichlet(np.ones(s), shape), (alpha + np.swapaxes(alpha, -1, -2)) / 2,
                   rng.uniform(0.05, 0.4, shape) if phi else 0.0)


def _chunk_sizes(monkeypatch, module, name: str) -> list[int]:
    """Replace ``module.name``, the per-chunk computation handed to parallel.by_chunks, by a
    spy; the returned list receives the batch size of every chunk it runs on."""
    sizes = []
    original = getattr(module, name)

    def spy(mixture, *args, **kwargs):
        sizes.append(math.prod(mixture.batch_shape))
        return original(mixture, *args, **kwargs)

    monkeypatch.setattr(module, name, spy)
    return sizes


def _assert_same(a, b) -> None:
    if a is None or b is None:
        assert a is None and b is None
        return
    for name, value in vars(a).items():
        other = getattr(b, name)
        if hasattr(value, "__dataclass_fields__"):
            _assert_same(value, other)
        else:
            np.testing.assert_array_equal(value, other, err_msg=name)


def test_rows_are_the_flattened_batch_elements():
    mix = _batch((3, 4), phi=True)
    part = mix.rows(5, 9)
    assert part.batch_shape == (4,) and part.d == mix.d
    np.testing.assert_array_equal(part.masses, mix.masses.reshape(12, 2)[5:9])
    np.testing.assert_array_equal(part.alpha, mix.alpha.reshape(12, 2, 2)[5:9])
    np.testing.assert_array_equal(part.phi, mix.phi.reshape(12)[5:9])


@pytest.mark.parametrize("phi", [True, False])
def test_chunked_transport_equals_one_call_bit_for_bit(monkeypatch, phi):
    """Equal chunks (of >= 4096 mixtures, so the HCS backend is the same) in threads give the
    numbers of one call on the whole (here 2-D) batch."""
    mix = _batch((90, 100), phi)
    whole = coefficients._coefficients(mix, "maxwellian", with_diffusion=not phi)
    monkeypatch.setattr(coefficients, "CHUNK", 4500)
    sizes = _chunk_sizes(monkeypatch, coefficients, "_coefficients")
    chunked = transport_coefficients(mix)
    assert sizes == [4500, 4500]
    assert chunked.bulk.varpi.shape == (90, 100, 2)
    _assert_same(chunked, whole)


def test_each_transport_function_is_chunked(monkeypatch):
    mix, dilute = _batch((9000,), True), _batch((9000,), False)  # chunks of 3000 < 4096
    per_chunk = {"bulk": "_bulk_viscosity", "shear": "_shear_viscosity",
                 "diffusion": "_diffusion"}
    modules = [importlib.import_module(f"granmix_sym.transport.{name}") for name in per_chunk]
    sizes = [_chunk_sizes(monkeypatch, module, function)
             for module, function in zip(modules, per_chunk.values(), strict=True)]
    ref = (bulk_viscosity(mix), shear_viscosity(mix), diffusion(dilute))
    assert sizes == [[9000]] * 3, "below CHUNK the batch is one call"
    for module, recorded in zip(modules, sizes, strict=True):
        monkeypatch.setattr(module, "CHUNK", 4000)
        recorded.clear()
    for got, want in zip((bulk_viscosity(mix), shear_viscosity(mix), diffusion(dilute)), ref,
                         strict=True):
        _assert_same(got, want)
    assert sizes == [[3000] * 3] * 3


def test_join_refuses_chunks_that_disagree():
    with pytest.raises(ValueError, match="disagree"):
        parallel._join([None, np.zeros(3)], (6,))
