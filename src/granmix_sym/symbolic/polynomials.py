"""Polynomial weights of the trial distributions, as functions of a velocity Vec.

S2: the Sonine polynomial of the leading Sonine approximation, Eq. 3.14,
    S_2(theta c^2) = (1/2)[theta^2 c^4 - (d+2) theta c^2 + d(d+2)/4].
W:  the energy weight of the Sonine form of D_i, Eq. 7.18, W = theta c^2 - d/2
    (m_i V^2 / (2 T_i) - d/2 in reduced velocity c = V / v_th).
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from granmix_sym.symbolic.symbols import d
from granmix_sym.symbolic.vectors import Scalar, Vec, coefficient, sq


def S2(theta: sp.Expr) -> Callable[[Vec], Scalar]:
    """c -> S_2(theta c^2) of Eq. 3.14."""
    t, dd = coefficient(theta), coefficient(d)

    def weight(c: Vec) -> Scalar:
        x = sq(c) * t
        return (x**2 - x * (dd + 2) + dd * (dd + 2) / 4) / 2

    return weight


def W(theta: sp.Expr) -> Callable[[Vec], Scalar]:
    """c -> W(c) = theta c^2 - d/2 of Eq. 7.18."""
    t, dd = coefficient(theta), coefficient(d)

    def weight(c: Vec) -> Scalar:
        return sq(c) * t - dd / 2

    return weight


def c2(c: Vec) -> Scalar:
    """psi = c^2 (energy moment)."""
    return sq(c)


def c4(c: Vec) -> Scalar:
    """psi = c^4 (fourth moment, Eq. 3.19)."""
    return sq(c) ** 2
