"""Code generation: printers, kernels vs mpmath, broadcasting, module format, LaTeX, the
runner's cache, determinism and stale-file removal (on fixture derivations)."""

from __future__ import annotations

import ast
import hashlib
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from kernel_checks import compare_kernel_to_mpmath, load_module, random_points

from granmix_sym.codegen import render
from granmix_sym.codegen.derivations import load_derivation
from granmix_sym.codegen.generation import generate
from granmix_sym.codegen.input_hash import PACKAGE_DIR, input_hashes, shared_input_hash
from granmix_sym.codegen.latex_pdf import build_pdf
from granmix_sym.codegen.latex_printer import PaperLatexPrinter, equation_lines
from granmix_sym.codegen.numpy_printer import ArrayPrinter, ScalarPrinter
from granmix_sym.manifest import read_manifest
from granmix_sym.symbolic.store import Derivation, Output
from granmix_sym.symbolic.symbols import alpha, d, mu, theta_i, theta_j

_HEAD = """\
import sympy as sp

from granmix_sym.symbolic.store import Derivation, Output
from granmix_sym.symbolic.symbols import PAIR_INPUTS, alpha, d, mu, theta_i, theta_j
"""

FIXTURES = {
    # zeta-like: Gamma functions of d, a square root of a ratio, half-integer powers, a
    # constant output, outputs of d only and of theta_i only
    "pair": _HEAD
    + textwrap.dedent("""
        def derive() -> Derivation:
            pref = 4 * sp.pi ** ((d - 1) / 2) / (d * sp.gamma(d / 2))
            root = sp.sqrt((theta_i + theta_j) / (theta_i * theta_j))
            bracket = 1 + mu * (1 + alpha) * (theta_i + theta_j) / (2 * theta_j)
            powers = (theta_i ** sp.Rational(3, 2) / theta_j ** sp.Rational(5, 2)
                      + theta_i**2 / theta_j**3 + 1 / sp.sqrt(theta_i + theta_j))
            return Derivation(
                name="pair",
                title="Fixture pair kernel",
                equations=("3.18",),
                inputs=PAIR_INPUTS,
                outputs=(
                    Output("rate", pref * mu * (1 + alpha) * root * bracket, r"\\zeta_{ij}",
                           "a rate like Eq. 3.18"),
                    Output("powers", powers * root, "P_{ij}", "half-integer powers"),
                    Output("const", sp.Rational(3, 7) * sp.pi, "c", "a constant"),
                    Output("only_d", sp.gamma((d + 1) / 2) / sp.gamma(d / 2), "g_d", "d only"),
                    Output("only_i", theta_i ** (d / 2) * pref, "t_i", "theta_i^(d/2)"),
                ),
                doc="Fixture with 50% special_characters & $signs$, ∫dσ.",
                scalar_inputs=(d,),
            )
    """),
    # a long polynomial (multline in LaTeX), exp/log, a float, a zero and an integer output
    "mixed": _HEAD
    + textwrap.dedent("""
        def derive() -> Derivation:
            poly = sp.expand((1 + alpha) ** 3 * (theta_i + theta_j) ** 4 * mu**2 * (2 - mu))
            long = poly / (theta_i * theta_j) ** 2 * sp.pi ** ((d - 1) / 2) / sp.gamma((d + 3) / 2)
            expo = sp.exp(-theta_i / theta_j) * sp.log(1 + theta_j) + sp.Float("0.1", 30) * theta_i
            return Derivation(
                name="mixed",
                title="Mixed fixture",
                equations=("3.20", "7.21"),
                inputs=PAIR_INPUTS,
                outputs=(
                    Output("long", long, r"\\Lambda_{ij}", "a long polynomial"),
                    Output("expo", expo, "E", "exp and log"),
                    Output("tj_only", theta_j ** sp.Rational(-3, 2), "T", "theta_j only"),
                    Output("zero", sp.S.Zero, "Z", "zero"),
                    Output("two", sp.Integer(2) + 0 * d, "N", "an integer"),
                ),
                scalar_inputs=(d,),
            )
    """),
    # no scalar inputs at all
    "plain": _HEAD
    + textwrap.dedent("""
        def derive() -> Derivation:
            return Derivation(
                name="plain",
                title="Plain fixture",
                equations=(),
                inputs=(theta_i, theta_j),
                outputs=(
                    Output("ratio", sp.sqrt(theta_i * theta_j) / (theta_i + theta_j), "r", "ratio"),
                    Output("one", sp.S.One, "1", "one"),
                ),
            )
    """),
}


def write_fixtures(directory: Path, names=tuple(FIXTURES)) -> Path:
    """Write the fixture derivation modules (and a helper to be skipped) to ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    for name in names:
        (directory / f"{name}.py").write_text(FIXTURES[name], encoding="utf-8")
    (directory / "_helper.py").write_text("raise RuntimeError('helpers are not derivations')\n")
    return directory


def tree_bytes(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*") if p.is_file()}


def run_python(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        check=False,
    )


@pytest.fixture(scope="module")
def fixture_tree(tmp_path_factory) -> tuple[Path, Path]:
    """(derivations dir, output dir) after one generation of all fixtures."""
    root = tmp_path_factory.mktemp("codegen")
    derivations = write_fixtures(root / "derivations")
    out = root / "generated"
    generate(derivations, out)
    return derivations, out


@pytest.fixture()
def fresh_tree(tmp_path) -> tuple[Path, Path]:
    """A private (derivations dir, output dir) pair, generated once, for tests that mutate."""
    derivations = write_fixtures(tmp_path / "derivations")
    out = tmp_path / "generated"
    generate(derivations, out)
    return derivations, out


# ---------------------------------------------------------------------------- printers

X, Y = sp.symbols("x y", positive=True)


@pytest.mark.parametrize(
    ("expr", "code"),
    [
        (X ** sp.Rational(1, 2), "np.sqrt(x)"),
        (X ** sp.Rational(3, 2), "x*np.sqrt(x)"),
        (X ** sp.Rational(5, 2), "x**2*np.sqrt(x)"),
        (X ** sp.Rational(-1, 2), "1/np.sqrt(x)"),
        (X ** sp.Rational(-3, 2), "1/(x*np.sqrt(x))"),
        (Y / X ** sp.Rational(3, 2), "y/(x*np.sqrt(x))"),
        # a negative product keeps its half-integer-power denominator in parentheses
        (-Y / X ** sp.Rational(3, 2), "-y/(x*np.sqrt(x))"),
        (-2 * Y / X ** sp.Rational(5, 2), "-2*y/(x**2*np.sqrt(x))"),
        (-(X ** sp.Rational(3, 2)), "-x*np.sqrt(x)"),
        (-X, "-x"),
        (Y * X ** sp.Rational(3, 2), "(x*np.sqrt(x))*y"),
        (X**3, "x**3"),
        (X**-2, "1/x**2"),
        (Y / X**2, "y/x**2"),
        ((X + Y) ** sp.Rational(3, 2), "(x + y)*np.sqrt(x + y)"),
        (X ** sp.Rational(1, 3), "x**(1/3)"),
        (sp.Rational(3, 4) * X, "0.75*x"),
        (X + sp.Rational(1, 3), "x + 1/3"),
        (sp.Float("0.1", 30) * X, "0.1*x"),
        (sp.Float(1) / 3 * X, f"{1 / 3!r}*x"),
        (sp.exp(X) + sp.log(Y), "np.exp(x) + np.log(y)"),
        (sp.pi * X, "np.pi*x"),
    ],
)
def test_array_printer(expr, code):
    assert ArrayPrinter().doprint(expr) == code
    value = eval(code, {"np": np}, {"x": 1.7, "y": 0.6})
    assert value == pytest.approx(float(expr.subs({X: 1.7, Y: 0.6})), rel=1e-15)


def test_scalar_printer_uses_math():
    code = ScalarPrinter().doprint(sp.sqrt(sp.pi) * sp.gamma(d / 2 + sp.Rational(1, 2)) / d)
    assert code == "math.sqrt(math.pi)*math.gamma(0.5*d + 0.5)/d"


def test_array_printer_refuses_gamma_of_arrays():
    with pytest.raises(NotImplementedError, match="gamma of an array argument"):
        ArrayPrinter().doprint(sp.gamma(X))


# ------------------------------------------------------------------ kernels vs mpmath


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_kernel_matches_mpmath(fixture_tree, name):
    derivations, out = fixture_tree
    derivation = load_derivation(derivations / f"{name}.py")
    module = load_module(out / f"{name}.py")
    compare_kernel_to_mpmath(derivation, module, random_points(derivation, 64, seed=7))


def test_compare_kernel_to_mpmath_detects_errors(fixture_tree):
    derivations, out = fixture_tree
    derivation = load_derivation(derivations / "pair.py")
    module = load_module(out / "pair.py")
    exact = module.evaluate
    module.evaluate = lambda *a, **k: {n: v * (1 + 1e-11) for n, v in exact(*a, **k).items()}
    with pytest.raises(AssertionError, match="mismatches"):
        compare_kernel_to_mpmath(derivation, module, random_points(derivation, 4, seed=1))


def test_scalar_subexpressions_are_hoisted(fixture_tree):
    derivations, _ = fixture_tree
    plan = render.plan_kernel(load_derivation(derivations / "pair.py"))
    scalar_symbols = {d} | {s for s, _ in plan.scalar}
    assert all(e.free_symbols <= scalar_symbols for _, e in plan.scalar)
    array_exprs = [e for _, e in plan.array] + list(plan.outputs)
    for expr in array_exprs:
        assert not expr.atoms(sp.gamma) and all(p.base != sp.pi for p in expr.atoms(sp.Pow))
    assert [str(s) for s, _ in plan.scalar + plan.array] == [
        f"x{k}" for k in range(len(plan.scalar) + len(plan.array))
    ]


# -------------------------------------------------------------------------- broadcasting


@pytest.mark.parametrize(
    ("shapes", "expected"),
    [
        ({"theta_i": (3, 1), "theta_j": (1, 4), "mu_ji": (), "alpha_ij": (4,)}, (3, 4)),
        ({"theta_i": (2, 3, 3), "theta_j": (2, 3, 3), "mu_ji": (3, 3), "alpha_ij": ()}, (2, 3, 3)),
        ({"theta_i": (), "theta_j": (), "mu_ji": (), "alpha_ij": ()}, ()),
        ({"theta_i": (5,), "theta_j": (), "mu_ji": (), "alpha_ij": ()}, (5,)),
    ],
)
@pytest.mark.parametrize("name", ["pair", "mixed"])
def test_broadcasting(fixture_tree, name, shapes, expected):
    _, out = fixture_tree
    module = load_module(out / f"{name}.py")
    rng = np.random.default_rng(3)
    args = {k: rng.uniform(0.3, 0.9, size=shape) for k, shape in shapes.items()}
    result = module.evaluate(d=3, **args)
    assert set(result) == set(module.OUTPUTS)
    full = {k: np.broadcast_to(v, expected) for k, v in args.items()}
    for out_name, value in result.items():
        assert isinstance(value, np.ndarray) and value.dtype == np.float64
        assert value.shape == expected, out_name
        assert value.flags.writeable
        assert not any(np.shares_memory(value, a) for a in args.values())
        for index in np.ndindex(expected):
            point = module.evaluate(d=3, **{k: v[index] for k, v in full.items()})[out_name]
            assert point.shape == () and point == value[index], (out_name, index)
            assert value[index] == pytest.approx(float(point), rel=1e-15, abs=0.0)


def test_outputs_do_not_alias_each_other(fixture_tree):
    _, out = fixture_tree
    result = load_module(out / "plain.py").evaluate(np.ones(3), np.ones(3))
    result["one"][0] = 5.0
    assert result["ratio"].tolist() == [0.5, 0.5, 0.5]
    assert result["one"].tolist() == [5.0, 1.0, 1.0]


def test_integer_inputs_and_scalar_d_types(fixture_tree):
    _, out = fixture_tree
    module = load_module(out / "pair.py")
    as_int = module.evaluate(1, 2, 0.5, 1, np.int64(3))
    as_float = module.evaluate(1.0, 2.0, 0.5, 1.0, 3.0)
    assert all(as_int[k] == as_float[k] for k in module.OUTPUTS)


# ------------------------------------------------------------------------ module format


def test_module_format(fixture_tree):
    derivations, out = fixture_tree
    text = (out / "pair.py").read_text()
    header, body = text.split("\n\n", 1)
    lines = header.splitlines()
    assert all(line.startswith("# ") for line in lines)
    assert "DO NOT EDIT" in lines[0]
    assert "Source: derivations/pair.py" in header
    entry = read_manifest(out).kernels["pair"]
    assert f"Input hash: {entry.input_hash}" in header
    assert f"Content hash: {hashlib.sha256(body.encode()).hexdigest()}" in header

    tree = ast.parse(text)
    imports = [n for n in ast.walk(tree) if isinstance(n, ast.Import | ast.ImportFrom)]
    assert sorted(ast.unparse(n) for n in imports) == ["import math", "import numpy as np"]
    module = load_module(out / "pair.py")
    assert module.INPUTS == ("theta_i", "theta_j", "mu_ji", "alpha_ij", "d")
    assert module.SCALAR_INPUTS == ("d",)
    assert module.OUTPUTS == ("rate", "powers", "const", "only_d", "only_i")
    evaluate = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "evaluate")
    assert [a.arg for a in evaluate.args.args] == list(module.INPUTS)
    assert ast.unparse(evaluate.returns) == "dict[str, np.ndarray]"
    doc = module.evaluate.__doc__
    assert "3.18" in doc and "a rate like Eq. 3.18" in doc and "half-integer powers" in doc


def test_math_imported_only_when_used(fixture_tree):
    _, out = fixture_tree
    for name in ("pair", "mixed", "plain"):
        text = (out / f"{name}.py").read_text()
        assert ("import math\n" in text) == ("math." in text.replace("import math\n", ""))


def test_generated_module_imports_without_sympy(fixture_tree):
    _, out = fixture_tree
    code = textwrap.dedent(f"""
        import importlib.util, sys
        spec = importlib.util.spec_from_file_location("pair", {str(out / "pair.py")!r})
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        print(module.evaluate(1.0, 2.0, 0.3, 0.9, 3)["rate"])
        assert "sympy" not in sys.modules, "sympy imported"
    """)
    run = run_python(code)
    assert run.returncode == 0, run.stderr


def test_invalid_names_are_refused():
    bad_input = sp.Symbol("x3")
    derivation = Derivation("k", "t", (), (bad_input,), (Output("o", bad_input, "o", "o"),))
    with pytest.raises(ValueError, match="clashes"):
        render.plan_kernel(derivation)
    derivation = Derivation("granmix", "t", (), (theta_i,), (Output("o", theta_i, "o", "o"),))
    with pytest.raises(ValueError, match="reserved"):
        render.plan_kernel(derivation)


def test_rendering_is_a_pure_function_of_the_derivation():
    outputs = (Output("z", sp.gamma(d / 2) * theta_i ** sp.Rational(3, 2), "z", "z"),)
    general = Derivation("k", "t", (), (theta_i, d), outputs, scalar_inputs=(d,))
    assert render.numpy_source(general) == render.numpy_source(general)
    specialised = Derivation(
        "k_d3",
        "t",
        (),
        (theta_i,),
        tuple(Output(o.name, o.expr.subs(d, 3), o.latex, o.doc) for o in outputs),
    )
    namespace: dict = {}
    exec(render.numpy_source(specialised), namespace)
    expected = float(sp.gamma(sp.Rational(3, 2))) * 2.0**1.5
    assert namespace["evaluate"](2.0)["z"] == pytest.approx(expected, rel=1e-15)


# ---------------------------------------------------------------------------- manifest


def test_manifest_records_op_counts_and_names(fixture_tree):
    derivations, out = fixture_tree
    raw = json.loads((out / "MANIFEST.json").read_text())
    assert raw["generator_version"] and sorted(raw["kernels"]) == ["mixed", "pair", "plain"]
    entry = read_manifest(out).kernels["pair"]
    plan = render.plan_kernel(load_derivation(derivations / "pair.py"))
    assert (entry.ops_before_cse, entry.ops_after_cse) == (plan.ops_before_cse, plan.ops_after_cse)
    assert entry.ops_after_cse < entry.ops_before_cse
    assert entry.outputs == ("rate", "powers", "const", "only_d", "only_i")
    assert entry.inputs == ("theta_i", "theta_j", "mu_ji", "alpha_ij", "d")
    assert entry.source == "derivations/pair.py"
    for rel, sha in entry.files.items():
        assert hashlib.sha256((out / rel).read_bytes()).hexdigest() == sha
    assert str(out.parent) not in (out / "MANIFEST.json").read_text()


def test_shared_input_hash_sees_every_file(tmp_path):
    tree = tmp_path / "tree"
    (tree / "templates").mkdir(parents=True)
    (tree / "templates" / "a.j2").write_text("a")
    before = shared_input_hash({"codegen": tree}, [])
    (tree / "__pycache__").mkdir()
    (tree / "__pycache__" / "x.pyc").write_bytes(b"cache")
    assert shared_input_hash({"codegen": tree}, []) == before
    (tree / "templates" / "a.j2").write_text("b")
    assert shared_input_hash({"codegen": tree}, []) != before


RUNTIME_MODULES = ("kernels.py", "specialised.py", "config.py", "manifest.py", "parallel.py",
                   "integrals.py", "pairs.py", "assembly.py", "linalg.py", "hcs/rates.py",
                   "hcs/c_backend.py", "transport/_common.py")


def test_runtime_edits_change_no_input_hash(tmp_path):
    """The input hashes of the committed kernels cover the generator only: editing runtime
    modules changes none of them, editing the generator's template changes all of them."""
    root = Path(__file__).resolve().parents[1]
    derivations, generated = root / "derivations", root / "generated"
    manifest = read_manifest(generated)
    package = tmp_path / "granmix_sym"
    shutil.copytree(PACKAGE_DIR, package, ignore=shutil.ignore_patterns("__pycache__"))
    before = input_hashes(derivations, manifest.specialise, package)
    assert before == {e.source: e.input_hash for e in manifest.kernels.values()}
    for rel in RUNTIME_MODULES:
        with open(package / rel, "a") as f:
            f.write("# a runtime-only edit\n")
    assert input_hashes(derivations, manifest.specialise, package) == before
    template = package / "codegen" / "templates" / "numpy_module.py.j2"
    template.write_text(template.read_text() + "\n")
    after = input_hashes(derivations, manifest.specialise, package)
    assert after.keys() == before.keys() and all(after[k] != before[k] for k in before)


def test_runtime_imports_no_generator_module():
    """The runtime (hcs, transport, scenes, kernels) never imports codegen/ or symbolic/."""
    code = textwrap.dedent("""
        import sys
        import granmix_sym, granmix_sym.kernels, granmix_sym.scenes, granmix_sym.specialised
        from granmix_sym import Mixture, hcs, shear_viscosity
        mix = Mixture(masses=[2, 1], diameters=[1, 1], fractions=[0.5, 0.5], alpha=0.8, phi=0.1)
        shear_viscosity(mix, approximation="sonine-3.24")
        generator = ("granmix_sym.codegen", "granmix_sym.symbolic")
        bad = [m for m in sys.modules if m.startswith(generator)]
        assert not bad and "sympy" not in sys.modules, bad
    """)
    run = run_python(code)
    assert run.returncode == 0, run.stderr


# ------------------------------------------------------------------------------- LaTeX


def test_latex_notation(fixture_tree):
    _, out = fixture_tree
    tex = (out / "latex" / "pair.tex").read_text()
    for snippet in (
        r"\theta_i",
        r"\theta_j",
        r"\mu_{ji}",
        r"\alpha_{ij}",
        r"\left(1 + \alpha_{ij}\right)",
        r"\Gamma\left(\frac{d}{2}\right)",
        r"\pi^{\frac{d - 1}{2}}",
        r"\Gamma\left(\frac{d + 1}{2}\right)",
        r"\theta_i^{3/2}",
        r"\label{eq:pair:rate}",
        r"\zeta_{ij} = ",
        r"theta\_i\textasciicircum{}(d/2)",
        "\\begin{verbatim}\nFixture with 50% special_characters & $signs$, int dsigma.\n",
        r"\section{Fixture pair kernel}",
        "3.18",
    ):
        assert snippet in tex, snippet
    assert tex.startswith("% Generated by granmix_sym.codegen")


def test_long_latex_is_broken_into_lines(fixture_tree):
    _, out = fixture_tree
    tex = (out / "latex" / "mixed.tex").read_text()
    # the fixture's expanded polynomial is printed factored in the review's groupings
    block = tex.split(r"\label{eq:mixed:long}")[1].split(r"\end{equation}")[0]
    assert r"\left(1 + \alpha_{ij}\right)^{3} \left(\theta_i + \theta_j\right)^{4}" in block
    # what stays long is broken at the signs of its sums, its long sum factors opened
    poly = sp.expand((1 + alpha) ** 3 * (theta_i + theta_j) ** 4 * mu**2 * (2 - mu))
    lines = equation_lines(PaperLatexPrinter(), poly / theta_j**2 * sp.pi ** ((d - 1) / 2))
    block = "\\\\\n".join(lines)
    assert len(lines) > 2
    assert r"\Bigl[" in block and r"\Bigr]" in block and r"\left" not in block.split(r"\Bigl[")[1]


def test_document_inputs_every_kernel(fixture_tree):
    _, out = fixture_tree
    document = (out / "latex" / "granmix.tex").read_text()
    assert [line for line in document.splitlines() if line.startswith(r"\input")] == [
        r"\input{mixed}",
        r"\input{pair}",
        r"\input{plain}",
    ]
    assert r"\usepackage{amsmath}" in document and r"\end{document}" in document


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
def test_latex_compiles(fixture_tree, tmp_path):
    _, out = fixture_tree
    latex = shutil.copytree(out / "latex", tmp_path / "latex")
    assert build_pdf(latex) == 0
    assert (latex / "granmix.pdf").read_bytes().startswith(b"%PDF")


def test_latex_pdf_without_pdflatex(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert build_pdf(tmp_path) == 0
    assert "pdflatex not found" in capsys.readouterr().err


# ---------------------------------------------------- runner: determinism, cache, stale


def test_generation_is_deterministic(tmp_path):
    derivations = write_fixtures(tmp_path / "derivations")
    trees = []
    for seed in ("1", "2"):
        out = tmp_path / f"out{seed}"
        run = subprocess.run(
            [
                sys.executable,
                "-m",
                "granmix_sym.codegen",
                "--derivations",
                str(derivations),
                "--out",
                str(out),
                "--jobs",
                "2",
            ],
            capture_output=True,
            text=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        )
        assert run.returncode == 0, run.stderr
        trees.append(tree_bytes(out))
    assert trees[0] == trees[1]


def test_cached_run_regenerates_nothing_and_skips_sympy(fresh_tree):
    derivations, out = fresh_tree
    before = tree_bytes(out)
    code = textwrap.dedent(f"""
        import sys
        from granmix_sym.codegen.generation import generate
        report = generate({str(derivations)!r}, {str(out)!r})
        assert report.generated == () and report.removed == (), report
        assert [k.status for k in report.kernels] == ["cached"] * 3, report
        assert "sympy" not in sys.modules and "jinja2" not in sys.modules
    """)
    run = run_python(code)
    assert run.returncode == 0, run.stderr
    assert tree_bytes(out) == before


def test_only_changed_kernels_are_regenerated(fresh_tree):
    derivations, out = fresh_tree
    (derivations / "pair.py").write_text(FIXTURES["pair"].replace("3, 7", "3, 8"))
    report = generate(derivations, out)
    assert report.generated == ("pair",)
    assert "0.375*np.pi" in (out / "pair.py").read_text()
    (out / "mixed.py").write_text("# hand edited\n")
    assert generate(derivations, out).generated == ("mixed",)
    assert (out / "mixed.py").read_text().startswith("# Generated")
    (derivations / "_helper.py").write_text("# changed helper\n")
    assert generate(derivations, out).generated == ("mixed", "pair", "plain")
    assert generate(derivations, out, force=True, only=["plain"]).generated == ("plain",)


def test_stale_kernel_files_are_removed(fresh_tree):
    derivations, out = fresh_tree
    (derivations / "mixed.py").unlink()
    report = generate(derivations, out)
    assert sorted(report.removed) == ["latex/mixed.tex", "mixed.py"]
    assert not (out / "mixed.py").exists() and not (out / "latex" / "mixed.tex").exists()
    assert "mixed" not in read_manifest(out).kernels
    assert r"\input{mixed}" not in (out / "latex" / "granmix.tex").read_text()
    assert 'KERNELS = ("pair", "plain")' in (out / "__init__.py").read_text()


def test_duplicate_kernel_names_are_refused(fresh_tree):
    derivations, out = fresh_tree
    (derivations / "pair_copy.py").write_text(FIXTURES["pair"])
    with pytest.raises(ValueError, match="'pair' is produced by"):
        generate(derivations, out)


def test_unknown_only_name_is_refused(fresh_tree):
    derivations, out = fresh_tree
    with pytest.raises(ValueError, match="no derivation named nope"):
        generate(derivations, out, only=["nope"])


def test_new_generator_version_regenerates_for_the_recorded_dimensions(fresh_tree):
    """A manifest of another generator version is stale, but still says which dimensions
    the tree is specialised to: regenerating must keep them."""
    derivations, out = fresh_tree
    generate(derivations, out, specialise=[3])
    raw = json.loads((out / "MANIFEST.json").read_text())
    raw["generator_version"] = "0"
    (out / "MANIFEST.json").write_text(json.dumps(raw))
    assert read_manifest(out).kernels == {} and read_manifest(out).specialise == (3,)
    report = generate(derivations, out)
    assert sorted(report.generated) == ["mixed", "pair", "plain"]
    assert read_manifest(out).specialise == (3,)
    assert (out / "pair_d3.py").exists()


def test_evaluate_scalar_is_the_kernel_at_one_point(fixture_tree):
    """evaluate_scalar: plain math on floats, a tuple in OUTPUTS order, equal to evaluate."""
    for name in ("pair", "mixed", "plain"):
        module = load_module(fixture_tree[1] / f"{name}.py")
        args = [2.0 if n == "d" else 0.7 + 0.1 * k for k, n in enumerate(module.INPUTS)]
        point = module.evaluate_scalar(*args)
        arrays = module.evaluate(*args)
        assert isinstance(point, tuple) and len(point) == len(module.OUTPUTS)
        for out, value in zip(module.OUTPUTS, point, strict=True):
            assert type(value) is float
            assert value == pytest.approx(float(arrays[out]), rel=1e-15)
        assert "np." not in module.evaluate_scalar.__code__.co_names
