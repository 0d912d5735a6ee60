"""Running a scene: resolve its outputs, evaluate the sweep chunk by chunk, collect results.

In-process the chunks run one after the other; with Dask (``dask=True`` for a local cluster,
or a scheduler address) the same chunks run as tasks on the workers. Both paths evaluate the
same chunks with the same code, so their results are identical.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from granmix_sym.config import RuntimeConfig
from granmix_sym.scenes.errors import SceneError
from granmix_sym.scenes.evaluate import NodeError, TraceEntry, evaluate_chunk, kernel_config
from granmix_sym.scenes.graph import resolve, scene_nodes
from granmix_sym.scenes.spec import Scene
from granmix_sym.scenes.sweep import FIELDS, chunk


@dataclass(frozen=True)
class SceneResult:
    """Results of a scene.

    shape:  sweep shape (one dimension per Cartesian axis, one for zipped axes, () if none);
    axes:   axis name -> values (1-D);
    data:   key -> array of shape ``shape + trailing`` (trailing: species axes), with key the
            output name (``gamma[maxwellian]``) or output.field for record outputs
            (``dsmc.gamma``, ``integrals[sonine-3.24].zeta0``);
    trace:  the nodes evaluated, in order, with time and peak memory;
    skipped: the nodes of the graph that the scene did not need.
    """

    scene: Scene
    shape: tuple[int, ...]
    axes: dict[str, np.ndarray]
    data: dict[str, np.ndarray]
    trace: tuple[TraceEntry, ...]
    skipped: tuple[str, ...]

    @property
    def evaluated(self) -> tuple[str, ...]:
        """Names of the evaluated nodes, in evaluation order."""
        return tuple(entry.node for entry in self.trace)


def chunk_ranges(size: int, chunk_size: int) -> list[tuple[int, int]]:
    """[(start, stop)] covering 0..size-1 (one empty-sweep point if size is 0-dimensional)."""
    return [(start, min(size, start + chunk_size)) for start in range(0, size, chunk_size)]


def run_chunk(scene: Scene, start: int, stop: int, config: RuntimeConfig | None = None
              ) -> tuple[dict[str, Any], list[TraceEntry]]:
    """Evaluate the outputs of ``scene`` on sweep points start..stop-1 (one Dask task) with
    ``config`` (None: the default) and the kernels of ``[run] kernels``."""
    nodes = resolve(scene.outputs, scene.dilute)
    config = kernel_config(scene.kernels, scene.base.d, config)
    part = chunk(scene.base, scene.sweep, start, stop, scene.dsmc, config)
    try:
        return evaluate_chunk(nodes, scene.outputs, part, scene.trace_memory)
    except NodeError as error:
        raise _located(scene, error) from None


def run(scene: Scene, dask: str | bool | None = None, *,
        config: RuntimeConfig | None = None) -> SceneResult:
    """Run ``scene`` in this process, or on Dask (True: local cluster; str: scheduler address),
    with the runtime configuration ``config`` (None: the default; ``[run] kernels`` sets its
    kernels)."""
    size = scene.sweep.size
    ranges = chunk_ranges(size, scene.chunk_size)
    if dask:
        from granmix_sym.scenes.dask_backend import map_chunks

        parts = map_chunks(scene, ranges, None if dask is True else dask, config)
    else:
        parts = (run_chunk(scene, start, stop, config) for start, stop in ranges)
    data, trace = _assemble(parts, ranges, size)
    shape = scene.sweep.shape
    data = {k: v.reshape(shape + v.shape[1:]) for k, v in data.items()}
    evaluated = {entry.node for entry in trace}
    skipped = tuple(n for n in scene_nodes(scene.dilute) if n not in evaluated)
    axes = {a.name: a.values for a in scene.sweep.axes}
    return SceneResult(scene, shape, axes, data, tuple(trace), skipped)


def _assemble(parts: Iterable[tuple[dict[str, Any], list[TraceEntry]]],
              ranges: list[tuple[int, int]], size: int):
    data: dict[str, np.ndarray] = {}
    trace: dict[str, TraceEntry] = {}
    for (start, stop), (values, entries) in zip(ranges, parts, strict=True):
        for key, value in _flatten(values).items():
            if key not in data:
                data[key] = np.empty((size, *value.shape[1:]), dtype=float)
            data[key][start:stop] = value
        for entry in entries:
            trace[entry.node] = trace[entry.node].merge(entry) if entry.node in trace else entry
    return data, list(trace.values())


def _flatten(values: dict[str, Any]) -> dict[str, np.ndarray]:
    out = {}
    for name, value in values.items():
        if isinstance(value, dict):
            out |= {f"{name}.{field}": np.asarray(v, dtype=float) for field, v in value.items()}
        else:
            out[name] = np.asarray(value, dtype=float)
    return out


def _located(scene: Scene, error: NodeError) -> SceneError:
    """A SceneError at the most relevant key: for an invalid mixture the axis setting the bad
    parameter (else [mixture]), for any other node the outputs."""
    message = error.message
    if error.node != "mixture":
        return scene.error(f"computing {error.node}: {message}", ("outputs",))
    field = next((f for f in FIELDS if message.startswith(f)), None)
    key: tuple = ("mixture",)
    for k, axis in enumerate(scene.sweep.axes):
        paths = [axis.parameter] if axis.parameter else []
        paths += [p for p, _ in axis.assign]
        if field and any(p.field == field for p in paths):
            key = ("sweep", k)
            break
    return scene.error(f"invalid mixture in the sweep: {message}", key)
