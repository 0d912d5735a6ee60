"""Running a scene: resolve its outputs, evaluate the sweep chunk by chunk, collect results.

In-process the chunks run one after the other; with Dask (``dask=True`` for a local cluster,
or a scheduler address) the same chunks run as tasks on the workers. Both paths evaluate the
same chunks with the same code, so their results are identical.

Every sweep point is flagged: ``SceneResult.converged`` is True where every HCS solve behind
the scene's outputs converged (hcs[...] and tracer[...] nodes) and every output value is finite.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from granmix_sym.config import RuntimeConfig, resolve
from granmix_sym.scenes import dask_backend
from granmix_sym.scenes.evaluate import TraceEntry
from granmix_sym.scenes.graph import scene_nodes
from granmix_sym.scenes.spec import Scene
from granmix_sym.scenes.task import CONVERGED, chunk_ranges, run_chunk


@dataclass(frozen=True)
class SceneResult:
    """Results of a scene.

    shape:  sweep shape (one dimension per Cartesian axis, one for zipped axes, () if none);
    axes:   axis name -> values (1-D);
    data:   key -> array of shape ``shape + trailing`` (trailing: species axes), with key the
            output name (``gamma[maxwellian]``) or output.field for record outputs
            (``dsmc.gamma``, ``integrals[sonine-3.24].zeta0``);
    trace:  the nodes evaluated, in order, with time and peak memory;
    skipped: the nodes of the graph that the scene did not need;
    converged: bool array of shape ``shape``: every HCS solve of the point converged and every
            value of the point is finite (the rows to trust).
    """

    scene: Scene
    shape: tuple[int, ...]
    axes: dict[str, np.ndarray]
    data: dict[str, np.ndarray]
    trace: tuple[TraceEntry, ...]
    skipped: tuple[str, ...]
    converged: np.ndarray

    @property
    def evaluated(self) -> tuple[str, ...]:
        """Names of the evaluated nodes, in evaluation order."""
        return tuple(entry.node for entry in self.trace)

    def summary(self) -> str | None:
        """One line on the points that did not converge, None if every point converged."""
        bad = int(np.size(self.converged) - np.count_nonzero(self.converged))
        if bad == 0:
            return None
        return (f"scene {self.scene.name}: {bad} of {np.size(self.converged)} sweep points did "
                "not converge (an HCS solve failed or a value is not finite); their rows have "
                "converged = 0")


def run(scene: Scene, dask: str | bool | None = None, *,
        config: RuntimeConfig | None = None,
        progress: Callable[[float], None] | None = None) -> SceneResult:
    """Run ``scene`` in this process, or on Dask (True: local cluster; str: scheduler address),
    with the runtime configuration ``config`` (None: the default; ``[run] kernels`` sets its
    kernels); ``progress(fraction)`` is called after every chunk (e.g. a
    :class:`granmix_sym.progress.ProgressBar`)."""
    config = resolve(config)  # a bad $GRANMIX_THREADS is named before any work (not a node's)
    size = scene.sweep.size
    ranges = chunk_ranges(size, scene.chunk_size)
    if dask:
        parts = dask_backend.map_chunks(scene, ranges, None if dask is True else dask, config)
    else:
        parts = (run_chunk(scene, start, stop, config) for start, stop in ranges)
    data, trace = _assemble(parts, ranges, size, progress)
    shape = scene.sweep.shape
    converged = data.pop(CONVERGED) != 0.0  # every HCS solve converged (task.py)
    for value in data.values():
        converged &= np.all(np.isfinite(value.reshape(size, -1)), axis=1)
    converged = converged.reshape(shape)
    data = {k: v.reshape(shape + v.shape[1:]) for k, v in data.items()}
    evaluated = {entry.node for entry in trace}
    skipped = tuple(n for n in scene_nodes(scene.dilute) if n not in evaluated)
    axes = {a.name: a.values for a in scene.sweep.axes}
    return SceneResult(scene, shape, axes, data, tuple(trace), skipped, converged)


def _assemble(parts: Iterable[tuple[dict[str, Any], list[TraceEntry]]],
              ranges: list[tuple[int, int]], size: int,
              progress: Callable[[float], None] | None = None):
    data: dict[str, np.ndarray] = {}
    trace: dict[str, TraceEntry] = {}
    for (start, stop), (values, entries) in zip(ranges, parts, strict=True):
        for key, value in _flatten(values).items():
            if key not in data:
                data[key] = np.empty((size, *value.shape[1:]), dtype=float)
            data[key][start:stop] = value
        for entry in entries:
            trace[entry.node] = trace[entry.node].merge(entry) if entry.node in trace else entry
        if progress is not None:
            progress(stop / size if size else 1.0)
    return data, list(trace.values())


def _flatten(values: dict[str, Any]) -> dict[str, np.ndarray]:
    out = {}
    for name, value in values.items():
        if isinstance(value, dict):
            out |= {f"{name}.{field}": np.asarray(v, dtype=float) for field, v in value.items()}
        else:
            out[name] = np.asarray(value, dtype=float)
    return out
