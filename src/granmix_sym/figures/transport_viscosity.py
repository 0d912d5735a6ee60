"""Figure `viscosity` (review Sec. 6): shear viscosity eta(alpha)/eta(1), first Sonine
(scenes/viscosity.toml).

d = 3, phi = 0.1, sigma_1 = sigma_2, x_1 = 1/2, m_1/m_2 = 0.5 and 4. Solid: HCS temperature
ratios; dashed / dash-dotted: equipartition (gamma_i = 1, mixture cooling rate).
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene
from granmix_sym.hcs.approximation import MAXWELLIAN
from granmix_sym.scenes.graph import EQUIPARTITION

FIGURES = {"transport_viscosity": ("viscosity",)}
CURVES = (("C0", "--"), ("C3", "-."))
"""Colour and equipartition line style per mass ratio, in the scene's order."""


def draw(outdir: str | Path) -> dict:
    """The shear viscosity figure from its scene."""
    plt, scene, result = _scene.prepare("viscosity")
    alpha = result.axes["alpha"]
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for ratio, (color, dash) in zip(result.axes["mass_ratio"], CURVES, strict=True):
        for approximation, ls, tail in ((MAXWELLIAN, "-", ""),
                                        (EQUIPARTITION, dash, ", equipartition")):
            key = f"eta[{approximation}]"
            y = _scene.along(result, key, "alpha", mass_ratio=ratio)
            ax.plot(alpha, _scene.relative(result, y, "alpha"), color=color, ls=ls,
                    label=rf"$m_1/m_2={ratio:g}$" + tail,
                    gid=_scene.gid(key, mass_ratio=ratio))
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$\eta(\alpha)/\eta(1)$")
    ax.set_title(_scene.caption(scene.description), fontsize=8)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return {"transport_viscosity": fig}
