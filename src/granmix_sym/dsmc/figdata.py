"""DSMC data for the review's figures (the figures module plots them)."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from granmix_sym.dsmc.simulate import simulate
from granmix_sym.mixture import Mixture


def fig1_series(particles: int = 100000, replicas: int = 2, collisions_per_particle: float = 40,
                seed: int = 1, **kwargs) -> dict[tuple[float, float], dict[str, np.ndarray]]:
    """Fig. 1: T_1/T_2 versus t/t0 for d = 3, sigma_1 = sigma_2, x_1 = 1/2, phi = 0, equal initial
    temperatures, m_1/m_2 in (0.5, 10) and alpha in (0.5, 0.8).

    Returns {(m1/m2, alpha): {"t_over_t0", "ratio", "ratio_stderr"}}: replica means (and their
    standard error) at every sample. The review uses particles=1e6, replicas=5.
    """
    out = {}
    for mass_ratio in (0.5, 10.0):
        for alpha in (0.5, 0.8):
            res = simulate(Mixture([mass_ratio, 1.0], [1.0, 1.0], [0.5, 0.5], alpha),
                           particles, collisions_per_particle, replicas, seed, **kwargs)
            ratio = res.gamma[:, :, 0] / res.gamma[:, :, 1]
            err = ratio.std(axis=0, ddof=1) / np.sqrt(replicas) if replicas > 1 else 0 * ratio[0]
            out[(mass_ratio, alpha)] = {"t_over_t0": res.t_over_t0.mean(axis=0),
                                        "ratio": ratio.mean(axis=0), "ratio_stderr": err}
    return out


def hcs_points(mixtures: Iterable[Mixture], particles: int = 100000, replicas: int = 5,
               collisions_per_particle: float = 200, seed: int = 1, **kwargs) -> list[dict]:
    """Stationary DSMC symbols for figs. 2-4, 6, ternary_dilute and ternary_dense: for each
    mixture gamma_i = T_i/T, a2_i, T_1/T_2 and the cooling rate with standard errors."""
    points = []
    for mix in mixtures:
        res = simulate(mix, particles, collisions_per_particle, replicas, seed, **kwargs)
        ratio = res.ratio(0, 1) if mix.s > 1 else None
        points.append({
            "gamma": res.gamma_mean, "gamma_stderr": res.gamma_stderr,
            "a2": res.a2_mean, "a2_stderr": res.a2_stderr,
            "ratio": None if ratio is None else float(ratio.mean),
            "ratio_stderr": None if ratio is None else float(ratio.stderr),
            "zeta": res.zeta_mean, "zeta_stderr": res.zeta_stderr,
            "stationary": res.stationary_ok,
        })
    return points
