"""Building, caching and threading the package's C kernels (the sources under ``csrc/``).

Libraries are compiled with ``gcc -O3 -shared`` (or ``$CC``) into a cache directory
(``$ISODESIGN_CACHE_DIR``, else ``~/.cache/isodesign``) under a name that hashes what the
binary depends on, the bytes of the C sources included. Each build writes to a temporary
directory and renames the result into place, under an exclusive lock file, so concurrent
processes compile a library once and no process ever loads a half-written one.
"""

from __future__ import annotations

import contextlib
import ctypes
import fcntl
import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
import threading
from collections.abc import Callable, Iterator
from importlib import resources
from pathlib import Path
from typing import Any

from isodesign.errors import ModelError

CACHE_ENV = "ISODESIGN_CACHE_DIR"
THREADS_ENV = "ISODESIGN_THREADS"
COMPILER_FLAGS = ("-O3", "-fno-math-errno", "-shared", "-fPIC", "-pthread")

CFunction = Callable[..., Any]
"""A C function of a loaded library, its signature declared (:func:`c_function`)."""


_CALLER = threading.local()


def default_threads() -> int:
    """Threads per batched call: those set for the calling thread by :func:`threads_per_call`,
    else ``$ISODESIGN_THREADS``, else ``$OMP_NUM_THREADS`` (so worker processes started with
    one BLAS thread also run the kernels on one), else up to 2 CPUs."""
    chosen = getattr(_CALLER, "threads", None)
    if chosen is not None:
        return int(chosen)
    for name in (THREADS_ENV, "OMP_NUM_THREADS"):
        value = os.environ.get(name, "")
        if value.strip().isdigit() and int(value) > 0:
            return int(value)
    return max(1, min(2, os.cpu_count() or 1))


@contextlib.contextmanager
def threads_per_call(count: int) -> Iterator[None]:
    """Within the block, the calling thread's kernels run on ``count`` threads (for callers that
    already run several batches side by side on threads)."""
    previous = getattr(_CALLER, "threads", None)
    _CALLER.threads = count
    try:
        yield
    finally:
        _CALLER.threads = previous


def cache_directory() -> Path:
    """Where compiled libraries live: ``$ISODESIGN_CACHE_DIR`` or ``~/.cache/isodesign``."""
    configured = os.environ.get(CACHE_ENV)
    return Path(configured) if configured else Path.home() / ".cache" / "isodesign"


def compiler() -> str | None:
    """The C compiler (``$CC``, else ``gcc``) on the PATH, or None."""
    return shutil.which(os.environ.get("CC", "gcc"))


def source_text(name: str) -> str:
    """The C source ``csrc/<name>`` shipped with the package."""
    return resources.files("isodesign").joinpath("csrc", name).read_text()


def _source_names() -> list[str]:
    folder = resources.files("isodesign").joinpath("csrc")
    return sorted(entry.name for entry in folder.iterdir() if entry.name.endswith((".c", ".h")))


def build_key(compiler_path: str, *parts: str) -> str:
    """A cache key over the bytes of every C source of the package, the compiler's name, the
    flags, the machine and any further ``parts``."""
    digest = hashlib.sha256()
    for name in _source_names():
        digest.update(name.encode() + b"\0" + source_text(name).encode() + b"\0")
    text = "|".join(
        (
            digest.hexdigest(),
            Path(compiler_path).name,
            " ".join(COMPILER_FLAGS),
            platform.machine(),
            *parts,
        )
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


@contextlib.contextmanager
def _lock(target: Path) -> Iterator[None]:
    """An exclusive lock on ``target``'s lock file (other processes wait, then reuse it)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target.with_suffix(".lock"), "w") as stream:
        fcntl.flock(stream, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(stream, fcntl.LOCK_UN)


def ensure_library(target: Path, sources: Callable[[], dict[str, str]], compiler_path: str) -> Path:
    """``target``, compiled first if it is not in the cache.

    Args:
        target: The shared library's path.
        sources: Returns the translation units to compile, file name -> C text; called only
            on a cache miss. They may ``#include`` any file of ``csrc/`` by its name.
        compiler_path: The C compiler.

    Raises:
        ModelError: The compiler failed.
        OSError: The cache directory is not writable.
    """
    if target.exists():
        return target
    with _lock(target):
        if not target.exists():
            _compile(sources(), compiler_path, target)
    return target


def _compile(units: dict[str, str], compiler_path: str, target: Path) -> None:
    with tempfile.TemporaryDirectory(dir=target.parent, prefix=".build-") as build:
        directory = Path(build)
        for name in _source_names():
            (directory / name).write_text(source_text(name))
        for name, text in units.items():
            (directory / name).write_text(text)
        partial = directory / target.name
        completed = subprocess.run(
            [compiler_path, *COMPILER_FLAGS, "-o", str(partial), *units, "-lm"],
            capture_output=True,
            text=True,
            check=False,
            cwd=directory,
        )
        if completed.returncode != 0:
            raise ModelError(f"compiling the dynamics failed: {completed.stderr.strip()[-500:]}")
        os.replace(partial, target)


def c_function(
    library: ctypes.CDLL | None, symbol: str, restype: Any, argtypes: list[Any]
) -> CFunction | None:
    """``symbol`` of ``library`` with its C signature declared, or None without a library."""
    if library is None:
        return None
    function = getattr(library, symbol)
    function.restype = restype
    function.argtypes = argtypes
    return function


def load_library(name: str, sources: tuple[str, ...]) -> ctypes.CDLL | None:
    """The robot-independent library ``name`` built from ``csrc/`` ``sources`` (compiled on a
    cache miss), or None without a working compiler (the callers then use NumPy or Python)."""
    path = compiler()
    if path is None:
        return None
    target = cache_directory() / f"{name}_{build_key(path)}.so"
    try:
        ensure_library(target, lambda: {source: source_text(source) for source in sources}, path)
        return ctypes.CDLL(str(target))
    except (ModelError, OSError):
        return None
