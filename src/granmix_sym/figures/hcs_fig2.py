"""Figure `fig2` (review Sec. 4.2): a2^(1), a2^(2) versus the common alpha (scenes/fig2.toml).

One panel per mass ratio of the scene. Solid: a2 from Eq. 3.21 ("sonine-3.21"), dashed: from
Eq. 3.24 ("sonine-3.24"), each solved self-consistently with the temperature ratios. DSMC
symbols (triangles a2^(1), circles a2^(2)) at the scene's [dsmc] points when cached by
dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene, dsmc_points
from granmix_sym.hcs.approximation import SONINE_3_21, SONINE_3_24

FIGURES = {"fig2": ("fig2",)}
STYLES = {SONINE_3_21: "-", SONINE_3_24: "--"}
"""Line style per approximation (output a2[approximation] of the scene)."""
SPECIES = (("C0", "^"), ("C3", "o"))
"""Colour and DSMC marker of a2^(1) and a2^(2)."""


def draw(outdir: str | Path) -> dict:
    """Fig. 2 from its scene and the cached DSMC symbols in outdir."""
    plt, scene, result = _scene.prepare("fig2")
    symbols = dsmc_points.points(outdir, scene)
    alpha, ratios = result.axes["alpha"], result.axes["mass_ratio"]
    fig, axes = plt.subplots(1, len(ratios), figsize=(4 * len(ratios), 3.8), squeeze=False)
    for ax, ratio, tag in zip(axes[0], ratios, "abcdefgh", strict=False):
        for approximation, ls in STYLES.items():
            key = f"a2[{approximation}]"
            a2 = _scene.along(result, key, "alpha", mass_ratio=ratio)
            for i, (color, _) in enumerate(SPECIES):
                ax.plot(alpha, a2[:, i], color=color, ls=ls,
                        label=rf"$a_2^{{({i + 1})}}$, Eq. ({approximation[-4:]})",
                        gid=_scene.gid(f"{key}_{i + 1}", mass_ratio=ratio))
        for point, values in symbols:
            if point.coordinates["mass_ratio"] == ratio:
                for i, (color, marker) in enumerate(SPECIES):
                    ax.errorbar(point.coordinates["alpha"], values["a2"][i],
                                yerr=values["a2_stderr"][i], fmt=marker, color=color,
                                mfc="none", ms=5)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_xlim(alpha[0], alpha[-1])
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$a_2^{(i)}$")
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"{scene.description}; solid: Eq. (3.21), dashed: Eq. (3.24)", fontsize=10)
    fig.tight_layout()
    return {"fig2": fig}
