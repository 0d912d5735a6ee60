"""Input hashes of the generated kernels (standard library only: the cached path of the
generator must not import SymPy).

The input hash of a kernel covers everything its emitted files are a function of, and nothing
else: the derivation file (and the helper modules next to it), every file of the symbolic
engine (src/granmix_sym/symbolic/) and of the code generator (src/granmix_sym/codegen/,
templates included), the specialised dimensions, and ``GENERATOR_VERSION``. Runtime modules
live outside these two trees (granmix_sym.kernels, granmix_sym.specialised,
granmix_sym.manifest, ...), so editing them changes no input hash. A kernel whose input hash
and emitted-file hashes match the manifest is up to date and is not regenerated.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from pathlib import Path

from granmix_sym.codegen.derivations import derivation_files, source_name
from granmix_sym.manifest import GENERATOR_VERSION, sha256_bytes

PACKAGE_DIR = Path(__file__).resolve().parents[1]
"""src/granmix_sym."""
GENERATOR_TREES = ("symbolic", "codegen")
"""The subpackages of granmix_sym that the emitted files are a function of."""


def tree_files(root: Path) -> list[Path]:
    """Every file below ``root``, sorted, without Python caches."""
    return sorted(
        p
        for p in root.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"
    )


def shared_input_hash(trees: dict[str, Path], extra_files: list[Path]) -> str:
    """Hash of the inputs every kernel depends on.

    trees:       label -> directory (e.g. "symbolic" -> src/granmix_sym/symbolic); each file is
                 hashed with its path relative to the directory, so renames count as changes.
    extra_files: further files hashed by name (helper modules beside the derivations).
    """
    digest = hashlib.sha256(f"granmix_sym.codegen {GENERATOR_VERSION}\n".encode())
    for label, root in sorted(trees.items()):
        for path in tree_files(root):
            name = f"{label}/{path.relative_to(root).as_posix()}"
            digest.update(f"{name}\n{sha256_bytes(path.read_bytes())}\n".encode())
    for path in sorted(extra_files):
        digest.update(f"extra/{path.name}\n{sha256_bytes(path.read_bytes())}\n".encode())
    return digest.hexdigest()


def generator_hash(
    derivations_dir: Path, specialise: Sequence[int] = (), package_dir: Path = PACKAGE_DIR
) -> str:
    """The shared input hash of a run: the generator trees of ``package_dir`` (default: this
    installation), the helper modules of ``derivations_dir`` and the specialised dimensions."""
    shared = shared_input_hash(
        {name: package_dir / name for name in GENERATOR_TREES},
        list(Path(derivations_dir).glob("_*.py")),
    )
    if specialise:
        shared = sha256_bytes(f"{shared}\nspecialise {tuple(specialise)}".encode())
    return shared


def kernel_input_hash(shared: str, source: str, derivation_bytes: bytes) -> str:
    """Input hash of one kernel: the shared hash, its source path and the derivation's bytes."""
    return sha256_bytes(f"{shared}\n{source}\n".encode() + derivation_bytes)


def input_hashes(
    derivations_dir: Path, specialise: Sequence[int] = (), package_dir: Path = PACKAGE_DIR
) -> dict[str, str]:
    """source (derivations/<name>.py) -> input hash, for every derivation of
    ``derivations_dir``, with the generator of ``package_dir`` (default: this installation)."""
    shared = generator_hash(derivations_dir, specialise, package_dir)
    hashes = {}
    for path in derivation_files(Path(derivations_dir)):
        source = source_name(path, derivations_dir)
        hashes[source] = kernel_input_hash(shared, source, path.read_bytes())
    return hashes
