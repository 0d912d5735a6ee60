"""Threads for batched work: how many, and batches split into chunks and joined again.

NumPy releases the GIL inside its array loops and the compiled HCS backend releases it for
its whole element loop, so chunks of one batch can run in parallel threads. How many threads
and how large the chunks are comes from the RuntimeConfig passed in (granmix_sym.config).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

import numpy as np

from granmix_sym.config import RuntimeConfig, resolve
from granmix_sym.mixture import Mixture

T = TypeVar("T")


def threads(config: RuntimeConfig | None = None) -> int:
    """Worker threads for a batch: config.threads (default: $GRANMIX_THREADS, else the CPUs
    this process may use)."""
    return resolve(config).threads


def by_chunks(mixture: Mixture, compute: Callable[[Mixture], T],
              config: RuntimeConfig | None = None, chunk: int | None = None) -> T:
    """compute(mixture) evaluated on equal chunks of at most ``chunk`` (default:
    config.transport_chunk) elements of the flattened batch, in config.threads threads, and
    joined: arrays of the result (also inside nested dataclasses) get the batch shape back.
    For element-wise computations the result is that of one call, bit for bit; the
    temporaries of a chunk stay in the CPU caches."""
    config = resolve(config)
    chunk = config.transport_chunk if chunk is None else chunk
    batch = mixture.batch_shape
    n = math.prod(batch)
    if n <= chunk:
        return compute(mixture)
    parts = -(-n // chunk)
    bounds = np.linspace(0, n, parts + 1).astype(int)
    pieces = [mixture.rows(lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    with ThreadPoolExecutor(min(config.threads, parts)) as pool:
        results = list(pool.map(compute, pieces))
    return _join(results, batch)


def _join(parts: list, batch: tuple[int, ...]):
    first = parts[0]
    if first is None:
        if any(p is not None for p in parts):
            raise ValueError("chunks disagree on an optional result")
        return None
    if dataclasses.is_dataclass(first):
        return type(first)(**{f.name: _join([getattr(p, f.name) for p in parts], batch)
                              for f in dataclasses.fields(first)})
    joined = np.concatenate([np.asarray(p) for p in parts], axis=0)
    return joined.reshape(batch + joined.shape[1:])
