"""The expression store: what a derivation module hands to the code generators.

Every module in derivations/ defines ``derive() -> Derivation``. A Derivation is a named,
ordered collection of SymPy results over declared input symbols; the NumPy emitter turns it
into one vectorised kernel module (one CSE over all outputs) and the LaTeX emitter into one
.tex file.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

SUM_FORMS = ("vector", "matrix", "total", "linear", "pair")
"""How a SpeciesSum combines its pair kernels f_ij with the weights W_ij (see SpeciesSum)."""
PAIR_TOKENS = ("x_i", "x_j", "gamma_i", "gamma_j", "chi", "c", "w", "c_d", "c_d1",
               "gamma_ratio")
"""Factors a weight may multiply: species fields at i or j and the pair fields of the pair
table (granmix_sym.pairs.PairTable)."""
OUTER_TOKENS = ("x", "gamma", "density")
"""Factors a prefactor may multiply: species fields at i (vector forms) and n sigma_bar^d."""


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
class SpeciesSum:
    """How a per-species quantity is assembled from a derivation's pair kernels.

    With W_ij the product of the ``weight`` tokens, P the product of the ``prefactor`` tokens
    and the pair kernels f (terms[0]) and, for "matrix" and "linear", g (terms[1]):

      vector: F_i  = P_i sum_j W_ij f_ij                                  (..., s)
      matrix: M_ij = delta_ij sum_k W_ik f_ik + V_ij g_ij                 (..., s, s)
      total:  F    = P sum_ij W_ij f_ij                                   (...)
      linear: F    = P sum_ij (W_ij f_ij u_i + V_ij g_ij u_j), given a vector u (...)
      pair:   F_ij = W_ij f_ij                                            (..., s, s)

    V_ij is the product of ``partner_weight`` (default: ``weight``). ``jacobian`` also emits
    d/d ln gamma_l at fixed weights: <name>__dy (..., s, s) for "vector", and for "matrix" the
    Jacobian of (M a)_i at fixed a, <name>__dy_a (given a Sonine vector a), and the
    derivatives along directions dw (..., s, s, k) of the weights w_ij, <name>__dw and
    <name>__dw_a. The kernels must then have theta derivatives (<f>__dtheta_i,
    <f>__dtheta_j) and the weight must be w. ``equation`` names the review's equation.
    """

    name: str
    form: str
    terms: tuple[str, ...]
    weight: tuple[str, ...] = ("w",)
    partner_weight: tuple[str, ...] | None = None
    prefactor: tuple[str, ...] = ()
    jacobian: bool = False
    doc: str = ""
    equation: str = ""

    def __post_init__(self) -> None:
        if self.form not in SUM_FORMS:
            raise ValueError(f"{self.name}: form must be one of {SUM_FORMS}, got {self.form!r}")
        arity = 2 if self.form in ("matrix", "linear") else 1
        if len(self.terms) != arity:
            raise ValueError(f"{self.name}: a {self.form} sum takes {arity} pair kernel(s)")
        for token in (*self.weight, *(self.partner_weight or ())):
            if token not in PAIR_TOKENS:
                raise ValueError(f"{self.name}: unknown weight factor {token!r}")
        for token in self.prefactor:
            if token not in OUTER_TOKENS:
                raise ValueError(f"{self.name}: unknown prefactor {token!r}")
        if self.jacobian:
            if self.form not in ("vector", "matrix") or self.prefactor:
                raise ValueError(f"{self.name}: Jacobians are emitted for vector and matrix "
                                 "sums without prefactor")
            if self.weight != ("w",) or self.partner_weight not in (None, ("w",)):
                raise ValueError(f"{self.name}: Jacobians are emitted for sums weighted by w "
                                 "(independent of gamma; its directions dw are given)")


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
    sums:      the species-sum structure: how the pair kernels assemble into per-species
               quantities (:class:`SpeciesSum`); emitted as the module's ``assemble``.
    degrees:   output name -> homogeneity degree in (theta_i, theta_j), checked symbolically
               by the generator and emitted as the module's ``DEGREE``.
    """

    name: str
    title: str
    equations: tuple[str, ...]
    inputs: tuple[sp.Symbol, ...]
    outputs: tuple[Output, ...]
    doc: str = ""
    scalar_inputs: tuple[sp.Symbol, ...] = field(default_factory=tuple)
    sums: tuple[SpeciesSum, ...] = field(default_factory=tuple)
    degrees: dict[str, sp.Rational] = field(default_factory=dict)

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
        declared = set(names)
        for total in self.sums:
            needed = set(total.terms)
            if total.jacobian:
                needed |= {f"{t}__dtheta_{side}" for t in total.terms for side in "ij"}
            if not needed <= declared:
                raise ValueError(f"{self.name}.{total.name}: no output {sorted(needed - declared)}")
        if not set(self.degrees) <= declared:
            raise ValueError(f"{self.name}: degrees of unknown outputs")

    def output(self, name: str) -> Output:
        """The output called ``name``."""
        for out in self.outputs:
            if out.name == name:
                return out
        raise KeyError(name)
