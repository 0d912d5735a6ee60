"""Figure `jenkins` (review Sec. 7): varpi_1* vs m_1/m_2 for elastic hard disks
(scenes/jenkins.toml).

d = 2, alpha = 1, x_1 = 1/2, phi = 0.25, sigma_1/sigma_2 = (m_1/m_2)^(1/2) (same material),
chi_ij of Eq. 7.25. Solid: this theory (Eq. 7.23 / the general solver). The Jenkins-Mancini
(1987) curve (dashed in the review) is not drawn: its expression is not given in the review
and could not be obtained here.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures import _scene

FIGURES = {"transport_jenkins": ("jenkins",)}


def draw(outdir: str | Path) -> dict:
    """The varpi_1* figure of hard disks from its scene."""
    plt, scene, result = _scene.prepare("jenkins")
    (key,) = result.data
    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.plot(result.axes["mass_ratio"], result.data[key][:, 0], "k-",
            label="this theory (Eq. 7.23)", gid=_scene.gid(f"{key}_1"))
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel(r"$m_1/m_2$")
    ax.set_ylabel(r"$\varpi_1^*$")
    ax.set_title(_scene.caption(scene.description), fontsize=8)
    ax.text(0.02, 0.04, "Jenkins-Mancini (1987) curve not drawn: expression unavailable",
            transform=ax.transAxes, fontsize=7, color="0.4")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return {"transport_jenkins": fig}
