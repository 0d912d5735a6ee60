"""Shared pieces of the figures: a figure's scene and its theory result, the Agg pyplot and
output.

Every figure is defined by its scene file (scenes/<name>.toml: mixture, sweep, outputs and the
DSMC runs of its symbols); a figure module only draws the scene's results.
"""

from __future__ import annotations

import dataclasses
import textwrap
from pathlib import Path

import numpy as np

from granmix_sym.scenes import Scene, SceneResult, load, run

SCENES_DIR = Path(__file__).resolve().parents[3] / "scenes"
"""The scene files of the figures (scenes/ of the source checkout)."""


def load_scene(name: str) -> Scene:
    """The scene SCENES_DIR/<name>.toml."""
    return load(SCENES_DIR / f"{name}.toml")


def scene_names() -> list[str]:
    """The scenes of every figure (the modules' FIGURES tables), in module order."""
    from granmix_sym.figures import review_figures

    names: list[str] = []
    for scenes in review_figures().values():
        names += [n for n in scenes if n not in names]
    return names


def theory(scene: Scene) -> SceneResult:
    """The scene's results without its "dsmc" output (the DSMC symbols come from the cache of
    granmix_sym.figures.dsmc_points)."""
    outputs = tuple(o for o in scene.outputs if o != "dsmc")
    return run(dataclasses.replace(scene, outputs=outputs, trace_memory=False))


def prepare(name: str) -> tuple:
    """(pyplot, the scene ``name``, its :func:`theory` result): the start of every figure."""
    scene = load_scene(name)
    return pyplot(), scene, theory(scene)


def along(result: SceneResult, key: str, x: str, **at: float) -> np.ndarray:
    """result.data[key] along the axis x (first dimension), every other axis at the value
    given for it in ``at``; species dimensions trail."""
    index = tuple(slice(None) if name == x else int(np.flatnonzero(values == at[name])[0])
                  for name, values in result.axes.items())
    return result.data[key][index]


def relative(result: SceneResult, y: np.ndarray, x: str) -> np.ndarray:
    """y (along the axis x) divided by its value at x = [figure] relative_to of the scene."""
    k = int(np.flatnonzero(result.axes[x] == result.scene.figure.relative_to)[0])
    return y / y[k]


def caption(text: str, width: int = 60) -> str:
    """text (a scene's description) wrapped to lines of at most width characters."""
    return "\n".join(textwrap.wrap(text, width))


def gid(key: str, **coordinates: float) -> str:
    """The id of a plotted line: the data key and the values of the other axes."""
    return " ".join([key, *(f"{name}={value:g}" for name, value in coordinates.items())])


def save(fig, outdir: str | Path, name: str) -> Path:
    """Write fig as outdir/name.png (120 dpi) and close it."""
    import matplotlib.pyplot as plt

    path = Path(outdir) / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def pyplot():
    """matplotlib.pyplot on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
