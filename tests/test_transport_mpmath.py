"""Float64 transport coefficients against a 50-digit mpmath evaluation of the same equations.

The reference re-implements the transport equations per mixture with plain loops: the pair
kernels are the derivations' SymPy expressions lambdified with mpmath, the HCS (Maxwellian) is
solved by mpmath.findroot, the implicit derivatives and linear systems by mpmath LU, chi and
d chi/d phi by mpmath (numerical differentiation of Eqs. 3.25 / 7.25). The stress grid covers
near-elastic and elastic collisions, extreme mass and size ratios, tracer concentrations and
dense states. Tolerance: |float - exact| <= 1e-10 |exact| + 1e-13 max|exact| per quantity.
"""

from __future__ import annotations

import functools

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from conftest import load_derivation

from granmix_sym import Mixture, bulk_viscosity, diffusion, shear_viscosity

KERNELS = {"zeta0": ("zeta0_pair", "zeta0_pair__dtheta_i", "zeta0_pair__dtheta_j"),
           "omega": ("omega_self", "omega_partner"), "xi": ("xi_pair",), "nu_D": ("nuD_pair",),
           "tau": ("tau_self", "tau_partner"),
           "transfer": ("p_pair", "etab1_pair", "etab2_self", "etab2_partner", "etac_self",
                        "etac_partner"),
           "gradient_source": ("A_pair", "zeta10_pair", "etak_pair")}


@functools.cache
def _exact():
    out = {}
    for module, names in KERNELS.items():
        deriv = load_derivation(module)
        for name in names:
            out[name] = sp.lambdify(deriv.inputs, deriv.output(name).expr, modules="mpmath")
    return out


def _chi(phi, x, sig, d):
    s = len(x)
    if d == 3:
        m2 = mp.fsum(x[k] * sig[k] ** 2 for k in range(s))
        m3 = mp.fsum(x[k] * sig[k] ** 3 for k in range(s))
    else:
        m2 = mp.fsum(x[k] * sig[k] for k in range(s))
        m3 = mp.fsum(x[k] * sig[k] ** 2 for k in range(s))
    out = mp.matrix(s, s)
    for i in range(s):
        for j in range(s):
            xi = sig[i] * sig[j] * m2 / ((sig[i] + sig[j]) / 2 * m3)
            if d == 3:
                out[i, j] = (1 / (1 - phi) + mp.mpf(3) / 2 * phi / (1 - phi) ** 2 * xi
                             + phi**2 / (2 * (1 - phi) ** 3) * xi**2)
            else:
                out[i, j] = 1 / (1 - phi) + mp.mpf(9) / 16 * phi / (1 - phi) ** 2 * xi
    return out


class Exact:
    """All transport coefficients of one mixture at 50 digits (Maxwellian HCS)."""

    def __init__(self, m, sig, x, alpha, phi, d, gamma0):
        k = _exact()
        self.k, self.d, self.s = k, d, len(m)
        s = self.s
        self.m, self.sig, self.x = [mp.mpf(v) for v in m], [mp.mpf(v) for v in sig], \
            [mp.mpf(v) for v in x]
        self.al = [[mp.mpf(alpha[i][j]) for j in range(s)] for i in range(s)]
        self.phi = mp.mpf(phi)
        self.mbar, self.sbar = mp.fsum(self.m) / s, mp.fsum(self.sig) / s
        vol = mp.pi ** (mp.mpf(d) / 2) / (2**d * mp.gamma(mp.mpf(d) / 2 + 1))
        self.n = self.phi / (vol * mp.fsum(self.x[i] * self.sig[i] ** d for i in range(s))) \
            * self.sbar**d
        self.chi = _chi(self.phi, self.x, self.sig, d) if phi else mp.ones(s, s)
        self.dchi = (mp.matrix([[mp.diff(lambda p, i=i, j=j: _chi(p, self.x, self.sig, d)[i, j],
                                         self.phi) for j in range(s)] for i in range(s)])
                     if d in (2, 3) else mp.zeros(s, s))
        self.ratio = [[(self.sig[i] + self.sig[j]) / (2 * self.sbar) for j in range(s)]
                      for i in range(s)]
        self.c = [[self.chi[i, j] * self.ratio[i][j] ** (d - 1) for j in range(s)]
                  for i in range(s)]
        self.gamma = self._hcs(gamma0)

    def kern(self, name, gamma, i, j):
        th = [self.m[q] / (self.mbar * gamma[q]) for q in range(self.s)]
        mu = self.m[j] / (self.m[i] + self.m[j])
        return self.k[name](th[i], th[j], mu, self.al[i][j], self.d)

    def zeta_i(self, gamma, weights):
        return [mp.fsum(weights[i][j] * self.kern("zeta0_pair", gamma, i, j)
                        for j in range(self.s)) for i in range(self.s)]

    def w(self):
        return [[self.x[j] * self.c[i][j] for j in range(self.s)] for i in range(self.s)]

    def row(self):
        return max(range(self.s), key=lambda i: self.x[i])

    def _hcs(self, gamma0):
        s, p = self.s, self.row()

        def residual(*y):
            g = [mp.e**v for v in y]
            z = self.zeta_i(g, self.w())
            return [z[i] - z[p] if i != p else mp.fsum(self.x[q] * g[q] for q in range(s)) - 1
                    for i in range(s)]

        y = mp.findroot(residual, [mp.log(mp.mpf(g)) for g in gamma0], tol=mp.mpf(10) ** -45)
        return [mp.e**v for v in (y if s > 1 else [y])]

    def response(self, dweights, dconstraint):
        """d gamma / dp for directions: dweights[k][i][j], dconstraint[k]."""
        s, p, g = self.s, self.row(), self.gamma
        th = [self.m[q] / (self.mbar * g[q]) for q in range(s)]
        w = self.w()
        jz = mp.matrix(s, s)
        for i in range(s):
            for l in range(s):
                total = mp.mpf(0)
                if i == l:
                    total -= th[i] * mp.fsum(w[i][j] * self.kern("zeta0_pair__dtheta_i", g, i, j)
                                             for j in range(s))
                total -= th[l] * w[i][l] * self.kern("zeta0_pair__dtheta_j", g, i, l)
                jz[i, l] = total
        jac = mp.matrix(s, s)
        for i in range(s):
            for l in range(s):
                jac[i, l] = self.x[l] * g[l] if i == p else jz[i, l] - jz[p, l]
        out = []
        for dw, dc in zip(dweights, dconstraint, strict=True):
            dz = self.zeta_i(g, dw)
            rhs = mp.matrix([dc if i == p else dz[i] - dz[p] for i in range(s)])
            dy = -mp.lu_solve(jac, rhs)
            dzeta = dz[p] + mp.fsum(jz[p, l] * dy[l] for l in range(s))
            out.append(([g[i] * dy[i] for i in range(s)], dzeta))
        return out

    def zeta(self):
        return self.zeta_i(self.gamma, self.w())[self.row()]

    def constrained(self, matrix, rhs, weights):
        a = matrix.copy()
        b = rhs.copy()
        p = self.row()
        for j in range(self.s):
            a[p, j] = weights[j]
        b[p] = 0
        return mp.lu_solve(a, b)

    def bulk(self):
        s, g, d, x, n = self.s, self.gamma, self.d, self.x, self.n
        kern = functools.partial(self.kern, gamma=g)
        cd = [[self.c[i][j] * self.ratio[i][j] for j in range(s)] for i in range(s)]
        pairs = [(i, j) for i in range(s) for j in range(s)]
        p_star = 1 + n * mp.fsum(x[i] * x[j] * cd[i][j] * g[i] * kern("p_pair", i=i, j=j)
                                 for i, j in pairs)
        zeta10 = n * mp.fsum(x[i] * x[j] * cd[i][j] * g[i] * kern("zeta10_pair", i=i, j=j)
                             for i, j in pairs)
        a_red = [n * g[i] * mp.fsum(x[j] * cd[i][j] * kern("A_pair", i=i, j=j) for j in range(s))
                 for i in range(s)]
        dw = [[[x[j] * self.dchi[i, j] * self.ratio[i][j] ** (d - 1) for j in range(s)]
               for i in range(s)]]
        dgamma = self.response(dw, [0])[0][0]
        zeta = self.zeta()
        w = self.w()
        rhs = mp.matrix([g[i] * (mp.mpf(2) / d * (1 - p_star) - zeta10) - self.phi * dgamma[i]
                         - a_red[i] for i in range(s)])
        xi = [x[i] * mp.fsum(w[i][j] * kern("xi_pair", i=i, j=j) for j in range(s))
              for i in range(s)]
        mat = mp.matrix(s, s)
        for i in range(s):
            for j in range(s):
                val = w[i][j] * g[i] / g[j] * kern("omega_partner", i=i, j=j) + g[i] * xi[j]
                if i == j:
                    val += mp.fsum(w[i][q] * kern("omega_self", i=i, j=q) for q in range(s))
                    val += zeta / 2
                mat[i, j] = val
        varpi = self.constrained(mat, rhs, x)
        cd1 = [[cd[i][j] * self.ratio[i][j] for j in range(s)] for i in range(s)]
        eta_b1 = n**2 * mp.fsum(x[i] * x[j] * cd1[i][j] * g[i] * kern("etab1_pair", i=i, j=j)
                                for i, j in pairs)
        eta_b2 = n * mp.fsum(x[i] * x[j] * cd[i][j] * (kern("etab2_self", i=i, j=j) * varpi[i]
                                                       + kern("etab2_partner", i=i, j=j) * varpi[j])
                             for i, j in pairs)
        zeta11 = mp.fsum(xi[i] * varpi[i] for i in range(s))
        return {"varpi": list(varpi), "eta_b": eta_b1 + eta_b2, "zeta_U": zeta10 + zeta11,
                "eta_b_prime": eta_b1}

    def shear(self):
        s, g, d, x, n = self.s, self.gamma, self.d, self.x, self.n
        kern = functools.partial(self.kern, gamma=g)
        w = self.w()
        cd = [[self.c[i][j] * self.ratio[i][j] for j in range(s)] for i in range(s)]
        zeta = self.zeta()
        mat = mp.matrix(s, s)
        for i in range(s):
            for j in range(s):
                val = x[i] * self.c[i][j] * kern("tau_partner", i=i, j=j)
                if i == j:
                    val += mp.fsum(w[i][q] * kern("tau_self", i=i, j=q) for q in range(s))
                    val -= zeta / 2
                mat[i, j] = val
        source = [mp.fsum(x[j] * cd[i][j] * kern("etak_pair", i=i, j=j) for j in range(s))
                  for i in range(s)]
        rhs = mp.matrix([x[i] * g[i] * (1 - n * source[i]) for i in range(s)])
        eta = mp.lu_solve(mat, rhs)
        transfer = n * mp.fsum(cd[i][j] * (x[j] * kern("etac_self", i=i, j=j) * eta[i]
                                           + x[i] * kern("etac_partner", i=i, j=j) * eta[j])
                               for i in range(s) for j in range(s))
        return {"eta": mp.fsum(eta) + mp.mpf(d) / (d + 2) * self.bulk()["eta_b_prime"] + transfer}

    def diffusion(self):
        s, g, x = self.s, self.gamma, self.x
        kern = functools.partial(self.kern, gamma=g)
        r = [self.m[i] / mp.fsum(x[k] * self.m[k] for k in range(s)) for i in range(s)]
        nu = [[kern("nuD_pair", i=i, j=j) * self.c[i][j] if i != j else mp.mpf(0)
               for j in range(s)] for i in range(s)]
        lap = mp.matrix(s, s)
        for i in range(s):
            for k in range(s):
                lap[i, k] = (mp.fsum(x[q] * nu[i][q] for q in range(s)) if i == k
                             else -x[i] * r[i] * nu[i][k] / r[k])
        dws = [[[((1 if j == k else 0) - x[j]) * self.c[i][j] for j in range(s)]
                for i in range(s)] for k in range(s)]
        dcs = [g[k] - 1 for k in range(s)]
        resp = self.response(dws, dcs)
        zeta = self.zeta()
        ones = [1] * s
        dt = self.constrained(lap - zeta * mp.eye(s),
                              mp.matrix([x[i] * (g[i] - r[i]) for i in range(s)]), ones)
        cols = []
        for j in range(s):
            dg, dz = resp[j]
            rhs = mp.matrix([(zeta + dz) * dt[i] + (g[i] if i == j else 0) + x[i] * (dg[i] - r[i])
                             for i in range(s)])
            cols.append(self.constrained(lap - zeta / 2 * mp.eye(s), rhs, ones))
        return {"DT": list(dt), "D": [[cols[j][i] for j in range(s)] for i in range(s)]}


def _grid():
    points = []
    for alpha in (0.1, 0.7, 1 - 1e-9, 1.0):
        for mass_ratio in (1e-3, 0.5, 1e3):
            points.append(([mass_ratio, 1.0], [1.0, 1.0], [0.5, 0.5], alpha, 0.0, 3))
    points += [
        ([1e3, 1.0], [10.0, 1.0], [1e-12, 1 - 1e-12], 0.8, 0.0, 3),
        ([1e-3, 1.0], [0.1, 1.0], [1 - 1e-12, 1e-12], 0.6, 0.0, 3),
        ([5.0, 1.0], [1.7, 1.0], [0.5, 0.5], 0.5, 0.45, 3),
        ([1e2, 1.0], [1e-1, 1.0], [0.3, 0.7], 1 - 1e-9, 0.3, 3),
        ([0.5, 1.0], [0.8, 1.0], [0.5, 0.5], 0.5, 0.6, 2),
        ([30.0, 1.0], [3.0, 1.0], [0.2, 0.8], 0.9, 0.0, 2),
        ([4.0, 1.0, 0.1], [1.5, 1.0, 0.5], [0.2, 0.5, 0.3], 0.7, 0.35, 3),
        ([2.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8, 0.0, 4),
        ([1e6, 1.0], [1e3, 1.0], [0.5, 0.5], 0.9, 0.0, 3),
        ([1e-6, 1.0], [1e-3, 1.0], [0.5, 0.5], 0.9, 0.0, 2),
        ([3.0, 1.0], [1.0, 1.0], [0.5, 0.5], 1 - 1e-15, 0.2, 3),
        ([3.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.0, 0.2, 3),
        ([1.0, 2.0, 3.0, 4.0, 5.0], [1.0, 1.2, 1.4, 1.6, 1.8], [0.2] * 5, 0.6, 0.3, 3),
        ([2.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8, 0.0, 5),
    ]
    return points


def _close(ours, exact):
    ours = np.atleast_1d(np.asarray(ours, dtype=float)).ravel()
    ref = np.array([float(v) for v in np.atleast_1d(np.array(exact, dtype=object)).ravel()])
    scale = np.max(np.abs(ref))
    assert np.all(np.isfinite(ours)), ours
    ok = np.abs(ours - ref) <= 1e-10 * np.abs(ref) + 1e-13 * scale
    return bool(np.all(ok)), ours, ref


@pytest.mark.slow
@pytest.mark.parametrize("point", _grid(), ids=lambda p: f"m{p[0]}-a{p[3]}-phi{p[4]}-d{p[5]}")
def test_float64_matches_50_digit_reference(point):
    m, sig, x, alpha, phi, d = point
    s = len(m)
    mix = Mixture(m, sig, x, alpha, phi=phi, d=d)
    b, e = bulk_viscosity(mix), shear_viscosity(mix)
    al = np.broadcast_to(mix.alpha, (s, s)).tolist()
    with mp.workdps(50):
        ref = Exact(m, sig, x, al, phi, d, b.gamma)
        checks = [("gamma", b.gamma, ref.gamma), ("eta", e.eta, ref.shear()["eta"])]
        exact_bulk = ref.bulk()
        checks += [("varpi", b.varpi, exact_bulk["varpi"]), ("eta_b", b.eta_b, exact_bulk["eta_b"]),
                   ("zeta_U", b.zeta_U, exact_bulk["zeta_U"])]
        if phi == 0.0:
            r = diffusion(mix)
            exact_d = ref.diffusion()
            checks += [("DT", r.DT, exact_d["DT"]), ("D", r.D, exact_d["D"])]
        failures = []
        for name, ours, exact in checks:
            if name in ("varpi",) and phi == 0.0:
                assert np.all(np.asarray(ours) == 0.0)
                continue
            ok, got, want = _close(ours, exact)
            if not ok:
                failures.append(f"{name}: {got} vs {want}")
    assert not failures, failures
