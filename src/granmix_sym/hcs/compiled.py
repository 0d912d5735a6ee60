"""Compiled backend of the HCS Newton iteration (optional, needs numba: the ``fast`` extra).

The NumPy path (newton.py + rates.py) spends most of its time in the per-call overhead of the
~100 small array operations of a Newton step. This module runs the same algorithm element by
element in machine code: the same unknowns y_i = ln gamma_i, the same cooling rates and
Jacobians (rates.py, from the generated kernels' ``evaluate_scalar``, Eqs. 3.17-3.24), the
same merit function, step cap, Armijo backtracking, stopping tests and statuses (newton.py).
Results agree with the NumPy path to rounding (tests/test_hcs_compiled.py), not bit for bit:
the floating-point operations are the same but their grouping differs in places.

Threads: the element loop releases the GIL; hcs() runs its chunks in parallel.threads()
Python threads (``GRANMIX_THREADS``, default: the CPUs available), so that the NumPy set-up and
finishing of one chunk overlaps the compiled loop of another.

Caching: numba caches the compiled code on disk, but keys it on this file only; the generated
kernels it inlines are keyed in by compiling under a cache directory named after their
source (:func:`_kernel_key`), so regenerated kernels are never served stale machine code. The
first use after installing or regenerating compiles for about a minute per approximation.
"""

from __future__ import annotations

import hashlib
import inspect
import math
from pathlib import Path

import numpy as np

from granmix_sym.codegen.dispatch import cache_dir
from granmix_sym.generated import (
    hcs_maxwell,
    hcs_maxwell_d2,
    hcs_maxwell_d3,
    hcs_sonine,
    hcs_sonine_d2,
    hcs_sonine_d3,
)
from granmix_sym.hcs import newton
from granmix_sym.hcs.approximation import MAXWELLIAN, SONINE_3_21, SONINE_3_24
from granmix_sym.hcs.problem import Problem
from granmix_sym.hcs.rates import MaxwellianRates, SonineRates, State

try:
    import numba
except ImportError:  # pragma: no cover - exercised when numba is absent
    numba = None

AVAILABLE = numba is not None
VARIANT = {MAXWELLIAN: 0, SONINE_3_21: 1, SONINE_3_24: 2}
"""approximation -> the integer the compiled code branches on."""
_SONINE_SELF = ("rhs_ratio", "sonine_self", "sonine_partner", "zeta1_self", "zeta1_partner")
"""The self-pair Sonine values (rates.SonineRates.self_values) in the order of the data rows."""
_KERNELS = (hcs_maxwell, hcs_maxwell_d2, hcs_maxwell_d3, hcs_sonine, hcs_sonine_d2,
            hcs_sonine_d3)
# newton.py's constants, as plain numbers for the compiled code
_CONVERGED, _MAX_ITERATIONS, _LINE_SEARCH, _NON_FINITE, _NO_PROGRESS = (
    int(newton.Status.CONVERGED), int(newton.Status.MAX_ITERATIONS),
    int(newton.Status.LINE_SEARCH), int(newton.Status.NON_FINITE),
    int(newton.Status.NO_PROGRESS))
_RESIDUAL_TOL, _STEP_RTOL, _STEP_MAX = newton.RESIDUAL_TOL, newton.STEP_RTOL, newton.STEP_MAX
_ARMIJO, _MAX_HALVINGS = newton.ARMIJO, newton.MAX_HALVINGS
_DAMPED, _MAX_DAMPED = newton.DAMPED, newton.MAX_DAMPED


def _kernel_key() -> str:
    """Hash of the source of the generated kernel functions compiled into this module's."""
    digest = hashlib.sha256()
    for module in _KERNELS:
        digest.update(inspect.getsource(module.evaluate_scalar).encode())
    return digest.hexdigest()[:16]


def solve(problem: Problem, approximation: str, max_iterations: int,
          warm_start_tol: float) -> newton.Outcome:
    """The Newton outcome of every mixture of ``problem`` (as newton.solve gives it for the
    rates of ``approximation``; Sonine solves warm-started from the Maxwellian iteration
    stopped at the relative step ``warm_start_tol``), in this thread (the GIL released)."""
    if not AVAILABLE:
        raise RuntimeError("the compiled HCS backend needs numba (pip install granmix_sym[fast])")
    s, n = problem.s, problem.n
    maxwellian = MaxwellianRates(problem)
    variant = VARIANT[approximation]
    columns = [problem.x, problem.mass, maxwellian.self_zeta0, problem.w, problem.q,
               problem.e, problem.c]
    if variant:
        sv = SonineRates(problem, approximation, maxwellian).self_values
        columns += [sv[k] for k in _SONINE_SELF]
    # one row of constants per mixture (a single memory stream for the element loop)
    data = np.ascontiguousarray(np.concatenate(columns, axis=0).T)
    y = np.empty((n, s))
    state = np.empty((n, 4 * s + 1 + s * s))
    status, iterations = np.empty(n, np.int8), np.empty(n, np.int32)
    residual = np.empty(n)
    args = (float(problem.d), s, data, max_iterations, warm_start_tol, y, state, status,
            iterations, residual)
    _SOLVERS[variant](0, n, *args)
    cols = state.T
    return newton.Outcome(
        y=np.ascontiguousarray(y.T),
        state=State(zeta=cols[:s].copy(), jac=cols[4 * s + 1:].reshape(s, s, n).copy(),
                    terms=cols[s:2 * s].copy(), weight=cols[2 * s:3 * s].copy(),
                    a2=cols[3 * s:4 * s].copy(), a2_residual=cols[4 * s].copy()),
        status=status, iterations=iterations, residual=residual)


if AVAILABLE:
    _previous_cache_dir = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(Path(numba.config.CACHE_DIR or cache_dir()) / "numba"
                                 / _kernel_key())
    try:
        _options = {"cache": True, "nogil": True, "error_model": "numpy"}
        _jit = numba.njit(**_options)
        _inline = numba.njit(**_options, inline="always")
        _mg, _m2, _m3 = (_jit(k.evaluate_scalar) for k in _KERNELS[:3])
        _sg, _s2, _s3 = (_jit(k.evaluate_scalar) for k in _KERNELS[3:])

        # Layouts. data[e] (constants of mixture e, P = s(s-1) cross pairs, i-major):
        #   x (s), mass (s), w_ii zeta0_ii (s), w, q, e, c (P each) [, 5 Sonine self values
        #   (s each, in _SONINE_SELF order)];
        # st[b] (state buffer b of the two of the Newton iteration):
        #   zeta (s), terms (s), weight (s), a2 (s), a2 residual (1), jac (s*s, row-major).

        @_jit
        def _maxwell_pair(ti, tj, q, eps, d):
            if d == 3.0:
                return _m3(ti, tj, q, eps)
            if d == 2.0:
                return _m2(ti, tj, q, eps)
            return _mg(ti, tj, q, eps, d)

        @_jit
        def _sonine_pair(ti, tj, q, eps, d):
            if d == 3.0:
                return _s3(ti, tj, q, eps)
            if d == 2.0:
                return _s2(ti, tj, q, eps)
            return _sg(ti, tj, q, eps, d)

        @_inline
        def _partner(i, p, s):
            """Partner j of cross pair p of species i (pairs i-major, j ascending, j != i)."""
            j = p - i * (s - 1)
            return j + 1 if j >= i else j

        @_inline
        def _inverse(a, out, k, work):
            """out[:k, :k] = a[:k, :k]^-1, as linalg.inverse: closed forms for k <= 3, else
            Gauss-Jordan with partial pivoting (work: k x 2k); non-finite where singular."""
            if k == 1:
                out[0, 0] = 1.0 / a[0, 0]
            elif k == 2:
                det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
                out[0, 0], out[0, 1] = a[1, 1] / det, -a[0, 1] / det
                out[1, 0], out[1, 1] = -a[1, 0] / det, a[0, 0] / det
            elif k == 3:
                p, q, r = a[0, 0], a[0, 1], a[0, 2]
                s, t, u = a[1, 0], a[1, 1], a[1, 2]
                v, w, x = a[2, 0], a[2, 1], a[2, 2]
                out[0, 0], out[0, 1], out[0, 2] = t * x - u * w, r * w - q * x, q * u - r * t
                out[1, 0], out[1, 1], out[1, 2] = u * v - s * x, p * x - r * v, r * s - p * u
                out[2, 0], out[2, 1], out[2, 2] = s * w - t * v, q * v - p * w, p * t - q * s
                det = p * out[0, 0] + q * out[1, 0] + r * out[2, 0]
                for i in range(3):
                    for j in range(3):
                        out[i, j] /= det
            else:
                for i in range(k):
                    for j in range(k):
                        work[i, j] = a[i, j]
                        work[i, k + j] = 1.0 if i == j else 0.0
                for col in range(k):
                    pivot = col
                    for row in range(col + 1, k):
                        if abs(work[row, col]) > abs(work[pivot, col]):
                            pivot = row
                    for j in range(2 * k):
                        work[col, j], work[pivot, j] = work[pivot, j], work[col, j]
                    head = work[col, col]
                    for j in range(2 * k):
                        work[col, j] /= head
                    for row in range(k):
                        if row != col:
                            factor = work[row, col]
                            for j in range(2 * k):
                                work[row, j] -= factor * work[col, j]
                for i in range(k):
                    for j in range(k):
                        out[i, j] = work[i, k + j]

        @_inline
        def _rates(variant, d, s, data, e, y, st, b, kz, ks, mats, vecs, gj):
            """The state of mixture e at y into st[b] (rates.MaxwellianRates.__call__, and
            rates.SonineRates.__call__ for variant 1 = Eq. 3.21, 2 = Eq. 3.24)."""
            npair = s * (s - 1)
            ow = 3 * s
            jac0 = 4 * s + 1
            inv_gamma, half = vecs[9], vecs[10]
            for i in range(s):
                inv_gamma[i] = math.exp(-y[i])
                half[i] = math.exp(0.5 * y[i])
            for p in range(npair):
                i = p // (s - 1)
                j = _partner(i, p, s)
                ti = data[e, s + i] * inv_gamma[i]
                tj = data[e, s + j] * inv_gamma[j]
                # (m_ij / m_bar)(1/gamma_i - 1/gamma_j), exact for gamma_i -> gamma_j
                spread = data[e, ow + 3 * npair + p] * inv_gamma[j] * math.expm1(y[j] - y[i])
                eps = data[e, ow + 2 * npair + p] * (ti + tj) - 2.0 * spread
                q = data[e, ow + npair + p]
                z, zi = _maxwell_pair(ti, tj, q, eps, d)
                kz[p, 0], kz[p, 1], kz[p, 2] = z, zi, 0.5 * z - zi
                if variant != 0:
                    out = _sonine_pair(ti, tj, q, eps, d)
                    for k in range(5):
                        value, dyi = out[2 * k], out[2 * k + 1]
                        ks[p, 3 * k] = value
                        ks[p, 3 * k + 1] = dyi
                        # partner derivative by Euler: degree 0 (rhs_ratio), else -1/2
                        ks[p, 3 * k + 2] = -dyi if k == 0 else 0.5 * value - dyi
            for i in range(s):
                zs = data[e, 2 * s + i] * half[i]
                acc_z, acc_abs, acc_zi, acc_w = 0.0, 0.0, 0.0, 0.0
                for p in range(i * (s - 1), (i + 1) * (s - 1)):
                    wp = data[e, ow + p]
                    acc_z += wp * kz[p, 0]
                    acc_abs += abs(wp * kz[p, 0])
                    acc_zi += wp * kz[p, 1]
                    acc_w += abs(wp * kz[p, 1])
                    st[b, jac0 + i * s + _partner(i, p, s)] = wp * kz[p, 2]
                st[b, i] = zs + acc_z
                st[b, jac0 + i * s + i] = 0.5 * zs + acc_zi
                st[b, s + i] = abs(zs) + acc_abs
                wt = 0.5 * abs(zs) + acc_w
                st[b, 2 * s + i] = wt if wt > 0.0 else 1.0
                st[b, 3 * s + i] = 0.0
            st[b, 4 * s] = 0.0
            if variant != 0:
                _sonine(variant, s, data, e, y, st, b, kz, ks, mats, vecs, gj)

        @_inline
        def _sonine(variant, s, data, e, y, st, b, kz, ks, mats, vecs, gj):
            """The Sonine part of _rates (rates.SonineRates.__call__): a2 from Eq. 3.21 or
            3.24, zeta_i* of Eq. 3.17 and the total Jacobian; st[b] holds the Maxwellian
            state on entry."""
            npair = s * (s - 1)
            ow, osv, jac0 = 3 * s, 3 * s + 4 * npair, 4 * s + 1
            m, m_inv, g_y, z1 = mats[0], mats[1], mats[2], mats[3]
            bb, zeta0, zs, rs, ss, sp, z1s, z1p, a2 = (vecs[0], vecs[1], vecs[2], vecs[3],
                                                       vecs[4], vecs[5], vecs[6], vecs[7],
                                                       vecs[8])
            half = vecs[10]
            for i in range(s):
                zs[i] = data[e, 2 * s + i] * half[i]
                rs[i] = data[e, osv + i]
                ss[i] = data[e, osv + s + i] * half[i]
                sp[i] = data[e, osv + 2 * s + i] * half[i]
                z1s[i] = data[e, osv + 3 * s + i] * half[i]
                z1p[i] = data[e, osv + 4 * s + i] * half[i]
            # b = -(zeta0 + Lt0); Eq. 3.21: M = N + diag(zeta0); Eq. 3.24: M = N - diag(Lt0)
            for i in range(s):
                acc_b, acc_n = 0.0, 0.0
                for p in range(i * (s - 1), (i + 1) * (s - 1)):
                    wp = data[e, ow + p]
                    acc_b += wp * kz[p, 0] * ks[p, 0]
                    acc_n += wp * ks[p, 3]
                    m[i, _partner(i, p, s)] = wp * ks[p, 6]
                zeta0[i] = st[b, i]
                bb[i] = -(zs[i] * rs[i] + acc_b)
                extra = zeta0[i] if variant == 1 else zeta0[i] + bb[i]
                m[i, i] = (ss[i] + sp[i]) + acc_n + extra
            _inverse(m, m_inv, s, gj)
            a_norm = 0.0
            for i in range(s):
                acc = 0.0
                for k in range(s):
                    acc += m_inv[i, k] * bb[k]
                a2[i] = acc
                a_norm = max(a_norm, abs(acc))
            # G_i = (M a2 - b)_i = sum_j w_ij g_ij at fixed a2,
            #   g = a_i S + a_j P + a_i z + c z r,  c = 1 (Eq. 3.21) or 1 - a_i (Eq. 3.24)
            for i in range(s):
                c_i = 1.0 if variant == 1 else 1.0 - a2[i]
                g_self = a2[i] * (ss[i] + sp[i] + zs[i]) + c_i * zs[i] * rs[i]
                acc_g, acc_z1, acc_h = 0.0, 0.0, 0.0
                for p in range(i * (s - 1), (i + 1) * (s - 1)):
                    j, wp = _partner(i, p, s), data[e, ow + p]
                    z, zi, zj = kz[p, 0], kz[p, 1], kz[p, 2]
                    r, ri, rj = ks[p, 0], ks[p, 1], ks[p, 2]
                    acc_g += wp * (a2[i] * ks[p, 4] + a2[j] * ks[p, 7] + a2[i] * zi
                                   + c_i * (zi * r + z * ri))
                    g_y[i, j] = wp * (a2[i] * ks[p, 5] + a2[j] * ks[p, 8] + a2[i] * zj
                                      + c_i * (zj * r + z * rj))
                    acc_z1 += wp * ks[p, 9]
                    z1[i, j] = wp * ks[p, 12]
                    acc_h += wp * (zi + a2[i] * ks[p, 10] + a2[j] * ks[p, 13])
                    st[b, jac0 + i * s + j] = wp * (zj + a2[i] * ks[p, 11] + a2[j] * ks[p, 14])
                g_y[i, i] = 0.5 * g_self + acc_g
                z1[i, i] = (z1s[i] + z1p[i]) + acc_z1
                st[b, jac0 + i * s + i] = 0.5 * (zs[i] + a2[i] * (z1s[i] + z1p[i])) + acc_h
            # jac += z1 @ da2, da2 = -m_inv @ g_y
            for i in range(s):
                for k in range(s):
                    acc = 0.0
                    for r in range(s):
                        da2 = 0.0
                        for t in range(s):
                            da2 -= m_inv[r, t] * g_y[t, k]
                        acc += z1[i, r] * da2
                    st[b, jac0 + i * s + k] += acc
            res = 0.0
            for i in range(s):
                t_self = abs(zs[i]) + a_norm * (abs(z1s[i]) + abs(z1p[i]))
                acc_t = 0.0
                for p in range(i * (s - 1), (i + 1) * (s - 1)):
                    wp = data[e, ow + p]
                    acc_t += abs(wp * kz[p, 0]) + a_norm * (abs(wp * ks[p, 9])
                                                            + abs(wp * ks[p, 12]))
                st[b, s + i] = t_self + acc_t
                mag, lin, z1a = 0.0, 0.0, 0.0
                for k in range(s):
                    mag += abs(m[i, k])
                    lin += m[i, k] * a2[k]
                    z1a += z1[i, k] * a2[k]
                mag = mag * a_norm + abs(bb[i])
                lin = abs(lin - bb[i])
                st[b, i] = zeta0[i] + z1a
                st[b, 3 * s + i] = a2[i]
                if mag > 0.0:
                    res = max(res, lin / mag)
            st[b, 4 * s] = res

        @_inline
        def _relative_residual(s, data, e, y, st, b):
            """newton.relative_residual of mixture e at y, state st[b]."""
            jac0 = 4 * s + 1
            num, den = 0.0, 0.0
            for k in range(s):
                g = data[e, k] * math.exp(y[k])
                num += g * st[b, k]
                den += g
            mean = num / den
            worst = 0.0
            for i in range(s):
                scale = st[b, s + i] + abs(mean)
                for k in range(s):
                    scale += abs(st[b, jac0 + i * s + k]) * abs(y[k])
                dev = abs(st[b, i] - mean)
                if scale > 0.0:
                    rel = dev / scale
                else:
                    rel = 0.0 if dev == 0.0 else math.inf
                worst = max(worst, rel)
            return max(worst, st[b, 4 * s])

        @_inline
        def _newton(variant, d, s, data, e, y, stop_tol, max_iterations, st, kz, ks, mats,
                    vecs, gj, red, step, trial_y):
            """newton.solve for mixture e from y (updated in place), in the two state
            buffers st; returns (status, iterations, buffer of the final state).
            stop_tol > 0: stop early at a relative step stop_tol (warm starts).

            One loop evaluates the rates at trial_y, first at the start point, then at the
            line-search trials (newton._line_search); after each accepted point it takes the
            Newton step of newton.solve. (One call site of _rates, which is inlined; _newton is
            inlined too: a call of a compiled function increfs and decrefs every array
            argument, ~0.3 us per mixture here.)"""
            jac0 = 4 * s + 1
            red_inv = mats[4]
            for i in range(s):
                trial_y[i] = y[i]
            cur, new, searching, halvings, damped, iteration = 0, 0, False, 0, 0, 0
            previous, size, t, full, merit0 = math.inf, 0.0, 1.0, 1.0, 0.0
            while True:
                _rates(variant, d, s, data, e, trial_y, st, new, kz, ks, mats, vecs, gj)
                if searching:
                    merit, a2_sum = 0.0, 0.0
                    for i in range(s - 1):
                        f = (st[new, i] - st[new, s - 1]) / st[cur, 2 * s + i]
                        merit += f * f
                    for i in range(s):
                        a2_sum += st[new, 3 * s + i]
                    ok = (math.isfinite(merit) and math.isfinite(a2_sum)
                          and merit <= (1.0 - 2.0 * _ARMIJO * t) * merit0)
                    if not ok:
                        ok = _relative_residual(s, data, e, trial_y, st, new) <= _RESIDUAL_TOL
                    if not ok:
                        halvings += 1
                        if halvings == _MAX_HALVINGS:
                            return _LINE_SEARCH, iteration + 1, cur
                        t *= 0.5
                        for i in range(s - 1):
                            trial_y[i] = y[i] + t * step[i]
                        continue
                    for i in range(s):
                        y[i] = trial_y[i]
                    previous = size
                    damped = damped + 1 if t / full < _DAMPED else 0
                    iteration += 1
                    if damped >= _MAX_DAMPED:
                        return _NO_PROGRESS, iteration, new
                cur = new
                size, y_size, finite = 0.0, 0.0, True
                if s > 1:
                    for i in range(s - 1):
                        for k in range(s - 1):
                            red[i, k] = st[cur, jac0 + i * s + k] - st[cur, jac0 + (s - 1) * s + k]
                    _inverse(red, red_inv, s - 1, gj)
                    for i in range(s - 1):
                        acc = 0.0
                        for k in range(s - 1):
                            acc += red_inv[i, k] * (st[cur, k] - st[cur, s - 1])
                        step[i] = -acc
                        finite = finite and math.isfinite(acc)
                        size = max(size, abs(acc))
                for i in range(s):
                    y_size = max(y_size, abs(y[i]))
                if not finite:
                    return _NON_FINITE, iteration, cur
                done = size <= _STEP_RTOL * y_size
                if not done and size > 0.5 * previous:
                    done = _relative_residual(s, data, e, y, st, cur) <= _RESIDUAL_TOL
                if not done and stop_tol > 0.0:
                    done = size <= stop_tol * (1.0 + y_size)
                if done:
                    return _CONVERGED, iteration, cur
                if iteration == max_iterations:
                    return _MAX_ITERATIONS, iteration, cur
                merit0 = 0.0
                for i in range(s - 1):
                    f = (st[cur, i] - st[cur, s - 1]) / st[cur, 2 * s + i]
                    merit0 += f * f
                t = min(1.0, _STEP_MAX / size) if size > 0.0 else 1.0
                full, halvings, searching, new = t, 0, True, 1 - cur
                for i in range(s - 1):
                    trial_y[i] = y[i] + t * step[i]

        @_inline
        def _solve_range(lo, hi, variant, d, s, data, max_iterations, warm_start_tol, y_out,
                         state_out, status_out, iterations_out, residual_out):
            """Solve mixtures lo..hi-1 (rows of data); y_out (n, s), state_out (n, L) in the
            layout of a state buffer, status, iterations and relative residual (n).

            Inlined into one compiled function per variant (_SOLVERS), so that variant is a
            constant there and the Maxwellian solver carries no Sonine code."""
            npair = s * (s - 1)
            kz = np.empty((max(npair, 1), 3))
            ks = np.empty((max(npair, 1), 15))
            mats = np.empty((5, s, s))
            vecs = np.empty((11, s))
            gj = np.empty((s, 2 * s))
            red = np.empty((s, s))
            step = np.zeros(s)
            y = np.empty(s)
            trial_y = np.empty(s)
            st = np.empty((2, state_out.shape[1]))
            for e in range(lo, hi):
                for i in range(s):
                    y[i] = 0.0
                if variant != 0:
                    _newton(0, d, s, data, e, y, warm_start_tol, max_iterations, st, kz, ks,
                            mats, vecs, gj, red, step, trial_y)
                    for i in range(s):
                        if not math.isfinite(y[i]):
                            for k in range(s):
                                y[k] = 0.0
                            break
                status, iterations, cur = _newton(variant, d, s, data, e, y, 0.0,
                                                  max_iterations, st, kz, ks, mats, vecs, gj,
                                                  red, step, trial_y)
                status_out[e] = status
                iterations_out[e] = iterations
                residual_out[e] = _relative_residual(s, data, e, y, st, cur)
                for i in range(s):
                    y_out[e, i] = y[i]
                for k in range(state_out.shape[1]):
                    state_out[e, k] = st[cur, k]
        @_jit
        def _solve_maxwellian(lo, hi, d, s, data, max_iterations, warm_start_tol, y_out,
                              state_out, status_out, iterations_out, residual_out):
            _solve_range(lo, hi, 0, d, s, data, max_iterations, warm_start_tol, y_out,
                         state_out, status_out, iterations_out, residual_out)

        @_jit
        def _solve_sonine_3_21(lo, hi, d, s, data, max_iterations, warm_start_tol, y_out,
                               state_out, status_out, iterations_out, residual_out):
            _solve_range(lo, hi, 1, d, s, data, max_iterations, warm_start_tol, y_out,
                         state_out, status_out, iterations_out, residual_out)

        @_jit
        def _solve_sonine_3_24(lo, hi, d, s, data, max_iterations, warm_start_tol, y_out,
                               state_out, status_out, iterations_out, residual_out):
            _solve_range(lo, hi, 2, d, s, data, max_iterations, warm_start_tol, y_out,
                         state_out, status_out, iterations_out, residual_out)

        _SOLVERS = (_solve_maxwellian, _solve_sonine_3_21, _solve_sonine_3_24)
    finally:
        numba.config.CACHE_DIR = _previous_cache_dir
