"""Figure `fig1` (review Sec. 4): DSMC time evolution of T_1/T_2 from equal temperatures.

d = 3, sigma_1/sigma_2 = 1, x_1 = 1/2, phi = 0; m_1/m_2 = 0.5 (dashed) and 10 (solid); black
alpha = 0.5, red alpha = 0.8; time in units of t0 = l_11/v_th,1(0). Thin dotted lines: the HCS
value of the theory (Eq. 3.11 with a2 of Eq. 3.24). The DSMC series come from the cache of
dsmc_points (computed there, about 30 s, if missing); the band is one standard error.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.dsmc.figdata import FIG1_CASES, FULL, QUICK, fig1_mixture
from granmix_sym.figures import dsmc_points
from granmix_sym.figures._theory import pyplot, save
from granmix_sym.hcs import hcs

T_MAX = 20.0  # t/t0 range shown (every run reaches it): the ratios are stationary by 10


def main(outdir: str | Path, full: bool = False) -> list[Path]:
    """Write fig1.png into outdir (computing the DSMC series if not cached); returns paths."""
    plt = pyplot()

    dsmc_points.update_fig1(outdir, FULL if full else QUICK)
    cached = dsmc_points.load(outdir)["fig1"]
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for mass_ratio, alpha in FIG1_CASES:
        s = {k: np.asarray(v) for k, v in cached[dsmc_points.fig1_label(mass_ratio, alpha)].items()}
        keep = s["t_over_t0"] <= T_MAX
        t, r, e = s["t_over_t0"][keep], s["ratio"][keep], s["ratio_stderr"][keep]
        color = "k" if alpha == 0.5 else "r"
        ls = "-" if mass_ratio > 1 else "--"
        ax.plot(t, r, color=color, ls=ls, label=rf"$m_1/m_2={mass_ratio:g}$, $\alpha={alpha:g}$")
        ax.fill_between(t, r - e, r + e, color=color, alpha=0.2, lw=0)
        theory = float(hcs(fig1_mixture(mass_ratio, alpha)).temperature_ratio(0, 1))
        ax.axhline(theory, color=color, ls=":", lw=0.8)
    ax.set_xlim(0.0, T_MAX)
    ax.set_xlabel(r"$t/t_0$")
    ax.set_ylabel(r"$T_1/T_2$")
    ax.set_title(r"DSMC, $d=3$, $\sigma_1=\sigma_2$, $x_1=1/2$, $\phi=0$", fontsize=10)
    ax.legend(fontsize=8, loc="center right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [save(fig, outdir, "fig1")]
