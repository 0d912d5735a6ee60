"""DSMC benchmark: collision throughput and the statistical error of T_1/T_2 versus cost.

Prints a markdown section. Run with `python -m bench` (all benches) or
`python -m bench.bench_dsmc`.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from granmix_sym import Mixture
from granmix_sym.dsmc import accel, simulate

BINARY = Mixture([3.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8)  # fig. 3, m1/m2 = 3, alpha = 0.8


def _throughput(report: Callable[[str], None]) -> None:
    report("| backend | N | collisions | wall time (s) | collisions/s |")
    report("|---|---:|---:|---:|---:|")
    backends = ["numba"] if accel.AVAILABLE else []
    backends.append("numpy")
    for backend in backends:
        for n in (100_000, 1_000_000):
            cpp = (20 if n == 100_000 else 4) if backend == "numba" else 2
            simulate(BINARY, 1000, 1, 1, backend=backend)  # JIT / import warm-up
            res = simulate(BINARY, n, cpp, 1, seed=1, backend=backend)
            report(f"| {backend} | {n:.0e} | {res.collisions} | {res.wall_time_s:.2f} | "
                   f"{res.collisions / res.wall_time_s:.3g} |")


def _error_vs_cost(report: Callable[[str], None]) -> None:
    report("| N | collisions per particle | replicas | wall time (s) | T1/T2 | std. error |"
           " rel. error |")
    report("|---:|---:|---:|---:|---:|---:|---:|")
    for n, cpp in ((10_000, 50), (10_000, 200), (100_000, 50), (100_000, 100)):
        start = time.perf_counter()
        res = simulate(BINARY, n, cpp, 3, seed=2)
        wall = time.perf_counter() - start
        r = res.ratio()
        report(f"| {n:.0e} | {cpp} | 3 | {wall:.1f} | {r.mean:.4f} | {r.stderr:.4f} | "
               f"{r.stderr / r.mean:.2%} |")


def _theory(report: Callable[[str], None]) -> None:
    try:
        from granmix_sym import hcs
    except ImportError:
        report("granmix_sym.hcs is not available: theory cost/error table skipped.")
        return
    solver = getattr(hcs, "hcs", hcs)
    res = simulate(BINARY, 100_000, 100, 3, seed=3)
    r = res.ratio()
    report(f"DSMC reference T1/T2 = {r.mean:.4f} +- {r.stderr:.4f}")
    report("| theory | time per call (ms) | T1/T2 | error vs DSMC |")
    report("|---|---:|---:|---:|")
    for approx in ("maxwellian", "sonine-3.21", "sonine-3.24"):
        start = time.perf_counter()
        sol = solver(BINARY, approximation=approx)
        ms = 1e3 * (time.perf_counter() - start)
        ratio = float(sol.gamma[0] / sol.gamma[1])
        report(f"| {approx} | {ms:.2f} | {ratio:.4f} | {(ratio - r.mean) / r.mean:+.2%} |")


def run(report: Callable[[str], None] = print) -> None:
    """Write the DSMC section of the benchmark report (markdown) through `report`."""
    report("## DSMC (homogeneous cooling state, binary m1/m2 = 3, alpha = 0.8, d = 3)")
    report(f"numba available: {accel.AVAILABLE}; default sub-step 0.003 collisions/particle")
    report("")
    report("### Collision throughput (one core, one replica)")
    _throughput(report)
    report("")
    report("### Statistical error of T1/T2 versus N and run length")
    _error_vs_cost(report)
    report("")
    report("### Theory against DSMC")
    _theory(report)


def main() -> None:
    """Print the DSMC benchmark section."""
    run()


if __name__ == "__main__":
    main()
