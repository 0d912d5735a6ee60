"""Chunk-wise evaluation of a scene on Dask (the optional 'dask' extra: dask[distributed]).

Without an address a local cluster is started for the run (one single-threaded worker
process per core); with one, the chunks go to that existing distributed scheduler. Each chunk
is one task running :func:`granmix_sym.scenes.task.run_chunk`; results come back in chunk
order.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any

from granmix_sym.config import RuntimeConfig
from granmix_sym.scenes.spec import Scene
from granmix_sym.scenes.task import run_chunk

CONNECT_TIMEOUT = 10.0
"""Seconds to reach a scheduler ADDRESS before giving up."""


def client(address: str | None):
    """A distributed Client: connected to ``address``, or on a new local cluster."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ValueError("--dask needs the 'dask' extra: pip install 'granmix_sym[dask]'"
                         ) from None
    if address:
        try:
            return Client(address, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as error:
            raise ValueError(f"--dask {address}: cannot reach a Dask scheduler there within "
                             f"{CONNECT_TIMEOUT:g} s ({type(error).__name__}: {error}); give "
                             "the address of a running scheduler (tcp://HOST:PORT) or --dask "
                             "alone for a local cluster") from None
    cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1,
                           processes=True, dashboard_address=None)
    return Client(cluster)


def map_chunks(scene: Scene, ranges: list[tuple[int, int]], address: str | None,
               config: RuntimeConfig | None = None) -> Iterator[tuple[dict[str, Any], list]]:
    """(values, trace) of every chunk ``ranges``, evaluated as Dask tasks with ``config``
    (None: the default of each worker), in order."""
    dask_client = client(address)
    cluster = None if address else dask_client.cluster
    try:
        with dask_client:
            remote_scene = dask_client.scatter(scene, broadcast=True)
            futures = [dask_client.submit(run_chunk, remote_scene, start, stop, config,
                                          pure=False) for start, stop in ranges]
            for future in futures:
                yield future.result()
            del futures, remote_scene  # released before the workers stop: no lost-data noise
    finally:
        if cluster is not None:
            cluster.close()
