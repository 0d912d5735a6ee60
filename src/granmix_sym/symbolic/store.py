"""The expression store: what a derivation module hands to the code generators.

Every module in derivations/ defines ``derive() -> Derivation``. A Derivation is a named,
ordered collection of SymPy results over declared input symbols; the NumPy emitter turns it
into one vectorised kernel module (one CSE over all outputs) and the LaTeX emitter into one
.tex file.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp


@dataclass(frozen=True)
class Output:
    """One named result of a derivation.

    name:  Python identifier used as the key of the kernel's result dict.
    expr:  the SymPy expression (only the derivation's input symbols may appear).
    latex: the LaTeX symbol the result is printed under (e.g. r"\\zeta_{ij}^{(0)}").
    doc:   one line: what it is and which equation of the review it belongs to.
    """

    name: str
    expr: sp.Expr
    latex: str
    doc: str


@dataclass(frozen=True)
class Derivation:
    """A derivation: inputs (ordered kernel arguments) and named outputs.

    name:      module name of the generated kernel (generated/<name>.py, latex/<name>.tex).
    title:     human title for headers and the collected LaTeX document.
    equations: equation numbers of the review this derivation reproduces or extends.
    inputs:    ordered SymPy symbols, the kernel's positional arguments. Symbols listed in
               ``scalar_inputs`` (e.g. the dimension d) are Python scalars at run time; all
               others are broadcastable NumPy arrays.
    outputs:   ordered outputs; the kernel returns a dict with these keys, each an array of
               the broadcast shape of the array inputs.
    """

    name: str
    title: str
    equations: tuple[str, ...]
    inputs: tuple[sp.Symbol, ...]
    outputs: tuple[Output, ...]
    doc: str = ""
    scalar_inputs: tuple[sp.Symbol, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        allowed = set(self.inputs)
        names = [o.name for o in self.outputs]
        if len(set(names)) != len(names):
            raise ValueError(f"{self.name}: duplicate output names {names}")
        for out in self.outputs:
            extra = out.expr.free_symbols - allowed
            if extra:
                names = sorted(map(str, extra))
                raise ValueError(f"{self.name}.{out.name}: undeclared symbols {names}")
        if not set(self.scalar_inputs) <= allowed:
            raise ValueError(f"{self.name}: scalar_inputs must be among inputs")

    def output(self, name: str) -> Output:
        """The output called ``name``."""
        for out in self.outputs:
            if out.name == name:
                return out
        raise KeyError(name)
