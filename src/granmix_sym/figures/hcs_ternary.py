"""Figures `ternary_dilute` and `ternary_dense` (review Sec. 4.3): T_1/T, T_2/T versus alpha
(scenes/ternary_dilute.toml, scenes/ternary_dense.toml).

Solid T_1/T, dashed T_2/T. As in the review, the theory neglects the non-Gaussian corrections
(Maxwellian approximation, a2 = 0); the Eq. 3.24 result is drawn thin and grey for comparison.
DSMC symbols (squares species 1, triangles species 2) at the scenes' [dsmc] points when cached
by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene, dsmc_points
from granmix_sym.hcs.approximation import MAXWELLIAN, SONINE_3_24

FIGURES = {"ternary_dilute": ("ternary_dilute",), "ternary_dense": ("ternary_dense",)}
SPECIES = (("-", "s"), ("--", "^"))
"""Line style and DSMC marker of T_1/T and T_2/T."""


def draw(outdir: str | Path) -> dict:
    """Both ternary figures from their scenes and the cached DSMC symbols in outdir."""
    plt = _scene.pyplot()
    figures = {}
    for name, (scene_name,) in FIGURES.items():
        scene = _scene.load_scene(scene_name)
        result = _scene.theory(scene)
        alpha, masses = result.axes["alpha"], scene.base.masses
        fig, ax = plt.subplots(figsize=(5, 3.8))
        for approximation, style in ((MAXWELLIAN, {"color": "k"}),
                                     (SONINE_3_24, {"color": "0.6", "lw": 0.8})):
            key = f"gamma[{approximation}]"
            for i, (ls, _) in enumerate(SPECIES):
                label = (rf"$T_{i + 1}^{{(0)}}/T$, $m_{i + 1}/m_3={masses[i] / masses[2]:g}$"
                         if approximation == MAXWELLIAN else
                         "with $a_2$ of Eq. (3.24)" if i else None)
                ax.plot(alpha, result.data[key][:, i], ls=ls, label=label,
                        gid=_scene.gid(f"{key}_{i + 1}"), **style)
        for point, values in dsmc_points.points(outdir, scene):
            for i, (_, marker) in enumerate(SPECIES):
                ax.errorbar(point.coordinates["alpha"], values["gamma"][i],
                            yerr=values["gamma_stderr"][i], fmt=marker, color="k", mfc="none",
                            ms=5)
        ax.set_xlim(alpha[0], alpha[-1])
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$T_i^{(0)}/T$")
        ax.set_title(_scene.caption(scene.description), fontsize=8)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        figures[name] = fig
    return figures
