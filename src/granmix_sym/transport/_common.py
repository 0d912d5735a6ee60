"""Shared pieces of the transport solvers: the context (pair table, species sums), chunking.

Index convention (as in granmix_sym.integrals): species vectors (..., s), species pairs
(..., s, s) with [..., i, j] = (i, j); leading axes are batch axes. Reduced units: frequencies
in nu = n sigma_bar^(d-1) v_th, viscosities in n T / nu, varpi_i in T / nu (Eq. 7.19).
Sums over the (short) species axes and the s x s solves are written as loops over species
with batch-vectorised operations: NumPy reductions and LAPACK calls over tiny trailing axes
cost 10-30x more per element.
"""

from __future__ import annotations

import math
from types import ModuleType

import numpy as np

from granmix_sym.hcs.solve import auto_backend
from granmix_sym.kernels import evaluate
from granmix_sym.mixture import Mixture
from granmix_sym.pairs import pair_table

CHUNK = 16384
"""Mixtures per chunk of the public transport functions (parallel.by_chunks): their
(..., s, s) temporaries then stay in the CPU caches, and chunks run in parallel threads.
The HCS backend is chosen once for the whole batch (whole_batch_backend), so that chunking
never changes a number."""


def whole_batch_backend(mixture: Mixture) -> str:
    """The HCS backend hcs(mixture) would take for the whole batch ("auto")."""
    return auto_backend(math.prod(mixture.batch_shape))


class Context:
    """A mixture at temperature ratios gamma: its pair table, kernel outputs and species sums.

    table   the :class:`~granmix_sym.pairs.PairTable` (weights w, c, c_d, c_d1, density, ...)
    gamma, theta, x (..., s), s, d: shortcuts to the table's fields
    """

    def __init__(self, mixture: Mixture, gamma: np.ndarray):
        self.mixture, self.gamma = mixture, gamma
        self.table = pair_table(mixture, gamma)
        self.s, self.d, self.x, self.theta = mixture.s, mixture.d, self.table.x, self.table.theta
        self._kernels: dict[str, dict[str, np.ndarray]] = {}
        self._sums: dict[str, dict[str, np.ndarray]] = {}
        self.memo: dict[str, np.ndarray] = {}
        """Results shared by the solvers at this context (e.g. eta_b', used by bulk and shear)."""

    def kernel(self, module: ModuleType) -> dict[str, np.ndarray]:
        """The outputs of a generated pair kernel at this context (evaluated once)."""
        if module.__name__ not in self._kernels:
            self._kernels[module.__name__] = evaluate(module, *self.table.kernel_args())
        return self._kernels[module.__name__]

    def sums(self, module: ModuleType, a: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """The species sums the module's derivation declares (generated ``assemble``); with
        Sonine coefficients ``a``, also the Jacobians of its Sonine terms (not cached)."""
        if a is not None:
            return module.assemble(self.table, self.kernel(module), a)
        if module.__name__ not in self._sums:
            self._sums[module.__name__] = module.assemble(self.table, self.kernel(module))
        return self._sums[module.__name__]


def largest(x: np.ndarray) -> np.ndarray:
    """Index (...) of the species with the largest mole fraction."""
    return np.argmax(x, axis=-1)
