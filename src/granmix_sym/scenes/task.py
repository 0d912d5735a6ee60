"""One chunk of a scene: the unit of work of both backends (in-process and Dask).

:func:`run_chunk` evaluates the outputs of a scene on a range of its sweep points; runner.py
calls it in this process, dask_backend.py submits it as one Dask task per chunk.
"""

from __future__ import annotations

from typing import Any

from granmix_sym.scenes.errors import SceneError
from granmix_sym.scenes.evaluate import NodeError, TraceEntry, evaluate_chunk, kernel_mode
from granmix_sym.scenes.graph import resolve
from granmix_sym.scenes.spec import Scene
from granmix_sym.scenes.sweep import FIELDS, chunk


def chunk_ranges(size: int, chunk_size: int) -> list[tuple[int, int]]:
    """[(start, stop)] covering the sweep points 0..size-1 in chunks of chunk_size."""
    return [(start, min(size, start + chunk_size)) for start in range(0, size, chunk_size)]


def run_chunk(scene: Scene, start: int, stop: int) -> tuple[dict[str, Any], list[TraceEntry]]:
    """Evaluate the outputs of ``scene`` on sweep points start..stop-1 (one Dask task)."""
    nodes = resolve(scene.outputs, scene.dilute)
    with kernel_mode(scene.kernels, scene.base.d):
        part = chunk(scene.base, scene.sweep, start, stop, scene.dsmc)
        try:
            return evaluate_chunk(nodes, scene.outputs, part, scene.trace_memory)
        except NodeError as error:
            raise located(scene, error) from None


def located(scene: Scene, error: NodeError) -> SceneError:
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
