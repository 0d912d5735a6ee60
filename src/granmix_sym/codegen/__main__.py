"""The code generation runner (``make``, ``make check``, ``make latex``).

    python -m granmix_sym.codegen [--derivations DIR] [--out DIR] [--only NAME ...]
                                  [--force] [--jobs N] [--specialise [D ...]]
                                  [--check] [--latex-pdf]

Every module of the derivations directory (sorted, files starting with "_" skipped) defines
``derive() -> Derivation``; each becomes <out>/<name>.py (NumPy kernel) and
<out>/latex/<name>.tex, collected by <out>/latex/granmix.tex, with <out>/MANIFEST.json.
With ``--specialise 2 3`` every kernel with the scalar input d also gets <out>/<name>_d2.py and
<out>/<name>_d3.py (d substituted, codegen/specialise.py), which <name>.evaluate calls for
those d; the manifest records the dimensions, so later runs and the drift check keep them
(``--specialise`` without values drops them).

Only kernels whose input hash (input_hash.py) or emitted files changed are regenerated; when
nothing changed the run reads hashes only and never imports SymPy. Kernels whose derivation
disappeared have their files deleted. ``--check`` regenerates everything into a temporary
directory and fails (exit 1) with a unified diff when the output directory differs from it.

This module is the command line only; the library is in derivations.py (finding and loading
derivations), generation.py (generate, cached by input_hash.py), drift.py (the drift check)
and latex_pdf.py (the PDF).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from granmix_sym.codegen.derivations import display, repo_root
from granmix_sym.codegen.drift import check
from granmix_sym.codegen.generation import generate
from granmix_sym.codegen.latex_pdf import build_pdf


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m granmix_sym.codegen",
        description="Generate NumPy kernels and LaTeX from the derivations (see module doc).",
    )
    parser.add_argument(
        "--derivations", type=Path, help="derivation modules (default: derivations/)"
    )
    parser.add_argument("--out", type=Path, help="output directory (default: generated/)")
    parser.add_argument("--force", action="store_true", help="regenerate even if up to date")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="derivation modules or kernels")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="worker processes")
    parser.add_argument(
        "--specialise",
        nargs="*",
        type=int,
        metavar="D",
        help="also emit kernels with d substituted for these dimensions (recorded in the "
        "manifest; no values: none)",
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="fail with a diff if out is stale")
    mode.add_argument("--latex-pdf", action="store_true", help="also build latex/granmix.pdf")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.check and (args.force or args.only or args.specialise is not None):
        parser.error(
            "--check always regenerates everything as recorded; drop --force/--only/--specialise"
        )
    root = repo_root()
    if root is None and (args.derivations is None or args.out is None):
        parser.error("cannot locate the repository root: pass --derivations and --out")
    derivations_dir = args.derivations or root / "derivations"
    out_dir = args.out or root / "generated"
    if args.check:
        problems, n_files = check(derivations_dir, out_dir, jobs=args.jobs)
        for problem in problems:
            print(problem.rstrip("\n"))
        if problems:
            print(
                f"drift check FAILED: {len(problems)} of {n_files} files differ from a fresh "
                f"regeneration; run `make` and commit {display(out_dir)}/"
            )
            return 1
        print(
            f"drift check passed: {display(out_dir)}/ matches a fresh regeneration "
            f"({n_files} files)"
        )
        return 0
    try:
        report = generate(
            derivations_dir, out_dir, args.force, args.only, args.jobs, log=print,
            specialise=args.specialise,
        )
    except ValueError as error:
        parser.exit(2, f"error: {error}\n")
    n_new = len(report.generated)
    print(
        f"granmix_sym.codegen: {n_new} generated, {len(report.kernels) - n_new} up to date, "
        f"{len(report.removed)} removed in {report.seconds:.2f} s"
    )
    return build_pdf(out_dir / "latex") if args.latex_pdf else 0


if __name__ == "__main__":
    sys.exit(main())
