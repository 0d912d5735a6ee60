"""Kernels specialised to one dimension: a Derivation with d substituted (needs SymPy).

Substituting an integer d folds every Gamma function and power of pi into a constant and turns
powers such as theta^(d/2) into integer and half-integer powers that print as products and
square roots; the kernel is then planned (CSE) and rendered like any other. Substitution runs
with SymPy's automatic distribution of numbers over sums switched off, so the factored,
cancellation-free forms the derivations chose are kept (e.g. the eps_ij form of hcs_maxwell).

Naming: the kernel ``zeta0`` specialised to d = 3 is ``zeta0_d3`` (generated/zeta0_d3.py).
"""

from __future__ import annotations

import sympy as sp
from sympy.core.parameters import distribute

from granmix_sym.symbolic.store import Derivation, Output
from granmix_sym.symbolic.symbols import d as D


def specialised_name(name: str, d: int) -> str:
    """Module name of kernel ``name`` specialised to dimension ``d``."""
    return f"{name}_d{d}"


def has_dimension(derivation: Derivation) -> bool:
    """Whether the dimension d is a scalar input of ``derivation`` (so it can be specialised)."""
    return D in derivation.scalar_inputs


def specialise(derivation: Derivation, d: int) -> Derivation:
    """``derivation`` with the dimension ``d`` (an integer >= 1) substituted; d is no input."""
    if not has_dimension(derivation):
        raise ValueError(f"{derivation.name}: d is not a scalar input, nothing to specialise")
    if isinstance(d, bool) or int(d) != d or d < 1:
        raise ValueError(f"d must be an integer >= 1, got {d!r}")
    d = int(d)
    with distribute(False):
        outputs = tuple(
            Output(out.name, sp.sympify(out.expr).subs(D, d), out.latex, out.doc)
            for out in derivation.outputs
        )
    return Derivation(
        name=specialised_name(derivation.name, d),
        title=f"{derivation.title} (d = {d})",
        equations=derivation.equations,
        inputs=tuple(s for s in derivation.inputs if s != D),
        outputs=outputs,
        doc=derivation.doc,
        scalar_inputs=tuple(s for s in derivation.scalar_inputs if s != D),
    )
