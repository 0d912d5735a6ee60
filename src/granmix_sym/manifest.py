"""generated/MANIFEST.json: what the generator emitted, read by the runtime and the generator.

Standard library only (the cached path of the generator and the runtime must not import
SymPy). The runtime reads the kernels' input hashes to name the specialised kernels it caches
(granmix_sym.specialised); the generator writes the manifest and decides from it what is up to
date (granmix_sym.codegen.input_hash computes the input hashes). A runtime module, outside
codegen/: editing it changes no input hash.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

GENERATOR_VERSION = "2"
"""Bump when the emitted format changes in a way the hashed sources do not show."""

MANIFEST_NAME = "MANIFEST.json"

_TUPLE_FIELDS = ("equations", "inputs", "scalar_inputs", "outputs")


def sha256_bytes(data: bytes) -> str:
    """Hex sha256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


def sha256_file(path: Path) -> str | None:
    """Hex sha256 of a file's bytes, or None when it does not exist."""
    try:
        return sha256_bytes(path.read_bytes())
    except FileNotFoundError:
        return None


@dataclass(frozen=True)
class KernelEntry:
    """What the manifest records about one kernel.

    source:      derivation module, relative to the repository root (POSIX separators).
    files:       emitted file (relative to the output directory) -> sha256 of its bytes.
    """

    name: str
    source: str
    input_hash: str
    title: str
    equations: tuple[str, ...]
    inputs: tuple[str, ...]
    scalar_inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    ops_before_cse: int
    ops_after_cse: int
    files: dict[str, str]

    def up_to_date(self, input_hash: str, out_dir: Path) -> bool:
        """Whether this entry matches ``input_hash`` and every emitted file is intact on disk."""
        return self.input_hash == input_hash and files_intact(out_dir, self.files)


@dataclass(frozen=True)
class Manifest:
    """generated/MANIFEST.json: the kernels and the shared files (document, package init).

    specialise: the dimensions d whose specialised kernels <name>_d<d>.py the tree holds
    (``--specialise``; kept by later runs and by the drift check).
    """

    kernels: dict[str, KernelEntry] = field(default_factory=dict)
    files: dict[str, str] = field(default_factory=dict)
    generator_version: str = GENERATOR_VERSION
    specialise: tuple[int, ...] = ()

    def text(self) -> str:
        """The deterministic JSON text (sorted keys, no timestamps, trailing newline)."""
        return json.dumps(asdict(self), indent=2, sort_keys=True) + "\n"


def files_intact(out_dir: Path, files: dict[str, str]) -> bool:
    """Whether every file exists under ``out_dir`` with the recorded sha256."""
    return all(sha256_file(out_dir / rel) == sha for rel, sha in files.items())


def read_manifest(out_dir: Path) -> Manifest:
    """The manifest in ``out_dir``; an empty one when missing or unreadable, and one without
    kernels when of another generator version (so everything is regenerated, for the
    dimensions it records)."""
    try:
        raw = json.loads((out_dir / MANIFEST_NAME).read_text(encoding="utf-8"))
        specialise = tuple(int(d) for d in raw.get("specialise", ()))
        if raw.get("generator_version") != GENERATOR_VERSION:
            return Manifest(specialise=specialise)
        kernels = {
            name: KernelEntry(**{**entry, **{k: tuple(entry[k]) for k in _TUPLE_FIELDS}})
            for name, entry in raw["kernels"].items()
        }
        return Manifest(kernels=kernels, files=dict(raw["files"]), specialise=specialise)
    except (OSError, ValueError, KeyError, TypeError):
        return Manifest()
