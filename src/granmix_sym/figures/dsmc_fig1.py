"""Figure `fig1` (review Sec. 4): DSMC time evolution of T_1/T_2 from equal temperatures
(scenes/fig1.toml: its sweep points are the runs, its [dsmc] table their options).

Line style per mass ratio (the review's m_1/m_2 = 0.5 dashed, 10 solid), colour per alpha
(0.5 black, 0.8 red), in the scene's order; time in units of t0 = l_11/v_th,1(0). Thin dotted
lines: the scene's HCS value of the theory (Eq. 3.11 with a2 of Eq. 3.24). The DSMC series
come from the cache of dsmc_points (computed there, about 30 s, if missing); the band is one
standard error.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _scene, dsmc_points

FIGURES = {"fig1": ("fig1",)}
LINES = ("--", "-")
"""Line style per mass ratio, in the scene's order."""
COLORS = ("k", "r")
"""Colour per alpha, in the scene's order."""
T_MAX = 20.0
"""t/t0 range shown (every run reaches it): the ratios are stationary by 10."""


def draw(outdir: str | Path, full: bool = False) -> dict:
    """Fig. 1 from its scene (computing the DSMC series if not cached in outdir)."""
    plt = _scene.pyplot()
    scene = _scene.load_scene("fig1")
    dsmc_points.update(outdir, scene, "series", full)
    result = _scene.theory(scene)
    (key,) = result.data
    ratios, alphas = list(result.axes["mass_ratio"]), list(result.axes["alpha"])
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for point, values in dsmc_points.series(outdir, scene):
        ratio, alpha = point.coordinates["mass_ratio"], point.coordinates["alpha"]
        s = {k: np.asarray(v) for k, v in values.items() if k in ("t_over_t0", "ratio",
                                                                   "ratio_stderr")}
        keep = s["t_over_t0"] <= T_MAX
        t, r, e = s["t_over_t0"][keep], s["ratio"][keep], s["ratio_stderr"][keep]
        color, ls = COLORS[alphas.index(alpha)], LINES[ratios.index(ratio)]
        ax.plot(t, r, color=color, ls=ls, label=rf"$m_1/m_2={ratio:g}$, $\alpha={alpha:g}$",
                gid=_scene.gid("dsmc.ratio", mass_ratio=ratio, alpha=alpha))
        ax.fill_between(t, r - e, r + e, color=color, alpha=0.2, lw=0)
        theory = float(_scene.along(result, key, "alpha", mass_ratio=ratio)[alphas.index(alpha)])
        ax.axhline(theory, color=color, ls=":", lw=0.8,
                   gid=_scene.gid(key, mass_ratio=ratio, alpha=alpha))
    ax.set_xlim(0.0, T_MAX)
    ax.set_xlabel(r"$t/t_0$")
    ax.set_ylabel(r"$T_1/T_2$")
    ax.set_title(_scene.caption(scene.description), fontsize=8)
    ax.legend(fontsize=8, loc="center right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return {"fig1": fig}
