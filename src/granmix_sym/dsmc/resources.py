"""Memory and time of a DSMC run, estimated before it starts (docs/dsmc.md, "Limits").

simulate() refuses a run whose estimate exceeds the memory available on this machine
(MemAvailable of /proc/meminfo, else the free physical pages of os.sysconf) or MAX_HOURS of
wall time, with a message that gives the estimate; ``force=True`` (CLI ``--force``) runs it
anyway. The rates are those of a machine shared with other jobs (docs/dsmc.md, "Limits"):
a run on idle cores is up to ~3x faster than estimated.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

MAX_HOURS = 24.0
COLLISION_RATE = {"numba": 2e6, "numpy": 2e5}
"""Collisions per second and thread (measured: 1-5e6 numba, 2-7e5 NumPy)."""
NUMPY_SUBSTEP_SECONDS = 5e-4  # one NumPy sub-step apart from its collisions (2e-4 .. 1e-3 s)
SERIES_VALUE_BYTES = 72  # a series value kept per replica, stacked, and as JSON (--json)
REPLICA_OVERHEAD_BYTES = 4096  # per replica: its seed, slot, dictionaries and array headers


@dataclass(frozen=True)
class Estimate:
    """Peak memory (bytes), wall time (seconds) and number of collisions of a run."""

    bytes: float
    seconds: float
    collisions: float

    def __str__(self) -> str:
        return (f"{format_bytes(self.bytes)} of memory, {format_duration(self.seconds)} "
                f"({self.collisions:.3g} collisions)")


def estimate(particles: int, species: int, d: int, samples: int, replicas: int, threads: int,
             backend: str, collisions_per_particle: float, substep: float) -> Estimate:
    """Estimate of a run of ``replicas`` cells of ``particles`` particles, ``threads`` at a
    time: the running cells' velocities and work arrays (NumPy temporaries: 4 copies of the
    velocities), every replica's time series, and the collisions at COLLISION_RATE."""
    running = min(threads, replicas)
    copies, mark = (2, 1) if backend == "numba" else (4, 8)
    cell = particles * (8.0 * d * copies + mark)
    series = samples * (3 + 2 * species) * SERIES_VALUE_BYTES
    memory = running * cell + replicas * (series + REPLICA_OVERHEAD_BYTES)
    collisions = replicas * particles * collisions_per_particle / 2.0
    parallel = max(1, min(running, os.cpu_count() or 1))
    seconds = collisions / (COLLISION_RATE[backend] * parallel)
    if backend == "numpy":
        seconds += replicas * collisions_per_particle / substep * NUMPY_SUBSTEP_SECONDS / parallel
    return Estimate(memory, seconds, collisions)


def available_memory() -> float | None:
    """Bytes of memory available for a new run (MemAvailable, else free pages), or None."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES")) * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check(est: Estimate, force: bool) -> None:
    """ValueError giving the estimate when it exceeds the available memory or MAX_HOURS
    (unless ``force``)."""
    if force:
        return
    memory = available_memory()
    if memory is not None and est.bytes > memory:
        raise ValueError(f"this run needs about {est}, more than the {format_bytes(memory)} "
                         "of memory available; use fewer particles or replicas (or force=True "
                         "/ --force)")
    if est.seconds > MAX_HOURS * 3600.0:
        raise ValueError(f"this run needs about {est}, more than the limit of {MAX_HOURS:g} "
                         "hours; use fewer particles, replicas or collisions per particle "
                         "(or force=True / --force)")


def format_bytes(value: float) -> str:
    """A number of bytes for a message: 2.3 GB."""
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if value >= size:
            return f"{value / size:.3g} {unit}"
    return f"{value / 1e3:.3g} kB"


def format_duration(seconds: float) -> str:
    """A duration for a message: 5 min, 1.2 days."""
    if not math.isfinite(seconds) or seconds >= 86400 * 365:
        return f"{seconds / (86400 * 365):.3g} years"
    for unit, size in (("days", 86400), ("hours", 3600), ("min", 60)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.2g} s"
