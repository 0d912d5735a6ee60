"""`granmix run SCENE.toml`: run a scene file (docs/scenes.md).

`register(subparsers)` adds the subcommand to an argparse subparsers object (the parser's
``func`` default runs it and returns the exit code); `main(argv)` runs it standalone:
``python -m granmix_sym.scenes.cli scenes/fig3.toml``. Exit codes: 0 done, 1 done but some
sweep points did not converge (the files are written, their rows flagged converged = 0; one
summary line on stderr) or a file could not be written, 2 bad scene file or environment
(FILE:LINE: key KEY: message, or the option or variable at fault) or an output directory that
cannot be written (checked before the run: every existing part of its path a directory, new
files possible in the deepest one), 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from granmix_sym.progress import ProgressBar
from granmix_sym.scenes.runner import SceneResult, run
from granmix_sym.scenes.spec import FORMATS, load
from granmix_sym.scenes.writers import check_extras, write

PROG = "granmix run"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options of the run subcommand."""
    p.add_argument("scene", type=Path, help="scene file (TOML, see docs/scenes.md)")
    p.add_argument("--dask", nargs="?", const=True, default=None, metavar="ADDRESS",
                   help="evaluate the sweep chunk-wise on Dask: a local cluster, or the "
                        "distributed scheduler at ADDRESS (needs the 'dask' extra)")
    p.add_argument("--out", type=Path, help="output directory (default: [output] directory "
                                            "of the scene, else results/<name>)")
    p.add_argument("--formats", nargs="+", choices=FORMATS,
                   help="output formats (default: [output] formats, else csv json)")
    p.add_argument("--no-figure", action="store_true", help="do not draw the [figure]")
    p.add_argument("--quiet", action="store_true", help="print only the written paths")


def register(subparsers) -> argparse.ArgumentParser:
    """Add the `run` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser("run", help="run a scene file (sweeps, outputs, figures)",
                              description=__doc__.splitlines()[0])
    add_arguments(p)
    p.set_defaults(func=run_command)
    return p


def trace_table(result: SceneResult) -> str:
    """The trace as a readable table: node, chunks, seconds, peak MiB."""
    lines = [f"{'node':32s} {'chunks':>6s} {'seconds':>9s} {'peak MiB':>9s}"]
    for e in result.trace:
        lines.append(f"{e.node:32s} {e.chunks:6d} {e.seconds:9.3f} {e.peak_bytes / 2**20:9.2f}")
    lines.append(f"skipped {len(result.skipped)} of {len(result.skipped) + len(result.trace)} "
                 "nodes of the graph")
    return "\n".join(lines)


def unwritable(directory: Path) -> str | None:
    """Why files cannot be written into ``directory`` (created if missing), or None: a part of
    its path that exists and is not a directory, or a deepest existing folder that refuses a
    new file (probed with a temporary file, removed at once)."""
    existing = directory
    try:
        while not existing.exists() and existing.parent != existing:
            existing = existing.parent
        if not existing.is_dir():
            return f"{existing} is not a directory"
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".granmix-probe-")
    except OSError as error:  # no permission, read-only, /proc, name too long, ...
        return f"cannot create files in {existing} ({error.strerror})"
    os.close(fd)
    os.unlink(probe)
    return None


def run_command(args: argparse.Namespace) -> int:
    """Run the subcommand for parsed arguments; returns the exit code (module docstring)."""
    try:
        return _run(args)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except ValueError as error:  # SceneError, $GRANMIX_THREADS, an unreachable scheduler
        print(f"error: {error}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace) -> int:
    scene = load(args.scene)
    directory = args.out or Path(scene.directory)
    problem = unwritable(directory)  # before the run: a result is never lost to it
    if problem is not None and args.out is not None:
        raise ValueError(f"--out {args.out}: {problem}")
    if problem is not None:
        raise scene.error(f"output directory {directory}: {problem}", ("output", "directory"))
    formats = tuple(args.formats) if args.formats else scene.formats
    check_extras(formats, figure=scene.figure is not None and not args.no_figure)
    bar = ProgressBar(f"scene {scene.name}", delay=2.0) if not args.quiet else None
    try:
        result = run(scene, dask=args.dask, progress=bar)
    finally:
        if bar is not None:
            bar.close()
    try:
        paths = write(result, directory, formats, figure=not args.no_figure)
    except OSError as error:
        print(f"error: cannot write into {directory}: {error}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"scene {scene.name}: {result.scene.sweep.size} sweep points")
        print(trace_table(result))
    for path in paths:
        print(f"wrote {path}")
    summary = result.summary()
    if summary is not None:
        print(f"{PROG}: {summary}", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    """Standalone entry point: python -m granmix_sym.scenes.cli SCENE [options]."""
    parser = argparse.ArgumentParser(prog="granmix run", description=__doc__.splitlines()[0])
    add_arguments(parser)
    return run_command(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
