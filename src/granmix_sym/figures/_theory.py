"""Shared pieces of the figures: grids, mixtures, DSMC overlay, the Agg pyplot and output."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from granmix_sym.figures import dsmc_points
from granmix_sym.mixture import Mixture

ALPHA = np.linspace(0.0, 1.0, 201)
"""Common coefficient of restitution on the horizontal axis of figs. 2, 3 and the ternaries."""


def common_alpha(alpha: np.ndarray, s: int) -> np.ndarray:
    """alpha_ij = alpha for every pair: (n,) -> (n, s, s)."""
    return np.broadcast_to(np.asarray(alpha)[:, None, None], (len(alpha), s, s))


def binary(mass_ratio, diameter_ratio, x1, alpha, phi=0.0) -> Mixture:
    """The d = 3 binary (m_1/m_2, sigma_1/sigma_2, x_1) for an alpha grid (n,) or (n, 2, 2);
    mass_ratio, diameter_ratio, x1 and phi may be arrays of the same length n instead."""
    m = np.stack(np.broadcast_arrays(mass_ratio, 1.0), axis=-1)
    sig = np.stack(np.broadcast_arrays(diameter_ratio, 1.0), axis=-1)
    x1 = np.asarray(x1, dtype=float)
    alpha = np.asarray(alpha, dtype=float)
    if alpha.ndim < 3:
        n = max(np.size(alpha), len(np.atleast_2d(m)))
        alpha = np.broadcast_to(alpha[..., None, None], (n, 2, 2))
    return Mixture(m, sig, np.stack([x1, 1.0 - x1], axis=-1), alpha, phi, d=3)


def dsmc(outdir: str | Path, figure: str) -> list[dict]:
    """The cached DSMC symbols of a figure (none until `dsmc_points` has run)."""
    return dsmc_points.points(outdir, figure)


def save(fig, outdir: str | Path, name: str) -> Path:
    """Write fig as outdir/name.png (120 dpi) and close it."""
    import matplotlib.pyplot as plt

    path = Path(outdir) / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def pyplot():
    """matplotlib.pyplot on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
