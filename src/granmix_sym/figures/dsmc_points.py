"""DSMC symbols of the review's figures (Sec. 4), cached in ``<outdir>/dsmc_points.json``.

``main(outdir)`` (re)computes what is missing: the stationary points of figs. 2, 3, 4, 6,
ternary_dilute and ternary_dense and the fig. 1 time series (mixtures and budgets in
granmix_sym.dsmc.figdata; QUICK takes about ten minutes on two cores, ``full=True`` the review's
N = 1e6 with five replicas). Each point is written as soon as it is done (atomic rewrite of the
file), so an interrupted run continues where it stopped. Points computed with another budget,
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


def _stamp(budget: Budget) -> dict:
    return {"budget": budget.to_dict(), "seed": SEED, "dsmc_version": CHECKPOINT_VERSION}


def _write(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


def load(outdir: str | Path) -> dict:
    """The cache content ({} when absent): "points" {key: point dict}, "fig1" {label: series}
    and the "budget", "seed", "dsmc_version" it was computed with."""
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


def main(outdir: str | Path, full: bool = False, log: TextIO = sys.stderr) -> list[Path]:
    """Compute the missing DSMC points and fig. 1 series into outdir/dsmc_points.json."""
    budget = FULL if full else QUICK
    path = cache_path(outdir)
    stamp = _stamp(budget)
    data = load(outdir)
    if {k: data.get(k) for k in stamp} != stamp:
        data = dict(stamp, points={}, fig1={})
    start = time.perf_counter()
    todo = [p for p in figure_points() if p.key not in data["points"]]
    for n, pt in enumerate(todo, 1):
        values = stationary_point(pt.mixture(), budget, SEED)
        data["points"][pt.key] = pt.to_dict() | values
        _write(path, data)
        log.write(f"dsmc point {n}/{len(todo)} {pt.key}: T1/T2 = {values['ratio']:.4f} "
                  f"+- {values['ratio_stderr']:.4f} ({time.perf_counter() - start:.0f} s)\n")
    if len(data["fig1"]) != len(FIG1_CASES):
        series = fig1_series(budget, SEED)
        data["fig1"] = {fig1_label(*case): {k: v.tolist() for k, v in s.items()}
                        for case, s in series.items()}
        _write(path, data)
        log.write(f"dsmc fig1 series done ({time.perf_counter() - start:.0f} s)\n")
    return [path]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="the review's N = 1e6, 5 replicas")
    parser.add_argument("--outdir", default="figures", help="folder of the cache (figures/)")
    args = parser.parse_args()
    main(args.outdir, full=args.full)
