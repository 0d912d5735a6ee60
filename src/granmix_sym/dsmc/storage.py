"""Atomic .npz files for DSMC results and checkpoints."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np


def atomic_savez(path: str | os.PathLike, arrays: dict[str, np.ndarray]) -> None:
    """Write arrays to path as .npz through a temporary file in the same folder + os.replace,
    so a reader (or a resumed run) never sees a half-written file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def load_npz(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read every array of an .npz file (no pickles)."""
    with np.load(path, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def to_json_array(obj) -> np.ndarray:
    """A JSON-serialisable object stored as a 0-d string array (readable without pickles)."""
    return np.array(json.dumps(obj))


def from_json_array(arr: np.ndarray):
    """Inverse of to_json_array."""
    return json.loads(str(arr[()]))
