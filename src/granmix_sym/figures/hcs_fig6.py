"""Figure `fig6` (review Sec. 4.2): T_1/T_2 versus m_1/m_2 (a) and sigma_1/sigma_2 (b).

d = 3, common alpha = 0.95 and 0.8, phi = 0.1 and 0.2. (a) sigma_1/sigma_2 = 1, x_1 = 1/2: here
chi_11 = chi_22 = chi_12, so the Enskog theory does not depend on phi (one line per alpha).
(b) m_1 = m_2, x_1 = sigma_2^3/(sigma_1^3 + sigma_2^3) (equal species volume fractions): solid
phi = 0.1, dashed phi = 0.2. Theory with a2 from Eq. 3.24; DSMC symbols (open phi = 0.1,
filled phi = 0.2; diamonds alpha = 0.95, squares alpha = 0.8) when cached by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import _theory
from granmix_sym.hcs import hcs

ALPHAS = (0.95, 0.8)
PHIS = (0.1, 0.2)
MASS_RATIO = np.geomspace(1.0, 20.0, 81)
DIAMETER_RATIO = np.linspace(1.0, 3.0, 81)
APPROXIMATION = "sonine-3.24"


def data() -> dict[str, dict[tuple[float, float], dict[str, np.ndarray]]]:
    """{"mass": {(alpha, phi): {"x" (m_1/m_2), "ratio", "converged"}}, "diameter": {...,
    "x" (sigma_1/sigma_2)}}."""
    out = {"mass": {}, "diameter": {}}
    for alpha in ALPHAS:
        for phi in PHIS:
            n = MASS_RATIO.size
            r = hcs(_theory.binary(MASS_RATIO, 1.0, 0.5, np.full(n, alpha), phi), APPROXIMATION)
            out["mass"][alpha, phi] = {"x": MASS_RATIO, "ratio": r.temperature_ratio(0, 1),
                                       "converged": r.converged}
            x1 = 1.0 / (DIAMETER_RATIO**3 + 1.0)
            r = hcs(_theory.binary(1.0, DIAMETER_RATIO, x1, np.full(n, alpha), phi),
                    APPROXIMATION)
            out["diameter"][alpha, phi] = {"x": DIAMETER_RATIO,
                                           "ratio": r.temperature_ratio(0, 1),
                                           "converged": r.converged}
    return out


def main(outdir: str | Path) -> list[Path]:
    """Write fig6.png into outdir; returns the paths written."""
    plt = _theory.pyplot()
    curves = data()
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
    colors = {0.95: "C0", 0.8: "C3"}
    markers = {0.95: "D", 0.8: "s"}
    for alpha in ALPHAS:
        c = curves["mass"][alpha, PHIS[0]]
        left.plot(c["x"], c["ratio"], color=colors[alpha], label=rf"$\alpha={alpha:g}$")
        for phi, ls in zip(PHIS, ("-", "--"), strict=True):
            c = curves["diameter"][alpha, phi]
            right.plot(c["x"], c["ratio"], color=colors[alpha], ls=ls,
                       label=rf"$\alpha={alpha:g}$, $\phi={phi:g}$")
    for ax, figure in ((left, "fig6a"), (right, "fig6b")):
        for p in _theory.dsmc(outdir, figure):
            alpha = p["alpha"]
            ax.errorbar(p["x"], p["ratio"], yerr=p["ratio_stderr"], fmt=markers[alpha],
                        color=colors[alpha], mfc="none" if p["phi"] == PHIS[0] else colors[alpha],
                        ms=5)
    left.set_xscale("log")
    left.set_xlabel(r"$m_1/m_2$")
    left.set_title(r"(a) $\sigma_1/\sigma_2=1$, $x_1=1/2$ (independent of $\phi$)", fontsize=10)
    right.set_xlabel(r"$\sigma_1/\sigma_2$")
    right.set_title(r"(b) $m_1=m_2$, $x_1=\sigma_2^3/(\sigma_1^3+\sigma_2^3)$", fontsize=10)
    for ax in (left, right):
        ax.set_ylabel(r"$T_1^{(0)}/T_2^{(0)}$")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(r"$d=3$, Eq. (3.24); solid $\phi=0.1$, dashed $\phi=0.2$", fontsize=10)
    fig.tight_layout()
    return [_theory.save(fig, outdir, "fig6")]
