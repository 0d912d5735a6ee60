"""LaTeX in the review's notation, and line breaking of long results for ``multline``.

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

from granmix_sym.symbolic.symbols import d

LINE_WIDTH = 150
"""Characters of LaTeX source per displayed line (a proxy for the printed width)."""

OPEN_MIN = 40
"""Sum factors of a long product printing longer than this are opened with brackets."""


class PaperLatexPrinter(LatexPrinter):
    """SymPy's LaTeX printer with the notation of the review."""

    def __init__(self) -> None:
        super().__init__({"fold_frac_powers": True})

    def _print_Symbol(self, expr: sp.Symbol, style: str = "plain") -> str:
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
