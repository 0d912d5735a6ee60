"""Scenes and specialised kernels: what a scene skips, and what that and d-substitution save.

1. Generic-d kernels against the kernels with d substituted (generated/<name>_d<d>.py), on
   the same random pair arguments (best of 5 calls).
2. A scene asking only for Maxwellian gamma over 1e6 mixtures against one asking for every
   output available to a dense scene over the same sweep (DSMC excluded: one simulation per
   point), each in a fresh process: wall time, peak RSS, largest per-node peak (tracemalloc).
3. The trace of every example scene in scenes/: nodes evaluated, nodes skipped.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from granmix_sym import specialised

ROOT = Path(__file__).resolve().parents[1]
SWEEP = """
[mixture]
d = 3
masses = [2.0, 1.0]
diameters = [1.0, 1.0]
fractions = [0.5, 0.5]
alpha = 0.9
phi = 0.1

[[sweep]]
name = "alpha"
parameter = "alpha"
range = {{ start = 0.5, stop = 1.0, num = {n} }}

[[sweep]]
name = "mass_ratio"
parameter = "masses[1]"
logrange = {{ start = 0.1, stop = 10.0, num = {n} }}
"""
EVERY_DENSE = [
    f"{q}[{a}]" for a in ("maxwellian", "sonine-3.21", "sonine-3.24")
    for q in ("gamma", "a2", "zeta", "converged", "temperature_ratio", "integrals", "eta",
              "eta_kinetic", "eta_collisional", "eta_b", "eta_b_prime", "eta_b_second", "varpi",
              "zeta_U", "zeta10", "zeta11", "p_star")
] + ["eta[equipartition]", "chi"]
_RUN = """
import json, re, sys, time
from granmix_sym.scenes import parse, run
scene = parse(sys.stdin.read())
start = time.perf_counter()
result = run(scene)
seconds = time.perf_counter() - start
rss = int(re.search(r"VmHWM:\\s+(\\d+) kB", open("/proc/self/status").read()).group(1))
print(json.dumps({"seconds": seconds, "rss": rss,
                  "node_peak": max(e.peak_bytes for e in result.trace),
                  "nodes": len(result.trace)}))
"""
"""Peak RSS from VmHWM: getrusage's ru_maxrss is inherited across fork + exec, so a child
of the (large) bench process would report the parent's peak."""


def _best(fn, *args, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - start)
    return min(times)


def kernel_table(n: int = 200_000) -> list[str]:
    """Generic against specialised timing of every kernel for d = 2, 3."""
    rng = np.random.default_rng(0)
    lines = ["| kernel | d | generic (ms) | specialised (ms) | speed-up |", "|---|---|---|---|---|"]
    total = {2: [0.0, 0.0], 3: [0.0, 0.0]}
    for name, module in sorted(specialised.kernel_modules().items()):
        args = [rng.uniform(0.2, 2.0, n) for a in module.INPUTS if a != "d"]
        for d in (2, 3):
            special = module.SPECIALISED[d].evaluate
            generic = _best(module.evaluate, *args, d)
            fast = _best(special, *args)
            total[d][0] += generic
            total[d][1] += fast
            lines.append(f"| {name} | {d} | {generic * 1e3:.1f} | {fast * 1e3:.1f} | "
                         f"{generic / fast:.2f} |")
    for d, (generic, fast) in total.items():
        lines.append(f"| **all kernels** | {d} | {generic * 1e3:.1f} | {fast * 1e3:.1f} | "
                     f"**{generic / fast:.2f}** |")
    return lines


def _scene_run(outputs: list[str], n: int, kernels: str = "auto", trace: bool = False) -> dict:
    text = (f"name = \"bench\"\noutputs = {json.dumps(outputs)}\n"
            f"[run]\nkernels = \"{kernels}\"\ntrace_memory = {json.dumps(trace)}\n"
            + SWEEP.format(n=n))
    out = subprocess.run([sys.executable, "-c", _RUN], input=text, capture_output=True,
                         text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout)


def scene_cost_table(n: int = 1000) -> list[str]:
    """Maxwellian-gamma-only against every output, over n x n mixtures."""
    gamma = _scene_run(["gamma[maxwellian]"], n)
    rows = [("Maxwellian gamma only", gamma),
            ("Maxwellian gamma only, generic kernels",
             _scene_run(["gamma[maxwellian]"], n, kernels="generic")),
            ("Maxwellian gamma only, per-node memory traced",
             _scene_run(["gamma[maxwellian]"], n, trace=True))]
    every = _scene_run(EVERY_DENSE, n)
    rows.append((f"every dense output ({len(EVERY_DENSE)} requested)", every))
    lines = [f"{n * n:.0e} mixtures (alpha x m1/m2, d = 3, phi = 0.1), each scene in a fresh "
             "process (peak RSS includes the imports); `[run] trace_memory = false` except "
             "where noted.", "",
             "| scene | nodes | wall time (s) | us / mixture | peak RSS (MiB) | "
             "largest node peak (MiB, traced) |", "|---|---|---|---|---|---|"]
    for label, r in rows:
        peak = f"{r['node_peak'] / 2**20:.0f}" if r["node_peak"] else "-"
        lines.append(f"| {label} | {r['nodes']} | {r['seconds']:.2f} | "
                     f"{r['seconds'] / n**2 * 1e6:.2f} | {r['rss'] / 1024:.0f} | {peak} |")
    lines += ["", f"Gamma-only scene is **{every['seconds'] / gamma['seconds']:.1f}x** faster "
              "than the every-output scene (target >= 5x)."]
    return lines


def skipped_table() -> list[str]:
    """Nodes evaluated and skipped by every example scene (fig1's DSMC shortened)."""
    import dataclasses

    from granmix_sym.scenes import load, run

    lines = ["| scene | evaluated | skipped | Sonine nodes | transport nodes | chi |",
             "|---|---|---|---|---|---|"]
    for path in sorted((ROOT / "scenes").glob("*.toml")):
        scene = load(path)
        if scene.dsmc:
            scene = dataclasses.replace(scene, dsmc={"particles": 200,
                                                     "collisions_per_particle": 4,
                                                     "replicas": 1})
        result = run(scene)
        done = set(result.evaluated)
        sonine = sorted(n for n in done if "sonine" in n)
        transport = sorted(n for n in done if n.split("[")[0] in
                           ("context", "shear", "bulk", "diffusion", "tracer"))
        lines.append(f"| {scene.name} | {', '.join(result.evaluated)} | "
                     f"{len(result.skipped)} of {len(result.skipped) + len(done)} | "
                     f"{'yes' if sonine else 'skipped'} | "
                     f"{'yes' if transport else 'skipped'} | "
                     f"{'yes' if 'chi' in done else 'skipped'} |")
    return lines


def main() -> str:
    """The markdown section of the report."""
    lines = ["## Scenes and specialised kernels (bench/bench_scenes.py)", "",
             "### Generic-d against d-substituted kernels", "",
             "200000 random pair arguments per call, best of 5.", "", *kernel_table(), "",
             "### What a scene costs: only what it asks for", "", *scene_cost_table(), "",
             "### What each example scene evaluated and skipped", "", *skipped_table(), ""]
    return "\n".join(lines)


if __name__ == "__main__":
    print(main())
