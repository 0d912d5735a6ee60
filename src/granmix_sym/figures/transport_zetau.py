"""Figure `zetau` (review Sec. 7): |zeta_U| vs alpha with and without zeta^(1,1)
(scenes/zetau.toml).

d = 3, x_1 = 1/2, phi = 0.25, one panel per mass ratio (0.5, 5), same reading of the diameter
ratio as Fig. etab (m_1/m_2 = (sigma_1/sigma_2)^3). Solid: zeta_U = zeta^(1,0) + zeta^(1,1)
(Eq. 7.9); dashed: zeta^(1,1) neglected (zeta^(1,0)).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures.transport_etab import mass_ratio_panels

FIGURES = {"transport_zetau": ("zetau",)}
CURVES = (("zeta_U", "k-", r"$\zeta^{(1,0)}+\zeta^{(1,1)}$"),
          ("zeta10", "k--", r"$\zeta^{(1,1)}$ neglected"))
"""Output, line format and label of each curve."""


def draw(outdir: str | Path) -> dict:
    """The zeta_U figure from its scene."""
    fig = mass_ratio_panels("zetau", CURVES, r"$|\zeta_U|$", lambda result, y: np.abs(y))
    return {"transport_zetau": fig}
