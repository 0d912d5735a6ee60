"""Figure `fig2` (review Sec. 4.2): a2^(1), a2^(2) versus the common alpha.

d = 3, sigma_1/sigma_2 = 1, x_1 = 1/2, phi = 0; m_1/m_2 = 0.5 (a), 3 (b), 5 (c). Solid: a2
from Eq. 3.21 ("sonine-3.21"), dashed: from Eq. 3.24 ("sonine-3.24"), each solved
self-consistently with the temperature ratios. DSMC symbols (triangles a2^(1), circles a2^(2))
when cached by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _theory
from granmix_sym.hcs import hcs

MASS_RATIOS = (0.5, 3.0, 5.0)
APPROXIMATIONS = {"sonine-3.21": "-", "sonine-3.24": "--"}


def data(alpha: np.ndarray = _theory.ALPHA) -> dict[float, dict[str, np.ndarray]]:
    """{m_1/m_2: {"alpha", "a2_<approximation>" (n, 2), "converged_<approximation>"}}."""
    out = {}
    for ratio in MASS_RATIOS:
        curves = {"alpha": alpha}
        for approximation in APPROXIMATIONS:
            r = hcs(_theory.binary(ratio, 1.0, 0.5, alpha), approximation)
            curves[f"a2_{approximation}"] = r.a2
            curves[f"converged_{approximation}"] = r.converged
        out[ratio] = curves
    return out


def main(outdir: str | Path) -> list[Path]:
    """Write fig2.png into outdir; returns the paths written."""
    plt = _theory.pyplot()
    curves = data()
    points = _theory.dsmc(outdir, "fig2_fig3")
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ax, ratio, tag in zip(axes, MASS_RATIOS, "abc", strict=True):
        c = curves[ratio]
        for approximation, ls in APPROXIMATIONS.items():
            for i, color in ((0, "C0"), (1, "C3")):
                ax.plot(c["alpha"], c[f"a2_{approximation}"][:, i], color=color, ls=ls,
                        label=rf"$a_2^{{({i + 1})}}$, Eq. ({approximation[-4:]})")
        for p in (p for p in points if p["curve"] == f"m1/m2={ratio:g}"):
            for i, (color, marker) in enumerate((("C0", "^"), ("C3", "o"))):
                ax.errorbar(p["x"], p["a2"][i], yerr=p["a2_stderr"][i], fmt=marker, color=color,
                            mfc="none", ms=5)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_xlim(0.0, 1.0)
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$a_2^{(i)}$")
        ax.set_title(rf"({tag}) $m_1/m_2={ratio:g}$", fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(r"$d=3$, $\sigma_1/\sigma_2=1$, $x_1=1/2$, $\phi=0$; solid: Eq. (3.21), "
                 r"dashed: Eq. (3.24)", fontsize=10)
    fig.tight_layout()
    return [_theory.save(fig, outdir, "fig2")]
