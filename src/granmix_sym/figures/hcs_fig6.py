"""Figure `fig6` (review Sec. 4.2): T_1/T_2 versus m_1/m_2 (a, scenes/fig6a.toml) and
sigma_1/sigma_2 (b, scenes/fig6b.toml), for two alphas and two volume fractions.

(a) sigma_1 = sigma_2, x_1 = 1/2: here chi_11 = chi_22 = chi_12, so the Enskog theory does not
depend on phi (one line per alpha, that of the first phi). (b) m_1 = m_2, x_1 =
sigma_2^3/(sigma_1^3 + sigma_2^3): solid first phi, dashed second. Colours and DSMC markers
(diamonds, squares) per alpha in the scenes' order; DSMC symbols open at the first phi, filled
at the second, when cached by dsmc_points.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene, dsmc_points

FIGURES = {"fig6": ("fig6a", "fig6b")}
PANELS = (("fig6a", "mass_ratio", r"$m_1/m_2$", True, False),
          ("fig6b", "size_ratio", r"$\sigma_1/\sigma_2$", False, True))
"""Scene, x axis, its label, whether x is logarithmic and whether every phi has its own line,
of panels (a) and (b)."""
ALPHA_STYLES = (("C0", "D"), ("C3", "s"))
"""Colour and DSMC marker per alpha, in the scenes' order."""
PHI_LINES = ("-", "--")
"""Line style per phi, in the scenes' order."""


def draw(outdir: str | Path) -> dict:
    """Fig. 6 from its two scenes and the cached DSMC symbols in outdir."""
    plt = _scene.pyplot()
    fig, axes = plt.subplots(1, len(PANELS), figsize=(10, 3.8))
    for ax, (name, x, xlabel, logx, every_phi), tag in zip(axes, PANELS, "ab", strict=True):
        scene = _scene.load_scene(name)
        result = _scene.theory(scene)
        (key,) = scene.outputs
        alphas, phis = result.axes["alpha"], result.axes["phi"]
        for alpha, (color, marker) in zip(alphas, ALPHA_STYLES, strict=True):
            lines = list(zip(phis, PHI_LINES, strict=True))[: None if every_phi else 1]
            for phi, ls in lines:
                ax.plot(result.axes[x], _scene.along(result, key, x, alpha=alpha, phi=phi),
                        color=color, ls=ls, label=rf"$\alpha={alpha:g}$"
                        + (rf", $\phi={phi:g}$" if every_phi else ""),
                        gid=_scene.gid(f"{name}.{key}", alpha=alpha, phi=phi))
            for point, values in dsmc_points.points(outdir, scene):
                c = point.coordinates
                if c["alpha"] == alpha:
                    ax.errorbar(c[x], values["ratio"], yerr=values["ratio_stderr"], fmt=marker,
                                color=color, mfc="none" if c["phi"] == phis[0] else color, ms=5)
        if logx:
            ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(r"$T_1^{(0)}/T_2^{(0)}$")
        ax.set_title(_scene.caption(f"({tag}) {scene.description}", 70), fontsize=8)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(r"$d=3$, Eq. (3.24); (b) solid: first $\phi$, dashed: second", fontsize=10)
    fig.tight_layout()
    return {"fig6": fig}
