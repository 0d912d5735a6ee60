"""DSMC data for the review's figures (Sec. 4), defined by their scene files.

A figure's scene (scenes/<name>.toml) gives the DSMC runs of the figure in its [dsmc] table:
the options of :func:`granmix_sym.dsmc.simulate` (particles, replicas, run length, seed) and,
for the stationary symbols of figs. 2-4, 6 and the ternaries, ``points``: the values some axes
take at the symbols (the other axes keep theirs), e.g. ``points = { alpha = [0.1, ..., 0.9] }``.
Without ``points`` the runs are at the scene's own sweep points (fig. 1: four time series).
:data:`FULL` replaces the run size by the review's (N = 1e6, five replicas; hours).

A point is identified by its mixture (:func:`mixture_key`), so figures sharing runs (figs. 2
and 3) share them in the cache of granmix_sym.figures.dsmc_points.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from granmix_sym.dsmc.simulate import CHECKPOINT_VERSION, simulate
from granmix_sym.mixture import Mixture
from granmix_sym.scenes.spec import Scene
from granmix_sym.scenes.sweep import Sweep, chunk

FULL = {"particles": 1_000_000, "replicas": 5}
"""The review's run size (Sec. 4.1: N = 10^6 particles, five replicas), replacing the scene's."""


@dataclass(frozen=True)
class Point:
    """One DSMC run of a figure: the scene's axis values there and the mixture."""

    coordinates: dict[str, float]
    mixture: Mixture

    @property
    def key(self) -> str:
        """Cache key of the point: its mixture."""
        return mixture_key(self.mixture)


def mixture_key(mixture: Mixture) -> str:
    """A single mixture as text (12 significant digits): d, masses, diameters, fractions, the
    alpha matrix (row-major) and phi; the identity of a DSMC point in the cache."""

    def text(values) -> str:
        return ",".join(f"{v:.12g}" for v in np.ravel(values))

    return (f"d={mixture.d} m={text(mixture.masses)} sigma={text(mixture.diameters)} "
            f"x={text(mixture.fractions)} alpha={text(mixture.alpha)} phi={text(mixture.phi)}")


def scene_points(scene: Scene) -> list[Point]:
    """The DSMC points of a scene with a [dsmc] table (none without one): its sweep with the
    axes named in [dsmc] points taking those values, in the sweep's C order."""
    if not scene.dsmc and not scene.dsmc_points:
        return []
    axes = tuple(replace(a, values=scene.dsmc_points.get(a.name, a.values))
                 for a in scene.sweep.axes)
    sweep = Sweep(axes, scene.sweep.combine)
    part = chunk(scene.base, sweep, 0, sweep.size, {})
    coordinates = sweep.axis_arrays(0, sweep.size)
    return [Point({name: float(v[k]) for name, v in coordinates.items()},
                  Mixture(part.masses[k], part.diameters[k], part.fractions[k], part.alpha[k],
                          float(part.phi[k]), part.d))
            for k in range(sweep.size)]


def run_options(scene: Scene, full: bool = False) -> dict:
    """The simulate() options of the scene's DSMC runs ([dsmc]; the FULL run size if full)."""
    return dict(scene.dsmc) | (FULL if full else {})


def run_record(options: dict) -> dict:
    """What a run was computed with (its options and the DSMC version): cached values with
    another record are recomputed."""
    return dict(options) | {"dsmc_version": CHECKPOINT_VERSION}


def time_series(mixture: Mixture, options: dict) -> dict[str, np.ndarray]:
    """T_1/T_2 versus t/t0 (t0 = l_11/v_th,1(0)) from equal initial temperatures (fig. 1):
    "t_over_t0", "collisions_per_particle", "ratio" (replica means of every sample) and
    "ratio_stderr" (replica spread). options: those of :func:`granmix_sym.dsmc.simulate`."""
    res = simulate(mixture, **options)
    ratio = res.gamma[:, :, 0] / res.gamma[:, :, 1]
    r = ratio.shape[0]
    err = ratio.std(axis=0, ddof=1) / np.sqrt(r) if r > 1 else np.zeros(ratio.shape[1])
    return {
        "t_over_t0": res.t_over_t0.mean(axis=0),
        "collisions_per_particle": res.collisions_per_particle.mean(axis=0),
        "ratio": ratio.mean(axis=0),
        "ratio_stderr": err,
    }


def stationary_point(mixture: Mixture, options: dict) -> dict:
    """Stationary DSMC values of one mixture: gamma_i = T_i/T, a2_i (Eq. 3.16), T_1/T_2 and
    zeta* with standard errors, the transient cut and whether a stationary part was found.
    options: those of :func:`granmix_sym.dsmc.simulate`."""
    res = simulate(mixture, **options)
    ratio = res.ratio(0, 1)
    return {
        "gamma": res.gamma_mean.tolist(), "gamma_stderr": res.gamma_stderr.tolist(),
        "a2": res.a2_mean.tolist(), "a2_stderr": res.a2_stderr.tolist(),
        "ratio": float(ratio.mean), "ratio_stderr": float(ratio.stderr),
        "zeta": res.zeta_mean, "zeta_stderr": res.zeta_stderr,
        "cut_collisions_per_particle": res.cut_collisions_per_particle,
        "stationary": res.stationary_ok, "wall_time_s": res.wall_time_s,
    }
