"""Arithmetic expressions of sweep axes, e.g. ``"1 / (1 + r**3)"`` (no ``eval``).

Allowed: numbers, axis names, + - * / ** (and unary -), and the functions of :data:`FUNCTIONS`.
Values are NumPy float64 arrays (one value per sweep point), so expressions are vectorised and
an overflow (``9**9**9``) or an invalid operation (``log(-1)``, ``1/0``) gives a non-finite
value, which :func:`evaluate` refuses with an :class:`ExpressionError` naming the expression.
"""

from __future__ import annotations

import ast
import operator
from collections.abc import Callable, Mapping

import numpy as np

FUNCTIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "sqrt": np.sqrt, "cbrt": np.cbrt, "exp": np.exp, "log": np.log, "log10": np.log10,
}
_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}


class ExpressionError(ValueError):
    """An expression whose value is not a finite number at some sweep point; ``text`` is it."""

    def __init__(self, text: str, message: str) -> None:
        self.text = text
        super().__init__(message)


def names(text: str) -> set[str]:
    """The variable names an expression uses (raises ValueError if it is not allowed)."""
    tree = _parse(text)
    return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and n.id not in FUNCTIONS}


def evaluate(text: str, variables: Mapping[str, np.ndarray]) -> np.ndarray:
    """The value of the expression ``text`` with ``variables`` (name -> array); ExpressionError
    if it is not finite at some point (overflow, division by zero, log of a negative number)."""
    with np.errstate(all="ignore"):
        value = np.asarray(_eval(_parse(text).body, variables), dtype=float)
    if not np.all(np.isfinite(value)):
        full, *columns = np.broadcast_arrays(value, *variables.values())
        first = np.flatnonzero(~np.isfinite(full))[0]
        at = ", ".join(f"{name} = {np.ravel(v)[first]:g}"
                       for name, v in zip(variables, columns, strict=True))
        raise ExpressionError(text, f"expression {text!r} is not a finite number"
                                    f"{' at ' + at if at else ''} (overflow or invalid "
                                    "operation); the allowed values are finite floats, "
                                    "|value| < 1.8e308")
    return value


def _parse(text: str) -> ast.Expression:
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as error:
        raise ValueError(f"cannot parse expression {text!r}: {error.msg}") from None
    for node in ast.walk(tree):
        ok = isinstance(node, ast.Expression | ast.BinOp | ast.UnaryOp | ast.Name | ast.Load
                        | ast.Call | ast.operator | ast.unaryop)
        ok = ok or (isinstance(node, ast.Constant) and _is_number(node.value))
        if isinstance(node, ast.BinOp) and type(node.op) not in _BINARY:
            ok = False
        if isinstance(node, ast.UnaryOp) and not isinstance(node.op, ast.USub | ast.UAdd):
            ok = False
        if isinstance(node, ast.Call) and not (
            isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS
            and len(node.args) == 1 and not node.keywords
        ):
            raise ValueError(f"expression {text!r}: only {', '.join(FUNCTIONS)} of one "
                             "argument may be called")
        if not ok:
            raise ValueError(f"expression {text!r}: only numbers, axis names, + - * / ** and "
                             f"{', '.join(FUNCTIONS)} are allowed")
    return tree


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _eval(node: ast.AST, variables: Mapping[str, np.ndarray]):
    if isinstance(node, ast.Constant):
        try:
            return np.float64(node.value)
        except OverflowError:
            return np.float64(np.inf)
    if isinstance(node, ast.Name):
        if node.id not in variables:
            raise ValueError(f"unknown name {node.id!r} (axis names: {', '.join(variables)})")
        return variables[node.id]
    if isinstance(node, ast.UnaryOp):
        value = _eval(node.operand, variables)
        return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.Call):
        return FUNCTIONS[node.func.id](_eval(node.args[0], variables))
    return _BINARY[type(node.op)](_eval(node.left, variables), _eval(node.right, variables))
