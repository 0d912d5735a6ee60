"""The drift check (`make check`): passes on a fresh generation, fails with a diff after a
derivation changes, and reports stale and missing files."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from granmix_sym.codegen.derivations import repo_root
from granmix_sym.codegen.drift import check
from granmix_sym.codegen.generation import generate

DERIVATION = textwrap.dedent("""
    import sympy as sp

    from granmix_sym.symbolic.store import Derivation, Output
    from granmix_sym.symbolic.symbols import d, theta_i, theta_j


    def derive() -> Derivation:
        expr = sp.sqrt(theta_i + theta_j) * sp.gamma(d / 2) / theta_j ** sp.Rational(3, 2)
        return Derivation(
            name="{name}",
            title="Drift fixture",
            equations=("3.18",),
            inputs=(theta_i, theta_j, d),
            outputs=(Output("value", expr, "v", "a value"),),
            scalar_inputs=(d,),
        )
""")


def run_check(derivations: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "granmix_sym.codegen",
            "--derivations",
            str(derivations),
            "--out",
            str(out),
            "--check",
        ],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.fixture()
def tree(tmp_path) -> tuple[Path, Path]:
    derivations = tmp_path / "derivations"
    derivations.mkdir()
    for name in ("alpha", "beta"):
        (derivations / f"{name}.py").write_text(DERIVATION.format(name=name))
    out = tmp_path / "generated"
    generate(derivations, out)
    return derivations, out


def test_check_passes_on_fresh_generation(tree):
    run = run_check(*tree)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "drift check passed" in run.stdout


def test_check_fails_with_diff_after_derivation_change(tree):
    derivations, out = tree
    path = derivations / "beta.py"
    path.write_text(path.read_text().replace("Rational(3, 2)", "Rational(5, 2)"))
    run = run_check(derivations, out)
    assert run.returncode == 1
    assert f"--- {out}/beta.py" in run.stdout and "+++ regenerated/beta.py" in run.stdout
    assert "+++ regenerated/latex/beta.tex" in run.stdout
    assert "+++ regenerated/MANIFEST.json" in run.stdout
    assert "alpha.py" not in run.stdout
    assert "drift check FAILED" in run.stdout
    generate(derivations, out)
    assert run_check(derivations, out).returncode == 0


def test_check_reports_stale_and_missing_files(tree):
    derivations, out = tree
    (derivations / "alpha.py").rename(derivations / "_disabled.py")
    (out / "latex" / "beta.tex").unlink()
    problems, _ = check(derivations, out)
    assert f"stale: {out}/alpha.py (no derivation produces it)" in problems
    assert f"stale: {out}/latex/alpha.tex (no derivation produces it)" in problems
    assert f"missing: {out}/latex/beta.tex (produced by the derivations)" in problems
    assert run_check(derivations, out).returncode == 1


def test_check_ignores_build_products(tree):
    derivations, out = tree
    (out / "latex" / "granmix.pdf").write_bytes(b"%PDF")
    (out / "__pycache__").mkdir()
    (out / "__pycache__" / "alpha.cpython-311.pyc").write_bytes(b"")
    assert check(derivations, out)[0] == []


@pytest.mark.slow
def test_repository_generated_is_in_sync():
    """generated/ of this repository matches its derivations/ (what CI's `make check` runs)."""
    root = repo_root()
    if root is None or not (root / "generated").is_dir():
        pytest.skip("not running from a source checkout")
    problems, _ = check(root / "derivations", root / "generated", jobs=2)
    assert problems == [], "run `make` and commit generated/:\n" + "\n".join(problems)
