"""Independent numerical reference for the pair collision integrals (numpy + scipy only).

Everything here is computed straight from the definition, in the reduced units of the review
(c = v / v_th, Eqs. 2.4, 3.13 and 3.14):

    I[F] = int dc1 int dc2 phi_i(c1) phi_j(c2) int dsigma Theta(sigma.g) F(c1, c2, c1', c2', sigma),
    phi_i(c) = (theta_i / pi)^(d/2) exp(-theta_i c^2),     g = c1 - c2,
    c1' = c1 - mu_ji (1 + alpha)(sigma.g) sigma,    c2' = c2 + mu_ij (1 + alpha)(sigma.g) sigma,

with mu_ij = 1 - mu_ji. Nothing is shared with the symbolic engine (no Gamma-function reduction):
the integrals are evaluated by quadrature or by Monte Carlo sampling of the integrand itself.

Quadrature (``method="quadrature"``)
    The change of variables c1 = G + (theta_j / A) g, c2 = G - (theta_i / A) g (Jacobian 1),
    A = theta_i + theta_j, B = theta_i theta_j / A, factorises the Maxwellians,
    theta_i c1^2 + theta_j c2^2 = A G^2 + B g^2. For a fixed sigma, write g = s sigma + g_perp with
    s = sigma.g (> 0 because of Theta) and g_perp orthogonal to sigma, and scale G = x / sqrt(A),
    s = z / sqrt(B), g_perp = y / sqrt(B):

        J(sigma) = int dc1 dc2 phi_i phi_j Theta(sigma.g) F
                 = pi^(-d) int d^d x e^(-x^2) int d^(d-1) y e^(-y^2) int_0^oo dz e^(-z^2) F.

    Gauss-Hermite rules in every component of x and y and an n-point half-range Gauss rule for
    e^(-z^2) on [0, oo) (:func:`half_range_gauss`, built numerically here) make every factor exact
    for polynomials of degree <= 2n - 1 in its variable. The integrands of the theory (polynomials
    in the components of c1, c2, c1', c2', sigma times (sigma.g)^k or |sigma.g|^k, which equal s^k
    on the integration domain) are therefore integrated exactly, up to rounding, once
    2n - 1 >= their degree in each variable; ``n = 8`` covers degree 15.

    Rotation invariance: if F(R c1, R c2, R c1', R c2', R sigma) = F(c1, c2, c1', c2', sigma) for
    all rotations R (any scalar built from dot products, e.g. vector moments contracted as a.b or
    tensor moments as Pi(a):Pi(b)), J(sigma) does not depend on sigma and I = |S^(d-1)| J(e_d).
    This is the default (``rotation_invariant=True``) and is WRONG for F that single out a fixed
    direction (e.g. a component c_x): for those pass ``rotation_invariant=False`` (d = 2, 3), which
    integrates J(sigma) over the sphere with a product rule, each sigma with its own orthonormal
    frame for g_perp; J(sigma) is a polynomial in the components of sigma, so this is exact too.

    Integrals without sigma, ``pair_integral_nosigma``, use g = r g_hat with r = z / sqrt(B) and the
    half-range rule for z^(d-1) e^(-z^2), exact for polynomials in c1, c2 times |g|^p (integer
    p >= 0); g_hat is fixed (rotation-invariant F2) or integrated over the sphere.

Monte Carlo (``method="montecarlo"``, any d >= 2)
    c1 ~ phi_i, c2 ~ phi_j (Gaussians of variance 1 / (2 theta) per component), sigma uniform on
    S^(d-1), reflected into the hemisphere sigma.g > 0 (the reflection preserves the uniform measure
    and maps the other hemisphere onto this one), so that
    int dsigma Theta(sigma.g) F = (|S^(d-1)| / 2) E[F(sigma_reflected)]. Returns the mean and its
    standard error.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import eigh_tridiagonal
from scipy.special import gamma, roots_hermite, roots_legendre

FloatArray = NDArray[np.float64]
PairIntegrand = Callable[[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray], ArrayLike]
NoSigmaIntegrand = Callable[[FloatArray, FloatArray], ArrayLike]
VelocityFunction = Callable[[FloatArray], ArrayLike]

DEFAULT_NODES = 8
"""Nodes per Gauss factor: exact for degree <= 15 in each integration variable."""
DEFAULT_SPHERE_NODES = 8
"""Sphere rule size for ``rotation_invariant=False``: exact for degree <= 15 in sigma."""
DEFAULT_SAMPLES = 2**20
"""Monte Carlo samples."""
CHUNK = 2**17
"""Points evaluated per vectorised call of the integrand."""


class MCResult(NamedTuple):
    """Monte Carlo estimate of an integral and its standard error."""

    mean: float
    stderr: float


def sphere_area(d: int) -> float:
    """|S^(d-1)| = 2 pi^(d/2) / Gamma(d/2), the area of the unit sphere in R^d."""
    return 2.0 * math.pi ** (d / 2) / math.gamma(d / 2)


def collide(
    c1: ArrayLike, c2: ArrayLike, sigma: ArrayLike, mu_ji: float, alpha: float
) -> tuple[FloatArray, FloatArray]:
    """Post-collisional velocities of the direct collision, Eq. 2.4 (last axis = components).

    c1' = c1 - mu_ji (1 + alpha)(sigma.g) sigma and c2' = c2 + mu_ij (1 + alpha)(sigma.g) sigma,
    g = c1 - c2, mu_ij = 1 - mu_ji; the leading axes broadcast.
    """
    c1 = np.asarray(c1, dtype=float)
    c2 = np.asarray(c2, dtype=float)
    sigma = np.asarray(sigma, dtype=float)
    kick = (1.0 + alpha) * np.sum(sigma * (c1 - c2), axis=-1, keepdims=True) * sigma
    return c1 - mu_ji * kick, c2 + (1.0 - mu_ji) * kick


@functools.cache
def half_range_gauss(n: int, m: int) -> tuple[FloatArray, FloatArray]:
    """n-point Gauss rule for int_0^oo x^m e^(-x^2) f(x) dx (exact for deg f <= 2n - 1).

    The recurrence coefficients come from a Lanczos process (with full reorthogonalisation) on a
    positive discretisation of the weight by composite Gauss-Legendre panels, accurate to rounding
    for the polynomials involved; nodes and weights then follow from the Jacobi matrix
    (Golub-Welsch), the weights as Christoffel numbers normalised to the exact mass
    Gamma((m+1)/2) / 2.
    """
    if n < 1 or m < 0:
        raise ValueError(f"need n >= 1 and m >= 0, got n={n}, m={m}")
    # Lanczos integrands: x^m e^(-x^2) times polynomials of degree <= 2n + 1; x^k e^(-x^2) peaks
    # at sqrt(k/2), and beyond the peak + 9 it is below e^(-81) of its maximum.
    length = math.sqrt((2 * n + m + 1) / 2) + 9.0
    panels = math.ceil(2.0 * length)
    per_panel = n + m + 30  # degree 2n + m + 1 polynomial times a Gaussian on a width-1/2 panel
    t, wt = roots_legendre(per_panel)
    edges = np.linspace(0.0, length, panels + 1)
    half = 0.5 * np.diff(edges)
    x = (0.5 * (edges[:-1] + edges[1:])[:, None] + half[:, None] * t[None, :]).ravel()
    v = (half[:, None] * wt[None, :]).ravel() * x**m * np.exp(-(x**2))
    basis = np.zeros((n, x.size))
    diag = np.zeros(n)
    offdiag = np.zeros(max(n - 1, 0))
    basis[0] = np.sqrt(v) / math.sqrt(v.sum())
    for k in range(n):
        w = x * basis[k]
        diag[k] = basis[k] @ w
        if k == n - 1:
            break
        for _ in range(2):
            w -= basis[: k + 1].T @ (basis[: k + 1] @ w)
        offdiag[k] = np.linalg.norm(w)
        basis[k + 1] = w / offdiag[k]
    nodes = eigh_tridiagonal(diag, offdiag, eigvals_only=True)
    # Christoffel numbers 1 / sum_k p_k(x)^2 from the orthonormal recurrence: relatively accurate
    # even for the tiny weights of the outer nodes (unlike squared eigenvector components).
    p_prev = np.zeros_like(nodes)
    p = np.full_like(nodes, 1.0 / math.sqrt(0.5 * gamma((m + 1) / 2)))
    norm2 = p**2
    for k in range(n - 1):
        back = offdiag[k - 1] * p_prev if k else 0.0
        p_prev, p = p, ((nodes - diag[k]) * p - back) / offdiag[k]
        norm2 += p**2
    weights = 1.0 / norm2
    nodes.flags.writeable = weights.flags.writeable = False  # shared through the cache
    return nodes, weights


def _hermite_grid(n: int, k: int) -> tuple[FloatArray, FloatArray]:
    """Tensor Gauss-Hermite rule for int d^k x e^(-x^2): points (n^k, k), weights (n^k,)."""
    x, w = roots_hermite(n)
    axes = np.meshgrid(*([x] * k), indexing="ij")
    points = np.stack([a.ravel() for a in axes], axis=-1).reshape(-1, k)
    weights = np.ones(points.shape[0])
    for wk in np.meshgrid(*([w] * k), indexing="ij"):
        weights = weights * wk.ravel()
    return points, weights


def sphere_rule(d: int, n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Product rule on S^(d-1), d = 2, 3, exact for polynomials of degree <= 2n - 1.

    Returns points (N, d), weights (N,) summing to |S^(d-1)|, and for each point an orthonormal
    frame of its orthogonal complement, (N, d-1, d). d = 2: trapezoid with 2n angles; d = 3:
    Gauss-Legendre in cos(theta) (n nodes) times trapezoid in phi (2n angles).
    """
    phi = np.pi * np.arange(2 * n) / n
    if d == 2:
        points = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
        frames = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)[:, None, :]
        return points, np.full(2 * n, np.pi / n), frames
    if d == 3:
        u, wu = roots_legendre(n)
        uu, pp = (a.ravel() for a in np.meshgrid(u, phi, indexing="ij"))
        su = np.sqrt(1.0 - uu**2)
        cp, sp = np.cos(pp), np.sin(pp)
        points = np.stack([su * cp, su * sp, uu], axis=-1)
        e_theta = np.stack([uu * cp, uu * sp, -su], axis=-1)
        e_phi = np.stack([-sp, cp, np.zeros_like(pp)], axis=-1)
        weights = np.repeat(wu, 2 * n) * (np.pi / n)
        return points, weights, np.stack([e_theta, e_phi], axis=1)
    raise ValueError(f"sphere quadrature is implemented for d = 2, 3 only, got d={d}")


def _check_args(theta_i: float, theta_j: float, d: int) -> None:
    """Reject non-positive theta and d < 2."""
    if not (theta_i > 0 and theta_j > 0):
        raise ValueError(f"theta_i, theta_j must be positive, got {theta_i}, {theta_j}")
    if d < 2:
        raise ValueError(f"d must be >= 2, got {d}")


def _gaussian_pair_sum(
    evaluate: Callable[[FloatArray, FloatArray], FloatArray],
    theta_i: float,
    theta_j: float,
    d: int,
    n: int,
    rel_points: FloatArray,
    rel_weights: FloatArray,
) -> float:
    """pi^(-d) sum_G sum_rel w_G w_rel evaluate(c1, c2) on the Gauss-Hermite grid in x.

    c1 = G + (theta_j / A) g, c2 = G - (theta_i / A) g, G = x / sqrt(A), g = rel_points / sqrt(B);
    ``evaluate`` maps arrays (k, m, d) to values (k, m). The G grid is processed in chunks.
    """
    a_sum = theta_i + theta_j
    b_red = theta_i * theta_j / a_sum
    x, wx = _hermite_grid(n, d)
    big_g = x / math.sqrt(a_sum)
    g = rel_points / math.sqrt(b_red)
    step = max(1, CHUNK // g.shape[0])
    partial = []
    for start in range(0, big_g.shape[0], step):
        gc = big_g[start : start + step, None, :]
        values = evaluate(gc + (theta_j / a_sum) * g, gc - (theta_i / a_sum) * g)
        partial.append(float(np.einsum("i,j,ij->", wx[start : start + step], rel_weights, values)))
    return math.fsum(partial) / math.pi**d


def _values(result: ArrayLike, shape: tuple[int, ...]) -> FloatArray:
    """An integrand's result as floats of the grid's shape (constants broadcast)."""
    return np.broadcast_to(np.asarray(result, dtype=float), shape)


def _quad_sigma_fixed(
    F: PairIntegrand,
    theta_i: float,
    theta_j: float,
    mu_ji: float,
    alpha: float,
    d: int,
    n: int,
    sigma: FloatArray,
    frame: FloatArray,
) -> float:
    """J(sigma) = int dc1 dc2 phi_i phi_j Theta(sigma.g) F for one unit vector sigma."""
    z, wz = half_range_gauss(n, 0)
    y, wy = _hermite_grid(n, d - 1)
    rel = (z[:, None, None] * sigma + (y @ frame)[None, :, :]).reshape(-1, d)
    rel_w = np.outer(wz, wy).ravel()

    def evaluate(c1: FloatArray, c2: FloatArray) -> FloatArray:
        sig = np.broadcast_to(sigma, c1.shape).copy()
        c1p, c2p = collide(c1, c2, sig, mu_ji, alpha)
        return _values(F(c1, c2, c1p, c2p, sig), c1.shape[:-1])

    return _gaussian_pair_sum(evaluate, theta_i, theta_j, d, n, rel, rel_w)


def _mc_mean(
    sample: Callable[[np.random.Generator, int], FloatArray], n: int, seed: int | None
) -> MCResult:
    """Mean and standard error of ``sample(rng, k)`` over n draws, combined chunk by chunk."""
    if n < 2:
        raise ValueError(f"need at least 2 samples, got {n}")
    rng = np.random.default_rng(seed)
    count, mean, m2 = 0, 0.0, 0.0
    for start in range(0, n, CHUNK):
        vals = sample(rng, min(CHUNK, n - start))
        k, chunk_mean = vals.size, float(vals.mean())
        delta = chunk_mean - mean
        total = count + k
        mean += delta * k / total
        m2 += float(np.sum((vals - chunk_mean) ** 2)) + delta**2 * count * k / total
        count = total
    return MCResult(mean, math.sqrt(m2 / (count - 1) / count))


def pair_integral(
    F: PairIntegrand,
    theta_i: float,
    theta_j: float,
    mu_ji: float,
    alpha: float,
    d: int,
    method: str = "quadrature",
    n: int | None = None,
    seed: int | None = 0,
    rotation_invariant: bool = True,
    n_sphere: int = DEFAULT_SPHERE_NODES,
) -> float | MCResult:
    """I[F] = int dc1 dc2 phi_i(c1) phi_j(c2) int dsigma Theta(sigma.g) F(c1, c2, c1', c2', sigma).

    F is a vectorised callable of arrays (..., d) returning values (...) (or anything that
    broadcasts to them); it must include any (sigma.g) factor itself.

    method="quadrature": returns a float. ``n`` (default 8) nodes per Gauss factor, exact for
    integrands of degree <= 2n - 1 in each of the 2d variables (see the module docstring); the
    cost is n^(2d) evaluations of F. With ``rotation_invariant=True`` (default) F must be invariant
    under simultaneous rotations of all its arguments; otherwise pass False (d = 2, 3 only,
    ``n_sphere`` sets the sphere rule, cost multiplied by 2 n_sphere^(d-1)).

    method="montecarlo": returns ``MCResult(mean, stderr)`` from ``n`` samples (default 2^20)
    drawn with ``numpy.random.default_rng(seed)``; valid for any F and any d >= 2.
    """
    _check_args(theta_i, theta_j, d)
    if method == "quadrature":
        nodes = DEFAULT_NODES if n is None else n
        if rotation_invariant:
            e_d = np.eye(d)[-1]
            j = _quad_sigma_fixed(F, theta_i, theta_j, mu_ji, alpha, d, nodes, e_d, np.eye(d)[:-1])
            return sphere_area(d) * j
        points, weights, frames = sphere_rule(d, n_sphere)
        parts = [
            w * _quad_sigma_fixed(F, theta_i, theta_j, mu_ji, alpha, d, nodes, s, e)
            for s, w, e in zip(points, weights, frames, strict=True)
        ]
        return math.fsum(parts)
    if method == "montecarlo":

        def sample(rng: np.random.Generator, k: int) -> FloatArray:
            c1 = rng.standard_normal((k, d)) / math.sqrt(2.0 * theta_i)
            c2 = rng.standard_normal((k, d)) / math.sqrt(2.0 * theta_j)
            sigma = rng.standard_normal((k, d))
            sigma /= np.linalg.norm(sigma, axis=-1, keepdims=True)
            sigma *= np.where(np.sum(sigma * (c1 - c2), axis=-1, keepdims=True) < 0, -1.0, 1.0)
            c1p, c2p = collide(c1, c2, sigma, mu_ji, alpha)
            return _values(F(c1, c2, c1p, c2p, sigma), (k,))

        res = _mc_mean(sample, DEFAULT_SAMPLES if n is None else n, seed)
        half_area = 0.5 * sphere_area(d)
        return MCResult(half_area * res.mean, half_area * res.stderr)
    raise ValueError(f"unknown method {method!r}")


def pair_integral_nosigma(
    F2: NoSigmaIntegrand,
    theta_i: float,
    theta_j: float,
    d: int,
    method: str = "quadrature",
    n: int | None = None,
    seed: int | None = 0,
    rotation_invariant: bool = True,
    n_sphere: int = DEFAULT_SPHERE_NODES,
) -> float | MCResult:
    """int dc1 dc2 phi_i(c1) phi_j(c2) F2(c1, c2), e.g. F2 = |g|^3 P(c1).

    Same conventions as :func:`pair_integral`. The quadrature writes g = r g_hat and is exact for
    polynomials in the components of c1, c2 times |g|^p (integer p >= 0) of degree <= 2n - 1 in
    each variable (r counting with its full power); ``rotation_invariant=True`` fixes g_hat = e_d,
    False integrates g_hat over the sphere (d = 2, 3).
    """
    _check_args(theta_i, theta_j, d)
    if method == "quadrature":
        nodes = DEFAULT_NODES if n is None else n
        z, wz = half_range_gauss(nodes, d - 1)

        def evaluate(c1: FloatArray, c2: FloatArray) -> FloatArray:
            return _values(F2(c1, c2), c1.shape[:-1])

        def along(g_hat: FloatArray) -> float:
            rel = z[:, None] * g_hat
            return _gaussian_pair_sum(evaluate, theta_i, theta_j, d, nodes, rel, wz)

        if rotation_invariant:
            return sphere_area(d) * along(np.eye(d)[-1])
        points, weights, _ = sphere_rule(d, n_sphere)
        return math.fsum(w * along(p) for p, w in zip(points, weights, strict=True))
    if method == "montecarlo":

        def sample(rng: np.random.Generator, k: int) -> FloatArray:
            c1 = rng.standard_normal((k, d)) / math.sqrt(2.0 * theta_i)
            c2 = rng.standard_normal((k, d)) / math.sqrt(2.0 * theta_j)
            return _values(F2(c1, c2), (k,))

        return _mc_mean(sample, DEFAULT_SAMPLES if n is None else n, seed)
    raise ValueError(f"unknown method {method!r}")


def weak_form(
    psi: VelocityFunction,
    P_i: VelocityFunction,
    P_j: VelocityFunction,
    theta_i: float,
    theta_j: float,
    mu_ji: float,
    alpha: float,
    d: int,
    **kw: Any,
) -> float | MCResult:
    """I_ij[psi; P_i, P_j] of the review's weak form (collision-integrals design note).

    int dc1 dc2 phi_i(c1) P_i(c1) phi_j(c2) P_j(c2) int dsigma Theta(sigma.g)(sigma.g)
    [psi(c1') - psi(c1)], with psi, P_i, P_j callables of c (..., d) -> (...). Keyword arguments
    go to :func:`pair_integral` (method, n, seed, rotation_invariant, n_sphere); with the default
    quadrature the product P_i(c1) P_j(c2) psi(c1') must be rotation invariant (all scalar
    functions of |c| are), otherwise pass ``rotation_invariant=False``.
    """

    def F(
        c1: FloatArray, c2: FloatArray, c1p: FloatArray, c2p: FloatArray, sigma: FloatArray
    ) -> FloatArray:
        sg = np.sum(sigma * (c1 - c2), axis=-1)
        p_i = np.asarray(P_i(c1), dtype=float)
        p_j = np.asarray(P_j(c2), dtype=float)
        dpsi = np.asarray(psi(c1p), dtype=float) - np.asarray(psi(c1), dtype=float)
        return sg * p_i * p_j * dpsi

    return pair_integral(F, theta_i, theta_j, mu_ji, alpha, d, **kw)


def sonine_S2(theta: float, d: int) -> Callable[[ArrayLike], FloatArray]:
    """c -> (1/2)[theta^2 c^4 - (d + 2) theta c^2 + d(d + 2)/4], the Sonine polynomial of Eq. 3.14.

    It is orthogonal to 1 and c^2 under phi_i and <S2^2> = d(d + 2)/8.
    """

    def s2(c: ArrayLike) -> FloatArray:
        x = theta * np.sum(np.asarray(c, dtype=float) ** 2, axis=-1)
        return 0.5 * (x**2 - (d + 2) * x + d * (d + 2) / 4)

    return s2


def W(theta: float, d: int) -> Callable[[ArrayLike], FloatArray]:
    """c -> theta c^2 - d/2, the polynomial W_i of Eq. 7.18 in reduced units."""

    def w(c: ArrayLike) -> FloatArray:
        return theta * np.sum(np.asarray(c, dtype=float) ** 2, axis=-1) - d / 2

    return w
