"""Helpers shared by the derivation modules: pair-kernel outputs and their theta-derivatives."""

from __future__ import annotations

import sympy as sp

from granmix_sym.symbolic.store import Output
from granmix_sym.symbolic.symbols import theta_i, theta_j


def with_theta_derivatives(out: Output) -> tuple[Output, Output, Output]:
    """The output and its partial derivatives with respect to theta_i and theta_j.

    The HCS solver needs them for analytic Jacobians (d theta_i / d ln gamma_i = -theta_i).
    """
    base = out.latex
    return (
        out,
        Output(f"{out.name}__dtheta_i", sp.diff(out.expr, theta_i),
               rf"\partial_{{\theta_i}} {base}", f"d/d theta_i of {out.name}"),
        Output(f"{out.name}__dtheta_j", sp.diff(out.expr, theta_j),
               rf"\partial_{{\theta_j}} {base}", f"d/d theta_j of {out.name}"),
    )
