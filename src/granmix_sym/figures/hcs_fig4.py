"""Figure `fig4` (review Sec. 4.2): T_1/T_2 versus alpha_12 for species differing only in alpha.

d = 3, m_1 = m_2, sigma_1 = sigma_2, x_1 = 1/2, phi = 0, alpha_11 = 0.9, alpha_22 = 0.5.
Solid: a2 from Eq. 3.24; dashed: Maxwellian approximation (a2 = 0). DSMC symbols when cached.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _theory
from granmix_sym.hcs import hcs

ALPHA_11, ALPHA_22 = 0.9, 0.5
ALPHA_12 = np.linspace(0.5, 1.0, 101)
APPROXIMATIONS = {"sonine-3.24": "-", "maxwellian": "--"}


def alpha_matrix(alpha_12: np.ndarray) -> np.ndarray:
    """((alpha_11, alpha_12), (alpha_12, alpha_22)) for each alpha_12: (n, 2, 2)."""
    out = np.empty((len(alpha_12), 2, 2))
    out[:, 0, 0], out[:, 1, 1] = ALPHA_11, ALPHA_22
    out[:, 0, 1] = out[:, 1, 0] = alpha_12
    return out


def data(alpha_12: np.ndarray = ALPHA_12) -> dict[str, dict[str, np.ndarray]]:
    """{approximation: {"alpha_12", "ratio" (T_1/T_2), "converged"}}."""
    mix = _theory.binary(1.0, 1.0, 0.5, alpha_matrix(alpha_12))
    out = {}
    for approximation in APPROXIMATIONS:
        r = hcs(mix, approximation)
        out[approximation] = {"alpha_12": alpha_12, "ratio": r.temperature_ratio(0, 1),
                              "converged": r.converged}
    return out


def main(outdir: str | Path) -> list[Path]:
    """Write fig4.png into outdir; returns the paths written."""
    plt = _theory.pyplot()
    curves = data()
    fig, ax = plt.subplots(figsize=(5, 3.8))
    labels = {"sonine-3.24": "$a_2^{(i)}$ from Eq. (3.24)",
              "maxwellian": "Maxwellian ($a_2^{(i)}=0$)"}
    for approximation, ls in APPROXIMATIONS.items():
        c = curves[approximation]
        ax.plot(c["alpha_12"], c["ratio"], "k", ls=ls, label=labels[approximation])
    for p in _theory.dsmc(outdir, "fig4"):
        ax.errorbar(p["x"], p["ratio"], yerr=p["ratio_stderr"], fmt="o", color="k", mfc="none",
                    ms=5)
    ax.set_xlim(ALPHA_12[0], ALPHA_12[-1])
    ax.set_xlabel(r"$\alpha_{12}$")
    ax.set_ylabel(r"$T_1^{(0)}/T_2^{(0)}$")
    ax.set_title(r"$d=3$, $m_1=m_2$, $\sigma_1=\sigma_2$, $x_1=1/2$, $\phi=0$, "
                 r"$\alpha_{11}=0.9$, $\alpha_{22}=0.5$", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [_theory.save(fig, outdir, "fig4")]
