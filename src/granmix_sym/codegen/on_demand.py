"""Kernels specialised to a dimension d on demand (granmix_sym.specialised calls this)."""

from __future__ import annotations

from granmix_sym.codegen import render
from granmix_sym.codegen.derivations import load_derivation, repo_root
from granmix_sym.codegen.specialise import specialise
from granmix_sym.manifest import KernelEntry
from granmix_sym.specialised import SpecialisationUnavailable


def specialised_source(entry: KernelEntry, d: int) -> str:
    """The source of the kernel ``entry`` with d substituted, from its derivation in the
    repository's derivations/ (a source checkout is needed)."""
    root = repo_root()
    path = root / entry.source if root is not None else None
    if path is None or not path.is_file():
        raise SpecialisationUnavailable(
            f"generating specialised kernels needs the derivation {entry.source} of a "
            "source checkout of granmix_sym"
        )
    variant = specialise(load_derivation(path), d)
    return render.numpy_source(variant, source=entry.source, input_hash=entry.input_hash)
