"""Writing scene results: CSV and JSON (default), netCDF via xarray, a figure via matplotlib.

Columns and variables are named after the outputs; species indices are numbered from 1 as in
the review: ``gamma[maxwellian]_1``, ``D[maxwellian]_1_2``, ``dsmc.gamma_2``. Every format
carries the per-point flag ``converged`` (SceneResult.converged): a CSV column of 1/0 after the
axes, a JSON array of booleans, a netCDF variable; the figure leaves unconverged points out.
"""

from __future__ import annotations

import csv
import importlib.util
import itertools
import json
import math
from pathlib import Path

import numpy as np

from granmix_sym.scenes.runner import SceneResult


def columns(result: SceneResult) -> dict[str, np.ndarray]:
    """Column name -> values over the flattened sweep points (axes first, then ``converged``
    (bool), then the data)."""
    n = math.prod(result.shape)
    cols = {name: v.reshape(n) for name, v in sweep_coordinates(result).items()}
    cols["converged"] = result.converged.reshape(n)
    for key, value in result.data.items():
        trailing = value.shape[len(result.shape):]
        flat = value.reshape(n, *trailing)
        for index in itertools.product(*(range(k) for k in trailing)):
            suffix = "".join(f"_{i + 1}" for i in index)
            cols[key + suffix] = flat[(slice(None), *index)]
    return cols


def sweep_coordinates(result: SceneResult) -> dict[str, np.ndarray]:
    """Axis name -> its value at every sweep point, shape ``result.shape``."""
    if result.scene.sweep.combine == "zip":
        return dict(result.axes)
    grids = np.meshgrid(*result.axes.values(), indexing="ij")
    return dict(zip(result.axes, grids, strict=True))


def write_csv(result: SceneResult, path: Path) -> Path:
    """One row per sweep point; floats written with repr (round-trip exact), converged as 1/0."""
    cols = columns(result)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(cols)
        for row in zip(*cols.values(), strict=True):
            writer.writerow(str(int(v)) if isinstance(v, np.bool_) else repr(float(v))
                            for v in row)
    return path


def trace_records(result: SceneResult) -> list[dict]:
    """The trace as JSON-ready records."""
    return [{"node": e.node, "chunks": e.chunks, "seconds": e.seconds,
             "peak_bytes": e.peak_bytes} for e in result.trace]


def write_json(result: SceneResult, path: Path) -> Path:
    """Scene metadata, axes, converged (nested booleans of the sweep shape), data (nested
    lists, NaN as null), trace and skipped nodes."""

    def clean(value: np.ndarray):
        return np.where(np.isfinite(value), value, None).tolist()

    document = {
        "scene": result.scene.name,
        "description": result.scene.description,
        "source": result.scene.source,
        "combine": result.scene.sweep.combine,
        "shape": list(result.shape),
        "axes": {k: v.tolist() for k, v in result.axes.items()},
        "converged": result.converged.tolist(),
        "data": {k: clean(v) for k, v in result.data.items()},
        "trace": trace_records(result),
        "skipped": list(result.skipped),
    }
    path.write_text(json.dumps(document, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    return path


def to_xarray(result: SceneResult):
    """An xarray Dataset with the sweep axes as labelled dimensions (needs xarray)."""
    import xarray as xr

    if result.scene.sweep.combine == "zip":
        dims = ("point",)
        coords = {name: ("point", values) for name, values in result.axes.items()}
    else:
        dims = tuple(result.axes)
        coords = dict(result.axes)
    variables = {}
    for key, value in result.data.items():
        trailing = value.shape[len(result.shape):]
        species = ("species", "partner")[: len(trailing)]
        variables[key] = (dims + species, value)
    variables["converged"] = (dims, result.converged)
    attrs = {"scene": result.scene.name, "description": result.scene.description,
             "trace": json.dumps(trace_records(result))}
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def write_netcdf(result: SceneResult, path: Path) -> Path:
    """The :func:`to_xarray` dataset as netCDF (needs the 'netcdf' extra)."""
    try:
        dataset = to_xarray(result)
    except ImportError as error:
        raise RuntimeError("netCDF output needs the 'netcdf' extra: "
                           "pip install 'granmix_sym[netcdf]'") from error
    dataset.to_netcdf(path)
    return path


def write_figure(result: SceneResult, path: Path) -> Path:
    """Plot the figure quantities against the figure's x axis: one line per component and,
    for a 2-D sweep, per value of the other axis (needs matplotlib)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spec = result.scene.figure
    names = list(result.axes)
    x = result.axes[spec.x]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for key in spec.quantities:
        for field, label in _series(result, key):
            trusted = np.where(result.converged, field, np.nan)  # unconverged points left out
            curves = _curves(result, trusted, names.index(spec.x))
            for other, y in curves:
                if spec.relative_to is not None:
                    y = y / y[int(np.argmin(np.abs(x - spec.relative_to)))]
                ax.plot(x, y, label=label + other)
    ax.set_xlabel(spec.x)
    ax.set_ylabel(f"value / value at {spec.x} = {spec.relative_to:g}"
                  if spec.relative_to is not None else "value")
    if spec.logx:
        ax.set_xscale("log")
    ax.set_title(spec.title or result.scene.description[:80])
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _series(result: SceneResult, key: str) -> list[tuple[np.ndarray, str]]:
    """(array over the sweep, label) for every component of output ``key``."""
    fields = [k for k in result.data if k == key or k.startswith(key + ".")]
    out = []
    for name in fields:
        value = result.data[name]
        trailing = value.shape[len(result.shape):]
        for index in itertools.product(*(range(k) for k in trailing)):
            label = name + "".join(f"_{i + 1}" for i in index)
            out.append((value[(..., *index)], label))
    return out


def _curves(result: SceneResult, value: np.ndarray, x_axis: int) -> list[tuple[str, np.ndarray]]:
    if result.scene.sweep.combine == "zip" or len(result.shape) == 1:
        return [("", value)]
    other = 1 - x_axis
    name = list(result.axes)[other]
    moved = np.moveaxis(value, other, 0)
    return [(f", {name} = {v:g}", moved[k]) for k, v in enumerate(result.axes[name])]


EXTRAS = {"netcdf": ("netcdf", ("xarray", "netCDF4")), "figure": ("figures", ("matplotlib",))}
"""Output -> (the extra of granmix_sym that provides it, the modules it needs)."""


def check_extras(formats: tuple[str, ...], figure: bool) -> None:
    """ValueError naming the output and its extra if a module it needs is not installed (called
    before a run, so that a missing extra never costs a result)."""
    wanted = [*formats, *(["figure"] if figure else [])]
    for output in wanted:
        extra, modules = EXTRAS.get(output, ("", ()))
        missing = [m for m in modules if importlib.util.find_spec(m) is None]
        if missing:
            raise ValueError(f"{output} output needs {', '.join(missing)} (the {extra!r} extra: "
                             f"pip install 'granmix_sym[{extra}]'); or leave it out "
                             "(--formats, --no-figure)")


WRITERS = {"csv": ("csv", write_csv), "json": ("json", write_json),
           "netcdf": ("nc", write_netcdf)}


def write(result: SceneResult, directory: Path, formats: tuple[str, ...] | None = None,
          figure: bool = True) -> list[Path]:
    """Write the scene's formats (or ``formats``) and, if asked for, its figure; the paths."""
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in formats or result.scene.formats:
        suffix, writer = WRITERS[fmt]
        written.append(writer(result, directory / f"{result.scene.name}.{suffix}"))
    if figure and result.scene.figure is not None:
        written.append(write_figure(result, directory / result.scene.figure.file))
    return written
