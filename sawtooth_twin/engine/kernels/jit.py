"""The numba flags and cache policy, in one place.

Kernels are cached on disk (numba's ``cache=True``), so a scene shape compiles once per machine.
numba keys a cached kernel on its own source file only, not on the kernels it inlines, so the cache
lives in a folder named after a hash of every kernel source: editing any kernel starts a fresh
cache. The folder is ``$NUMBA_CACHE_DIR`` if set, else ``~/.cache/sawtooth_twin/numba-<hash>``.
``error_model="numpy"`` drops the division checks of the Python error model (zero distances are
guarded explicitly). Of ``fastmath`` only ``contract`` (fused multiply-add): nothing is
reassociated, so a run is bit-identical to a rerun on the same machine. Where two loops must
round one formula alike, its multiplications are written out (``rounding.py``).

numba saves a kernel into its cache by reading the function's index file, picking a free data
file name and writing the index back, without a lock: two processes saving different kernels
of one function at once (sweep workers compiling different plans) can both pick the same data
file, so one plan's key ends up naming another plan's machine code. The save therefore runs
under an exclusive lock on the index (:func:`_locked_save`).

Vector width and loop versioning (both set here, before numba builds its one target machine at
the first compile in the process, and for all numba code of the process). LLVM's tuning for
Intel's AVX-512 cores prefers 256-bit vectors; the integrator passes are branch-free loops over
flat rows that a side measurement on an Intel Xeon (Emerald Rapids) ran up to twice as fast at
512 bits, so ``-prefer-256-bit`` turns that preference off. It changes nothing on CPUs without
it (AVX2-only or AMD cores); a user's ``NUMBA_CPU_FEATURES`` is left as it is. gear5's one pass
reads and writes ten arrays, more than LLVM's default budget of runtime checks for a vector loop
allows (16 SCEV assumptions: the loop then stays scalar), so the budget is raised; a check that
fails runs the scalar loop, so no result depends on it.
"""
from __future__ import annotations

import fcntl
import hashlib
import os
import platform
from pathlib import Path
from typing import Any, Callable

import llvmlite.binding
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

if (platform.machine().lower() in ("x86_64", "amd64")
        and numba.core.config.CPU_FEATURES is None):
    numba.core.config.CPU_FEATURES = (llvmlite.binding.get_host_cpu_features().flatten()
                                      + ",-prefer-256-bit")
llvmlite.binding.set_option("sawtooth_twin", "-vectorize-scev-check-threshold=128")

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
