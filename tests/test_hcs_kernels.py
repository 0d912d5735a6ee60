"""The HCS solver's kernels (derivations/hcs_maxwell.py, hcs_sonine.py) against the engine's.

Symbolically: with q_ij = mu_ji (1 + alpha_ij) and eps_ij = 2 theta_j - q_ij (theta_i + theta_j)
substituted back, every output equals its definition in terms of the foundation kernels
(zeta0, zeta1, Lambda), and the stated homogeneity degrees hold (Euler's relation, used by the
solver for the partner derivatives). Numerically: the float64 kernels, fed with the solver's
cancellation-free eps_ij, agree with a 60-digit evaluation of the foundation kernels to 1e-13
relative, also at elastic equipartition, alpha -> 1 and in the Lorentz and Brownian corners.
"""

from __future__ import annotations

import itertools

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from granmix_sym.generated import hcs_maxwell, hcs_sonine

from granmix_sym.hcs.rates import DEGREE
from granmix_sym.symbolic.symbols import PAIR_INPUTS, alpha, d, mu, theta_i, theta_j

q = sp.Symbol("q_ij", positive=True)
eps = sp.Symbol("eps_ij", real=True)


@pytest.fixture(scope="module")
def definitions(derivation):
    """The HCS kernels' definitions in terms of the foundation kernels (Eqs. 3.17-3.24)."""
    lam = 2 * theta_i**2 / (d * (d + 2))
    z0 = derivation("zeta0").output("zeta0_pair").expr
    z1, big = derivation("zeta1"), derivation("Lambda")
    return {
        "zeta0": z0,
        "rhs_ratio": 1 + lam * big.output("Lambda0_pair").expr / z0,
        "sonine_self": lam * big.output("Lambda1_self").expr + z1.output("zeta1_self").expr,
        "sonine_partner": lam * big.output("Lambda1_partner").expr
        + z1.output("zeta1_partner").expr,
        "zeta1_self": z1.output("zeta1_self").expr,
        "zeta1_partner": z1.output("zeta1_partner").expr,
    }


def _outputs(derivation):
    return [(module, out) for module in ("hcs_maxwell", "hcs_sonine")
            for out in derivation(module).outputs]


def test_every_output_is_its_definition(derivation, definitions):
    back = {eps: 2 * theta_j - q * (theta_i + theta_j)}
    for module, out in _outputs(derivation):
        name = out.name.removesuffix("__dy_i")
        expected = definitions[name]
        if out.name.endswith("__dy_i"):
            expected = -theta_i * sp.diff(expected, theta_i)
        got = out.expr.subs(back).subs(q, mu * (1 + alpha))
        assert sp.cancel(sp.together(got - expected)) == 0, f"{module}.{out.name}"


def test_kernel_set_and_homogeneity_degrees(derivation, definitions):
    names = {out.name for _, out in _outputs(derivation)}
    assert names == set(DEGREE) | {f"{k}__dy_i" for k in DEGREE}
    for name, degree in DEGREE.items():
        f = definitions[name]
        euler = theta_i * sp.diff(f, theta_i) + theta_j * sp.diff(f, theta_j) - degree * f
        assert sp.cancel(sp.together(euler)) == 0, name


def test_zeta0_carries_the_factor_eps(derivation):
    expr = derivation("hcs_maxwell").output("zeta0").expr
    assert eps in sp.Mul.make_args(expr)


def _pairs():
    """(m_i, y_i, alpha) over extreme corners; m_j = 1, y_j = 0."""
    return list(itertools.product(
        [1e-7, 1e-3, 0.5, 1.0, 3.0, 1e4, 1e7],
        [0.0, 1e-15, 1e-9, -1e-3, 0.4, -3.0, 12.0],
        [0.0, 0.5, 0.9, 1 - 1e-9, 1 - 1e-15, 1.0],
    ))


@pytest.mark.parametrize("dim", [2, 3, 5])
def test_float_kernels_match_60_digit_foundation_kernels(derivation, dim):
    rows = np.array(_pairs()).T
    mi, yi, a = rows
    mj, m_bar = 1.0, (rows[0] + 1.0) / 2
    ti, tj = mi / m_bar * np.exp(-yi), mj / m_bar
    mu_ji = mj / (mi + mj)
    # eps_ij as the solver computes it (rates.py), from 1 - alpha and expm1 of y_j - y_i
    e = mu_ji * (1 - a) * (ti + tj) - 2 * mi * mu_ji / m_bar * np.expm1(-yi)
    got = hcs_maxwell.evaluate(ti, tj, mu_ji * (1 + a), e, dim)
    got |= hcs_sonine.evaluate(ti, tj, mu_ji * (1 + a), e, dim)
    lam = sp.Rational(2) * theta_i**2 / (dim * (dim + 2))
    exprs = {
        "zeta0": derivation("zeta0").output("zeta0_pair").expr,
        "zeta1_self": derivation("zeta1").output("zeta1_self").expr,
        "zeta1_partner": derivation("zeta1").output("zeta1_partner").expr,
        **{k: derivation("Lambda").output(k).expr
           for k in ("Lambda0_pair", "Lambda1_self", "Lambda1_partner")},
    }
    f = {k: sp.lambdify(PAIR_INPUTS, v, modules="mpmath") for k, v in exprs.items()}
    lam_f = sp.lambdify((theta_i,), lam, modules="mpmath")
    worst = 0.0
    with mp.workdps(60):
        for k, (m, y, al) in enumerate(_pairs()):
            m, y, al = mp.mpf(m), mp.mpf(y), mp.mpf(al)
            mb = (m + 1) / 2
            args = (m / mb * mp.exp(-y), 1 / mb, 1 / (m + 1), al, dim)
            z0, z1s, z1p = f["zeta0"](*args), f["zeta1_self"](*args), f["zeta1_partner"](*args)
            ref = {
                "zeta0": z0,
                "sonine_self": lam_f(args[0]) * f["Lambda1_self"](*args) + z1s,
                "sonine_partner": lam_f(args[0]) * f["Lambda1_partner"](*args) + z1p,
                "zeta1_self": z1s,
                "zeta1_partner": z1p,
            }
            if abs(z0) > mp.mpf(10) ** -40:
                ref["rhs_ratio"] = 1 + lam_f(args[0]) * f["Lambda0_pair"](*args) / z0
            else:  # elastic equipartition: an exact zero, which the eps_ij form reproduces
                assert got["zeta0"][k] == 0.0
                del ref["zeta0"]
            for name, value in ref.items():
                worst = max(worst, float(abs(got[name][k] - value) / abs(value)))
    assert worst < 1e-13
