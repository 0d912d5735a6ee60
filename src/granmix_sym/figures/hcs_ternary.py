"""Figures `ternary_dilute` and `ternary_dense` (review Sec. 4.3): T_1/T, T_2/T versus alpha.

d = 3, s = 3, x_1 = x_2 = 1/3, m_1/m_3 = 5, m_2/m_3 = 2, common alpha; dilute (phi = 0) with
sigma_1 = sigma_2 = sigma_3, and dense (phi = 0.1) with sigma_i/sigma_3 = (m_i/m_3)^(1/3).
Solid T_1/T, dashed T_2/T. As in the review, the theory neglects the non-Gaussian corrections
(Maxwellian approximation, a2 = 0); the Eq. 3.24 result is drawn thin and grey for comparison.
DSMC symbols (squares species 1, triangles species 2) when cached by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _theory
from granmix_sym.hcs import hcs
from granmix_sym.mixture import Mixture

MASSES = (5.0, 2.0, 1.0)
FIGURES = {
    "ternary_dilute": {"diameters": (1.0, 1.0, 1.0), "phi": 0.0,
                       "title": r"$\phi=0$, $\sigma_1=\sigma_2=\sigma_3$"},
    "ternary_dense": {"diameters": tuple(m ** (1 / 3) for m in MASSES), "phi": 0.1,
                      "title": r"$\phi=0.1$, $\sigma_i/\sigma_3=(m_i/m_3)^{1/3}$"},
}
APPROXIMATIONS = ("maxwellian", "sonine-3.24")


def mixture(name: str, alpha: np.ndarray = _theory.ALPHA) -> Mixture:
    """The ternary of figure `name` on an alpha grid."""
    spec = FIGURES[name]
    return Mixture(MASSES, spec["diameters"], (1 / 3, 1 / 3, 1 / 3),
                   _theory.common_alpha(alpha, 3), spec["phi"], d=3)


def data(name: str, alpha: np.ndarray = _theory.ALPHA) -> dict[str, dict[str, np.ndarray]]:
    """{approximation: {"alpha", "gamma" (n, 3) = T_i/T, "converged"}} for figure `name`."""
    out = {}
    for approximation in APPROXIMATIONS:
        r = hcs(mixture(name, alpha), approximation)
        out[approximation] = {"alpha": alpha, "gamma": r.gamma, "converged": r.converged}
    return out


def main(outdir: str | Path) -> list[Path]:
    """Write ternary_dilute.png and ternary_dense.png into outdir; returns the paths."""
    plt = _theory.pyplot()
    paths = []
    for name, spec in FIGURES.items():
        curves = data(name)
        fig, ax = plt.subplots(figsize=(5, 3.8))
        for i, ls in ((0, "-"), (1, "--")):
            ax.plot(curves["maxwellian"]["alpha"], curves["maxwellian"]["gamma"][:, i], "k",
                    ls=ls, label=rf"$T_{i + 1}^{{(0)}}/T$, $m_{i + 1}/m_3={MASSES[i]:g}$")
        for i, ls in ((0, "-"), (1, "--")):
            ax.plot(curves["sonine-3.24"]["alpha"], curves["sonine-3.24"]["gamma"][:, i],
                    color="0.6", ls=ls, lw=0.8, label="with $a_2$ of Eq. (3.24)" if i else None)
        for p in _theory.dsmc(outdir, name):
            for i, marker in ((0, "s"), (1, "^")):
                ax.errorbar(p["x"], p["gamma"][i], yerr=p["gamma_stderr"][i], fmt=marker,
                            color="k", mfc="none", ms=5)
        ax.set_xlim(0.0, 1.0)
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$T_i^{(0)}/T$")
        ax.set_title(rf"$d=3$, $s=3$, $x_1=x_2=1/3$, {spec['title']}", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        paths.append(_theory.save(fig, outdir, name))
    return paths
