"""The mixture options shared by every `granmix` subcommand (hcs, transport, dsmc).

`add_mixture_arguments(parser)` adds --masses --diameters --fractions --alpha | --alpha-matrix
--phi --dim; `mixture_from_args(args, parser)` builds the Mixture and reports every problem
through ``parser.error`` (exit status 2) with the option's name and its allowed range.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from granmix_sym.chi import PHI_MAX
from granmix_sym.mixture import D_MAX, FRACTION_TOL, Mixture

RANGES = f"""\
allowed ranges: masses and diameters finite and > 0; fractions in [0, 1] summing to 1 within
{FRACTION_TOL:g} (0 is the exact tracer limit); restitution coefficients in [0, 1], the matrix
symmetric; phi in [0, {PHI_MAX[3]:.4f}) for --dim 3 (spheres, chi_ij of Eq. 3.25) and
[0, {PHI_MAX[2]:.4f}) for --dim 2 (disks, Eq. 7.25), phi = 0 for any other dimension; --dim an
integer in [1, {D_MAX}]."""


def add_mixture_arguments(p: argparse.ArgumentParser) -> None:
    """Add the mixture options to ``p``."""
    p.add_argument("--masses", type=float, nargs="+", required=True, metavar="M",
                   help="masses m_i, one per species (s >= 1); finite, > 0, any unit")
    p.add_argument("--diameters", type=float, nargs="+", metavar="SIGMA",
                   help="diameters sigma_i, one per species; finite, > 0 (default: all 1)")
    p.add_argument("--fractions", type=float, nargs="+", metavar="X",
                   help="mole fractions x_i in [0, 1], summing to 1 (default: all 1/s)")
    alpha = p.add_mutually_exclusive_group(required=True)
    alpha.add_argument("--alpha", type=float, metavar="A",
                       help="common coefficient of restitution alpha_ij = A in [0, 1]")
    alpha.add_argument("--alpha-matrix", type=float, nargs="+", metavar="A_IJ",
                       help="the s*s coefficients alpha_ij in [0, 1], row-major "
                            "(a11 a12 ... a1s a21 ...), symmetric")
    p.add_argument("--phi", type=float, default=0.0,
                   help="solid volume (d = 3) or area (d = 2) fraction, default 0 (dilute)")
    p.add_argument("--dim", type=int, default=3, metavar="D",
                   help=f"dimension d, an integer in [1, {D_MAX}] (default 3)")


def json_ready(value):
    """``value`` (numbers, arrays, nested lists, dicts) as JSON-ready Python objects with every
    non-finite number as None (null): json.dumps(..., allow_nan=False) then never fails."""
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return json_ready(value.item())
    if isinstance(value, np.ndarray | list | tuple):
        return [json_ready(v) for v in value]
    if isinstance(value, bool | np.bool_):
        return bool(value)
    number = float(value)
    return number if math.isfinite(number) else None


def mixture_from_args(args: argparse.Namespace, parser: argparse.ArgumentParser,
                      dims: tuple[int, ...] | None = None, min_dim: int = 1) -> Mixture:
    """The Mixture of the options; ``dims`` restricts --dim (e.g. (2, 3)), ``min_dim`` is the
    smallest --dim allowed."""
    s = len(args.masses)
    diameters = args.diameters if args.diameters is not None else [1.0] * s
    fractions = args.fractions if args.fractions is not None else [1.0 / s] * s
    for option, values in (("--diameters", diameters), ("--fractions", fractions)):
        if len(values) != s:
            parser.error(f"{option} needs one value per species (s = {s} from --masses), "
                         f"got {len(values)}")
    if args.alpha_matrix is not None:
        if len(args.alpha_matrix) != s * s:
            parser.error(f"--alpha-matrix needs s*s = {s * s} values, got "
                         f"{len(args.alpha_matrix)}")
        alpha, alpha_option = np.array(args.alpha_matrix).reshape(s, s), "--alpha-matrix"
    else:
        alpha, alpha_option = np.full((s, s), args.alpha), "--alpha"
    if not (np.all(np.isfinite(alpha)) and np.all((alpha >= 0.0) & (alpha <= 1.0))):
        parser.error(f"{alpha_option} must lie in [0, 1] (coefficients of restitution), got "
                     f"{np.ravel(alpha).tolist() if args.alpha is None else args.alpha}")
    if not min_dim <= args.dim <= D_MAX:
        parser.error(f"--dim must be an integer in [{min_dim}, {D_MAX}], got {args.dim}")
    if dims is not None and args.dim not in dims:
        allowed = " or ".join(map(str, dims))
        parser.error(f"--dim must be {allowed}, got {args.dim}")
    if args.dim in PHI_MAX and not (np.isfinite(args.phi) and 0.0 <= args.phi < PHI_MAX[args.dim]):
        parser.error(f"--phi must lie in [0, {PHI_MAX[args.dim]:.4f}) for --dim {args.dim}, "
                     f"got {args.phi}")
    options = {"masses": "--masses", "diameters": "--diameters", "fractions": "--fractions",
               "alpha": alpha_option, "phi": "--phi", "d": "--dim"}
    try:
        return Mixture(args.masses, diameters, fractions, alpha, args.phi, args.dim)
    except ValueError as exc:
        name = str(exc).split()[0]
        parser.error(f"{options.get(name, name)}: {exc}")
