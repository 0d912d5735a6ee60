"""Scenes: one study in one TOML file, computed as exactly the closure of what it asks for.

    >>> from granmix_sym import scenes
    >>> scene = scenes.load("scenes/fig3.toml")          # doctest: +SKIP
    >>> result = scenes.run(scene)                       # or run(scene, dask=True)
    >>> result.data["temperature_ratio[sonine-3.24]"]    # shape: the sweep's
    >>> result.evaluated, result.skipped                 # the trace, what was not needed
    >>> scenes.write(result, Path("out"))                # CSV + JSON (+ netCDF, figure)

Format reference: docs/scenes.md. The named quantities and their dependencies: graph.py.
"""

from granmix_sym.scenes.errors import SceneError
from granmix_sym.scenes.graph import QUANTITIES, Node, resolve, table
from granmix_sym.scenes.runner import SceneResult, run
from granmix_sym.scenes.spec import Scene, load, parse
from granmix_sym.scenes.writers import write

__all__ = ["QUANTITIES", "Node", "Scene", "SceneError", "SceneResult", "load", "parse",
           "resolve", "run", "table", "write"]
