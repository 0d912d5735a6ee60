"""Figure `tracer` (review Sec. 6): tracer diffusion D_11(alpha)/D_11(1), Eq. 6.11.1.

d = 3, dilute, x_1 -> 0, sigma_1/sigma_2 = 2, m_1/m_2 = 8. Solid: HCS temperature ratio; dashed:
equipartition (gamma_1 = 1 in Eq. 6.11.1). The DSMC symbols of the caption (Ref. GM04) are not
reproduced here (no data).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym import Mixture, tracer_diffusion
from granmix_sym.figures._theory import pyplot, save

ALPHA = np.linspace(0.3, 1.0, 71)


def curve(equipartition: bool) -> np.ndarray:
    """D_11(alpha)/D_11(1) on ALPHA."""
    a = np.broadcast_to(ALPHA[:, None, None], (ALPHA.size, 2, 2))
    mix = Mixture([8.0, 1.0], [2.0, 1.0], [0.0, 1.0], a, d=3)
    d11 = tracer_diffusion(mix, equipartition=equipartition).D[:, 0, 0]
    return d11 / d11[-1]


def main(outdir: str | Path) -> list[Path]:
    """Write transport_tracer.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.plot(ALPHA, curve(False), "k-", label="HCS temperature ratio")
    ax.plot(ALPHA, curve(True), "k--", label="equipartition")
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$D_{11}(\alpha)/D_{11}(1)$")
    ax.set_title(r"tracer, $d=3$, $\sigma_1/\sigma_2=2$, $m_1/m_2=8$", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [save(fig, outdir, "transport_tracer")]
