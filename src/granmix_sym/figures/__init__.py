"""The review's figures as PNGs: ``python -m granmix_sym.figures`` (``make figures``).

Each figure is defined by its scene file (scenes/<name>.toml): mixture, sweep, outputs and the
DSMC runs of its symbols ([dsmc]). A figure module only draws: ``FIGURES`` maps each PNG it
writes (file stem) to its scenes, and ``draw(outdir[, full]) -> {stem: matplotlib Figure}``
draws them from the scenes' results (granmix_sym.scenes.run) and the cached DSMC symbols.
:func:`run` calls the modules in order, the DSMC cache (dsmc_points, ``main(outdir, full)``)
first so that the figures can overlay its symbols. Modules: hcs_* (theory of Sec. 4: figs. 2,
3, 4, 6 and the ternaries), dsmc_fig1 (fig. 1), transport_* (Secs. 6-7). matplotlib, Agg.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable
from pathlib import Path

FIRST = ("dsmc_points",)
"""Modules run before all others (data the figures read)."""


def review_figures() -> dict[str, tuple[str, ...]]:
    """PNG stem -> the scenes it is drawn from, over every figure module."""
    out: dict[str, tuple[str, ...]] = {}
    for name in modules():
        out |= getattr(importlib.import_module(f"{__name__}.{name}"), "FIGURES", {})
    return out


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
    from granmix_sym.figures._scene import save

    written = []
    for name in selected:
        module = importlib.import_module(f"{__name__}.{name}")
        if hasattr(module, "draw"):
            figures = module.draw(outdir, **_full(module.draw, full))
            paths = [save(fig, outdir, stem) for stem, fig in figures.items()]
        else:
            paths = module.main(outdir, **_full(module.main, full))
        log(f"{name}: " + ", ".join(str(p) for p in paths))
        written += paths
    return written


def _full(function: Callable, full: bool) -> dict:
    """{"full": full} if function takes it, else {}."""
    return {"full": full} if "full" in inspect.signature(function).parameters else {}
