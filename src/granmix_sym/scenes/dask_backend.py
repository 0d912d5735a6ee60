"""Chunk-wise evaluation of a scene on Dask (the optional 'dask' extra: dask[distributed]).

Without an address a local cluster is started for the run (one single-threaded worker
process per core, so that switching kernels with ``[run] kernels`` is safe); with one, the
chunks go to that existing distributed scheduler. Each chunk is one task running
:func:`granmix_sym.scenes.task.run_chunk`; results come back in chunk order.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any

from granmix_sym.scenes.spec import Scene
from granmix_sym.scenes.task import run_chunk


def client(address: str | None):
    """A distributed Client: connected to ``address``, or on a new local cluster."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as error:
        raise RuntimeError("--dask needs the 'dask' extra: pip install 'granmix_sym[dask]'"
                           ) from error
    if address:
        return Client(address)
    cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1,
                           processes=True, dashboard_address=None)
    return Client(cluster)


def map_chunks(scene: Scene, ranges: list[tuple[int, int]],
               address: str | None) -> Iterator[tuple[dict[str, Any], list]]:
    """(values, trace) of every chunk ``ranges``, evaluated as Dask tasks, in order."""
    with client(address) as dask_client:
        remote_scene = dask_client.scatter(scene, broadcast=True)
        futures = [dask_client.submit(run_chunk, remote_scene, start, stop, pure=False)
                   for start, stop in ranges]
        for future in futures:
            yield future.result()
        if not address:
            dask_client.cluster.close()
