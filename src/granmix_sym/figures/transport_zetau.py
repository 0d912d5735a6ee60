"""Figure `zetau` (review Sec. 7): |zeta_U| vs alpha with and without zeta^(1,1).

d = 3, x_1 = 1/2, phi = 0.25, m_1/m_2 = 0.5 (a) and 5 (b), same reading of the diameter
ratio as Fig. etab (m_1/m_2 = (sigma_1/sigma_2)^3). Solid: zeta_U = zeta^(1,0) + zeta^(1,1)
(Eq. 7.9); dashed: zeta^(1,1) neglected.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import bulk_viscosity
from granmix_sym.figures._theory import pyplot, save
from granmix_sym.figures.transport_om1 import ALPHA, same_material

MASS_RATIOS = (0.5, 5.0)


def main(outdir: str | Path) -> list[Path]:
    """Write transport_zetau.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, ratio, tag in zip(axes, MASS_RATIOS, "ab", strict=True):
        b = bulk_viscosity(same_material(ratio))
        ax.plot(ALPHA, np.abs(b.zeta_U), "k-", label=r"$\zeta^{(1,0)}+\zeta^{(1,1)}$")
        ax.plot(ALPHA, np.abs(b.zeta10), "k--", label=r"$\zeta^{(1,1)}$ neglected")
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$|\zeta_U|$")
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(r"$d=3$, $x_1=1/2$, $\phi=0.25$, $\sigma_1/\sigma_2=(m_1/m_2)^{1/3}$")
    fig.tight_layout()
    return [save(fig, outdir, "transport_zetau")]
