"""Homogeneous DSMC (review Sec. 4.1): the simulation side of every HCS comparison.

    >>> from granmix_sym import Mixture
    >>> from granmix_sym.dsmc import simulate
    >>> res = simulate(Mixture([5, 1], [1, 1], [0.5, 0.5], 0.8), particles=20000,
    ...                collisions_per_particle=50, replicas=3)        # doctest: +SKIP
    >>> res.ratio(0, 1).mean, res.ratio(0, 1).stderr                  # doctest: +SKIP
"""

from granmix_sym.dsmc.result import DsmcResult
from granmix_sym.dsmc.simulate import simulate

__all__ = ["DsmcResult", "simulate"]
