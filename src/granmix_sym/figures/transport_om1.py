"""Figure `om1` (review Sec. 7): varpi_1* vs alpha for hard spheres.

d = 3, x_1 = 1/2, phi = 0.25, sigma_1/sigma_2 = (m_1/m_2)^(1/3), m_1/m_2 = 0.5, 2, 5 (panels
a-c). The review shows no comparison curve for this figure; the elastic value (Eq. 7.23) is
marked at alpha = 1.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import Mixture, bulk_viscosity
from granmix_sym.figures._theory import pyplot, save

ALPHA = np.linspace(0.3, 1.0, 71)
MASS_RATIOS = (0.5, 2.0, 5.0)


def same_material(mass_ratio: float, phi: float = 0.25) -> Mixture:
    """The binary of Figs. om1, etab and zetau on the ALPHA grid."""
    a = np.broadcast_to(ALPHA[:, None, None], (ALPHA.size, 2, 2))
    return Mixture([mass_ratio, 1.0], [mass_ratio ** (1 / 3), 1.0], [0.5, 0.5], a, phi=phi, d=3)


def main(outdir: str | Path) -> list[Path]:
    """Write transport_om1.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ax, ratio, tag in zip(axes, MASS_RATIOS, "abc", strict=True):
        varpi = bulk_viscosity(same_material(ratio)).varpi[:, 0]
        ax.plot(ALPHA, varpi, "k-")
        ax.plot([1.0], [varpi[-1]], "ko", ms=4, label="elastic, Eq. 7.23")
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$\varpi_1^*$")
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(r"$d=3$, $x_1=1/2$, $\phi=0.25$, $\sigma_1/\sigma_2=(m_1/m_2)^{1/3}$")
    fig.tight_layout()
    return [save(fig, outdir, "transport_om1")]
