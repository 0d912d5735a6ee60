"""Finding and loading the derivation modules (derivations/*.py, each ``derive() ->
Derivation``)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from granmix_sym.symbolic.store import Derivation

CODEGEN_DIR = Path(__file__).resolve().parent


def repo_root() -> Path | None:
    """The repository root (pyproject.toml and derivations/), from this file or the cwd."""
    cwd = Path.cwd().resolve()
    for candidate in (CODEGEN_DIR.parents[2], cwd, *cwd.parents):
        if (candidate / "pyproject.toml").is_file() and (candidate / "derivations").is_dir():
            return candidate
    return None


def derivation_files(derivations_dir: Path) -> list[Path]:
    """The derivation modules, sorted; files starting with "_" are helpers, not derivations."""
    return sorted(p for p in derivations_dir.glob("*.py") if not p.name.startswith("_"))


def source_name(path: Path, derivations_dir: Path) -> str:
    """``path`` relative to the repository root, else to the parent of ``derivations_dir``."""
    root = repo_root()
    if root is not None and path.resolve().is_relative_to(root):
        return path.resolve().relative_to(root).as_posix()
    return f"{derivations_dir.name}/{path.name}"


def display(path: Path) -> str:
    """``path`` relative to the repository root when inside it (for messages)."""
    root = repo_root()
    resolved = path.resolve()
    return (
        resolved.relative_to(root).as_posix()
        if root and resolved.is_relative_to(root)
        else str(path)
    )


def load_derivation(path: Path) -> Derivation:
    """Import the derivation module at ``path`` and return its ``derive()``."""
    from granmix_sym.symbolic.store import Derivation

    name = f"_granmix_derivation_{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    derivation = module.derive()
    if not isinstance(derivation, Derivation):
        raise TypeError(f"{path}: derive() returned {type(derivation).__name__}, not Derivation")
    return derivation
