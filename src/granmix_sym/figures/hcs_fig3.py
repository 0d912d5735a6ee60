"""Figure `fig3` (review Sec. 4.2): T_1/T_2 versus the common alpha (scenes/fig3.toml).

One curve per mass ratio of the scene, in its order: solid and squares, dashed and triangles,
dash-dotted and circles (the review's m_1/m_2 = 5, 3, 0.5). Theory with the scene's
approximation (Eq. 3.24, the review's choice); DSMC symbols at the scene's [dsmc] points
when cached by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene, dsmc_points

FIGURES = {"fig3": ("fig3",)}
STYLES = (("-", "s"), ("--", "^"), ("-.", "o"))
"""Line style and DSMC marker of the curves, in the order of the scene's mass ratios."""


def draw(outdir: str | Path) -> dict:
    """Fig. 3 from its scene and the cached DSMC symbols in outdir."""
    plt, scene, result = _scene.prepare("fig3")
    (key,) = scene.figure.quantities
    symbols = dsmc_points.points(outdir, scene)
    alpha = result.axes["alpha"]
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for ratio, (ls, marker) in zip(result.axes["mass_ratio"], STYLES, strict=True):
        ax.plot(alpha, _scene.along(result, key, "alpha", mass_ratio=ratio), "k", ls=ls,
                label=rf"$m_1/m_2={ratio:g}$", gid=_scene.gid(key, mass_ratio=ratio))
        for point, values in symbols:
            if point.coordinates["mass_ratio"] == ratio:
                ax.errorbar(point.coordinates["alpha"], values["ratio"],
                            yerr=values["ratio_stderr"], fmt=marker, color="k", mfc="none",
                            ms=5)
    ax.set_xlim(alpha[0], alpha[-1])
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$T_1^{(0)}/T_2^{(0)}$")
    ax.set_title(_scene.caption(f"{scene.description} ({key})"), fontsize=8)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return {"fig3": fig}
