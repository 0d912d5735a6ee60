"""``python -m granmix_sym.figures [--outdir figures] [--full] [NAME ...]`` (``make figures``)."""

from __future__ import annotations

import argparse
import sys

from granmix_sym.figures import modules, run


def main(argv: list[str] | None = None) -> int:
    """Write the figures; returns the exit status (2 for an unknown module name)."""
    parser = argparse.ArgumentParser(prog="python -m granmix_sym.figures",
                                     description="Write the review's figures as PNGs.")
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help=f"figure modules to run (default: all of {', '.join(modules())})")
    parser.add_argument("--outdir", default="figures", help="output folder (default: figures)")
    parser.add_argument("--full", action="store_true",
                        help="DSMC with the review's budget (N = 1e6, 5 replicas; hours)")
    args = parser.parse_args(argv)
    try:
        run(args.outdir, args.names, args.full)
    except ValueError as exc:
        parser.error(str(exc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
