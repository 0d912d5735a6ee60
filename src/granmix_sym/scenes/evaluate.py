"""Evaluation of a resolved graph on one chunk of a sweep, instrumented node by node.

Each node records its wall time and its peak memory (tracemalloc: the largest amount of
traced memory, NumPy arrays included, allocated while the node ran, above what was allocated
before it). A value is released as soon as no later node needs it and it was not requested.
"""

from __future__ import annotations

import time
import tracemalloc
import warnings
from dataclasses import dataclass
from typing import Any

from granmix_sym import specialised
from granmix_sym.config import RuntimeConfig, resolve
from granmix_sym.scenes.graph import Node
from granmix_sym.scenes.sweep import Chunk


class NodeError(ValueError):
    """A node's compute function refused its input (e.g. an invalid mixture)."""

    def __init__(self, node: str, message: str) -> None:
        self.node, self.message = node, message
        super().__init__(f"{node}: {message}")


@dataclass(frozen=True)
class TraceEntry:
    """One evaluated node: chunks it ran on, total seconds, largest peak memory (bytes)."""

    node: str
    chunks: int
    seconds: float
    peak_bytes: int

    def merge(self, other: TraceEntry) -> TraceEntry:
        """The entry of both runs together (times add up, peaks take the maximum)."""
        return TraceEntry(self.node, self.chunks + other.chunks, self.seconds + other.seconds,
                          max(self.peak_bytes, other.peak_bytes))


def evaluate_chunk(nodes: list[Node], requested: tuple[str, ...], chunk: Chunk,
                   trace_memory: bool = True) -> tuple[dict[str, Any], list[TraceEntry]]:
    """Values of ``requested`` on ``chunk`` and the trace of every node evaluated (peak
    memory 0 without ``trace_memory``: tracemalloc can double the cost of allocation-heavy
    nodes such as the chunked HCS solve)."""
    last_use = {}
    for k, node in enumerate(nodes):
        for dep in node.deps:
            last_use[dep] = k
    values: dict[str, Any] = {}
    trace = []
    started = trace_memory and not tracemalloc.is_tracing()
    if started:
        tracemalloc.start()
    try:
        for k, node in enumerate(nodes):
            tracemalloc.reset_peak()
            before = tracemalloc.get_traced_memory()[0] if trace_memory else 0
            start = time.perf_counter()
            try:
                values[node.name] = node.compute(chunk, *(values[d] for d in node.deps))
            except ValueError as error:
                raise NodeError(node.name, str(error)) from error
            seconds = time.perf_counter() - start
            peak = tracemalloc.get_traced_memory()[1] - before if trace_memory else 0
            trace.append(TraceEntry(node.name, 1, seconds, peak))
            for dep in node.deps:
                if last_use[dep] == k and dep not in requested:
                    del values[dep]
    finally:
        if started:
            tracemalloc.stop()
    return {name: values[name] for name in requested}, trace


def kernel_config(mode: str, d: int, config: RuntimeConfig | None = None) -> RuntimeConfig:
    """``config`` (None: the default) with the kernels of a run: "generic" (generic-d forms
    only), "specialised" (kernels with d substituted, generated on demand into the registry
    if needed: error if impossible) or "auto" (specialised when available or can be
    generated, else generic with a warning)."""
    config = resolve(config)
    if mode == "generic":
        return config.replace(kernels="generic")
    try:
        specialised.ensure_specialised(d, config=config)
    except specialised.SpecialisationUnavailable as error:
        if mode == "specialised":
            raise
        warnings.warn(f"using the generic kernels for d = {d}: {error}", stacklevel=3)
        return config.replace(kernels="generic")
    return config.replace(kernels="specialised")
