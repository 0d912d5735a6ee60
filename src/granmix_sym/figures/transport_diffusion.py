"""Figure `diffusion` (review Sec. 6): D_11, D_12, D_1^T scaled by their elastic values vs alpha.

d = 3, dilute, sigma_1 = sigma_2, x_1 = 1/2, m_1/m_2 = 0.5 and 4 (the caption's values; the text
once says 0.5 and 2 but then discusses m_1/m_2 = 4, see docs/transport.md). Solid: HCS
temperature ratios (Eqs. 6.3-6.6); dashed: energy equipartition (Eqs. 6.7-6.11).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import Mixture, diffusion
from granmix_sym.figures._theory import pyplot, save

ALPHA = np.linspace(0.3, 1.0, 71)
MASS_RATIOS = (0.5, 4.0)


def curves(mass_ratio: float, equipartition: bool) -> dict[str, np.ndarray]:
    """D_11(alpha)/D_11(1), D_12(alpha)/D_12(1), D_1^T(alpha)/D_1^T(1) on ALPHA."""
    a = np.broadcast_to(ALPHA[:, None, None], (ALPHA.size, 2, 2))
    mix = Mixture([mass_ratio, 1.0], [1.0, 1.0], [0.5, 0.5], a, d=3)
    r = diffusion(mix, equipartition=equipartition)
    values = {"D11": r.D[:, 0, 0], "D12": r.D[:, 0, 1], "DT": r.DT[:, 0]}
    return {k: v / v[-1] for k, v in values.items()}


def main(outdir: str | Path) -> list[Path]:
    """Write transport_diffusion.png into outdir; returns the paths written."""
    plt = pyplot()

    labels = {"D11": r"$D_{11}(\alpha)/D_{11}(1)$", "D12": r"$D_{12}(\alpha)/D_{12}(1)$",
              "DT": r"$D_1^T(\alpha)/D_1^T(1)$"}
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ratio, color in zip(MASS_RATIOS, ("C0", "C3"), strict=True):
        full, eq = curves(ratio, False), curves(ratio, True)
        for ax, key in zip(axes, labels, strict=True):
            ax.plot(ALPHA, full[key], color=color, label=rf"$m_1/m_2={ratio:g}$")
            ax.plot(ALPHA, eq[key], color=color, ls="--" if ratio < 1 else "-.",
                    label=rf"$m_1/m_2={ratio:g}$, equipartition")
    for ax, key in zip(axes, labels, strict=True):
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(labels[key])
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(r"dilute binary, $d=3$, $\sigma_1=\sigma_2$, $x_1=1/2$")
    fig.tight_layout()
    return [save(fig, outdir, "transport_diffusion")]
