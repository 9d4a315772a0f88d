"""The numba flags and cache policy, in one place.

Kernels are cached on disk (numba's ``cache=True``), so a scene shape compiles once per machine.
numba keys a cached kernel on its own source file only, not on the kernels it inlines, so the cache
lives in a folder named after a hash of every kernel source: editing any kernel starts a fresh
cache. The folder is ``$NUMBA_CACHE_DIR`` if set, else ``~/.cache/sawtooth_twin/numba-<hash>``.
``error_model="numpy"`` drops the division checks of the Python error model (zero distances are
guarded explicitly). Of ``fastmath`` only ``contract`` (fused multiply-add): nothing is
reassociated, so a run is bit-identical to a rerun on the same machine.

numba saves a kernel into its cache by reading the function's index file, picking a free data
file name and writing the index back, without a lock: two processes saving different kernels
of one function at once (sweep workers compiling different plans) can both pick the same data
file, so one plan's key ends up naming another plan's machine code. The save therefore runs
under an exclusive lock on the index (:func:`_locked_save`).
"""
from __future__ import annotations

import fcntl
import hashlib
import os
from pathlib import Path
from typing import Any, Callable

import numba
import numba.core.config
from numba.core.caching import IndexDataCacheFile

JIT_OPTIONS: dict = {
    "cache": True,
    "error_model": "numpy",
    "nogil": True,
    "boundscheck": False,
    # fused multiply-add only: no reassociation, so results stay bit-identical run to run
    "fastmath": {"contract"},
}


def _cache_dir() -> str:
    here = Path(__file__).parent  # kernels/, this file included
    digest = hashlib.sha256(numba.__version__.encode())
    for src in sorted(here.glob("*.py")):
        digest.update(src.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return str(base / "sawtooth_twin" / f"numba-{digest.hexdigest()[:16]}")


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.core.config.CACHE_DIR = _cache_dir()

_unlocked_save = IndexDataCacheFile.save


def _locked_save(self: IndexDataCacheFile, key: Any, data: Any) -> None:
    """numba's cache save with the read-modify-write of the index under an exclusive lock
    (``<index>.lock``, released when closed), so concurrent saves of different kernels keep
    every entry and each its own data file. The index and data files themselves are written
    atomically by numba (a temporary file renamed), so readers need no lock."""
    with open(f"{self._index_path}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        _unlocked_save(self, key, data)


IndexDataCacheFile.save = _locked_save


def kernel(fn: Callable | None = None, *, cache: bool = True) -> Callable:
    """Compile ``fn`` with the project's flags (use for every numba function); as
    ``kernel(cache=False)``, a decorator that compiles without the disk cache."""
    compile_ = numba.njit(**{**JIT_OPTIONS, "cache": cache})
    return compile_ if fn is None else compile_(fn)


def inline_kernel(fn: Callable) -> Callable:
    """Like :func:`kernel`, inlined at numba IR level into its callers (small hot helpers), so
    compile-time constant flags of the caller prune the callee's branches too."""
    return numba.njit(inline="always", **JIT_OPTIONS)(fn)
