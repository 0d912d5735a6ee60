"""Cache-friendly evaluation of generated kernels on large batches.

A generated kernel evaluates its CSE'd expression with one NumPy temporary per
subexpression. On large batches each temporary leaves the CPU caches, so evaluating in
chunks of a few thousand elements is 1.2-3x faster (bench/bench_kernels.py) and needs far
less memory. Results are bit-for-bit those of a single call.
"""

from __future__ import annotations

from types import ModuleType

import numpy as np

CHUNK = 8192


def evaluate(module: ModuleType, *args, chunk: int = CHUNK) -> dict[str, np.ndarray]:
    """module.evaluate(*args), broadcast over the array arguments, in chunks of ``chunk``."""
    scalar = {module.INPUTS.index(name) for name in module.SCALAR_INPUTS}
    arrays = [np.asarray(a, dtype=float) for k, a in enumerate(args) if k not in scalar]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    size = int(np.prod(shape))
    if size <= chunk:
        return module.evaluate(*args)
    flat = iter([np.broadcast_to(a, shape).reshape(-1) for a in arrays])
    full = [a if k in scalar else next(flat) for k, a in enumerate(args)]
    out = {name: np.empty(size) for name in module.OUTPUTS}
    for start in range(0, size, chunk):
        part = slice(start, start + chunk)
        piece = module.evaluate(*(a if k in scalar else a[part] for k, a in enumerate(full)))
        for name, value in piece.items():
            out[name][part] = value
    return {name: value.reshape(shape) for name, value in out.items()}
