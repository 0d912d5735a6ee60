"""DSMC symbols of the review's figures (Sec. 4), cached in ``<outdir>/dsmc_points.json``.

The runs are those of the figures' scenes (their [dsmc] tables, granmix_sym.dsmc.figdata):
``main(outdir)`` computes what is missing, the stationary points of every scene with
``[dsmc] points`` (figs. 2, 3, 4, 6, ternary_dilute, ternary_dense) and the time series of
fig. 1 (about three minutes on two cores; ``full=True``: the review's N = 1e6 with five
replicas). Each run is written as soon as it is done (atomic rewrite of the file), so an
interrupted run continues where it stopped. Entries are keyed by their mixture; those
computed with other options or another DSMC version are recomputed.

Overlay in a figure module::

    for point, values in points(outdir, scene):   # figdata.Point, dict "gamma", "a2", "ratio"
        ax.errorbar(point.coordinates["alpha"], values["ratio"], yerr=values["ratio_stderr"])

Command line: ``python -m granmix_sym.figures.dsmc_points [--full] [--outdir figures]``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import TextIO

from granmix_sym.dsmc.figdata import (
    Point,
    run_options,
    run_record,
    scene_points,
    stationary_point,
    time_series,
)
from granmix_sym.figures import _scene
from granmix_sym.scenes.spec import Scene

FILENAME = "dsmc_points.json"
SERIES_SCENES = ("fig1",)
"""Scenes whose DSMC runs are drawn as time series (the others' as stationary symbols)."""


def cache_path(outdir: str | Path) -> Path:
    """The JSON cache of the DSMC symbols in outdir."""
    return Path(outdir) / FILENAME


def _write(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


def load(outdir: str | Path) -> dict:
    """The cache content: "points" {mixture key: stationary values} and "series" {mixture key:
    time series}; every entry records the "mixture" and the "run" it was computed with."""
    path = cache_path(outdir)
    stored = json.loads(path.read_text()) if path.exists() else {}
    return {"points": {}, "series": {}} | stored


def _cached(outdir: str | Path, kind: str, scene: Scene) -> list[tuple[Point, dict]]:
    entries = load(outdir)[kind]
    return [(p, entries[p.key]) for p in scene_points(scene) if p.key in entries]


def points(outdir: str | Path, scene: Scene) -> list[tuple[Point, dict]]:
    """The cached stationary values at the DSMC points of ``scene`` (those cached), in the
    scene's order: dicts with "gamma", "a2" (per species), "ratio" (T_1/T_2), "zeta" and
    their "*_stderr"."""
    return _cached(outdir, "points", scene)


def series(outdir: str | Path, scene: Scene) -> list[tuple[Point, dict]]:
    """The cached time series of the DSMC runs of ``scene``: dicts with "t_over_t0",
    "collisions_per_particle", "ratio", "ratio_stderr" (lists)."""
    return _cached(outdir, "series", scene)


def _mixture(point: Point) -> dict:
    m = point.mixture
    return {"d": m.d, "masses": m.masses.tolist(), "diameters": m.diameters.tolist(),
            "fractions": m.fractions.tolist(), "alpha": m.alpha.tolist(), "phi": float(m.phi)}


def update(outdir: str | Path, scene: Scene, kind: str, full: bool = False,
           log: TextIO = sys.stderr) -> Path:
    """Compute the runs of ``scene`` missing from the cache (or computed with other options):
    kind "points" (stationary values) or "series" (time series)."""
    path = cache_path(outdir)
    data = load(outdir)
    options = run_options(scene, full)
    record = run_record(options)
    todo = [p for p in scene_points(scene) if data[kind].get(p.key, {}).get("run") != record]
    start = time.perf_counter()
    for n, point in enumerate(todo, 1):
        if kind == "points":
            values = stationary_point(point.mixture, options)
        else:
            values = {k: v.tolist() for k, v in time_series(point.mixture, options).items()}
        data[kind][point.key] = {"mixture": _mixture(point)} | values | {"run": record}
        _write(path, data)
        log.write(f"dsmc {scene.name} {kind} {n}/{len(todo)} {point.coordinates} "
                  f"({time.perf_counter() - start:.0f} s)\n")
    return path


def main(outdir: str | Path, full: bool = False, log: TextIO = sys.stderr) -> list[Path]:
    """Bring outdir/dsmc_points.json up to date for every figure scene with DSMC runs."""
    path = cache_path(outdir)
    for name in _scene.scene_names():
        scene = _scene.load_scene(name)
        kind = "series" if name in SERIES_SCENES else "points"
        if scene_points(scene) and (kind == "series" or scene.dsmc_points):
            path = update(outdir, scene, kind, full, log)
    return [path]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="the review's N = 1e6, 5 replicas")
    parser.add_argument("--outdir", default="figures", help="folder of the cache (figures/)")
    args = parser.parse_args()
    main(args.outdir, full=args.full)
