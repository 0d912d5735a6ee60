"""Threads for batched work: how many, and batches split into chunks and joined again.

NumPy releases the GIL inside its array loops and the compiled HCS backend releases it for
its whole element loop, so chunks of one batch can run in parallel threads.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

import numpy as np

from granmix_sym.mixture import Mixture

T = TypeVar("T")


def threads() -> int:
    """Worker threads for a batch: $GRANMIX_THREADS, else the CPUs this process may use."""
    value = os.environ.get("GRANMIX_THREADS")
    if value:
        if not value.isdigit() or int(value) < 1:
            raise ValueError("environment variable GRANMIX_THREADS must be a positive integer "
                             f"(1, 2, ...; unset: all CPUs), got {value!r}")
        return int(value)
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def by_chunks(mixture: Mixture, compute: Callable[[Mixture], T], chunk: int) -> T:
    """compute(mixture) evaluated on equal chunks of at most ``chunk`` elements of the
    flattened batch, in threads(), and joined: arrays of the result (also inside nested
    dataclasses) get the batch shape back. For element-wise computations the result is that
    of one call, bit for bit; the temporaries of a chunk stay in the CPU caches."""
    batch = mixture.batch_shape
    n = math.prod(batch)
    if n <= chunk:
        return compute(mixture)
    parts = -(-n // chunk)
    bounds = np.linspace(0, n, parts + 1).astype(int)
    pieces = [mixture.rows(lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    with ThreadPoolExecutor(min(threads(), parts)) as pool:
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
