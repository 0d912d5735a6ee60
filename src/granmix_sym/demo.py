"""`make demo`: check the generated kernels against the review's closed forms, print a report.

Each check recomputes a printed equation of the review (transcribed here in NumPy) and the
same quantity from the generated kernels through the general-s runtime path, and prints the
largest relative difference. Exit status 1 if any check misses its tolerance.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from math import gamma, pi, sqrt

import numpy as np

from granmix_sym import Mixture
from granmix_sym.hcs.approximation import SONINE_3_21, SONINE_3_24
from granmix_sym.integrals import collision_integrals


def _r0(d: int) -> float:
    return pi ** ((d - 1) / 2) / gamma(d / 2)


def check_eq_3_18() -> float:
    """zeta_i^(0) of a random ternary against Eq. 3.18 written out."""
    rng = np.random.default_rng(1)
    worst = 0.0
    for d in (2, 3):
        m, sig = rng.uniform(0.5, 4, 3), rng.uniform(0.5, 2, 3)
        x = rng.dirichlet(np.ones(3))
        a = rng.uniform(0.4, 1, (3, 3))
        a = (a + a.T) / 2
        mix = Mixture(m, sig, x, a, phi=0.15, d=d)
        g = rng.uniform(0.7, 1.3, 3)
        g /= np.sum(x * g)
        th = mix.theta(g)
        chi, mu = mix.chi, mix.mu
        ref = np.zeros(3)
        for i in range(3):
            for j in range(3):
                sij = (sig[i] + sig[j]) / 2 / sig.mean()
                ref[i] += (4 * _r0(d) / d * x[j] * chi[i, j] * sij ** (d - 1) * mu[j, i]
                           * (1 + a[i, j]) * sqrt((th[i] + th[j]) / (th[i] * th[j]))
                           * (1 - 0.5 * mu[j, i] * (1 + a[i, j]) * (th[i] + th[j]) / th[j]))
        worst = max(worst, np.max(np.abs(collision_integrals(mix, g).zeta0 / ref - 1)))
    return worst


def _monocomponent_a2(alpha: float, d: int, system: str) -> float:
    ci = collision_integrals(Mixture([1.0], [1.0], [1.0], alpha, d=d), [1.0])
    k = d * (d + 2) / 2  # theta = 1 for one species
    z0, z1, l0, l1 = ci.zeta0[0], ci.zeta1[0, 0], ci.Lambda0[0], ci.Lambda1[0, 0]
    rhs = -k * z0 - l0
    if system == SONINE_3_21:
        return rhs / (l1 + k * (z0 + z1))
    return rhs / (l1 + k * z1 - l0)


def check_eqs_3_26_3_27() -> float:
    """Monocomponent a2 from the runtime linear systems 3.21/3.24 against Eqs. 3.26/3.27."""
    worst = 0.0
    for d in (2, 3, 4):
        for a in (0.2, 0.5, 0.8, 0.95):
            e26 = 16 * (1 - a) * (1 - 2 * a * a) / (9 + 24 * d - (41 - 8 * d) * a
                                                     + 30 * (1 - a) * a * a)
            e27 = 16 * (1 - a) * (1 - 2 * a * a) / (25 + 24 * d - (57 - 8 * d) * a
                                                     - 2 * (1 - a) * a * a)
            worst = max(worst, abs(_monocomponent_a2(a, d, SONINE_3_21) / e26 - 1),
                        abs(_monocomponent_a2(a, d, SONINE_3_24) / e27 - 1))
    return worst


def check_eqs_7_21_7_22() -> float:
    """omega_11*, omega_12* of a dense binary against Eqs. 7.21-7.22 written out."""
    worst = 0.0
    for d in (2, 3):
        m, sig, x = np.array([1.0, 2.5]), np.array([1.0, 1.4]), np.array([0.3, 0.7])
        a = np.array([[0.7, 0.8], [0.8, 0.9]])
        mix = Mixture(m, sig, x, a, phi=0.2, d=d)
        g = np.array([0.9, (1 - 0.3 * 0.9) / 0.7])
        t1, t2 = mix.theta(g)
        chi = mix.chi
        mu12, mu21 = m[0] / m.sum(), m[1] / m.sum()
        s12 = sig.mean()
        br = 3 * mu21 * (1 + a[0, 1]) * (t1 + t2)
        om11 = -_r0(d) / (d * g[0]) * (
            3 * sqrt(2) * x[0] * (sig[0] / s12) ** (d - 1) * mu12 * chi[0, 0] * t1**-1.5
            * (1 - a[0, 0] ** 2)
            - 2 * x[1] * mu12 * mu21 * chi[0, 1] * (1 + a[0, 1]) * (t1 + t2) ** -0.5 * t1**-1.5
            * t2**-0.5 * (br - 2 * (2 * t1 + 3 * t2)))
        om12 = (2 * _r0(d) / (d * g[1]) * x[1] * mu12 * mu21 * chi[0, 1] * (1 + a[0, 1])
                * (t1 + t2) ** -0.5 * t1**-0.5 * t2**-1.5 * (br - 2 * t2))
        om = collision_integrals(mix, g).omega
        worst = max(worst, abs(om[0, 0] / om11 - 1), abs(om[0, 1] / om12 - 1))
    return worst


def check_hcs_limits() -> float:
    """HCS solver: equivalent species (Eq. 3.27, gamma = 1) and the tracer ratio of Eq. 3.28."""
    from granmix_sym import hcs

    worst = 0.0
    for a in (0.3, 0.6, 0.9):
        res = hcs(Mixture([2.0, 2.0], [1.0, 1.0], [0.4, 0.6], a), approximation="sonine-3.24")
        e27 = 16 * (1 - a) * (1 - 2 * a * a) / (25 + 72 - (57 - 24) * a - 2 * (1 - a) * a * a)
        worst = max(worst, float(np.max(np.abs(res.gamma - 1))),
                    float(np.max(np.abs(res.a2 / e27 - 1))))
    for ratio in (0.5, 3.0):
        for a12 in (0.5, 0.8):
            mix = Mixture([ratio, 1.0], [1.0, 1.0], [0.0, 1.0], [[0.9, a12], [a12, 1.0]])
            t12 = hcs(mix, approximation="maxwellian").temperature_ratio(0, 1)
            e28 = (1 + a12) / (2 + (1 - a12) / ratio)
            worst = max(worst, abs(float(t12) / e28 - 1))
    return worst


CHECKS: list[tuple[str, Callable[[], float], float]] = [
    ("zeta_i^(0), Eq. 3.18 (ternary, dense, d = 2, 3)", check_eq_3_18, 1e-13),
    ("monocomponent a2, Eqs. 3.26 / 3.27 (d = 2, 3, 4)", check_eqs_3_26_3_27, 1e-12),
    ("omega_11*, omega_12*, Eqs. 7.21-7.22 (d = 2, 3)", check_eqs_7_21_7_22, 1e-13),
    ("HCS: equivalent species Eq. 3.27, tracer Eq. 3.28", check_hcs_limits, 1e-12),
]


def main() -> int:
    """Run every check, print a table, return the exit status."""
    print("granmix_sym: generated kernels against the review's closed forms\n")
    print(f"{'check':58s} {'max rel. diff':>14s} {'tol':>8s}  ok")
    failed = 0
    for name, check, tol in CHECKS:
        t0 = time.perf_counter()
        err = check()
        ok = err <= tol
        failed += not ok
        print(f"{name:58s} {err:14.2e} {tol:8.0e}  {'yes' if ok else 'NO'}"
              f"   ({time.perf_counter() - t0:.2f} s)")
    print(f"\n{len(CHECKS) - failed}/{len(CHECKS)} checks passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
