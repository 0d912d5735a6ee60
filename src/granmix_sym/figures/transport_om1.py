"""Figure `om1` (review Sec. 7): varpi_1* vs alpha for hard spheres (scenes/om1.toml).

d = 3, x_1 = 1/2, phi = 0.25, sigma_1/sigma_2 = (m_1/m_2)^(1/3), one panel per mass ratio
(0.5, 2, 5). The review shows no comparison curve for this figure; the elastic value
(Eq. 7.23) is marked at alpha = 1.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _scene

FIGURES = {"transport_om1": ("om1",)}


def draw(outdir: str | Path) -> dict:
    """The varpi_1* figure of hard spheres from its scene."""
    plt, scene, result = _scene.prepare("om1")
    (key,) = result.data
    alpha, ratios = result.axes["alpha"], result.axes["mass_ratio"]
    elastic = int(np.flatnonzero(alpha == 1.0)[0])
    fig, axes = plt.subplots(1, len(ratios), figsize=(4 * len(ratios), 3.8), squeeze=False)
    for ax, ratio, tag in zip(axes[0], ratios, "abcdefgh", strict=False):
        varpi = _scene.along(result, key, "alpha", mass_ratio=ratio)[:, 0]
        ax.plot(alpha, varpi, "k-", gid=_scene.gid(f"{key}_1", mass_ratio=ratio))
        ax.plot([1.0], [varpi[elastic]], "ko", ms=4, label="elastic, Eq. 7.23")
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$\varpi_1^*$")
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(scene.description, fontsize=9)
    fig.tight_layout()
    return {"transport_om1": fig}
