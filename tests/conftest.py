"""Shared fixtures: derivations loaded once per session, the repository root."""

from __future__ import annotations

import importlib.util
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@cache
def load_derivation(name: str):
    """derive() of derivations/<name>.py (cached: each derivation runs once per session)."""
    path = ROOT / "derivations" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"_derivation_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.derive()


@pytest.fixture(scope="session")
def derivation():
    """Callable fixture: derivation("zeta0") -> Derivation."""
    return load_derivation
