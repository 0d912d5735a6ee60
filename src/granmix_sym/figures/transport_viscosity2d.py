"""Figure `viscosity2d` (review Sec. 6): eta(alpha)/eta(1) of dilute hard disks.

d = 2, phi = 0, x_1 = 1/2, particles of the same mass density, m_1/m_2 = (sigma_1/sigma_2)^2;
the caption gives no size ratio: sigma_1/sigma_2 = 2 (m_1/m_2 = 4) is drawn. Solid: HCS
temperature ratios; dashed: equipartition. The DSMC symbols (Ref. GM07) are not reproduced.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import Mixture, shear_viscosity
from granmix_sym.figures._theory import pyplot, save

ALPHA = np.linspace(0.3, 1.0, 71)
SIZE_RATIO = 2.0


def curve(equipartition: bool) -> np.ndarray:
    """eta(alpha)/eta(1) on ALPHA."""
    a = np.broadcast_to(ALPHA[:, None, None], (ALPHA.size, 2, 2))
    mix = Mixture([SIZE_RATIO**2, 1.0], [SIZE_RATIO, 1.0], [0.5, 0.5], a, d=2)
    eta = shear_viscosity(mix, equipartition=equipartition).eta
    return eta / eta[-1]


def main(outdir: str | Path) -> list[Path]:
    """Write transport_viscosity2d.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.plot(ALPHA, curve(False), "k-", label="HCS temperature ratios")
    ax.plot(ALPHA, curve(True), "k--", label="equipartition")
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$\eta(\alpha)/\eta(1)$")
    ax.set_title(rf"$d=2$, dilute, $x_1=1/2$, $\sigma_1/\sigma_2={SIZE_RATIO:g}$, "
                 rf"$m_1/m_2={SIZE_RATIO**2:g}$", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [save(fig, outdir, "transport_viscosity2d")]
