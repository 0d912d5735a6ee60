"""Kernels specialised to d: agreement with the generic-d kernels to 1e-14, run-time dispatch,
on-demand generation into the content-hashed cache, and the runner's --specialise option.

Agreement is measured relative to each output's rounding scale: the same generated code
evaluated with every sum replaced by the sum of the absolute values of its terms (a running
error bound). Where an output is well conditioned the scale is |value| and this is the plain
relative difference; where it vanishes by cancellation (a derivative crossing zero, a
coefficient changing sign) both kernels carry errors of that scale times the machine epsilon,
and the plain relative difference of any two correct float64 evaluations is unbounded.
"""

from __future__ import annotations

import ast
import importlib
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from granmix_sym import Mixture
from granmix_sym.codegen import dispatch
from granmix_sym.codegen.__main__ import check, generate
from granmix_sym.codegen.manifest import read_manifest
from granmix_sym.integrals import collision_integrals

RTOL = 1e-14
RANGES = {"theta_i": (0.2, 5.0), "theta_j": (0.2, 5.0), "mu_ji": (0.0, 1.0),
          "alpha_ij": (0.0, 1.0), "q_ij": (0.0, 2.0), "eps_ij": (0.0, 2.0)}
KERNELS = sorted(dispatch.kernel_modules())


class _AbsoluteForm(ast.NodeTransformer):
    """expr -> an upper bound of the magnitudes summed while evaluating it."""

    def __init__(self, bounded: set[str]):
        self.bounded = bounded

    def visit_Constant(self, node):
        return ast.Constant(abs(node.value))

    def visit_Name(self, node):
        name = f"{node.id}__abs" if node.id in self.bounded else node.id
        return _abs(ast.Name(name, ast.Load()))

    def visit_Attribute(self, node):
        return _abs(node)

    def visit_UnaryOp(self, node):
        return self.visit(node.operand)

    def visit_BinOp(self, node):
        if isinstance(node.op, ast.Add | ast.Sub | ast.Mult):
            op = ast.Mult() if isinstance(node.op, ast.Mult) else ast.Add()
            return ast.BinOp(self.visit(node.left), op, self.visit(node.right))
        if isinstance(node.op, ast.Div):
            return ast.BinOp(self.visit(node.left), ast.Div(), _abs(node.right))
        exponent = ast.literal_eval(node.right)
        base = self.visit(node.left) if exponent > 0 else _abs(node.left)
        return ast.BinOp(base, ast.Pow(), node.right)

    def visit_Call(self, node):
        assert ast.unparse(node.func) == "np.sqrt", ast.unparse(node)
        return ast.Call(node.func, [self.visit(node.args[0])], [])


def _abs(node):
    return ast.Call(ast.Attribute(ast.Name("np", ast.Load()), "abs", ast.Load()), [node], [])


def rounding_scale(module, function: str):
    """A function with the arguments of ``module.<function>`` returning, per output, the
    evaluation of its code with absolute values (scalar statements are exact constants)."""
    tree = ast.parse(open(module.__file__).read())
    fn = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == function)
    arrays, bounded, body = set(), set(), []
    for stmt in fn.body:
        if isinstance(stmt, ast.Assign):
            name = stmt.targets[0].id
            body.append(stmt)
            if ast.unparse(stmt.value).startswith("np.asarray("):
                arrays.add(name)
            elif name != "shape" and {n.id for n in ast.walk(stmt.value)
                                      if isinstance(n, ast.Name)} & arrays:
                bound = _AbsoluteForm(bounded).visit(stmt.value)
                arrays.add(name)
                bounded.add(name)
                body.append(ast.Assign([ast.Name(f"{name}__abs", ast.Store())], bound))
        elif isinstance(stmt, ast.Return):
            values = [ast.Call(v.func, [v.args[0], _AbsoluteForm(bounded).visit(v.args[1])], [])
                      for v in stmt.value.values]
            body.append(ast.Return(ast.Dict(stmt.value.keys, values)))
    fn.body, fn.name = body, "scale"
    keep = [n for n in tree.body if not isinstance(n, ast.FunctionDef) or n.name == "_full"]
    code = ast.fix_missing_locations(ast.Module([*keep, fn], []))
    namespace = {"__name__": "scale", "__package__": module.__package__}
    exec(compile(code, module.__file__, "exec"), namespace)
    return namespace["scale"]


def points(module, n: int, seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(*RANGES[name], n) for name in module.INPUTS if name != "d"]


def scaled_difference(module, d: int, args: list[np.ndarray]) -> dict[str, float]:
    """max over points of |specialised - generic| / rounding scale, per output."""
    special = importlib.import_module(f"{module.__package__}.{module.__name__.split('.')[-1]}"
                                      f"_d{d}")
    generic = module.evaluate_generic(*args, d)
    fast = special.evaluate(*args)
    scale_g = rounding_scale(module, "evaluate_generic")(*args, d)
    scale_s = rounding_scale(special, "evaluate")(*args)
    out = {}
    for name, value in generic.items():
        scale = np.maximum(scale_g[name], scale_s[name])
        assert np.all(scale >= np.abs(value) * (1 - 1e-12)), name
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(scale > 0, np.abs(fast[name] - value) / scale, 0.0)
        out[name] = float(np.max(ratio))
    return out


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_specialised_kernels_agree_with_generic_to_1e_14(name, d):
    module = dispatch.kernel_modules()[name]
    worst = scaled_difference(module, d, points(module, 20000, seed=d))
    assert max(worst.values()) <= RTOL, worst


def test_agreement_check_can_fail(monkeypatch):
    module = dispatch.kernel_modules()["zeta0"]
    special = importlib.import_module("granmix_sym.generated.zeta0_d3")
    exact = special.evaluate
    monkeypatch.setattr(special, "evaluate",
                        lambda *a: {k: v * (1 + 1e-13) for k, v in exact(*a).items()})
    assert max(scaled_difference(module, 3, points(module, 100, seed=1)).values()) > RTOL


def test_evaluate_dispatches_on_d_and_generic_kernels_switches_off():
    from granmix_sym.generated import Lambda, Lambda_d3

    args = points(Lambda, 50, seed=4)
    fast = Lambda_d3.evaluate(*args)
    for d in (3, 3.0, np.int64(3)):
        assert all(np.array_equal(Lambda.evaluate(*args, d)[k], fast[k]) for k in fast)
    with dispatch.generic_kernels():
        assert dispatch.specialised_dims()["Lambda"] == ()
        generic = Lambda.evaluate(*args, 3)
    assert all(np.array_equal(generic[k], Lambda.evaluate_generic(*args, 3)[k]) for k in fast)
    assert dispatch.specialised_dims()["Lambda"] == (2, 3)
    assert Lambda.evaluate(*args, 4)["Lambda0_pair"].shape == (50,)


@pytest.mark.parametrize("d", [2, 3])
def test_runtime_results_equal_with_specialised_and_generic_kernels(d):
    """HCS solutions (all approximations) and the well-conditioned collision integrals
    (positive sums; Lambda sums over partners can cancel, see the module docstring)."""
    from granmix_sym.hcs import hcs

    rng = np.random.default_rng(d)
    n = 400
    masses = np.exp(rng.uniform(-2, 2, (n, 3)))
    x = rng.dirichlet(np.ones(3), n)
    x[:, 2] = 1.0 - x[:, 0] - x[:, 1]
    mixture = Mixture(masses, np.exp(rng.uniform(-1, 1, (n, 3))), x,
                      rng.uniform(0.5, 1.0, n)[:, None, None] * np.ones((3, 3)), 0.1, d)
    gamma = np.exp(rng.uniform(-0.3, 0.3, (n, 3)))
    gamma /= np.sum(x * gamma, axis=-1, keepdims=True)
    fast = collision_integrals(mixture, gamma)
    with dispatch.generic_kernels():
        slow = collision_integrals(mixture, gamma)
    pairs = [(getattr(fast, f), getattr(slow, f)) for f in ("zeta0", "zeta1", "omega", "xi")]
    for approximation in ("maxwellian", "sonine-3.21", "sonine-3.24"):
        # the NumPy backend: it evaluates the Python kernels generic_kernels() switches
        solved = hcs(mixture, approximation, backend="numpy")
        with dispatch.generic_kernels():
            reference = hcs(mixture, approximation, backend="numpy")
        assert np.all(solved.converged) and np.all(reference.converged)
        pairs += [(solved.gamma, reference.gamma), (solved.zeta, reference.zeta)]
    for a, b in pairs:
        size = np.max(np.abs(b).reshape(n, -1), axis=1)
        error = np.max(np.abs(a - b).reshape(n, -1), axis=1) / size
        assert np.max(error) <= RTOL, np.max(error)


def test_on_demand_kernels_are_generated_cached_and_reloaded(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANMIX_CACHE_DIR", str(tmp_path))
    modules = dispatch.kernel_modules()
    for name in ("xi", "nu_D"):
        monkeypatch.setitem(modules[name].__dict__, "SPECIALISED", dict(modules[name].SPECIALISED))
    assert dispatch.ensure_specialised(4, names=["xi", "nu_D"]) == ["xi", "nu_D"]
    for name in ("xi", "nu_D"):
        module = modules[name]
        assert 4 in module.SPECIALISED
        args = points(module, 2000, seed=5)
        fast, slow = module.evaluate(*args, 4), module.evaluate_generic(*args, 4)
        for key in fast:
            assert np.max(np.abs(fast[key] - slow[key]) / np.abs(slow[key])) <= RTOL
    files = sorted(p.name for p in (tmp_path / "kernels").iterdir())
    assert [f.split("-")[0] for f in files] == ["nu_D_d4", "xi_d4"]
    assert dispatch.ensure_specialised(4, names=["xi"]) == []
    code = textwrap.dedent("""
        import sys
        from granmix_sym.codegen import dispatch
        print(sorted(dispatch.load_cached(4)), "sympy" in sys.modules)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "GRANMIX_CACHE_DIR": str(tmp_path)})
    assert out.stdout.split() == ["['nu_D',", "'xi']", "False"], out.stderr


def test_cache_key_covers_the_kernel_inputs_and_d():
    entries = dispatch._entries()
    zeta0 = entries["zeta0"]
    changed = type(zeta0)(**{**zeta0.__dict__, "input_hash": "0" * 64})
    keys = {dispatch.cache_key(zeta0, 4), dispatch.cache_key(zeta0, 5),
            dispatch.cache_key(changed, 4)}
    assert len(keys) == 3


def test_missing_sympy_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setenv("GRANMIX_CACHE_DIR", str(tmp_path))
    monkeypatch.setitem(sys.modules, "sympy", None)
    with pytest.raises(dispatch.SpecialisationUnavailable, match="'derive' extra"):
        dispatch.ensure_specialised(7, names=["xi"])


FIXTURE = textwrap.dedent("""
    import sympy as sp

    from granmix_sym.symbolic.store import Derivation, Output
    from granmix_sym.symbolic.symbols import d, theta_i, theta_j


    def derive() -> Derivation:
        expr = sp.gamma(d / 2) * theta_i ** (d / 2) / (theta_j + d)
        return Derivation(
            name="{name}", title="Fixture", equations=(), inputs=(theta_i, theta_j, d),
            outputs=(Output("value", expr, "v", "a value"),), scalar_inputs=(d,),
        )
""")


def test_runner_specialise_option_is_recorded_checked_and_removable(tmp_path, monkeypatch):
    derivations = tmp_path / "derivations"
    derivations.mkdir()
    (derivations / "kern.py").write_text(FIXTURE.format(name="kern"))
    package = tmp_path / "pkg" / "fixture_generated"
    generate(derivations, package, specialise=[3, 2])
    assert read_manifest(package).specialise == (2, 3)
    assert {"kern_d2.py", "kern_d3.py"} <= {p.name for p in package.iterdir()}
    assert check(derivations, package)[0] == []
    assert generate(derivations, package).generated == ()
    monkeypatch.syspath_prepend(str(tmp_path / "pkg"))
    kern = importlib.import_module("fixture_generated.kern")
    assert kern.SPECIALISED.keys() == {2, 3}
    value = kern.evaluate(np.array([1.7]), np.array([0.4]), 3)["value"]
    assert value == pytest.approx(kern.evaluate_generic(np.array([1.7]), np.array([0.4]), 3)
                                  ["value"], rel=1e-15)
    assert "theta_i*np.sqrt(theta_i)" in (package / "kern_d3.py").read_text()
    assert "math.gamma" not in (package / "kern_d3.py").read_text()
    report = generate(derivations, package, specialise=[])
    assert sorted(report.removed) == ["kern_d2.py", "kern_d3.py"]
    (derivations / "kern_d3.py").write_text(FIXTURE.format(name="kern_d3"))
    with pytest.raises(ValueError, match="both produce kern_d3.py"):
        generate(derivations, package, specialise=[3])
