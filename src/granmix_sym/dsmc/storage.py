"""Atomic .npz files for DSMC results and checkpoints.

A file is written through a temporary file ``.NAME.tmp-PID`` in the same folder and moved into
place with os.replace, so a reader (or a resumed run) never sees a half-written file. A process
killed during a write (SIGKILL) leaves its temporary file behind; the next write beside it
removes the temporaries of processes that no longer exist (:func:`remove_stale_temporaries`).
"""

from __future__ import annotations

import json
import os
import re
import zipfile
import zlib
from pathlib import Path

import numpy as np


def temporary_path(path: str | os.PathLike, pid: int | None = None) -> Path:
    """The temporary file through which ``path`` is written by process ``pid`` (default: this)."""
    path = Path(path)
    return path.with_name(f".{path.name}.tmp-{os.getpid() if pid is None else pid}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return True
    except (OverflowError, ValueError):  # not a valid pid: no such process
        return False
    return True


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Delete the temporary files of ``path`` left by processes that no longer run (a run
    killed while writing); the temporaries of running processes are kept. The removed paths."""
    path = Path(path)
    pattern = re.compile(rf"^\.{re.escape(path.name)}\.tmp-(\d+)$")
    removed = []
    try:
        entries = list(os.scandir(path.parent))
    except OSError:
        return removed
    for entry in entries:
        match = pattern.match(entry.name)
        if match and not _alive(int(match.group(1))) and entry.is_file(follow_symlinks=False):
            try:
                os.unlink(entry.path)
            except FileNotFoundError:  # removed by another process meanwhile
                continue
            removed.append(Path(entry.path))
    return removed


def check_writable(path: str | os.PathLike, what: str) -> Path:
    """Raise ValueError (naming ``what`` and the path) unless ``path`` can be written atomically:
    its folder exists and takes new files, and ``path`` is not a folder. Creates and removes
    the temporary file of :func:`atomic_savez` as the probe."""
    path = Path(path)
    parent = path.parent
    try:
        if path.is_dir():
            raise ValueError(f"{what} {path} is a directory; give a file name")
        if not parent.exists():
            raise ValueError(f"{what} {path}: directory {parent} does not exist")
        if not parent.is_dir():
            raise ValueError(f"{what} {path}: {parent} is not a directory")
        fd = os.open(temporary_path(path), os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:  # our own temporary (a write of this process): writable
        return path
    except OSError as error:  # no permission, read-only, /proc, name too long, ...
        raise ValueError(f"{what} {path}: cannot write in {parent} ({error.strerror})") from None
    os.close(fd)
    os.unlink(temporary_path(path))
    return path


def atomic_savez(path: str | os.PathLike, arrays: dict[str, np.ndarray]) -> None:
    """Write arrays to path as .npz through a temporary file in the same folder + os.replace,
    so a reader (or a resumed run) never sees a half-written file; stale temporaries of killed
    processes beside it are removed first."""
    path = Path(path)
    remove_stale_temporaries(path)
    tmp = temporary_path(path)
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
    """Read every array of an .npz file (no pickles); ValueError naming the file if it is not
    a readable .npz archive (empty, truncated, another format)."""
    try:
        loaded = np.load(path, allow_pickle=False)
        if not isinstance(loaded, np.lib.npyio.NpzFile):
            raise ValueError("a single .npy array, not an .npz archive")
        with loaded as data:
            return {k: data[k] for k in data.files}
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile, zlib.error) as error:
        reason = getattr(error, "strerror", None) or str(error) or type(error).__name__
        raise ValueError(f"{path} is not a readable .npz file ({reason})") from None


def to_json_array(obj) -> np.ndarray:
    """A JSON-serialisable object stored as a 0-d string array (readable without pickles)."""
    return np.array(json.dumps(obj))


def from_json_array(arr: np.ndarray):
    """Inverse of to_json_array; ValueError unless ``arr`` is a 0-d string array holding JSON."""
    if not isinstance(arr, np.ndarray) or arr.ndim != 0 or arr.dtype.kind != "U":
        raise ValueError("expected a 0-d string array holding JSON")
    return json.loads(str(arr[()]))
