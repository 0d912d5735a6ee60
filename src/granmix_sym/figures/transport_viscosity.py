"""Figure `viscosity` (review Sec. 6): shear viscosity eta(alpha)/eta(1), first Sonine.

d = 3, phi = 0.1, sigma_1 = sigma_2, x_1 = 1/2, m_1/m_2 = 0.5 and 4. Solid: HCS temperature
ratios; dashed / dash-dotted: equipartition (gamma_i = 1, mixture cooling rate).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import Mixture, shear_viscosity
from granmix_sym.figures._theory import pyplot, save

ALPHA = np.linspace(0.3, 1.0, 71)
MASS_RATIOS = (0.5, 4.0)


def curve(mass_ratio: float, equipartition: bool) -> np.ndarray:
    """eta(alpha)/eta(1) on ALPHA."""
    a = np.broadcast_to(ALPHA[:, None, None], (ALPHA.size, 2, 2))
    mix = Mixture([mass_ratio, 1.0], [1.0, 1.0], [0.5, 0.5], a, phi=0.1, d=3)
    eta = shear_viscosity(mix, equipartition=equipartition).eta
    return eta / eta[-1]


def main(outdir: str | Path) -> list[Path]:
    """Write transport_viscosity.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(5, 3.8))
    for ratio, color, dash in zip(MASS_RATIOS, ("C0", "C3"), ("--", "-."), strict=True):
        ax.plot(ALPHA, curve(ratio, False), color=color, label=rf"$m_1/m_2={ratio:g}$")
        ax.plot(ALPHA, curve(ratio, True), color=color, ls=dash,
                label=rf"$m_1/m_2={ratio:g}$, equipartition")
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$\eta(\alpha)/\eta(1)$")
    ax.set_title(r"$d=3$, $\phi=0.1$, $\sigma_1=\sigma_2$, $x_1=1/2$", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [save(fig, outdir, "transport_viscosity")]
