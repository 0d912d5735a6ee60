"""Figure `jenkins` (review Sec. 7): varpi_1* vs m_1/m_2 for elastic hard disks.

d = 2, alpha = 1, x_1 = 1/2, phi = 0.25, sigma_1/sigma_2 = (m_1/m_2)^(1/2) (same material),
chi_ij of Eq. 7.25. Solid: this theory (Eq. 7.23 / the general solver). The Jenkins-Mancini
(1987) curve (dashed in the review) is not drawn: its expression is not given in the review
and could not be obtained here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import Mixture, bulk_viscosity
from granmix_sym.figures._theory import pyplot, save

MASS_RATIO = np.geomspace(0.1, 10.0, 81)


def curve() -> np.ndarray:
    """varpi_1* on MASS_RATIO."""
    n = MASS_RATIO.size
    masses = np.stack([MASS_RATIO, np.ones(n)], axis=-1)
    diameters = np.stack([np.sqrt(MASS_RATIO), np.ones(n)], axis=-1)
    mix = Mixture(masses, diameters, [0.5, 0.5], 1.0, phi=0.25, d=2)
    return bulk_viscosity(mix).varpi[:, 0]


def main(outdir: str | Path) -> list[Path]:
    """Write transport_jenkins.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.plot(MASS_RATIO, curve(), "k-", label="this theory (Eq. 7.23)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel(r"$m_1/m_2$")
    ax.set_ylabel(r"$\varpi_1^*$")
    ax.set_title(r"elastic disks, $x_1=1/2$, $\phi=0.25$, $\sigma_1/\sigma_2=(m_1/m_2)^{1/2}$",
                 fontsize=10)
    ax.text(0.02, 0.04, "Jenkins-Mancini (1987) curve not drawn: expression unavailable",
            transform=ax.transAxes, fontsize=7, color="0.4")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [save(fig, outdir, "transport_jenkins")]
