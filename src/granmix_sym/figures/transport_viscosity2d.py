"""Figure `viscosity2d` (review Sec. 6): eta(alpha)/eta(1) of dilute hard disks
(scenes/viscosity2d.toml).

d = 2, phi = 0, x_1 = 1/2, particles of the same mass density, m_1/m_2 = (sigma_1/sigma_2)^2;
the caption gives no size ratio: the scene draws sigma_1/sigma_2 = 2 (m_1/m_2 = 4). Solid: HCS
temperature ratios; dashed: equipartition. The DSMC symbols (Ref. GM07) are not reproduced.
"""

from __future__ import annotations

from pathlib import Path

from granmix_sym.figures.transport_tracer import relative_curves
from granmix_sym.hcs.approximation import MAXWELLIAN
from granmix_sym.scenes.graph import EQUIPARTITION

FIGURES = {"transport_viscosity2d": ("viscosity2d",)}
CURVES = ((MAXWELLIAN, "-", "HCS temperature ratios"), (EQUIPARTITION, "--", "equipartition"))
"""Approximation, line style and label of each curve."""


def draw(outdir: str | Path) -> dict:
    """The hard-disk shear viscosity figure from its scene."""
    return {"transport_viscosity2d": relative_curves("viscosity2d", "eta", CURVES,
                                                     r"$\eta(\alpha)/\eta(1)$")}
