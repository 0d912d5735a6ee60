"""The drift check (``make check``): regenerate everything into a temporary directory and
compare it, file by file and byte by byte, with the committed tree."""

from __future__ import annotations

import difflib
import tempfile
from pathlib import Path

from granmix_sym.codegen.derivations import display
from granmix_sym.codegen.generation import generate
from granmix_sym.manifest import read_manifest

IGNORED_SUFFIXES = (".pdf", ".pyc")
"""Build products the drift check does not compare (gitignored)."""


def check(derivations_dir: Path, out_dir: Path, jobs: int = 1) -> tuple[list[str], int]:
    """Regenerate from scratch into a temporary directory and compare with ``out_dir``.

    Returns (problems, number of files compared); each problem is a unified diff or a line
    naming a missing or stale file. No problems means ``out_dir`` is in sync. The fresh tree
    is specialised to the dimensions the manifest of ``out_dir`` records.
    """
    dims = read_manifest(Path(out_dir)).specialise
    with tempfile.TemporaryDirectory(prefix="granmix-check-") as tmp:
        fresh = Path(tmp) / "generated"
        generate(derivations_dir, fresh, force=True, jobs=jobs, specialise=dims)
        return compare_dirs(fresh, Path(out_dir), display(Path(out_dir)))


def compare_dirs(fresh: Path, committed: Path, label: str) -> tuple[list[str], int]:
    """Compare file lists and bytes of two directories (like SymForce's
    compare_or_update_directory); see :func:`check`."""
    fresh_files, committed_files = _listing(fresh), _listing(committed)
    problems = []
    for rel in sorted(fresh_files | committed_files):
        if rel not in committed_files:
            problems.append(f"missing: {label}/{rel} (produced by the derivations)")
        elif rel not in fresh_files:
            problems.append(f"stale: {label}/{rel} (no derivation produces it)")
        else:
            new, now = (fresh / rel).read_bytes(), (committed / rel).read_bytes()
            if new != now:
                diff = difflib.unified_diff(
                    now.decode(errors="replace").splitlines(keepends=True),
                    new.decode(errors="replace").splitlines(keepends=True),
                    fromfile=f"{label}/{rel}",
                    tofile=f"regenerated/{rel}",
                )
                problems.append("".join(diff))
    return problems, len(fresh_files | committed_files)


def _listing(root: Path) -> set[str]:
    if not root.is_dir():
        return set()
    return {
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.suffix not in IGNORED_SUFFIXES
    }
