"""Figure `tracer` (review Sec. 6): tracer diffusion D_11(alpha)/D_11(1), Eq. 6.11.1
(scenes/tracer.toml).

d = 3, dilute, x_1 -> 0, sigma_1/sigma_2 = 2, m_1/m_2 = 8. Solid: HCS temperature ratio; dashed:
equipartition (gamma_1 = 1 in Eq. 6.11.1). The DSMC symbols of the caption (Ref. GM04) are not
reproduced here (no data).
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene
from granmix_sym.hcs.approximation import MAXWELLIAN
from granmix_sym.scenes.graph import EQUIPARTITION

FIGURES = {"transport_tracer": ("tracer",)}
CURVES = ((MAXWELLIAN, "-", "HCS temperature ratio"), (EQUIPARTITION, "--", "equipartition"))
"""Approximation, line style and label of each curve."""


def relative_curves(name: str, output: str, curves: tuple, ylabel: str):
    """output[approximation](alpha) / its value at [figure] relative_to of scene ``name``
    (one axis, alpha), one line per (approximation, style, label) of ``curves``."""
    plt, scene, result = _scene.prepare(name)
    alpha = result.axes["alpha"]
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for approximation, ls, label in curves:
        key = f"{output}[{approximation}]"
        ax.plot(alpha, _scene.relative(result, result.data[key], "alpha"), "k", ls=ls,
                label=label, gid=_scene.gid(key))
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(ylabel)
    ax.set_title(_scene.caption(scene.description), fontsize=8)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def draw(outdir: str | Path) -> dict:
    """The tracer diffusion figure from its scene."""
    return {"transport_tracer": relative_curves("tracer", "tracer_D", CURVES,
                                                r"$D_{11}(\alpha)/D_{11}(1)$")}
