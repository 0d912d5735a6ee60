"""Figure `etab` (review Sec. 7): eta_b(alpha)/eta_b(1) with and without eta_b''.

d = 3, x_1 = 1/2, phi = 0.25, m_1/m_2 = 0.5 (a) and 5 (b). Diameter ratio: the text's
m_1/m_2 = (sigma_1/sigma_2)^3 ("as in Fig. om1"), not the caption's sigma_1/sigma_2 = 2 (see
docs/transport.md). Solid: eta_b = eta_b' + eta_b''; dashed: eta_b'' neglected.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym import bulk_viscosity
from granmix_sym.figures._theory import pyplot, save
from granmix_sym.figures.transport_om1 import ALPHA, same_material

MASS_RATIOS = (0.5, 5.0)


def main(outdir: str | Path) -> list[Path]:
    """Write transport_etab.png into outdir; returns the paths written."""
    plt = pyplot()

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, ratio, tag in zip(axes, MASS_RATIOS, "ab", strict=True):
        b = bulk_viscosity(same_material(ratio))
        ax.plot(ALPHA, b.eta_b / b.eta_b[-1], "k-", label=r"$\eta_b'+\eta_b''$")
        ax.plot(ALPHA, b.eta_b_prime / b.eta_b_prime[-1], "k--", label=r"$\eta_b''$ neglected")
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$\eta_b(\alpha)/\eta_b(1)$")
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(r"$d=3$, $x_1=1/2$, $\phi=0.25$, $\sigma_1/\sigma_2=(m_1/m_2)^{1/3}$")
    fig.tight_layout()
    return [save(fig, outdir, "transport_etab")]
