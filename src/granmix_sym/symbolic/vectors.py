"""Velocity vectors of a colliding pair as linear combinations of G, g and sigma.

After the change of variables c1 = G + theta_j/(theta_i+theta_j) g,
c2 = G - theta_i/(theta_i+theta_j) g (collision-integrals.md, step 1), every velocity that
appears in a collision integral (c1, c2 and the post-collision c1', c2' of Eq. 2.4) is a linear
combination of the centre-of-mass velocity G, the relative velocity g and the unit vector sigma.
Scalar integrands are then polynomials in the six dot products of {G, g, sigma}, which are
written in the reduced integration variables

  r = |g|,  G = Gp g_hat + G_perp,  Q = |G_perp|^2,  sigma = u g_hat + sigma_perp,
  w = sigma_perp . G_perp.

All arithmetic happens in a sparse polynomial ring whose coefficients are polynomials in the
pair parameters (theta_i, theta_j, mu_ji, alpha_ij, d) and in three auxiliary inverses
1/theta_i, 1/theta_j, 1/(theta_i + theta_j): exact, free of rational-function gcds, and far
faster than expanding SymPy expression trees. Vector and tensor moments are contracted to
scalars before integration (isotropy; collision-integrals.md step 4).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.polys.rings import PolyElement, ring

from granmix_sym.symbolic.symbols import alpha, d, mu, theta_i, theta_j

# auxiliary inverses: inv_i = 1/theta_i, inv_j = 1/theta_j, inv_A = 1/(theta_i + theta_j)
inv_i, inv_j, inv_A = sp.symbols("inv_i inv_j inv_A", positive=True)
INVERSES = {inv_i: 1 / theta_i, inv_j: 1 / theta_j, inv_A: 1 / (theta_i + theta_j)}
COEFFS = sp.QQ.poly_ring(theta_i, theta_j, inv_i, inv_j, inv_A, mu, alpha, d)
RING, r, Gp, Q, u, w = ring("r,G_p,Q,u,w", COEFFS)

Scalar = PolyElement

_BASIS = ("G", "g", "s")
_DOT = {
    ("G", "G"): Gp**2 + Q,
    ("G", "g"): r * Gp,
    ("G", "s"): u * Gp + w,
    ("g", "g"): r**2,
    ("g", "s"): r * u,
    ("s", "s"): RING.one,
}


def coefficient(expr) -> object:
    """A polynomial SymPy expression in the pair parameters (and inverses) as a coefficient."""
    return COEFFS.from_sympy(sp.sympify(expr))


@dataclass(frozen=True)
class Vec:
    """A vector G_coef * G + g_coef * g + s_coef * sigma.

    Coefficients are elements of RING (so post-collision velocities, whose sigma coefficient
    contains sigma.g = r u, are representable).
    """

    G: Scalar = RING.zero
    g: Scalar = RING.zero
    s: Scalar = RING.zero

    def __add__(self, other: Vec) -> Vec:
        return Vec(self.G + other.G, self.g + other.g, self.s + other.s)

    def __sub__(self, other: Vec) -> Vec:
        return Vec(self.G - other.G, self.g - other.g, self.s - other.s)

    def __neg__(self) -> Vec:
        return Vec(-self.G, -self.g, -self.s)

    def scale(self, k) -> Vec:
        """k * self for k in RING or FIELD."""
        return Vec(self.G * k, self.g * k, self.s * k)


def dot(a: Vec, b: Vec) -> Scalar:
    """Scalar product a . b as a polynomial in (r, Gp, Q, u, w)."""
    total = RING.zero
    for p in _BASIS:
        cp = getattr(a, p)
        if not cp:
            continue
        for q in _BASIS:
            cq = getattr(b, q)
            if cq:
                key = (p, q) if (p, q) in _DOT else (q, p)
                total += _DOT[key] * (cp * cq)
    return total


def sq(a: Vec) -> Scalar:
    """|a|^2."""
    return dot(a, a)


@dataclass(frozen=True)
class Pair:
    """The velocities of an i-j collision in the (G, g, sigma) basis (Eq. 2.4).

    c1, c2: pre-collision velocities of the i and the j particle; c1p, c2p: post-collision;
    g = c1 - c2; sigma_g = sigma . g, the normal relative velocity.
    """

    c1: Vec
    c2: Vec
    c1p: Vec
    c2p: Vec
    g: Vec
    sigma: Vec
    sigma_g: Scalar


def pair() -> Pair:
    """Velocities of a colliding i-j pair, Maxwellian parameters theta_i, theta_j (Eq. 2.4)."""
    m, a = coefficient(mu), coefficient(alpha)
    one = RING.one
    c1 = Vec(G=one, g=one * coefficient(theta_j * inv_A))
    c2 = Vec(G=one, g=one * coefficient(-theta_i * inv_A))
    sigma = Vec(s=one)
    g = Vec(g=one)
    sg = dot(sigma, g)
    kick = sigma.scale(sg * (1 + a))
    return Pair(c1, c2, c1 - kick.scale(m), c2 + kick.scale(1 - m), g, sigma, sg)
