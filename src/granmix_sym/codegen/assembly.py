"""Emitting the species assembly of a derivation: its ``SpeciesSum`` list as NumPy code.

A derivation declares how its pair kernels f_ij combine into per-species quantities
(symbolic/store.py, :class:`~granmix_sym.symbolic.store.SpeciesSum`) and which of them the
solvers differentiate. This module turns that declaration into the body of the generated
module's ``assemble(table, k, a=None)``: vectorised over (..., s, s) on a
:class:`granmix_sym.pairs.PairTable`, with the ln-gamma Jacobians by the chain rule
d theta_l / d ln gamma_l = -theta_l (Eq. 3.15). The species sums themselves use the runtime's
``rowsum``/``colsum``/``diag`` (granmix_sym.assembly), which fix the order of the additions.
"""

from __future__ import annotations

import sympy as sp

from granmix_sym.symbolic.store import Derivation, SpeciesSum

_PAIR = {
    "x_i": "table.x[..., :, None]",
    "x_j": "table.x[..., None, :]",
    "gamma_i": "table.gamma[..., :, None]",
    "gamma_j": "table.gamma[..., None, :]",
}
_OUTER = {"x": "table.x", "gamma": "table.gamma"}


def _weight(tokens: tuple[str, ...]) -> str:
    return " * ".join(_PAIR.get(t, f"table.{t}") for t in tokens)


def _prefactor(tokens: tuple[str, ...], vector: bool) -> str:
    density = "table.density[..., None]" if vector else "table.density"
    return "".join(f"{_OUTER.get(t, density)} * " for t in tokens)


def _kernel(name: str) -> str:
    return f'k["{name}"]'


def _dy(w: str, f: str, times_u: str) -> str:
    """d/d ln gamma_l of sum_j W_ij f_ij u_j at fixed u (u_j = a_j for times_u " * a_j"):
    -delta_il theta_i sum_j W_ij df/dtheta_i u_j - W_il df/dtheta_j theta_l u_l."""
    theta_u = "(table.theta * a)" if times_u else "table.theta"
    return (f'diag(-table.theta * rowsum({w} * {_kernel(f + "__dtheta_i")}{times_u})) '
            f'- {w} * {_kernel(f + "__dtheta_j")} * {theta_u}[..., None, :]')


def _lines(total: SpeciesSum) -> list[str]:
    """Statements computing out[total.name] (and its Jacobian) in ``assemble``."""
    w = _weight(total.weight)
    v = _weight(total.partner_weight or total.weight)
    f = total.terms[0]
    name, form = total.name, total.form
    if form == "vector":
        out = [f'out["{name}"] = {_prefactor(total.prefactor, True)}rowsum({w} * {_kernel(f)})']
        if total.jacobian:
            out += ["if jacobian:",
                    f'    out["{name}__dy"] = {_dy(w, f, "")}',
                    "if dw is not None:",
                    f'    out["{name}__dw"] = partner_sum(dw * {_kernel(f)}[..., None])']
        return out
    if form == "total":
        return [f'out["{name}"] = {_prefactor(total.prefactor, False)}'
                f'rowsum(rowsum({w} * {_kernel(f)}))']
    if form == "pair":
        return [f'out["{name}"] = {w} * {_kernel(f)}']
    g = total.terms[1]
    if form == "linear":
        wt, vt = total.weight, total.partner_weight or total.weight
        common = tuple(x for x in wt if x in vt)
        own_w = "".join(f"{_weight((x,))} * " for x in wt if x not in common)
        own_v = "".join(f"{_weight((x,))} * " for x in vt if x not in common)
        return [f'if u is not None and "{name}" in u:',
                f'    u_i, u_j = u["{name}"][..., :, None], u["{name}"][..., None, :]',
                f'    out["{name}"] = {_prefactor(total.prefactor, False)}rowsum(rowsum('
                f'{_weight(common)} * ({own_w}{_kernel(f)} * u_i + {own_v}{_kernel(g)} * u_j)))']
    out = [f'out["{name}"] = diag(rowsum({w} * {_kernel(f)})) + {v} * {_kernel(g)}']
    if total.jacobian:
        out += [
            "if jacobian and a is not None:",
            "    a_i, a_j = a[..., :, None], a[..., None, :]",
            f'    out["{name}__a"] = a * rowsum({w} * {_kernel(f)}) '
            f'+ rowsum({v} * {_kernel(g)} * a_j)',
            f'    out["{name}__dy_a"] = a_i * ({_dy(w, f, "")}) + ({_dy(v, g, " * a_j")})',
            "    if dw is not None:",
            f'        out["{name}__dw_a"] = a[..., None] * partner_sum(dw * {_kernel(f)}'
            f'[..., None]) + partner_sum(dw * ({_kernel(g)} * a_j)[..., None])',
        ]
    return out


_SHAPES = {"vector": "(..., s)", "matrix": "(..., s, s)", "total": "(...)",
           "linear": "(...)", "pair": "(..., s, s)"}


def _doc(total: SpeciesSum) -> list[str]:
    eq = f" (Eq. {total.equation})" if total.equation else ""
    given = " (given u[name])" if total.form == "linear" else ""
    lines = [f"{total.name} {_SHAPES[total.form]}: {total.doc}{eq}{given}"]
    if total.jacobian:
        suffix = "" if total.form == "vector" else "_a"
        what = "d/d ln gamma_l" if total.form == "vector" else "d (M a)_i / d ln gamma_l"
        if total.form == "matrix":
            lines.append(f"{total.name}__a (..., s): (M a)_i (with jacobian=True)")
        lines.append(f"{total.name}__dy{suffix} (..., s, s): {what} at fixed weights "
                     "(with jacobian=True)")
        lines.append(f"{total.name}__dw{suffix} (..., s, k): its derivative along the weight "
                     "directions dw (given dw)")
    return lines


def assemble_context(derivation: Derivation) -> dict | None:
    """Template variables of the ``assemble`` function (None when nothing is declared)."""
    if not derivation.sums:
        return None
    statements = []
    for total in derivation.sums:
        statements.append(f'if only is None or "{total.name}" in only:')
        statements += [f"    {line}" for line in _lines(total)]
    text = "\n".join(statements)
    helpers = [h for h in ("diag", "partner_sum", "rowsum") if f"{h}(" in text]
    return {
        "statements": statements,
        "docs": [line for total in derivation.sums for line in _doc(total)],
        "helpers": helpers,
        "takes_a": "a_i" in text,
        "takes_jacobian": "jacobian" in text,
        "takes_dw": "dw" in text,
        "takes_u": "u_i" in text,
    }


def degrees(derivation: Derivation) -> dict[str, str]:
    """name -> homogeneity degree (as a Python float literal), each checked symbolically:
    the output scales as lambda^k when every temperature-like input (theta_i, theta_j and the
    HCS solver's eps_ij, which is linear in them) is multiplied by lambda."""
    scale = sp.Symbol("lambda_", positive=True)
    like = {s: scale * s for s in derivation.inputs if str(s).startswith(("theta", "eps"))}
    out = {}
    for name, degree in derivation.degrees.items():
        expr = derivation.output(name).expr
        scaled = expr.subs(like, simultaneous=True)
        if sp.simplify(scaled - scale ** sp.Rational(degree) * expr) != 0:
            raise ValueError(f"{derivation.name}.{name}: not homogeneous of degree {degree}")
        out[name] = repr(float(degree))
    return out
