"""`python -m bench [NAME ...]`: run the bench_*.py modules, write bench/REPORT.md.

Each module defines main() that prints (or returns) a markdown section. Sections are
collected in module-name order; numbers are from this one run on this machine.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run(names: list[str]) -> str:
    """Run the named bench modules (all when empty) and return the report text."""
    modules = sorted(p.stem for p in HERE.glob("bench_*.py"))
    if names:
        modules = [m for m in modules if m.removeprefix("bench_") in names or m in names]
    lines = [
        "# granmix_sym benchmark report",
        "",
        f"Machine: {platform.machine()}, {platform.processor() or 'cpu'}, Python "
        f"{platform.python_version()}; ratios are measured in this one run.",
        "",
    ]
    for name in modules:
        t0 = time.perf_counter()
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            returned = importlib.import_module(f"bench.{name}").main()
        section = buf.getvalue() + (returned if isinstance(returned, str) else "")
        sys.stderr.write(f"{name}: {time.perf_counter() - t0:.1f} s\n")
        lines += [section.rstrip(), ""]
    return "\n".join(lines) + "\n"


def main() -> None:
    report = run(sys.argv[1:])
    (HERE / "REPORT.md").write_text(report)
    print(report)


if __name__ == "__main__":
    main()
