"""The C library built at install (src/granmix_sym/csrc, include/granmix.h): where it is.

``pip install`` compiles it into the package as ``_granmix_c*.so`` (setup.py; optional: without
a C compiler there is none and the NumPy path is used). Other codes compile against
:func:`c_include_dir` and link :func:`c_library`, as they would use ``numpy.get_include()``.
"""

from __future__ import annotations

import ctypes
from functools import cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def c_include_dir() -> str:
    """The directory of the installed header granmix.h (``-I`` for a C or Fortran code)."""
    return str(_PACKAGE / "include")


def c_library() -> str | None:
    """Path of the installed shared library (granmix.h's functions), None when the install
    built none (no C compiler)."""
    found = sorted(_PACKAGE.glob("_granmix_c*.so")) + sorted(_PACKAGE.glob("_granmix_c*.pyd"))
    return str(found[0]) if found else None


@cache
def load() -> ctypes.CDLL | None:
    """The library loaded with ctypes (once per process; calls release the GIL), or None."""
    path = c_library()
    return None if path is None else ctypes.CDLL(path)
