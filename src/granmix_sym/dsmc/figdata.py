"""DSMC data for the review's figures (Sec. 4): the fig. 1 time series and the stationary
symbols of figs. 2, 3, 4, 6, ternary_dilute and ternary_dense.

The mixtures are those of the captions (d = 3 throughout):
  fig1            T_1/T_2 vs t/t0; sigma_1 = sigma_2, x_1 = 1/2, phi = 0, m_1/m_2 = 0.5 and 10,
                  alpha = 0.5 and 0.8, equal initial temperatures;
  fig2, fig3      a2^(1), a2^(2) and T_1/T_2 vs alpha; sigma_1 = sigma_2, x_1 = 1/2, phi = 0,
                  m_1/m_2 = 0.5, 3, 5 (one set of runs serves both figures);
  fig4            T_1/T_2 vs alpha_12; m_1 = m_2, sigma_1 = sigma_2, x_1 = 1/2, phi = 0,
                  alpha_11 = 0.9, alpha_22 = 0.5;
  ternary_dilute  T_i/T vs alpha; sigma_i equal, x_i = 1/3, m_1/m_3 = 5, m_2/m_3 = 2, phi = 0;
  ternary_dense   the same masses, sigma_i/sigma_3 = (m_i/m_3)^(1/3), phi = 0.1;
  fig6a           T_1/T_2 vs m_1/m_2; sigma_1 = sigma_2, x_1 = 1/2; phi = 0.1, 0.2;
                  alpha = 0.95, 0.8;
  fig6b           T_1/T_2 vs sigma_1/sigma_2; m_1 = m_2, x_1 = sigma_2^3/(sigma_1^3 + sigma_2^3);
                  phi = 0.1, 0.2; alpha = 0.95, 0.8.
:data:`QUICK` fits all of them in about three minutes on two cores (``make figures``);
:data:`FULL` is the review's N = 1e6 with five replicas (hours).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from granmix_sym.dsmc.simulate import simulate
from granmix_sym.mixture import Mixture


@dataclass(frozen=True)
class Budget:
    """Run size of every figure point: particles and replicas per run, run length in
    collisions per particle (stationary points) and for the fig. 1 time series."""

    particles: int
    replicas: int
    collisions_per_particle: float
    fig1_collisions_per_particle: float

    def to_dict(self) -> dict:
        """Plain-dict view (JSON)."""
        return asdict(self)


QUICK = Budget(particles=50000, replicas=4, collisions_per_particle=100,
               fig1_collisions_per_particle=40)
FULL = Budget(particles=1_000_000, replicas=5, collisions_per_particle=200,
              fig1_collisions_per_particle=60)

ALPHA_GRID = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
FIG1_CASES = ((0.5, 0.5), (0.5, 0.8), (10.0, 0.5), (10.0, 0.8))  # (m_1/m_2, alpha)
FIG1_SAMPLE_EVERY = 0.25  # collisions per particle between the points of a fig. 1 curve


@dataclass(frozen=True)
class Point:
    """One stationary DSMC symbol: figure, curve label, abscissa x and the mixture."""

    figure: str
    curve: str
    x: float
    masses: tuple[float, ...]
    diameters: tuple[float, ...]
    fractions: tuple[float, ...]
    alpha: float | tuple[tuple[float, ...], ...]
    phi: float = 0.0

    @property
    def key(self) -> str:
        """Stable identifier of the point (cache key)."""
        return f"{self.figure}|{self.curve}|{self.x:.6g}"

    def mixture(self) -> Mixture:
        """The d = 3 mixture of the point."""
        return Mixture(self.masses, self.diameters, self.fractions, self.alpha, self.phi, d=3)

    def to_dict(self) -> dict:
        """Plain-dict view (JSON)."""
        return asdict(self)


def figure_points() -> list[Point]:
    """Every stationary point of figs. 2-4, 6, ternary_dilute and ternary_dense (see the
    module docstring for the mixtures)."""
    pts = []
    for ratio in (0.5, 3.0, 5.0):
        pts += [Point("fig2_fig3", f"m1/m2={ratio:g}", a, (ratio, 1.0), (1.0, 1.0), (0.5, 0.5), a)
                for a in ALPHA_GRID]
    pts += [Point("fig4", "alpha11=0.9 alpha22=0.5", a12, (1.0, 1.0), (1.0, 1.0), (0.5, 0.5),
                  ((0.9, a12), (a12, 0.5))) for a12 in (0.5, 0.6, 0.7, 0.8, 0.9, 1.0)]
    third = (1 / 3, 1 / 3, 1 / 3)
    pts += [Point("ternary_dilute", "m=5,2,1", a, (5.0, 2.0, 1.0), (1.0, 1.0, 1.0), third, a)
            for a in ALPHA_GRID]
    sizes = tuple(m ** (1 / 3) for m in (5.0, 2.0, 1.0))
    pts += [Point("ternary_dense", "m=5,2,1 phi=0.1", a, (5.0, 2.0, 1.0), sizes, third, a, 0.1)
            for a in ALPHA_GRID]
    for phi in (0.1, 0.2):
        for a in (0.95, 0.8):
            tag = f"phi={phi:g} alpha={a:g}"
            pts += [Point("fig6a", tag, r, (r, 1.0), (1.0, 1.0), (0.5, 0.5), a, phi)
                    for r in (1.0, 2.0, 4.0, 7.0, 10.0, 15.0, 20.0)]
            for q in (1.0, 1.5, 2.0, 2.5, 3.0):
                x1 = 1.0 / (q**3 + 1.0)
                pts.append(Point("fig6b", tag, q, (1.0, 1.0), (q, 1.0), (x1, 1.0 - x1), a, phi))
    return pts


def fig1_mixture(mass_ratio: float, alpha: float) -> Mixture:
    """The binary of fig. 1: d = 3, sigma_1 = sigma_2, x_1 = 1/2, phi = 0."""
    return Mixture([mass_ratio, 1.0], [1.0, 1.0], [0.5, 0.5], alpha)


def fig1_series(budget: Budget = QUICK, seed: int = 1, **kwargs
                ) -> dict[tuple[float, float], dict[str, np.ndarray]]:
    """Fig. 1: T_1/T_2 versus t/t0 (t0 = l_11/v_th,1(0)) from equal initial temperatures.

    Returns {(m1/m2, alpha): {"t_over_t0", "collisions_per_particle", "ratio",
    "ratio_stderr"}}: replica means of every sample and the standard error of the ratio
    (replica spread). kwargs go to :func:`granmix_sym.dsmc.simulate`.
    """
    out = {}
    for mass_ratio, alpha in FIG1_CASES:
        res = simulate(fig1_mixture(mass_ratio, alpha), budget.particles,
                       budget.fig1_collisions_per_particle, budget.replicas, seed,
                       **({"sample_every": FIG1_SAMPLE_EVERY} | kwargs))
        ratio = res.gamma[:, :, 0] / res.gamma[:, :, 1]
        r = budget.replicas
        err = ratio.std(axis=0, ddof=1) / np.sqrt(r) if r > 1 else np.zeros(ratio.shape[1])
        out[(mass_ratio, alpha)] = {
            "t_over_t0": res.t_over_t0.mean(axis=0),
            "collisions_per_particle": res.collisions_per_particle.mean(axis=0),
            "ratio": ratio.mean(axis=0),
            "ratio_stderr": err,
        }
    return out


def stationary_point(mixture: Mixture, budget: Budget = QUICK, seed: int = 1,
                     **kwargs) -> dict:
    """Stationary DSMC values of one mixture: gamma_i = T_i/T, a2_i (Eq. 3.16), T_1/T_2 and
    zeta* with standard errors, the transient cut and whether a stationary part was found."""
    res = simulate(mixture, budget.particles, budget.collisions_per_particle, budget.replicas,
                   seed, **kwargs)
    ratio = res.ratio(0, 1)
    return {
        "gamma": res.gamma_mean.tolist(), "gamma_stderr": res.gamma_stderr.tolist(),
        "a2": res.a2_mean.tolist(), "a2_stderr": res.a2_stderr.tolist(),
        "ratio": float(ratio.mean), "ratio_stderr": float(ratio.stderr),
        "zeta": res.zeta_mean, "zeta_stderr": res.zeta_stderr,
        "cut_collisions_per_particle": res.cut_collisions_per_particle,
        "stationary": res.stationary_ok, "wall_time_s": res.wall_time_s,
    }

