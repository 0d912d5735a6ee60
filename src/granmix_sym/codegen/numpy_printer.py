"""Code printers for the generated kernels: NumPy for array expressions, ``math`` for scalars.

The kernel renderer (render.py) splits every kernel into scalar statements (functions of the
scalar inputs such as the dimension d and of constants only: Gamma functions, powers of pi) and
array statements. :class:`ScalarPrinter` prints the former with the ``math`` module,
:class:`ArrayPrinter` the latter with NumPy (``np``). Both print

* floats with full precision (``repr``), rationals as exact literals (dyadic) or ``p/q``;
* half-integer powers with square roots: ``x**(3/2) -> x*np.sqrt(x)``,
  ``x**(-1/2) -> 1/np.sqrt(x)``; integer powers as ``x**n`` and reciprocals as ``1/x**n``.

Neither printer prints partially: anything without a translation raises.
"""

from __future__ import annotations

import math

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE, precedence
from sympy.printing.pycode import PythonCodePrinter

_SETTINGS = {"strict": True, "fully_qualified_modules": True}


class _KernelPrinting:
    """Number, power and precedence rules shared by both printers (a mixin)."""

    _sqrt: str

    def _print_Float(self, expr: sp.Float) -> str:
        value = float(expr)
        if math.isnan(value):
            return "math.nan"
        if math.isinf(value):
            return "math.inf" if value > 0 else "-math.inf"
        return repr(value)

    def _print_Rational(self, expr: sp.Rational) -> str:
        if _is_dyadic(expr):
            return repr(expr.p / expr.q)
        return f"{expr.p}/{expr.q}"

    def _print_Half(self, expr: sp.Rational) -> str:
        return self._print_Rational(expr)

    def _print_Pow(self, expr: sp.Pow, rational: bool = False) -> str:
        exp = expr.exp
        if not (exp.is_Rational and exp.q in (1, 2)) or exp.is_zero:
            base = self.parenthesize(expr.base, PRECEDENCE["Pow"], strict=False)
            return f"{base}**{self.parenthesize(exp, PRECEDENCE['Pow'], strict=False)}"
        base = self.parenthesize(expr.base, PRECEDENCE["Pow"], strict=False)
        whole = abs(exp.p) // 2 if exp.q == 2 else abs(exp.p)
        factors = []
        if whole == 1:
            factors.append(base)
        elif whole > 1:
            factors.append(f"{base}**{whole}")
        if exp.q == 2:
            factors.append(f"{self._module_format(self._sqrt)}({self._print(expr.base)})")
        numerator = "*".join(factors)
        if exp.is_negative:
            return f"1/{numerator}" if len(factors) == 1 else f"1/({numerator})"
        return numerator

    def _print_Mul(self, expr: sp.Mul) -> str:
        # SymPy gives a negative product the precedence of Add and parenthesizes its
        # denominator against that level; a denominator that prints as a product (a
        # half-integer power, x**(3/2) -> x*np.sqrt(x)) would then escape its parentheses:
        # -a/b**(3/2) -> -a/b*np.sqrt(b). Print the sign, then the positive product.
        if expr.as_coeff_Mul()[0].is_negative:
            positive = -expr
            if isinstance(positive, sp.Mul):
                return "-" + super()._print_Mul(positive)
            return "-" + self.parenthesize(positive, PRECEDENCE["Mul"], strict=True)
        return super()._print_Mul(expr)

    def parenthesize(self, item: sp.Basic, level: float, strict: bool = False) -> str:
        """Like SymPy's, but knows that a power may print as a product or a quotient."""
        prec = self._text_precedence(item)
        if prec < level or (not strict and prec <= level):
            return f"({self._print(item)})"
        return self._print(item)

    @staticmethod
    def _text_precedence(expr: sp.Basic) -> int:
        """Precedence of the text this printer emits for ``expr``."""
        return _precedence(expr)


def _is_dyadic(expr: sp.Rational) -> bool:
    """Whether the rational is exactly representable as a float literal."""
    return expr.q & (expr.q - 1) == 0 and abs(expr.p) < 2**53


def _precedence(expr: sp.Basic) -> int:
    """Precedence of the text the kernel printers emit for ``expr``."""
    if isinstance(expr, sp.Rational) and not expr.is_Integer and _is_dyadic(expr):
        return PRECEDENCE["Add"] if expr.is_negative else PRECEDENCE["Atom"]
    if not isinstance(expr, sp.Pow):
        return precedence(expr)
    exp = expr.exp
    if not exp.is_Rational or exp.q not in (1, 2):
        return PRECEDENCE["Pow"]
    if exp.is_negative or (exp.q == 2 and abs(exp.p) > 1):
        return PRECEDENCE["Mul"]
    return PRECEDENCE["Pow"] if exp.q == 1 else PRECEDENCE["Atom"]


class ScalarPrinter(_KernelPrinting, PythonCodePrinter):
    """Prints scalar (Python float) expressions with the ``math`` module."""

    _sqrt = "math.sqrt"

    def __init__(self) -> None:
        super().__init__(dict(_SETTINGS))


class ArrayPrinter(_KernelPrinting, NumPyPrinter):
    """Prints array expressions with NumPy imported as ``np``.

    Functions NumPy cannot vectorise (``math.gamma`` and friends) are refused: the renderer
    hoists every sub-expression of scalar inputs out of array expressions first, so reaching
    one means the kernel needs it of an array argument, which is not supported.
    """

    _sqrt = "numpy.sqrt"

    def __init__(self) -> None:
        super().__init__(dict(_SETTINGS))

    def _module_format(self, fqn: str, register: bool = True) -> str:
        if fqn.startswith("numpy."):
            fqn = "np." + fqn.removeprefix("numpy.")
        return super()._module_format(fqn, register)

    def _print_unvectorised(self, expr: sp.Function) -> str:
        raise NotImplementedError(
            f"{expr.func.__name__} of an array argument has no NumPy equivalent: {expr}"
        )


for _name in sorted(set(PythonCodePrinter._kf) - set(NumPyPrinter._kf)):
    setattr(ArrayPrinter, f"_print_{_name}", ArrayPrinter._print_unvectorised)
