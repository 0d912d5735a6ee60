"""A non-editable install carries the generated kernels (granmix_sym.generated) and works."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_contains_and_imports_the_generated_kernels(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(tmp_path), str(ROOT)], check=True, capture_output=True)
    (wheel,) = tmp_path.glob("granmix_sym-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for init in (ROOT / "src").rglob("__init__.py"):
        assert str(init.relative_to(ROOT / "src")) in names, f"{init} missing from the wheel"
    for module in (ROOT / "src" / "granmix_sym").rglob("*.py"):
        assert str(module.relative_to(ROOT / "src")) in names, f"{module} missing from the wheel"
    for kernel in ("zeta0", "zeta1", "Lambda", "omega", "xi"):
        assert f"granmix_sym/generated/{kernel}.py" in names
    assert "granmix_sym/generated/MANIFEST.json" in names
    assert "granmix_sym/generated/latex/granmix.tex" in names
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = ("import json, sys, granmix_sym; from granmix_sym.integrals import collision_integrals;"
            "m = granmix_sym.Mixture([1, 2], [1, 1], [0.5, 0.5], 0.9);"
            "print(json.dumps([collision_integrals(m, [1.0, 1.0]).zeta0.shape[0],"
            " granmix_sym.__file__, 'sympy' in sys.modules]))")
    deps = [p for p in sys.path if p.endswith("site-packages")]
    prelude = f"import sys; sys.path[:0] = [{str(site)!r}, *{deps!r}]; "
    out = subprocess.run([sys.executable, "-I", "-c", prelude + code], check=True,
                         capture_output=True, text=True, cwd=tmp_path)
    s, path, has_sympy = json.loads(out.stdout)
    assert s == 2 and path.startswith(str(site)) and has_sympy is False
