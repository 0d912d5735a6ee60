"""Figure `fig4` (review Sec. 4.2): T_1/T_2 versus alpha_12 for species differing only in
alpha (scenes/fig4.toml: alpha_11 = 0.9, alpha_22 = 0.5).

Solid: a2 from Eq. 3.24; dashed: Maxwellian approximation (a2 = 0). DSMC symbols at the
scene's [dsmc] points when cached.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene, dsmc_points
from granmix_sym.hcs.approximation import MAXWELLIAN, SONINE_3_24

FIGURES = {"fig4": ("fig4",)}
STYLES = {SONINE_3_24: ("-", "$a_2^{(i)}$ from Eq. (3.24)"),
          MAXWELLIAN: ("--", "Maxwellian ($a_2^{(i)}=0$)")}
"""Line style and label per approximation (output temperature_ratio[approximation])."""


def draw(outdir: str | Path) -> dict:
    """Fig. 4 from its scene and the cached DSMC symbols in outdir."""
    plt, scene, result = _scene.prepare("fig4")
    alpha_12 = result.axes["alpha12"]
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for approximation, (ls, label) in STYLES.items():
        key = f"temperature_ratio[{approximation}]"
        ax.plot(alpha_12, result.data[key], "k", ls=ls, label=label, gid=_scene.gid(key))
    for point, values in dsmc_points.points(outdir, scene):
        ax.errorbar(point.coordinates["alpha12"], values["ratio"], yerr=values["ratio_stderr"],
                    fmt="o", color="k", mfc="none", ms=5)
    ax.set_xlim(alpha_12[0], alpha_12[-1])
    ax.set_xlabel(r"$\alpha_{12}$")
    ax.set_ylabel(r"$T_1^{(0)}/T_2^{(0)}$")
    ax.set_title(_scene.caption(scene.description), fontsize=8)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return {"fig4": fig}
