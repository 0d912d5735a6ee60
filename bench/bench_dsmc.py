"""DSMC benchmark: collision throughput and the statistical error of T_1/T_2 versus cost.

Prints a markdown section (about a minute). Run with `python -m bench` (all benches) or
`python -m bench.bench_dsmc`. Also writes bench/dsmc_error_vs_cost.png when matplotlib is
installed.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path

from granmix_sym import Mixture
from granmix_sym.dsmc import accel, simulate
from granmix_sym.hcs import hcs

BINARY = Mixture([3.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8)  # fig. 3, m1/m2 = 3, alpha = 0.8
PLOT = Path(__file__).resolve().parent / "dsmc_error_vs_cost.png"


def _throughput(report: Callable[[str], None]) -> None:
    cores = os.cpu_count() or 1
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    report(f"Whole runs (sampling and bookkeeping included), {cores} cores shared with whatever "
           f"else runs (1-min load average at start: {load:.2f}). collisions/s is wall clock; "
           "per CPU-second divides by the process CPU time (all threads), i.e. the rate of one "
           "core that the run has to itself.")
    report("")
    report("| backend | N | replicas x threads | collisions | wall time (s) | collisions/s |"
           " per CPU-second |")
    report("|---|---:|---:|---:|---:|---:|---:|")
    runs = []
    if accel.AVAILABLE:
        runs += [("numba", n, cpp, r, t) for n, cpp in ((100_000, 40), (1_000_000, 8))
                 for r, t in ((1, 1), (cores, cores))]
    runs += [("numpy", n, 2, 1, 1) for n in (100_000, 1_000_000)]
    warm = set()
    for backend, n, cpp, replicas, threads in runs:
        if backend not in warm:  # JIT / import warm-up
            simulate(BINARY, 1000, 1, 1, backend=backend)
            warm.add(backend)
        cpu = time.process_time()
        res = simulate(BINARY, n, cpp, replicas, seed=1, backend=backend, threads=threads)
        cpu = time.process_time() - cpu
        report(f"| {backend} | {n:.0e} | {replicas} x {threads} | {res.collisions} | "
               f"{res.wall_time_s:.2f} | {res.collisions / res.wall_time_s:.3g} | "
               f"{res.collisions / cpu:.3g} |")


def _error_vs_cost(report: Callable[[str], None]) -> list[tuple[float, float, str]]:
    report("| N | collisions per particle | replicas | wall time (s) | T1/T2 | std. error |"
           " rel. error |")
    report("|---:|---:|---:|---:|---:|---:|---:|")
    rows = []
    for n, cpp in ((10_000, 50), (10_000, 200), (100_000, 50), (100_000, 200)):
        start = time.perf_counter()
        res = simulate(BINARY, n, cpp, 4, seed=2)
        wall = time.perf_counter() - start
        r = res.ratio()
        rows.append((wall, float(r.stderr / r.mean), f"N={n:.0e}, {cpp} coll./particle"))
        report(f"| {n:.0e} | {cpp} | 4 | {wall:.1f} | {r.mean:.4f} | {r.stderr:.4f} | "
               f"{r.stderr / r.mean:.3%} |")
    return rows


def _theory(report: Callable[[str], None]) -> list[tuple[float, float, str]]:
    res = simulate(BINARY, 200_000, 200, 4, seed=3)
    r = res.ratio()
    report(f"DSMC reference T1/T2 = {r.mean:.5f} +- {r.stderr:.5f} "
           f"({res.wall_time_s:.0f} s, N = 2e5, 200 collisions/particle, 4 replicas)")
    report("")
    report("| theory | time per call (ms) | T1/T2 | error vs DSMC | error / DSMC std. error |")
    report("|---|---:|---:|---:|---:|")
    rows = []
    for approx in ("maxwellian", "sonine-3.21", "sonine-3.24"):
        hcs(BINARY, approximation=approx)  # warm-up
        calls = 20
        start = time.perf_counter()
        for _ in range(calls):
            sol = hcs(BINARY, approximation=approx)
        sec = (time.perf_counter() - start) / calls
        ratio = float(sol.temperature_ratio(0, 1))
        err = (ratio - r.mean) / r.mean
        rows.append((sec, abs(err), approx))
        report(f"| {approx} | {1e3 * sec:.2f} | {ratio:.5f} | {err:+.3%} | "
               f"{(ratio - r.mean) / r.stderr:+.1f} |")
    return rows


def _plot(dsmc: list[tuple[float, float, str]], theory: list[tuple[float, float, str]]) -> bool:
    try:
        import matplotlib
    except ImportError:
        return False
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.loglog([w for w, _, _ in dsmc], [e for _, e, _ in dsmc], "o-", label="DSMC std. error")
    for w, e, label in dsmc:
        ax.annotate(label, (w, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
    for w, e, label in theory:
        ax.loglog([w], [max(e, 1e-6)], "s", label=f"{label} (error vs DSMC)")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(r"relative error of $T_1/T_2$")
    ax.set_title(r"binary $m_1/m_2=3$, $\alpha=0.8$, $d=3$", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(PLOT, dpi=120)
    plt.close(fig)
    return True


def run(report: Callable[[str], None] = print) -> None:
    """Write the DSMC section of the benchmark report (markdown) through `report`."""
    report("## DSMC (homogeneous cooling state, binary m1/m2 = 3, alpha = 0.8, d = 3)")
    report(f"numba available: {accel.AVAILABLE}; default sub-step (collisions per particle): "
           "3e-4 (numba), 3e-3 (numpy)")
    report("")
    report("### Collision throughput")
    _throughput(report)
    report("")
    report("### Statistical error of T1/T2 versus N and run length")
    dsmc = _error_vs_cost(report)
    report("")
    report("### Theory against DSMC: cost and error")
    theory = _theory(report)
    if _plot(dsmc, theory):
        report("")
        report(f"Plot: bench/{PLOT.name}")


def main() -> None:
    """Print the DSMC benchmark section."""
    run()


if __name__ == "__main__":
    main()
