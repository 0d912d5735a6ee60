"""Kernels specialised to a dimension d: the pre-generated ones and a registry of those
generated on demand (standard library only; SymPy only to generate).

Every generated kernel with the scalar input d lists its pre-generated specialisations in a
read-only table ``SPECIALISED`` (d -> module; d = 2, 3 in this repository). Kernels for other
dimensions are generated on demand into a cache and registered here, in a registry owned by
the runtime and guarded by a lock; generated modules are never modified. Which kernel a call
evaluates is decided by granmix_sym.kernels from the RuntimeConfig it is given.

    ensure_specialised(4)       # generate (needs the 'derive' extra) or load, then register
    load_cached(4)              # register those already in the cache; never imports SymPy

Cache: ``RuntimeConfig.cache_dir`` (default: $GRANMIX_CACHE_DIR, else
$XDG_CACHE_HOME/granmix_sym, else ~/.cache/granmix_sym); file kernels/<name>_d<d>-<key>.py,
where the key hashes the generator version and the kernel's input hash (its derivation, the
symbolic engine and the code generator, see codegen/input_hash.py) with d, so a stale kernel
is never loaded.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType

from granmix_sym.config import RuntimeConfig, resolve
from granmix_sym.manifest import GENERATOR_VERSION, KernelEntry, read_manifest, sha256_bytes

PACKAGE = "granmix_sym.generated"


class SpecialisationUnavailable(RuntimeError):
    """Kernels for a dimension cannot be generated here (no SymPy or no derivations)."""


class Registry:
    """(kernel name, d) -> module of the kernel specialised to d, for the kernels generated on
    demand; every access holds the lock, so threads may look up and register concurrently."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.generation_lock = threading.Lock()
        """Held while kernels are generated (one generation at a time)."""
        self._modules: dict[tuple[str, int], ModuleType] = {}

    def get(self, name: str, d: int) -> ModuleType | None:
        """The registered kernel ``name`` specialised to ``d``, or None."""
        with self._lock:
            return self._modules.get((name, d))

    def register(self, name: str, d: int, module: ModuleType) -> None:
        """Register ``module`` as the kernel ``name`` specialised to ``d``."""
        with self._lock:
            self._modules.setdefault((name, d), module)

    def dims(self, name: str) -> tuple[int, ...]:
        """The dimensions registered for the kernel ``name``."""
        with self._lock:
            return tuple(sorted(d for n, d in self._modules if n == name))


REGISTRY = Registry()
"""The registry of this process."""


def kernel_name(module: ModuleType) -> str:
    """The kernel name of a generated module (granmix_sym.generated.zeta0 -> zeta0)."""
    return module.__name__.rpartition(".")[2]


def lookup(module: ModuleType, d: float) -> ModuleType | None:
    """The kernel of the generic module ``module`` specialised to ``d``: pre-generated or
    registered, else None (also for kernels without the input d)."""
    table = getattr(module, "SPECIALISED", None)
    if table is None or float(d) != int(d):
        return None
    return table.get(int(d)) or REGISTRY.get(kernel_name(module), int(d))


def kernel_modules() -> dict[str, ModuleType]:
    """name -> generic kernel module, for every kernel that can be specialised (has d)."""
    package = importlib.import_module(PACKAGE)
    modules = {name: importlib.import_module(f"{PACKAGE}.{name}") for name in package.KERNELS}
    return {name: m for name, m in modules.items() if hasattr(m, "SPECIALISED")}


def specialised_dims() -> dict[str, tuple[int, ...]]:
    """name -> the dimensions with a specialised kernel now (pre-generated or registered)."""
    return {name: tuple(sorted({*m.SPECIALISED, *REGISTRY.dims(name)}))
            for name, m in kernel_modules().items()}


def cache_key(entry: KernelEntry, d: int) -> str:
    """Content hash naming the cached kernel ``entry`` specialised to ``d``."""
    text = f"granmix_sym specialised kernel\n{GENERATOR_VERSION}\n{entry.input_hash}\n{d}\n"
    return sha256_bytes(text.encode())[:20]


def cached_path(entry: KernelEntry, d: int, config: RuntimeConfig | None = None) -> Path:
    """Where the kernel ``entry`` specialised to ``d`` is cached (in config.cache_dir)."""
    return resolve(config).cache_dir / "kernels" / f"{entry.name}_d{d}-{cache_key(entry, d)}.py"


def load_cached(d: int, *, config: RuntimeConfig | None = None) -> list[str]:
    """Register every kernel specialised to ``d`` found in the cache of ``config`` (never
    imports SymPy); returns the names registered."""
    config = resolve(config)
    registered = []
    entries = _entries()
    for name, module in kernel_modules().items():
        if lookup(module, d) is not None:
            continue
        path = cached_path(entries[name], d, config)
        if path.is_file():
            REGISTRY.register(name, d, _load(path))
            registered.append(name)
    return registered


def ensure_specialised(
    d: int,
    names: Sequence[str] | None = None,
    log: Callable[[str], None] | None = None,
    *,
    config: RuntimeConfig | None = None,
) -> list[str]:
    """Make the kernels ``names`` (default: all) specialised to ``d`` available: pre-generated,
    cached, or generated now into the cache of ``config`` (needs SymPy and the repository's
    derivations/). Returns the names generated by this call."""
    if isinstance(d, bool) or not isinstance(d, int | float) or int(d) != d or d < 1:
        raise ValueError(f"d must be an integer >= 1, got {d!r}")
    d, config = int(d), resolve(config)
    modules = kernel_modules()
    unknown = set(names or ()) - set(modules)
    if unknown:
        raise ValueError(f"no specialisable kernel named {', '.join(sorted(unknown))}")
    wanted = modules if names is None else {name: modules[name] for name in names}
    with REGISTRY.generation_lock:
        load_cached(d, config=config)
        missing = [name for name, m in wanted.items() if lookup(m, d) is None]
        if not missing:
            return []
        entries = _entries()
        build = _builder()
        for name in missing:
            path = cached_path(entries[name], d, config)
            if log:
                log(f"generating kernel {name} specialised to d = {d} into {path}")
            _write_atomic(path, build(entries[name], d))
            REGISTRY.register(name, d, _load(path))
    return missing


def _entries() -> dict[str, KernelEntry]:
    package = importlib.import_module(PACKAGE)
    return read_manifest(Path(package.__file__).parent).kernels


def _builder() -> Callable[[KernelEntry, int], str]:
    """A function (manifest entry, d) -> source of the specialised kernel, or a clear error."""
    try:
        import jinja2  # noqa: F401
        import sympy  # noqa: F401
    except ImportError as error:
        raise SpecialisationUnavailable(
            "generating specialised kernels needs SymPy and Jinja2: install the 'derive' extra "
            "(pip install 'granmix_sym[derive]'), or use the generic kernels"
        ) from error
    from granmix_sym.codegen.on_demand import specialised_source

    return specialised_source


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _load(path: Path) -> ModuleType:
    name = f"_granmix_specialised_{path.stem.replace('-', '_')}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[name] = module
    return module
