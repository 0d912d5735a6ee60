"""Foundation benchmark (issue 2): derivation and generation cost, cache, import, throughput.

* time to derive and generate every kernel from scratch (2 cores), and a cached `make`;
* op counts per kernel before and after the module's CSE (from generated/MANIFEST.json);
* `import granmix_sym` time, and that SymPy is not imported;
* collision_integrals throughput for 1e6 binary and ternary mixtures against
  sympy.lambdify (NumPy backend, no CSE) of the derivations' expressions in the same run
  (lambdify timed on the first 1e5 of them: it takes minutes on 1e6).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _run(args: list[str], cwd: Path = ROOT) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *args], cwd=cwd, check=True, capture_output=True)
    return time.perf_counter() - t0


def generation_section() -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        fresh = _run(["-m", "granmix_sym.codegen", "--force", "--out", tmp])
    cached = min(_run(["-m", "granmix_sym.codegen"]) for _ in range(3))
    manifest = json.loads((ROOT / "generated" / "MANIFEST.json").read_text())
    lines = [
        "## Foundation: derivation, code generation, import",
        "",
        f"- derive + generate every kernel from scratch: **{fresh:.1f} s** (target <= 60 s)",
        f"- cached `make` (nothing changed): **{cached:.2f} s** (target ~1 s)",
        "",
        "| kernel | outputs | ops before CSE | ops after CSE |",
        "| --- | ---: | ---: | ---: |",
    ]
    for name, entry in sorted(manifest["kernels"].items()):
        lines.append(f"| {name} | {len(entry['outputs'])} | {entry['ops_before_cse']} | "
                     f"{entry['ops_after_cse']} |")
    return lines


def import_section() -> list[str]:
    elsewhere = Path(tempfile.gettempdir())  # not the repo root: as a user's script would
    base = min(_run(["-c", "pass"], elsewhere) for _ in range(5))
    imp = min(_run(["-c", "import granmix_sym"], elsewhere) for _ in range(5))
    probe = subprocess.run(
        [sys.executable, "-c", "import sys, granmix_sym, granmix_sym.integrals;"
         "print('sympy' in sys.modules)"], capture_output=True, text=True, check=True)
    return [
        "",
        f"- `python -c 'import granmix_sym'`: **{imp:.3f} s** ({imp - base:.3f} s above a bare "
        f"interpreter; target <= 0.3 s); SymPy in sys.modules: {probe.stdout.strip()}",
    ]


def _mixtures(n: int, s: int, rng: np.random.Generator):
    from granmix_sym import Mixture

    m = rng.uniform(0.2, 5.0, (n, s))
    sig = rng.uniform(0.5, 2.0, (n, s))
    x = rng.dirichlet(np.ones(s), n)
    a = rng.uniform(0.3, 1.0, (n, 1, 1)) * np.ones((s, s))
    g = rng.uniform(0.7, 1.3, (n, s))
    g /= np.sum(x * g, axis=-1, keepdims=True)
    return Mixture(m, sig, x, a, phi=0.1), g


def _lambdified_integrals(mix, gamma, funcs) -> dict[str, np.ndarray]:
    """The same species sums as collision_integrals with lambdify'd pair kernels."""
    from granmix_sym.pairs import pair_table

    p = pair_table(mix, gamma)
    return {name: np.sum(p.w * f(*p.kernel_args()), axis=-1) for name, f in funcs.items()}


def throughput_section() -> list[str]:
    import sympy as sp

    sys.path.insert(0, str(ROOT / "tests"))
    from conftest import load_derivation

    from granmix_sym.integrals import collision_integrals

    funcs = {}
    for module in ("zeta0", "zeta1", "Lambda", "omega", "xi"):
        der = load_derivation(module)
        for out in der.outputs:
            funcs[out.name] = sp.lambdify(der.inputs, out.expr, modules="numpy", cse=False)
    rng = np.random.default_rng(0)
    lines = [
        "",
        "| batch | collision_integrals | mixtures/s | lambdify (no CSE), 1e5 | mixtures/s "
        "| ratio |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for s in (2, 3):
        n, n_ref = 1_000_000, 100_000
        mix, g = _mixtures(n, s, rng)
        t0 = time.perf_counter()
        collision_integrals(mix, g)
        ours = time.perf_counter() - t0
        sub = _mixtures(n_ref, s, np.random.default_rng(0))
        t0 = time.perf_counter()
        ref = _lambdified_integrals(*sub, funcs)
        theirs = time.perf_counter() - t0
        assert np.allclose(ref["zeta0_pair"], collision_integrals(*sub).zeta0, rtol=1e-12)
        rate, rate_ref = n / ours, n_ref / theirs
        lines.append(f"| 1e6 mixtures, s = {s} | {ours:.2f} s | {rate:.3g} | {theirs:.2f} s | "
                     f"{rate_ref:.3g} | {rate / rate_ref:.1f}x |")
    lines.append("")
    lines.append("Both columns evaluate every output of the five modules (values and "
                 "theta-derivatives) on (n, s, s) pair arrays and sum over partners.")
    return lines


def main() -> str:
    return "\n".join(generation_section() + import_section() + throughput_section()) + "\n"
