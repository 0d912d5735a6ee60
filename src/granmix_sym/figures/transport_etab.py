"""Figure `etab` (review Sec. 7): eta_b(alpha)/eta_b(1) with and without eta_b''
(scenes/etab.toml).

d = 3, x_1 = 1/2, phi = 0.25, one panel per mass ratio (0.5, 5). Diameter ratio: the text's
m_1/m_2 = (sigma_1/sigma_2)^3 ("as in Fig. om1"), not the caption's sigma_1/sigma_2 = 2 (see
docs/transport.md). Solid: eta_b = eta_b' + eta_b''; dashed: eta_b'' neglected (eta_b').
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from granmix_sym.figures import _scene
from granmix_sym.hcs.approximation import MAXWELLIAN

FIGURES = {"transport_etab": ("etab",)}
CURVES = (("eta_b", "k-", r"$\eta_b'+\eta_b''$"), ("eta_b_prime", "k--", r"$\eta_b''$ neglected"))
"""Output, line format and label of each curve."""


def mass_ratio_panels(name: str, curves: tuple, ylabel: str,
                      transform: Callable[[object, np.ndarray], np.ndarray]):
    """One panel per mass ratio of scene ``name``: each (output, format, label) of ``curves``
    (Maxwellian HCS) along alpha, drawn as transform(result, values)."""
    plt, scene, result = _scene.prepare(name)
    alpha, ratios = result.axes["alpha"], result.axes["mass_ratio"]
    fig, axes = plt.subplots(1, len(ratios), figsize=(4.5 * len(ratios), 3.8), squeeze=False)
    for ax, ratio, tag in zip(axes[0], ratios, "abcdefgh", strict=False):
        for output, fmt, label in curves:
            key = f"{output}[{MAXWELLIAN}]"
            y = _scene.along(result, key, "alpha", mass_ratio=ratio)
            ax.plot(alpha, transform(result, y), fmt, label=label,
                    gid=_scene.gid(key, mass_ratio=ratio))
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(ylabel)
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(scene.description, fontsize=9)
    fig.tight_layout()
    return fig


def draw(outdir: str | Path) -> dict:
    """The bulk viscosity figure from its scene."""
    fig = mass_ratio_panels("etab", CURVES, r"$\eta_b(\alpha)/\eta_b(1)$",
                            lambda result, y: _scene.relative(result, y, "alpha"))
    return {"transport_etab": fig}
