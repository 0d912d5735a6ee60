"""A 50-digit mpmath solution of the HCS equations, independent of the float64 solver.

Same equations (Eqs. 3.11, 3.17-3.24 with chi_ij of Eqs. 3.25 / 7.25), different everything
else: the pair kernels are the engine's expressions of derivations/zeta0.py, zeta1.py and
Lambda.py in their original variables (theta_i, theta_j, mu_ji, alpha_ij, d), lambdified with
mpmath (no cancellation-free rewriting: at 60 working digits the cancellations near alpha = 1
cost at most ~20 of them); species sums, chi_ij and the Sonine systems are written out here in
mpmath; the unknowns are the gamma_i themselves, solved by a chord (fixed-Jacobian Newton) iteration
with a finite-difference Jacobian, from the float64 solution as initial guess.
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath as mp
import sympy as sp
from conftest import load_derivation

from granmix_sym.symbolic.symbols import PAIR_INPUTS

DPS = 60
"""Working digits (the reference is quoted to 50)."""

_KERNELS = {
    "zeta0": ("zeta0_pair",),
    "zeta1": ("zeta1_self", "zeta1_partner"),
    "Lambda": ("Lambda0_pair", "Lambda1_self", "Lambda1_partner"),
}


@dataclass(frozen=True)
class Solution:
    """The reference solution (mpf values): gamma (s), a2 (s), zeta*, final residual."""

    gamma: list
    a2: list
    zeta: object
    residual: object


class Reference:
    """Reference HCS solver; build once (lambdifies the kernels), call solve() per mixture."""

    def __init__(self) -> None:
        self.kernels = {}
        for module, names in _KERNELS.items():
            derivation = load_derivation(module)
            for name in names:
                expr = derivation.output(name).expr
                self.kernels[name] = sp.lambdify(PAIR_INPUTS, expr, modules="mpmath")

    def solve(self, masses, diameters, fractions, alpha, phi, d: int, approximation: str,
              gamma0) -> Solution:
        """Solve one mixture: lists of s floats (alpha an s x s nested list), from gamma0."""
        with mp.workdps(DPS):
            mix = _Mixture(masses, diameters, fractions, alpha, phi, d)
            s = len(masses)
            ref = max(range(s), key=lambda k: fractions[k])
            gamma = [mp.mpf(g) for g in gamma0]

            def equations(g):
                zeta, _ = self.rates(mix, g, approximation)
                eqs = [zeta[i] - zeta[ref] for i in range(s) if i != ref]
                return eqs + [mp.fsum(x * gi for x, gi in zip(mix.x, g, strict=True)) - 1]

            # Newton's method; the finite-difference Jacobian of the first step is kept (chord
            # iteration: from the float64 start each step gains about 14 digits)
            f = equations(gamma)
            h = [mp.mpf(10) ** -30 * max(abs(g), 1) for g in gamma]
            jac = mp.matrix(s, s)
            for k in range(s):
                shifted = list(gamma)
                shifted[k] += h[k]
                fk = equations(shifted)
                for i in range(s):
                    jac[i, k] = (fk[i] - f[i]) / h[k]
            for _ in range(40):
                step = mp.lu_solve(jac, mp.matrix(f))
                gamma = [g - step[k] for k, g in enumerate(gamma)]
                if max(abs(step[k]) / abs(gamma[k]) for k in range(s)) < mp.mpf(10) ** -52:
                    break
                f = equations(gamma)
            zeta, a2 = self.rates(mix, gamma, approximation)
            total = mp.fsum(x * g * z for x, g, z in zip(mix.x, gamma, zeta, strict=True))
            residual = max(abs(z - total) for z in zeta) / max(abs(total), mp.mpf(10) ** -300)
            return Solution(gamma, a2, total, residual)

    def rates(self, mix: _Mixture, gamma, approximation: str):
        """(zeta_i* list, a2 list) at temperature ratios gamma (Eqs. 3.17-3.24)."""
        s, d = len(gamma), mix.d
        theta = [mix.m[i] / (mix.m_bar * gamma[i]) for i in range(s)]

        def pair(name, i, j):
            return self.kernels[name](theta[i], theta[j], mix.m[j] / (mix.m[i] + mix.m[j]),
                                      mix.alpha[i][j], d)

        w = mix.w
        zeta0 = [mp.fsum(w[i][j] * pair("zeta0_pair", i, j) for j in range(s)) for i in range(s)]
        if approximation == "maxwellian":
            return zeta0, [mp.mpf(0)] * s

        def sonine_matrix(self_name, partner_name):
            out = mp.matrix(s, s)
            for i in range(s):
                for j in range(s):
                    out[i, j] = w[i][j] * pair(partner_name, i, j)
                out[i, i] += mp.fsum(w[i][k] * pair(self_name, i, k) for k in range(s))
            return out

        zeta1 = sonine_matrix("zeta1_self", "zeta1_partner")
        lam1 = sonine_matrix("Lambda1_self", "Lambda1_partner")
        lam0 = [mp.fsum(w[i][j] * pair("Lambda0_pair", i, j) for j in range(s))
                for i in range(s)]
        k = [d * (d + 2) / (2 * theta[i] ** 2) for i in range(s)]
        m = mp.matrix(s, s)
        b = mp.matrix(s, 1)
        for i in range(s):
            b[i] = -k[i] * zeta0[i] - lam0[i]
            for j in range(s):
                m[i, j] = lam1[i, j] + k[i] * zeta1[i, j]
            m[i, i] += k[i] * zeta0[i] if approximation == "sonine-3.21" else -lam0[i]
        a2 = mp.lu_solve(m, b)
        zeta = [zeta0[i] + mp.fsum(zeta1[i, j] * a2[j] for j in range(s)) for i in range(s)]
        return zeta, [a2[i] for i in range(s)]


class _Mixture:
    """Mixture parameters in mpmath: reduced masses, weights w_ij, chi_ij (Eqs. 3.25, 7.25)."""

    def __init__(self, masses, diameters, fractions, alpha, phi, d) -> None:
        s = len(masses)
        self.d = d
        self.m = [mp.mpf(v) for v in masses]
        sig = [mp.mpf(v) for v in diameters]
        self.x = [mp.mpf(v) for v in fractions]
        self.alpha = [[mp.mpf(v) for v in row] for row in alpha]
        self.m_bar = mp.fsum(self.m) / s
        sig_bar = mp.fsum(sig) / s
        phi = mp.mpf(phi)
        sig_ij = [[(sig[i] + sig[j]) / 2 for j in range(s)] for i in range(s)]
        if phi == 0:
            chi = [[mp.mpf(1)] * s for _ in range(s)]
        elif d == 3:
            m2 = mp.fsum(x * v**2 for x, v in zip(self.x, sig, strict=True))
            m3 = mp.fsum(x * v**3 for x, v in zip(self.x, sig, strict=True))
            chi = [[1 / (1 - phi) + mp.mpf(3) / 2 * phi / (1 - phi) ** 2 * xi
                    + phi**2 / (2 * (1 - phi) ** 3) * xi**2
                    for xi in (sig[i] * sig[j] * m2 / (sig_ij[i][j] * m3) for j in range(s))]
                   for i in range(s)]
        elif d == 2:
            m1 = mp.fsum(x * v for x, v in zip(self.x, sig, strict=True))
            m2 = mp.fsum(x * v**2 for x, v in zip(self.x, sig, strict=True))
            chi = [[1 / (1 - phi) + mp.mpf(9) / 16 * phi / (1 - phi) ** 2
                    * sig[i] * sig[j] * m1 / (sig_ij[i][j] * m2) for j in range(s)]
                   for i in range(s)]
        else:
            raise ValueError("phi > 0 needs d = 2 or 3")
        self.w = [[self.x[j] * chi[i][j] * (sig_ij[i][j] / sig_bar) ** (d - 1) for j in range(s)]
                  for i in range(s)]


ALPHAS = (0.0, 1e-12, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.99, 1 - 1e-9, 1 - 1e-15, 1.0)
MASS_RATIOS = (1e-6, 1e-3, 0.3, 1.0, 4.0, 1e3, 1e6)
DIAMETER_RATIOS = (1e-3, 0.5, 1.0, 3.0, 1e3)
FRACTIONS_1 = (1e-12, 0.1, 0.5, 0.9, 1 - 1e-12)
PHIS = {3: (0.0, 0.2, 0.45), 2: (0.0, 0.3, 0.6), 4: (0.0,), 5: (0.0,)}


@dataclass(frozen=True)
class Case:
    """One mixture of the stress grid."""

    masses: tuple
    diameters: tuple
    fractions: tuple
    alpha: float
    phi: float
    d: int


def binary_cases(d: int, alphas=ALPHAS, mass_ratios=MASS_RATIOS) -> list[Case]:
    """Every (alpha, m1/m2) of the grid; diameter ratio, x_1 and phi cycle through their
    values with coprime strides, so that every combination of neighbours appears."""
    cases = []
    phis = PHIS[d]
    for k, (alpha, mass) in enumerate((a, m) for a in alphas for m in mass_ratios):
        sigma = DIAMETER_RATIOS[(3 * k) % len(DIAMETER_RATIOS)]
        x1 = FRACTIONS_1[(2 * k + k // 7) % len(FRACTIONS_1)]
        phi = phis[(k // 3) % len(phis)]
        cases.append(Case((mass, 1.0), (sigma, 1.0), (x1, 1.0 - x1), alpha, phi, d))
    return cases


def multicomponent_cases(s: int, count: int, d: int = 3, seed: int = 0) -> list[Case]:
    """Random s-species mixtures: masses and diameters log-uniform over the grid's ratios,
    Dirichlet fractions, alpha cycling through ALPHAS from the top (so that even a few cases
    include the near-elastic ones), phi from PHIS[d]."""
    import random

    rng = random.Random(seed + 1000 * s + d)
    cases = []
    for k in range(count):
        masses = tuple(10 ** rng.uniform(-3, 3) for _ in range(s))
        diameters = tuple(10 ** rng.uniform(-1, 1) for _ in range(s))
        raw = [rng.expovariate(1.0) for _ in range(s)]
        fractions = tuple(v / sum(raw) for v in raw)
        alpha = ALPHAS[len(ALPHAS) - 1 - (3 * k + 1) % len(ALPHAS)]
        cases.append(Case(masses, diameters, fractions, alpha, rng.choice(PHIS[d]), d))
    return cases


ZERO = 1e-45
"""Reference values below this are the working precision's rounding of an exact zero (e.g.
gamma - 1 and a2 at alpha = 1): the float64 value must then be below it too."""


def _relative(got, exact) -> float:
    if abs(exact) < ZERO:
        return 0.0 if abs(got) < ZERO else 1.0
    return float(abs(got - exact) / abs(exact))


def errors(result, solution: Solution) -> dict[str, float]:
    """Relative errors of a float64 HCSResult element against the reference: gamma
    (componentwise), gamma - 1 (componentwise) and a2 (normwise: max_i |da2_i| / max_i
    |a2_i|)."""
    with mp.workdps(DPS):
        s = len(solution.gamma)
        got = [mp.mpf(float(result.gamma[i])) for i in range(s)]
        excess = [mp.mpf(float(result.gamma_minus_one[i])) for i in range(s)]
        a2 = [mp.mpf(float(result.a2[i])) for i in range(s)]
        scale = max(abs(a) for a in solution.a2)
        return {
            "gamma": max(_relative(got[i], solution.gamma[i]) for i in range(s)),
            "gamma-1": max(_relative(excess[i], solution.gamma[i] - 1) for i in range(s)),
            "a2": float(max(abs(a2[i] - solution.a2[i]) for i in range(s)) / scale)
            if scale >= ZERO else _relative(max(abs(a) for a in a2), scale),
        }


NEAR_ELASTIC = 1 - 1e-9
"""Cases with alpha >= NEAR_ELASTIC count for the gamma - 1 statistics."""


def run_cases(reference: Reference, cases: list[Case], approximation: str):
    """Solve every case in float64 (one batched call per d and s) and with the reference.

    Returns (rows, failures): rows of (case, errors dict) for the converged elements, and the
    cases the float64 solver flagged as not converged (with their reasons).
    """
    import numpy as np

    from granmix_sym import Mixture, hcs

    rows, failures = [], []
    groups: dict[tuple[int, int], list[Case]] = {}
    for case in cases:
        groups.setdefault((case.d, len(case.masses)), []).append(case)
    for (d, s), group in groups.items():
        alpha = np.array([np.full((s, s), c.alpha) for c in group])
        mixture = Mixture([c.masses for c in group], [c.diameters for c in group],
                          [c.fractions for c in group], alpha, [c.phi for c in group], d)
        result = hcs(mixture, approximation)
        for k, case in enumerate(group):
            if not result.converged[k]:
                failures.append((case, result.reason[k]))
                continue
            solution = reference.solve(case.masses, case.diameters, case.fractions,
                                       alpha[k].tolist(), case.phi, d, approximation,
                                       result.gamma[k].tolist())
            rows.append((case, errors(_Element(result, k), solution)))
    return rows, failures


class _Element:
    """One batch element of an HCSResult (the attributes errors() reads)."""

    def __init__(self, result, k: int) -> None:
        self.gamma, self.a2 = result.gamma[k], result.a2[k]
        self.gamma_minus_one = result.gamma_minus_one[k]
