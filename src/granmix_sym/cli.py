"""granmix: the command line of granmix_sym (kinetic theory of granular mixtures).

  granmix hcs --masses 5 1 --diameters 1 1 --fractions 0.5 0.5 --alpha 0.8 --phi 0.1 \\
              --dim 3 --approximation sonine-3.24 [--json]
  granmix dsmc ...   (homogeneous DSMC; see `granmix dsmc --help`)

Exit status: 0 on success, 1 when the HCS solver did not converge (the result is still printed,
flagged), 2 on bad input (the message on stderr names the option).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from granmix_sym.chi import PHI_MAX
from granmix_sym.dsmc.cli import register as register_dsmc
from granmix_sym.scenes.cli import register as register_run
from granmix_sym.transport.cli import register as register_transport
from granmix_sym.hcs import APPROXIMATIONS, HCSResult, hcs
from granmix_sym.mixture import FRACTION_TOL, Mixture

_HCS_EPILOG = f"""\
allowed ranges: masses and diameters finite and > 0; fractions in [0, 1] summing to 1 within
{FRACTION_TOL:g} (0 is the exact tracer limit); restitution coefficients in [0, 1], the matrix
symmetric; phi in [0, {PHI_MAX[3]:.4f}) for --dim 3 (spheres, chi_ij of Eq. 3.25) and
[0, {PHI_MAX[2]:.4f}) for --dim 2 (disks, Eq. 7.25), phi = 0 for any other dimension >= 1.
Output: gamma_i = T_i/T (sum_i x_i gamma_i = 1), the second Sonine coefficients a2_i and the
reduced cooling rate zeta* = zeta / (n sigma_bar^(d-1) sqrt(2T/m_bar)) (Eq. 3.8).
Exit status: 0 converged, 1 not converged (result printed and flagged), 2 bad input."""


def _add_hcs(subparsers) -> None:
    p = subparsers.add_parser(
        "hcs", help="homogeneous cooling state: temperature ratios and Sonine coefficients",
        description="Solve the equal-cooling conditions Eq. 3.11 of the review for one mixture.",
        epilog=_HCS_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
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
                   help="dimension d, an integer >= 1 (default 3)")
    p.add_argument("--approximation", choices=APPROXIMATIONS, default="sonine-3.24",
                   help="maxwellian (a2 = 0, Eq. 3.18), sonine-3.21 or sonine-3.24 "
                        "(a2 from Eq. 3.21 or 3.24); default sonine-3.24")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object with keys gamma, a2, zeta, converged")
    p.set_defaults(func=lambda args: _run_hcs(args, p))


def _mixture(args: argparse.Namespace, parser: argparse.ArgumentParser) -> Mixture:
    """The Mixture of the options; every problem is reported with the option's name."""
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
    if args.dim < 1:
        parser.error(f"--dim must be an integer >= 1, got {args.dim}")
    options = {"masses": "--masses", "diameters": "--diameters", "fractions": "--fractions",
               "alpha": alpha_option, "phi": "--phi", "d": "--dim"}
    try:
        return Mixture(args.masses, diameters, fractions, alpha, args.phi, args.dim)
    except ValueError as exc:
        name = str(exc).split()[0]
        parser.error(f"{options.get(name, name)}: {exc}")


def _finite(values: np.ndarray) -> list:
    """A JSON-safe list: non-finite entries (only in flagged results) become null."""
    return [float(v) if math.isfinite(v) else None for v in np.ravel(values)]


def _table(result: HCSResult) -> str:
    mix = result.mixture
    state = "converged" if result.converged else f"NOT converged: {result.reason}"
    lines = [f"HCS ({result.approximation}), d = {mix.d}, phi = {float(mix.phi):g}: {state} "
             f"(residual {float(result.residual):.1e})",
             f"{'species':>7} {'m_i':>11} {'sigma_i':>11} {'x_i':>11} {'T_i/T':>14} "
             f"{'a2_i':>14}"]
    for i in range(mix.s):
        lines.append(f"{i + 1:>7} {mix.masses[i]:11.5g} {mix.diameters[i]:11.5g} "
                     f"{mix.fractions[i]:11.5g} {result.gamma[i]:14.9f} {result.a2[i]:+14.9f}")
    lines.append(f"zeta* = {float(result.zeta):.9f}")
    if mix.s == 2:
        lines.append(f"T_1/T_2 = {float(result.temperature_ratio(0, 1)):.9f}")
    return "\n".join(lines)


def _run_hcs(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    result = hcs(_mixture(args, parser), args.approximation)
    if args.json:
        print(json.dumps({"gamma": _finite(result.gamma), "a2": _finite(result.a2),
                          "zeta": _finite(result.zeta)[0], "converged": bool(result.converged)}))
    else:
        print(_table(result))
    if not result.converged:
        print(f"granmix hcs: not converged: {result.reason}", file=sys.stderr)
        return 1
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The `granmix` argument parser with its subcommands."""
    parser = argparse.ArgumentParser(prog="granmix", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _add_hcs(subparsers)
    register_dsmc(subparsers)
    register_transport(subparsers)
    register_run(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `granmix` command; returns the exit status."""
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
