"""The review's figures as PNGs: ``python -m granmix_sym.figures`` (``make figures``).

Every public module of this package is one figure (or one data cache) with
``main(outdir[, full]) -> list[Path]`` writing its files into ``outdir``; :func:`run` calls them
in order, the DSMC cache (dsmc_points) first so that the theory figures can overlay its symbols.
Modules: hcs_* (theory of Sec. 4: figs. 2, 3, 4, 6 and the ternaries), dsmc_* (DSMC symbols
and fig. 1), transport_* (Secs. 6-7). matplotlib, Agg backend.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable
from pathlib import Path

FIRST = ("dsmc_points",)
"""Modules run before all others (data the figures read)."""


def modules() -> list[str]:
    """Names of the figure modules, in run order."""
    names = sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))
    return [n for n in FIRST if n in names] + [n for n in names if n not in FIRST]


def run(outdir: str | Path, names: list[str] | None = None, full: bool = False,
        log: Callable[[str], None] = print) -> list[Path]:
    """Run the figure modules (all, or those named) into outdir; returns the files written.

    full: passed to the modules that accept it (the DSMC budget of the review, hours).
    """
    selected = modules() if not names else names
    unknown = set(selected) - set(modules())
    if unknown:
        raise ValueError(f"unknown figure modules {sorted(unknown)}; known: {modules()}")
    written = []
    for name in selected:
        main = importlib.import_module(f"{__name__}.{name}").main
        kwargs = {"full": full} if "full" in inspect.signature(main).parameters else {}
        paths = main(outdir, **kwargs)
        log(f"{name}: " + ", ".join(str(p) for p in paths))
        written += paths
    return written
