"""Figure `fig3` (review Sec. 4.2): T_1/T_2 versus the common alpha.

d = 3, sigma_1/sigma_2 = 1, x_1 = 1/2, phi = 0; m_1/m_2 = 5 (solid, squares), 3 (dashed,
triangles), 0.5 (dash-dotted, circles). Theory with a2 from Eq. 3.24 (the review's choice for
this figure); DSMC symbols when cached by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _theory
from granmix_sym.hcs import hcs

CURVES = ((5.0, "-", "s"), (3.0, "--", "^"), (0.5, "-.", "o"))
APPROXIMATION = "sonine-3.24"


def data(alpha: np.ndarray = _theory.ALPHA) -> dict[float, dict[str, np.ndarray]]:
    """{m_1/m_2: {"alpha", "ratio" (T_1/T_2), "converged"}}."""
    out = {}
    for ratio, _, _ in CURVES:
        r = hcs(_theory.binary(ratio, 1.0, 0.5, alpha), APPROXIMATION)
        out[ratio] = {"alpha": alpha, "ratio": r.temperature_ratio(0, 1),
                      "converged": r.converged}
    return out


def main(outdir: str | Path) -> list[Path]:
    """Write fig3.png into outdir; returns the paths written."""
    plt = _theory.pyplot()
    curves = data()
    points = _theory.dsmc(outdir, "fig2_fig3")
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for ratio, ls, marker in CURVES:
        c = curves[ratio]
        ax.plot(c["alpha"], c["ratio"], "k", ls=ls, label=rf"$m_1/m_2={ratio:g}$")
        for p in (p for p in points if p["curve"] == f"m1/m2={ratio:g}"):
            ax.errorbar(p["x"], p["ratio"], yerr=p["ratio_stderr"], fmt=marker, color="k",
                        mfc="none", ms=5)
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$T_1^{(0)}/T_2^{(0)}$")
    ax.set_title(r"$d=3$, $\sigma_1/\sigma_2=1$, $x_1=1/2$, $\phi=0$ (Eq. 3.24)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return [_theory.save(fig, outdir, "fig3")]
