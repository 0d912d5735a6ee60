"""DSMC symbols of the review's figures (Sec. 4), cached in ``<outdir>/dsmc_points.json``.

``main(outdir)`` (re)computes what is missing: the stationary points of figs. 2, 3, 4, 6,
ternary_dilute and ternary_dense and the fig. 1 time series (mixtures and budgets in
granmix_sym.dsmc.figdata; QUICK takes about three minutes on two cores, ``full=True`` the review's
N = 1e6 with five replicas). Each point is written as soon as it is done (atomic rewrite of the
file), so an interrupted run continues where it stopped. Entries computed with another budget,
seed or DSMC version are recomputed.

Overlay in a figure module::

    from granmix_sym.figures.dsmc_points import points
    for p in points(outdir, "fig2_fig3"):   # dicts: "curve", "x", "gamma", "a2", "ratio", ...
        ax.errorbar(p["x"], p["ratio"], yerr=p["ratio_stderr"], fmt="s")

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
    FIG1_CASES,
    FULL,
    QUICK,
    Budget,
    fig1_series,
    figure_points,
    stationary_point,
)
from granmix_sym.dsmc.simulate import CHECKPOINT_VERSION

FILENAME = "dsmc_points.json"
SEED = 1


def cache_path(outdir: str | Path) -> Path:
    """The JSON cache of the DSMC symbols in outdir."""
    return Path(outdir) / FILENAME


def _run(budget: Budget, collisions_per_particle: float) -> dict:
    """What a cached entry was computed with; entries with another "run" are recomputed."""
    return {"particles": budget.particles, "replicas": budget.replicas,
            "collisions_per_particle": collisions_per_particle, "seed": SEED,
            "dsmc_version": CHECKPOINT_VERSION}


def _write(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


def load(outdir: str | Path) -> dict:
    """The cache content ({} when absent): "points" {key: point dict}, "fig1" {label: series}
    and "fig1_run"; every point and fig1_run record the "run" (N, replicas, length, seed,
    DSMC version) they were computed with."""
    path = cache_path(outdir)
    return json.loads(path.read_text()) if path.exists() else {}


def points(outdir: str | Path, figure: str) -> list[dict]:
    """Cached stationary points of one figure ("fig2_fig3", "fig4", "fig6a", "fig6b",
    "ternary_dilute", "ternary_dense"), in computation order. Each dict holds the mixture
    ("masses", "diameters", "fractions", "alpha", "phi"), "curve", "x" and the DSMC values
    "gamma", "a2" (per species), "ratio" (T_1/T_2), "zeta" with their "*_stderr"."""
    return [p for p in load(outdir).get("points", {}).values() if p["figure"] == figure]


def fig1_label(mass_ratio: float, alpha: float) -> str:
    """Key of a fig. 1 curve in the cache."""
    return f"m1/m2={mass_ratio:g} alpha={alpha:g}"


def update_points(outdir: str | Path, budget: Budget, log: TextIO = sys.stderr) -> Path:
    """Compute the stationary points missing from the cache (or computed with another run)."""
    path = cache_path(outdir)
    data = {"points": {}, "fig1": {}, "fig1_run": None} | load(outdir)
    run = _run(budget, budget.collisions_per_particle)
    start = time.perf_counter()
    todo = [p for p in figure_points() if data["points"].get(p.key, {}).get("run") != run]
    for n, pt in enumerate(todo, 1):
        values = stationary_point(pt.mixture(), budget, SEED)
        data["points"][pt.key] = pt.to_dict() | values | {"run": run}
        _write(path, data)
        log.write(f"dsmc point {n}/{len(todo)} {pt.key}: T1/T2 = {values['ratio']:.4f} "
                  f"+- {values['ratio_stderr']:.4f} ({time.perf_counter() - start:.0f} s)\n")
    return path


def update_fig1(outdir: str | Path, budget: Budget, log: TextIO = sys.stderr) -> Path:
    """Compute the fig. 1 series unless cached with the same run."""
    path = cache_path(outdir)
    data = {"points": {}, "fig1": {}, "fig1_run": None} | load(outdir)
    run = _run(budget, budget.fig1_collisions_per_particle)
    if data["fig1_run"] != run or len(data["fig1"]) != len(FIG1_CASES):
        start = time.perf_counter()
        series = fig1_series(budget, SEED)
        data["fig1"] = {fig1_label(*case): {k: v.tolist() for k, v in s.items()}
                        for case, s in series.items()}
        data["fig1_run"] = run
        _write(path, data)
        log.write(f"dsmc fig1 series done ({time.perf_counter() - start:.0f} s)\n")
    return path


def main(outdir: str | Path, full: bool = False, log: TextIO = sys.stderr) -> list[Path]:
    """Bring outdir/dsmc_points.json up to date: all stationary points and the fig. 1 series,
    with the QUICK budget or (full=True) the review's FULL one."""
    budget = FULL if full else QUICK
    update_points(outdir, budget, log)
    return [update_fig1(outdir, budget, log)]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="the review's N = 1e6, 5 replicas")
    parser.add_argument("--outdir", default="figures", help="folder of the cache (figures/)")
    args = parser.parse_args()
    main(args.outdir, full=args.full)
