"""Partial cooling rates, Sonine coefficients and their log-temperature Jacobians (Eqs. 3.17-3.24).

Layout as in problem.py: species-first, batch last. The unknowns are y_i = ln gamma_i
(Eq. 3.15: theta_i = (m_i / m_bar) exp(-y_i)), (s, n), unnormalised
during the iteration (all kernels are homogeneous in the theta's, so the equal-cooling
conditions Eq. 3.11 and the a2 only depend on temperature ratios). For a pair quantity f_ij of
(y_i, y_j) summed as F_i = sum_j w_ij f_ij,

  dF_i/dy_k = delta_ik sum_j w_ij f_ij__dy_i + w_ik f_ik__dy_j,

where the kernels provide f__dy_i and Euler's relation for their homogeneity degree k in
(theta_i, theta_j) gives f__dy_j = -k f - f__dy_i (:data:`DEGREE`). The self pair (i, i) enters
the diagonal through its total derivative -k f_ii: a kernel of degree -1/2 scales as
exp(y_i/2) along theta_i = theta_j. Kernels come from generated/hcs_maxwell.py and
generated/hcs_sonine.py (their docstrings define the sums used here).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from granmix_sym.config import RuntimeConfig
from granmix_sym.generated import hcs_maxwell, hcs_sonine
from granmix_sym.hcs.approximation import SONINE, SONINE_3_21, check_approximation
from granmix_sym.hcs.problem import Problem, cross_pairs
from granmix_sym.kernels import call
from granmix_sym.linalg import inverse, matmul, matvec

DEGREE = {**hcs_maxwell.DEGREE, **hcs_sonine.DEGREE}
"""Homogeneity degrees of the kernels in (theta_i, theta_j) (declared by their derivations and
checked symbolically by the generator)."""


@dataclass(frozen=True)
class State:
    """The cooling rates of n mixtures at unnormalised log-temperatures y (s, n).

    zeta:        zeta_i* (Eq. 3.17; zeta_i^(0) in the Maxwellian approximation), (s, n);
    jac:         d zeta_i* / d y_k, the a2 following y through their linear system, (s, s, n);
    terms:       sum over the pair terms of zeta_i* of their absolute values, (s, n);
    weight:      a positive frequency scale of species i (merit-function weight), (s, n);
    a2:          second Sonine coefficients (0 in the Maxwellian approximation), (s, n);
    a2_residual: relative residual of the a2 linear system, (n,).
    """

    zeta: np.ndarray
    jac: np.ndarray
    terms: np.ndarray
    weight: np.ndarray
    a2: np.ndarray
    a2_residual: np.ndarray

    def take(self, cols: np.ndarray) -> State:
        """The states of the given mixtures (integer indices)."""
        return State(*(np.take(getattr(self, f.name), cols, axis=-1) for f in fields(self)))

    def put(self, cols: np.ndarray, other: State) -> None:
        """Overwrite the given mixtures (integer indices) with ``other``, in place."""
        for f in fields(self):
            put_columns(getattr(self, f.name), cols, getattr(other, f.name))

    @classmethod
    def concatenate(cls, states: list[State]) -> State:
        """The states side by side (batch axis)."""
        return cls(*(np.concatenate([getattr(st, f.name) for st in states], axis=-1)
                     for f in fields(cls)))


def put_columns(dest: np.ndarray, cols: np.ndarray, values: np.ndarray) -> None:
    """dest[..., cols] = values, row by row (NumPy's multi-axis fancy assignment is slow)."""
    if not len(cols):
        return
    flat, src = dest.reshape(-1, dest.shape[-1]), values.reshape(-1, values.shape[-1])
    for row, value in zip(flat, src, strict=True):
        row[cols] = value


def _pair_sum(self_part: np.ndarray, cross: np.ndarray) -> np.ndarray:
    """F_i = self_part_i + sum_{j != i} cross_ij: (s, n), (P, n) -> (s, n)."""
    s, n = self_part.shape
    return self_part + cross.reshape(s, s - 1, n).sum(axis=1)


def _pair_matrix(diag_self: np.ndarray, diag_cross: np.ndarray, off: np.ndarray) -> np.ndarray:
    """The (s, s, n) matrices with diagonal _pair_sum(diag_self, diag_cross) and off-diagonal
    entries off (P, n) in cross-pair order."""
    s, n = diag_self.shape
    i, j = cross_pairs(s)
    out = np.empty((s * s, n))
    out[np.arange(s) * (s + 1)] = _pair_sum(diag_self, diag_cross)
    out[i * s + j] = off
    return out.reshape(s, s, n)


def _with_partner_derivatives(out: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Kernel outputs completed by name__dy_j = -k name - name__dy_i (Euler)."""
    for name, degree in DEGREE.items():
        if name in out:
            out[name + "__dy_j"] = -degree * out[name] - out[name + "__dy_i"]
    return out


def _positive(weight: np.ndarray) -> np.ndarray:
    """weight, with exact zeros (elastic self collisions only) replaced by 1."""
    return np.where(weight > 0.0, weight, 1.0)


class MaxwellianRates:
    """zeta_i^(0) (Eq. 3.18) and its Jacobian; a2 = 0. Call with y (s, n)."""

    def __init__(self, problem: Problem, self_zeta0: np.ndarray | None = None,
                 config: RuntimeConfig | None = None) -> None:
        self.problem, self.config = problem, config
        if self_zeta0 is None:
            theta = problem.mass
            q = 0.5 * (1.0 + problem.alpha_self)
            eps = (1.0 - problem.alpha_self) * theta
            self_zeta0 = problem.w_self * call(hcs_maxwell, theta, theta, q, eps, problem.d,
                                               config=config)["zeta0"]
        self.self_zeta0 = self_zeta0

    def take(self, cols: np.ndarray) -> MaxwellianRates:
        """The rates object of the given mixtures."""
        return MaxwellianRates(self.problem.take(cols), np.take(self.self_zeta0, cols, axis=1),
                               self.config)

    def zeta0(self, y: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray], tuple]:
        """(self-pair w_ii zeta0_ii, cross-pair kernel outputs, cross-pair kernel arguments
        (theta_i, theta_j, eps_ij)) at y."""
        p = self.problem
        i, j = cross_pairs(p.s)
        inv_gamma = np.exp(-y)
        theta = p.mass * inv_gamma
        ti, tj = theta[i], theta[j]
        # (m_ij / m_bar)(1/gamma_i - 1/gamma_j), exact for gamma_i -> gamma_j
        spread = p.c * inv_gamma[j] * np.expm1(y[j] - y[i])
        eps = p.e * (ti + tj) - 2.0 * spread
        pairs = _with_partner_derivatives(call(hcs_maxwell, ti, tj, p.q, eps, p.d,
                                                   config=self.config))
        return self.self_zeta0 * np.exp(0.5 * y), pairs, (ti, tj, eps)

    def __call__(self, y: np.ndarray) -> State:
        zs, pairs, _ = self.zeta0(y)
        w = self.problem.w
        wz, wzi = w * pairs["zeta0"], w * pairs["zeta0__dy_i"]
        return State(
            zeta=_pair_sum(zs, wz),
            jac=_pair_matrix(0.5 * zs, wzi, w * pairs["zeta0__dy_j"]),
            terms=_pair_sum(np.abs(zs), np.abs(wz)),
            weight=_positive(_pair_sum(0.5 * np.abs(zs), np.abs(wzi))),
            a2=np.zeros_like(y),
            a2_residual=np.zeros(y.shape[1]),
        )


_SONINE_KERNELS = ("rhs_ratio", "sonine_self", "sonine_partner", "zeta1_self",
                   "zeta1_partner")


class SonineRates:
    """zeta_i* of Eq. 3.17 with a2 from Eq. 3.21 or 3.24 (variant), and the total Jacobian.

    The a2 solve M(y) a2 = b(y) is exact at every y, and da2/dy = -M^-1 dG/dy with
    G = M a2 - b at fixed a2, so the Newton iteration on y alone is exact Newton on the
    coupled system.
    """

    def __init__(self, problem: Problem, variant: str, maxwellian: MaxwellianRates | None = None,
                 self_values: dict[str, np.ndarray] | None = None,
                 config: RuntimeConfig | None = None) -> None:
        self.problem, self.config = problem, config
        self.variant = check_approximation(variant, SONINE)
        self.maxwellian = maxwellian or MaxwellianRates(problem, config=config)
        if self_values is None:
            theta = problem.mass
            q = 0.5 * (1.0 + problem.alpha_self)
            eps = (1.0 - problem.alpha_self) * theta
            out = call(hcs_sonine, theta, theta, q, eps, problem.d, config=config)
            self_values = {k: out[k] * (1.0 if k == "rhs_ratio" else problem.w_self)
                           for k in _SONINE_KERNELS}
        self.self_values = self_values

    def take(self, cols: np.ndarray) -> SonineRates:
        """The rates object of the given mixtures."""
        return SonineRates(self.problem.take(cols), self.variant, self.maxwellian.take(cols),
                           {k: np.take(v, cols, axis=1) for k, v in self.self_values.items()},
                           self.config)

    def __call__(self, y: np.ndarray) -> State:
        p, s = self.problem, self.problem.s
        i, j = cross_pairs(s)
        zs, zp, (ti, tj, eps) = self.maxwellian.zeta0(y)
        k = _with_partner_derivatives(call(hcs_sonine, ti, tj, p.q, eps, p.d, config=self.config))
        half = np.exp(0.5 * y)
        sv = {name: v * half for name, v in self.self_values.items() if name != "rhs_ratio"}
        rs = self.self_values["rhs_ratio"]
        w = p.w
        z, zi, zj = zp["zeta0"], zp["zeta0__dy_i"], zp["zeta0__dy_j"]
        r, ri, rj = k["rhs_ratio"], k["rhs_ratio__dy_i"], k["rhs_ratio__dy_j"]

        # b = -(zeta0 + Lt0); Eq. 3.21: M = N + diag(zeta0); Eq. 3.24: M = N - diag(Lt0)
        zeta0 = _pair_sum(zs, w * z)
        b = -_pair_sum(zs * rs, w * z * r)
        n_matrix = _pair_matrix(sv["sonine_self"] + sv["sonine_partner"],
                                w * k["sonine_self"], w * k["sonine_partner"])
        extra = zeta0 if self.variant == SONINE_3_21 else zeta0 + b
        m = n_matrix + np.eye(s)[:, :, None] * extra[None]
        m_inv = inverse(m)
        a2 = matvec(m_inv, b)
        ai, aj = a2[i], a2[j]

        # G_i = (M a2 - b)_i = sum_j w_ij g_ij at fixed a2,
        #   g = a_i S + a_j P + a_i z + c z r,  c = 1 (Eq. 3.21) or 1 - a_i (Eq. 3.24)
        c_self, c_cross = (1.0, 1.0) if self.variant == SONINE_3_21 else (1.0 - a2, 1.0 - ai)

        def g_derivative(deriv: str, z_d: np.ndarray, r_d: np.ndarray) -> np.ndarray:
            return w * (ai * k["sonine_self" + deriv] + aj * k["sonine_partner" + deriv]
                        + ai * z_d + c_cross * (z_d * r + z * r_d))

        g_self = a2 * (sv["sonine_self"] + sv["sonine_partner"] + zs) + c_self * zs * rs
        g_y = _pair_matrix(0.5 * g_self, g_derivative("__dy_i", zi, ri),
                           g_derivative("__dy_j", zj, rj))
        da2 = -matmul(m_inv, g_y)

        z1 = _pair_matrix(sv["zeta1_self"] + sv["zeta1_partner"],
                          w * k["zeta1_self"], w * k["zeta1_partner"])
        h_i = w * (zi + ai * k["zeta1_self__dy_i"] + aj * k["zeta1_partner__dy_i"])
        h_j = w * (zj + ai * k["zeta1_self__dy_j"] + aj * k["zeta1_partner__dy_j"])
        h_self = zs + a2 * (sv["zeta1_self"] + sv["zeta1_partner"])
        jac = _pair_matrix(0.5 * h_self, h_i, h_j) + matmul(z1, da2)

        # magnitudes: a2 from a linear solve is accurate normwise, so its terms count with
        # max_k |a2_k| (the backward error of relative_residual)
        a_norm = np.max(np.abs(a2), axis=0)
        terms = _pair_sum(np.abs(zs) + a_norm * (np.abs(sv["zeta1_self"])
                                                 + np.abs(sv["zeta1_partner"])),
                          np.abs(w * z) + a_norm * (np.abs(w * k["zeta1_self"])
                                                    + np.abs(w * k["zeta1_partner"])))
        mag = np.sum(np.abs(m), axis=1) * a_norm + np.abs(b)
        lin = np.abs(matvec(m, a2) - b)
        return State(
            zeta=zeta0 + matvec(z1, a2),
            jac=jac,
            terms=terms,
            weight=_positive(_pair_sum(0.5 * np.abs(zs), np.abs(w * zi))),
            a2=a2,
            a2_residual=np.max(np.where(mag > 0.0, lin / np.where(mag > 0, mag, 1.0), 0.0),
                               axis=0),
        )
