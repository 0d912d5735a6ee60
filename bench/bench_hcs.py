"""HCS solver benchmark (issue 3): throughput, memory and the numerical stability report.

* Maxwellian binary, 1e6 mixtures in one call, against a per-mixture scipy.optimize.fsolve
  loop on the same equations (the foundation's zeta0 kernel, Eq. 3.18, in the unknown
  ln(T_1/T_2)) timed on a few hundred of them;
* Sonine (Eq. 3.24) ternary, 1e5 mixtures;
* peak RSS of a fresh process solving the 1e6 binary batch;
* float64 against the 50-digit reference of tests/hcs_reference.py over the whole stress grid.
Times are the best of a few repetitions (the machine is shared); ratios come from this run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
N_BINARY = 1_000_000
N_TERNARY = 100_000
N_FSOLVE = 300
COMPILED_MIN = 4096

_RSS_SCRIPT = """
import re
from bench.bench_hcs import _binary
from granmix_sym import hcs
assert hcs(_binary({n}), "maxwellian").converged.all()
status = open("/proc/self/status").read()
print(int(re.search(r"VmHWM:\\s+(\\d+) kB", status).group(1)))
"""
"""Peak RSS (VmHWM: unlike getrusage's ru_maxrss, not inherited across fork + exec)."""


def _best(f, repeat: int = 3) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _binary(n: int, seed: int = 0):
    from granmix_sym import Mixture

    rng = np.random.default_rng(seed)
    alpha = rng.uniform(0.05, 1.0, n)
    masses = np.stack([10 ** rng.uniform(-1, 1, n), np.ones(n)], -1)
    x1 = rng.uniform(0.1, 0.9, n)
    return Mixture(masses, [1.0, 1.0], np.stack([x1, 1 - x1], -1),
                   np.broadcast_to(alpha[:, None, None], (n, 2, 2)))


def _ternary(n: int, seed: int = 1):
    from granmix_sym import Mixture

    rng = np.random.default_rng(seed)
    alpha = rng.uniform(0.05, 1.0, n)
    return Mixture(10 ** rng.uniform(-1, 1, (n, 3)), [1.0, 1.5, 0.8], rng.dirichlet(np.ones(3), n),
                   np.broadcast_to(alpha[:, None, None], (n, 3, 3)), 0.1)


def _fsolve_loop(mix, count: int) -> np.ndarray:
    """T_1/T_2 of the first `count` mixtures, one scipy.optimize.fsolve per mixture (xtol
    1e-13; where fsolve stops short of it, its answer is still within ~1e-14)."""
    import warnings

    from granmix_sym.generated import zeta0
    from scipy.optimize import fsolve

    from granmix_sym import Mixture
    from granmix_sym.pairs import pair_table

    out = np.empty(count)
    for k in range(count):
        one = Mixture(mix.masses[k], mix.diameters[k], mix.fractions[k], mix.alpha[k],
                      mix.phi[k], mix.d)
        m, x, d = one.masses, one.fractions, one.d
        w, mu, alpha = pair_table(one, np.ones(2)).w, one.mu.T, one.alpha

        def residual(u, m=m, x=x, w=w, mu=mu, alpha=alpha, d=d):
            g2 = 1.0 / (x[0] * np.exp(u[0]) + x[1])
            theta = m / (m.mean() * np.array([g2 * np.exp(u[0]), g2]))
            z = zeta0.evaluate(theta[:, None], theta[None, :], mu, alpha, d)["zeta0_pair"]
            rates = np.sum(w * z, axis=1)
            return [rates[0] - rates[1]]

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            out[k] = np.exp(fsolve(residual, [0.0], xtol=1e-13)[0])
    return out


def _compile_seconds() -> float:
    """Wall time of a fresh process solving 4096 binaries with the compiled backend and an
    empty cache directory (numba compiles the Maxwellian solver), minus the same run with
    the cache filled."""
    script = ("import time; t = time.perf_counter(); from bench.bench_hcs import _binary; "
              "from granmix_sym import hcs; hcs(_binary(4096), 'maxwellian', "
              "backend='compiled'); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "GRANMIX_CACHE_DIR": cache}
        times = [float(subprocess.run([sys.executable, "-c", script], cwd=ROOT, env=env,
                                      capture_output=True, text=True, check=True).stdout)
                 for _ in range(2)]
    return times[0] - times[1]


def performance_section() -> list[str]:
    from granmix_sym import hcs, parallel

    binary = _binary(N_BINARY)
    hcs(_binary(COMPILED_MIN), "maxwellian", backend="compiled")  # load the machine code
    t_vec, result = _best(lambda: hcs(binary, "maxwellian"), repeat=3)
    t_np, result_np = _best(lambda: hcs(binary, "maxwellian", backend="numpy"), repeat=2)
    t_loop, ratio = _best(lambda: _fsolve_loop(binary, N_FSOLVE), repeat=2)
    agree = np.max(np.abs(ratio / result.temperature_ratio(0, 1)[:N_FSOLVE] - 1))
    backends = np.max(np.abs(result_np.gamma / result.gamma - 1))
    per_vec, per_loop = t_vec / N_BINARY, t_loop / N_FSOLVE
    ternary = _ternary(N_TERNARY)
    hcs(_ternary(COMPILED_MIN), "sonine-3.24", backend="compiled")
    t_ter, ter = _best(lambda: hcs(ternary, "sonine-3.24"), repeat=2)
    t_ter_np, _ = _best(lambda: hcs(ternary, "sonine-3.24", backend="numpy"), repeat=2)
    rss = subprocess.run([sys.executable, "-c", _RSS_SCRIPT.format(n=N_BINARY)], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    rss_mb = int(rss.stdout.split()[-1]) / 1024
    threads = parallel.threads()
    return [
        "## HCS solver: throughput and memory",
        "",
        f"Wall time, best of 2-3; the compiled backend (the default for batches >= "
        f"{COMPILED_MIN}) runs {threads} threads, the NumPy one a single thread.",
        "",
        "| case | backend | mixtures | time | per mixture | target |",
        "| --- | --- | ---: | ---: | ---: | --- |",
        f"| Maxwellian binary, one call | compiled | {N_BINARY:.0e} | {t_vec:.2f} s | "
        f"{per_vec * 1e6:.2f} us | <= 1 us |",
        f"| Maxwellian binary, one call | numpy | {N_BINARY:.0e} | {t_np:.2f} s | "
        f"{t_np / N_BINARY * 1e6:.2f} us | |",
        f"| Maxwellian binary, scipy fsolve loop | | {N_FSOLVE} | {t_loop:.2f} s | "
        f"{per_loop * 1e6:.0f} us | |",
        f"| Sonine Eq. 3.24 ternary (phi = 0.1) | compiled | {N_TERNARY:.0e} | {t_ter:.2f} s | "
        f"{t_ter / N_TERNARY * 1e6:.2f} us | <= 10 us |",
        f"| Sonine Eq. 3.24 ternary (phi = 0.1) | numpy | {N_TERNARY:.0e} | "
        f"{t_ter_np:.2f} s | {t_ter_np / N_TERNARY * 1e6:.2f} us | |",
        "",
        f"- batched (compiled) / fsolve-loop throughput: **{per_loop / per_vec:.0f}x**, numpy "
        f"backend {per_loop / (t_np / N_BINARY):.0f}x (target >= 300x); fsolve and the batch "
        f"agree to {agree:.1e} relative in T_1/T_2, the two backends to {backends:.1e} in gamma",
        f"- converged: binary {result.converged.mean():.1%}, ternary {ter.converged.mean():.1%}; "
        f"Newton iterations (binary) {np.bincount(result.iterations).tolist()}",
        f"- peak RSS of a fresh process solving the 1e6 binary batch: **{rss_mb:.0f} MB** "
        "(target < 1 GB)",
        f"- first use of the compiled Maxwellian solver (empty cache): {_compile_seconds():.0f} s "
        "of compilation, once per installation and kernel version (cached on disk)",
    ]


def _value(v: float) -> str:
    """A grid value for the report (1 - 1e-9 rather than the rounded 1)."""
    return f"1-{1 - v:.0e}" if 0.999 < v < 1 else f"{v:g}"


def stability_section() -> list[str]:
    sys.path.insert(0, str(ROOT / "tests"))
    import hcs_reference as ref

    groups = [(f"binary, d = {d}", ref.binary_cases(d)) for d in (3, 2, 4, 5)]
    groups += [(f"s = {s}, d = 3", ref.multicomponent_cases(s, count))
               for s, count in ((3, 15), (5, 6), (10, 2))]
    groups += [("s = 4, d = 2", ref.multicomponent_cases(4, 6, d=2))]
    reference = ref.Reference()
    lines = [
        "## HCS solver: float64 against a 50-digit solution (stress grid)",
        "",
        "Max relative error over the converged elements: gamma_i (componentwise), gamma_i - 1 "
        f"(componentwise, cases with alpha >= 1 - 1e-9) and a2 (normwise). Grid: alpha in "
        f"{{{', '.join(map(_value, ref.ALPHAS))}}}, m1/m2 in "
        f"{{{', '.join(map(_value, ref.MASS_RATIOS))}}}, sigma1/sigma2 in "
        f"{{{', '.join(map(_value, ref.DIAMETER_RATIOS))}}}, x1 in "
        f"{{{', '.join(map(_value, ref.FRACTIONS_1))}}}, phi up to 0.45 (d = 3) / 0.6 "
        "(d = 2); multicomponent: random masses 1e-3..1e3, diameters 0.1..10. "
        "Targets: gamma 1e-12, gamma - 1 1e-9.",
        "",
        "| approximation | cases | converged | gamma | gamma - 1 | a2 | not converged |",
        "| --- | --- | ---: | ---: | ---: | ---: | --- |",
    ]
    for approximation in ("maxwellian", "sonine-3.21", "sonine-3.24"):
        for label, cases in groups:
            rows, failures = ref.run_cases(reference, cases, approximation)
            near = [e["gamma-1"] for c, e in rows if c.alpha >= ref.NEAR_ELASTIC]

            def worst(key, rows=rows):
                return f"{max(e[key] for _, e in rows):.1e}" if rows else "-"

            reasons = sorted({reason.split(":")[0] for _, reason in failures})
            lines.append(
                f"| {approximation} | {label} | {len(rows)}/{len(cases)} | {worst('gamma')} | "
                f"{max(near):.1e} | {worst('a2')} | {'; '.join(reasons) or '-'} |"
                if near else
                f"| {approximation} | {label} | {len(rows)}/{len(cases)} | {worst('gamma')} | - | "
                f"{worst('a2')} | {'; '.join(reasons) or '-'} |")
    lines += ["", "Not converged (flagged, never a NaN presented as a result): Eq. 3.21 has no "
              "HCS solution for a heavy dilute species (x_1 = 1e-12, m1/m2 = 1e3) deep in the "
              "divergent region, where its a2 grows without bound with its temperature."]
    return lines


def main() -> str:
    """The markdown section of this benchmark."""
    return "\n".join(performance_section() + [""] + stability_section()) + "\n"


if __name__ == "__main__":
    print(main())
