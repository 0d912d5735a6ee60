"""LaTeX in the review's notation, and line breaking of long results for ``multline``.

:func:`paper_form` rewrites a result in the groupings of the review before it is printed:
``(1 + alpha_ij)`` and ``(theta_i + theta_j)`` become units of their own, the result is
factored (which also cancels rational functions of d, ``(d + 3)/(2 d + 6) -> 1/2``), and the
coefficients of the powers of ``(1 + alpha_ij)`` in its long polynomial factors are factored
in turn. :func:`name_subexpressions` replaces the polynomial factors that stay long by named
symbols ``P_1, P_2, ...`` printed on their own. The printed forms are SymPy expressions whose
``doit()`` (after substituting the named sub-expressions) is the derivation's expression;
tests/test_latex_forms.py checks that, so the factoring can never change the mathematics. The
NumPy kernels are planned from the derivation's expressions as derived (their CSE), never
from these forms.

:class:`PaperLatexPrinter` is SymPy's LaTeX printer with the review's conventions: subscripts
without braces when they are one character (``theta_i -> \\theta_i``, ``mu_ji -> \\mu_{ji}``),
a leading positive constant in sums (``1 + \\alpha_{ij}``) except in sums of the dimension
alone (``d + 2``), folded fractional powers (``\\theta_i^{3/2}``) and factored symbolic
exponents and Gamma arguments (``\\pi^{\\frac{d - 1}{2}}``, ``\\Gamma(\\frac{d + 1}{2})``).

:func:`equation_lines` splits a result at the ``+``/``-`` signs of its sums so that it fits an
amsmath ``multline``; sums that are factors of a product are opened with ``\\Bigl[ ... \\Bigr]``
(which, unlike ``\\left ... \\right``, may span lines).
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.latex import LatexPrinter, translate
from sympy.printing.precedence import PRECEDENCE

from granmix_sym.symbolic.symbols import alpha, d, mu, theta_i, theta_j

LINE_WIDTH = 150
"""Characters of LaTeX source per displayed line (a proxy for the printed width)."""

OPEN_MIN = 40
"""Sum factors of a long product printing longer than this are opened with brackets."""

NAME_MIN = LINE_WIDTH
"""Polynomial factors printing longer than this become named sub-expressions."""



class Grouping(sp.Symbol):
    """A quantity of the review kept as one unit (``1 + alpha_ij``, ``theta_i + theta_j``,
    ``mu_ij = 1 - mu_ji``): a positive symbol that :class:`PaperLatexPrinter` prints as the
    parenthesised sum, or as ``tex`` when given."""

    def __new__(cls, name: str, value: sp.Expr, tex: str = "") -> Grouping:
        obj = super().__new__(cls, name, positive=True)
        obj.value, obj.tex = value, tex
        return obj

    def __getnewargs_ex__(self):
        return ((self.name, self.value, self.tex), {})

    @classmethod
    def class_key(cls):
        """Ordered among the symbols by name (after mu_ji), not as a class of its own."""
        return sp.Symbol.class_key()


_ONE_PLUS_ALPHA = Grouping("one_plus_alpha_ij", 1 + alpha)
_THETA_SUM = Grouping("theta_i_plus_theta_j", theta_i + theta_j)
_MU_IJ = Grouping("mu_ij", 1 - mu, r"\mu_{ij}")
GROUPINGS = {g: g.value for g in (_ONE_PLUS_ALPHA, _THETA_SUM, _MU_IJ)}
"""The review's groupings: symbol -> the expression it stands for."""


def unfold(form: sp.Expr, definitions: list[tuple[sp.Symbol, sp.Expr]] = ()) -> sp.Expr:
    """A printed form as a plain expression: named sub-expressions and groupings substituted."""
    for symbol, value in reversed(list(definitions)):
        form = form.xreplace({symbol: value})
    return form.xreplace(GROUPINGS)


def paper_form(expr: sp.Expr) -> sp.Expr:
    """``expr`` factored in the review's groupings; ``unfold(paper_form(expr)) == expr``.

    Candidates: alpha_ij -> (1 + alpha_ij) - 1 and one of theta_i -> (theta_i + theta_j) -
    theta_j, theta_j -> (theta_i + theta_j) - theta_i or neither, each factored with the
    substituted temperature restored where it stands alone; the one with the fewest
    operations wins (the first on ties). A sum of (1 + alpha_ij) and a number is written
    with alpha_ij, a sum 1 - mu_ji left standing as mu_ij.
    """
    expr = sp.sympify(expr)
    if not expr.free_symbols & {alpha, theta_i, theta_j}:
        return sp.factor(expr)
    base = expr.xreplace({alpha: _ONE_PLUS_ALPHA - 1})
    candidates = [
        _restore(sp.factor(base.xreplace(sub)), sub)
        for sub in ({}, {theta_i: _THETA_SUM - theta_j}, {theta_j: _THETA_SUM - theta_i})
        if not sub or expr.has(*sub)
    ]
    best = _collect_factors(min(candidates, key=sp.count_ops))
    best = best.replace(  # (1 + alpha) - 2 is alpha - 1
        lambda e: e.is_Add and e.free_symbols == {_ONE_PLUS_ALPHA},
        lambda e: e.xreplace({_ONE_PLUS_ALPHA: 1 + alpha}),
    )
    return _restore(best, {_MU_IJ: 1 - mu})


def _restore(expr: sp.Expr, sub: dict[sp.Symbol, sp.Expr]) -> sp.Expr:
    """Replace each sum equal to a value of ``sub`` (or its negative) by its symbol: the
    substituted temperature where ``(theta_i + theta_j) - theta_k`` stands alone, mu_ij for
    ``1 - mu_ji``."""
    for symbol, value in sub.items():
        expr = expr.replace(lambda e, v=value: e.is_Add and e == v, lambda e, s=symbol: s)
        expr = expr.replace(lambda e, v=value: e.is_Add and e == -v, lambda e, s=symbol: -s)
    return expr


def _collect_factors(expr: sp.Expr) -> sp.Expr:
    """Every polynomial factor collected in powers of (1 + alpha), each coefficient factored
    and its sum factors collected in powers of (theta_i + theta_j), coefficients factored;
    each step only where it is not longer."""

    def shorter(new: sp.Expr, old: sp.Expr) -> sp.Expr:
        return new if sp.count_ops(new) <= sp.count_ops(old) else old

    def by_theta_sum(coeff: sp.Expr) -> sp.Expr:
        factors = sp.Mul.make_args(sp.factor(coeff))
        return sp.Mul(*(
            shorter(sp.collect(sp.expand(f), _THETA_SUM, func=sp.factor), f) if f.is_Add else f
            for f in factors
        ))

    def collected(factor: sp.Expr) -> sp.Expr:
        base, exp = factor.as_base_exp()
        if not base.is_Add or not base.has(_ONE_PLUS_ALPHA, _THETA_SUM):
            return factor
        new = sp.collect(sp.expand(base), _ONE_PLUS_ALPHA, func=by_theta_sum)
        return shorter(new, base) ** exp

    if expr.is_Mul:
        return sp.Mul(*(collected(f) for f in expr.args))
    return collected(expr)


def name_subexpressions(
    printer: PaperLatexPrinter, forms: list[sp.Expr], width: int = NAME_MIN
) -> tuple[list[sp.Expr], list[tuple[sp.Symbol, sp.Expr]]]:
    """Replace the polynomial factors of ``forms`` printing longer than ``width`` characters
    by symbols P_1, P_2, ... (equal factors share one name, numbered in order of first use).

    Returns the forms with the names and the (name, factor) definitions. Substituting the
    definitions back gives the forms.
    """
    names: dict[sp.Expr, sp.Symbol] = {}

    def name(factor: sp.Expr) -> sp.Expr:
        base, exp = factor.as_base_exp()
        if not base.is_Add or len(printer.doprint(base)) <= width:
            return factor
        if base not in names:
            names[base] = sp.Symbol(f"P_{len(names) + 1}")
        return names[base] ** exp

    renamed = [
        sp.Mul(*(name(f) for f in form.args)) if form.is_Mul else name(form) for form in forms
    ]
    return renamed, [(symbol, base) for base, symbol in names.items()]


class PaperLatexPrinter(LatexPrinter):
    """SymPy's LaTeX printer with the notation of the review."""

    def __init__(self) -> None:
        super().__init__({"fold_frac_powers": True})

    def _print_Symbol(self, expr: sp.Symbol, style: str = "plain") -> str:
        if isinstance(expr, Grouping):
            return expr.tex or rf"\left({self._print(expr.value)}\right)"
        base, sep, sub = expr.name.partition("_")
        if not sep or not base.isalpha() or not sub.isalnum():
            return super()._print_Symbol(expr, style)
        sub_tex = translate(sub)
        return (
            f"{translate(base)}_{sub_tex}" if len(sub) == 1 else f"{translate(base)}_{{{sub_tex}}}"
        )

    def _as_ordered_terms(self, expr: sp.Basic, order: str | None = None) -> list[sp.Basic]:
        terms = list(super()._as_ordered_terms(expr, order=order))
        leading_number = expr.is_Add and terms[-1].is_Number and terms[-1].is_positive
        if leading_number and expr.free_symbols != {d}:
            terms.insert(0, terms.pop())
        return terms

    def _print_gamma(self, expr: sp.gamma, exp: str | None = None) -> str:
        factored = sp.gamma(sp.factor_terms(expr.args[0]), evaluate=False)
        return super()._print_gamma(factored, exp)

    def _print_Pow(self, expr: sp.Pow) -> str:
        if isinstance(expr.base, Grouping) and expr.exp == sp.S.Half:
            return rf"\sqrt{{{expr.base.tex or self._print(expr.base.value)}}}"
        if expr.exp.is_Number:
            return super()._print_Pow(expr)
        exp = sp.factor_terms(expr.exp)
        if exp == expr.exp:
            return super()._print_Pow(expr)
        base = self.parenthesize(expr.base, PRECEDENCE["Pow"], strict=False)
        return f"{base}^{{{self._print(exp)}}}"


def equation_lines(printer: PaperLatexPrinter, expr: sp.Expr, width: int = LINE_WIDTH) -> list[str]:
    """The LaTeX of ``expr`` as one or more lines of about ``width`` source characters.

    A line break is only placed before a ``+``/``-`` of a sum that is the expression itself or
    an (opened) factor of a product at a breakable level, or before such an opened factor;
    never inside a fraction, root, exponent or function argument.
    """
    whole = printer.doprint(expr)
    if len(whole) <= width:
        return [whole]
    lines: list[str] = []
    current = ""
    for text, breakable in _pieces(printer, expr, width):
        if breakable and current and len(current) + len(text) > width:
            lines.append(current.rstrip())
            current = text.lstrip()
        else:
            current += text
    lines.append(current)
    return lines


def _pieces(printer: PaperLatexPrinter, expr: sp.Expr, width: int) -> list[tuple[str, bool]]:
    """``expr`` as (text, may-break-before) pieces whose concatenation is its LaTeX."""
    if expr.is_Add:
        return _sum_pieces(printer, expr, width)
    if expr.is_Mul:
        return _product_pieces(printer, expr, width)
    return [(printer.doprint(expr), False)]


def _sum_pieces(printer: PaperLatexPrinter, expr: sp.Add, width: int) -> list[tuple[str, bool]]:
    pieces: list[tuple[str, bool]] = []
    for k, term in enumerate(printer._as_ordered_terms(expr)):
        negative = term.could_extract_minus_sign()
        body = _pieces(printer, -term if negative else term, width)
        first, _ = body[0]
        if k == 0:
            body[0] = (("- " if negative else "") + first, False)
        else:
            body[0] = ((" - " if negative else " + ") + first, True)
        pieces += body
    return pieces


def _product_pieces(printer: PaperLatexPrinter, expr: sp.Mul, width: int) -> list[tuple[str, bool]]:
    """A long product: its sum factors (and integer powers of sums) longer than
    :data:`OPEN_MIN` are opened as ``\\Bigl[ ... \\Bigr]`` after the other factors."""
    if len(printer.doprint(expr)) <= width:
        return [(printer.doprint(expr), False)]
    opened, rest = [], []
    for factor in sp.Mul.make_args(expr):
        base, exp = (factor.base, factor.exp) if factor.is_Pow else (factor, sp.S.One)
        if base.is_Add and exp.is_Integer and len(printer.doprint(factor)) > OPEN_MIN:
            opened.append((base, exp))
        else:
            rest.append(factor)
    if not opened:
        return [(printer.doprint(expr), False)]
    prefix = sp.Mul(*rest)
    pieces = [
        ("- " if prefix == -1 else "" if prefix == 1 else printer.doprint(prefix) + " ", False)
    ]
    for base, exp in opened:
        pieces.append((r"\Bigl[", True))
        pieces += _pieces(printer, base, width)
        pieces.append((r"\Bigr]" if exp == 1 else rf"\Bigr]^{{{printer.doprint(exp)}}}", False))
    return pieces
