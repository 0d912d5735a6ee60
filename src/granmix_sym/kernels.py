"""Evaluation of the generated kernels: the kernel chosen by the runtime configuration, and
cache-friendly chunks on large batches.

A generated module's ``evaluate`` is the generic-d form, a pure function of its arguments.
For kernels with the input d, :func:`call` and :func:`evaluate` evaluate instead the kernel
with d substituted when ``config.kernels`` is "specialised" (the default) and one exists,
pre-generated or registered (granmix_sym.specialised); results agree to rounding.

A generated kernel evaluates its CSE'd expression with one NumPy temporary per
subexpression. On large batches each temporary leaves the CPU caches, so evaluating in
chunks of a few thousand elements is 1.2-3x faster (bench/bench_kernels.py) and needs far
less memory. Results are bit-for-bit those of a single call.
"""

from __future__ import annotations

from types import ModuleType

import numpy as np

from granmix_sym.config import RuntimeConfig
from granmix_sym.specialised import lookup

CHUNK = RuntimeConfig.kernel_chunk
"""Default elements per chunk (RuntimeConfig.kernel_chunk)."""


def select(module: ModuleType, args: tuple, config: RuntimeConfig | None = None
           ) -> tuple[ModuleType, tuple]:
    """The module to evaluate for ``module.evaluate(*args)`` under ``config`` (default: the
    specialised kernels) and its arguments: the specialised module without the argument d,
    or ``module`` and ``args`` themselves."""
    mode = "specialised" if config is None else config.kernels
    if mode == "specialised" and "d" in module.SCALAR_INPUTS:
        k = module.INPUTS.index("d")
        special = lookup(module, args[k])
        if special is not None:
            return special, args[:k] + args[k + 1:]
    return module, args


def call(module: ModuleType, *args, config: RuntimeConfig | None = None
         ) -> dict[str, np.ndarray]:
    """module.evaluate(*args) in one call, with the kernel ``config`` selects (:func:`select`)."""
    chosen, chosen_args = select(module, args, config)
    return chosen.evaluate(*chosen_args)


def evaluate(module: ModuleType, *args, config: RuntimeConfig | None = None,
             chunk: int | None = None) -> dict[str, np.ndarray]:
    """module.evaluate(*args), broadcast over the array arguments, in chunks of ``chunk``
    (default: config.kernel_chunk), with the kernel ``config`` selects (:func:`select`)."""
    module, args = select(module, args, config)
    if chunk is None:
        chunk = CHUNK if config is None else config.kernel_chunk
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
