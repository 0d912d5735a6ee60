"""Figure `diffusion` (review Sec. 6): D_11, D_12, D_1^T scaled by their elastic values vs alpha
(scenes/diffusion.toml).

d = 3, dilute, sigma_1 = sigma_2, x_1 = 1/2, m_1/m_2 = 0.5 and 4 (the caption's values; the text
once says 0.5 and 2 but then discusses m_1/m_2 = 4, see docs/transport.md). Solid: HCS
temperature ratios (Eqs. 6.3-6.6); dashed / dash-dotted: energy equipartition (Eqs. 6.7-6.11).
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene
from granmix_sym.hcs.approximation import MAXWELLIAN
from granmix_sym.scenes.graph import EQUIPARTITION

FIGURES = {"transport_diffusion": ("diffusion",)}
PANELS = (("D", (0, 0), r"$D_{11}(\alpha)/D_{11}(1)$"),
          ("D", (0, 1), r"$D_{12}(\alpha)/D_{12}(1)$"),
          ("DT", (0,), r"$D_1^T(\alpha)/D_1^T(1)$"))
"""Output, component and label of each panel."""
CURVES = (("C0", "--"), ("C3", "-."))
"""Colour and equipartition line style per mass ratio, in the scene's order."""


def draw(outdir: str | Path) -> dict:
    """The diffusion figure from its scene."""
    plt, scene, result = _scene.prepare("diffusion")
    alpha = result.axes["alpha"]
    fig, axes = plt.subplots(1, len(PANELS), figsize=(12, 3.8))
    for ratio, (color, dash) in zip(result.axes["mass_ratio"], CURVES, strict=True):
        for ax, (name, component, _) in zip(axes, PANELS, strict=True):
            for approximation, ls, tail in ((MAXWELLIAN, "-", ""),
                                            (EQUIPARTITION, dash, ", equipartition")):
                key = f"{name}[{approximation}]"
                y = _scene.along(result, key, "alpha", mass_ratio=ratio)[(slice(None),
                                                                          *component)]
                suffix = "".join(f"_{i + 1}" for i in component)
                ax.plot(alpha, _scene.relative(result, y, "alpha"), color=color, ls=ls,
                        label=rf"$m_1/m_2={ratio:g}$" + tail,
                        gid=_scene.gid(key + suffix, mass_ratio=ratio))
    for ax, (_, _, label) in zip(axes, PANELS, strict=True):
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(scene.description)
    fig.tight_layout()
    return {"transport_diffusion": fig}
