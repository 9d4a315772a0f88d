# SPDX-License-Identifier: MIT
"""The numba flags, the kernels' disk cache and the process settings they need, in one place.

Every kernel is made by :func:`kernel` or :func:`inline_kernel`. Importing this module changes
nothing in numba: the kernels' cache is theirs alone (:class:`KernelCache`), and the two process
settings they need are made by :func:`configure`, once, before the first kernel is built.

**Flags.** ``error_model="numpy"`` drops the division checks of the Python error model (zero
distances are guarded explicitly). Of ``fastmath`` only ``contract`` (fused multiply-add):
nothing is reassociated, so a run is bit-identical to a rerun on the same machine. Where two
loops must round one formula alike, its multiplications are written out (``rounding.py``).

**Cache.** A scene shape compiles once per machine. numba keys a cached kernel on its own source
file only, not on the kernels it inlines or calls, so the kernels' cache lives in a folder named
after a hash of every kernel source and numba's version (editing any kernel starts a fresh
cache), ``$NUMBA_CACHE_DIR`` if set, else ``~/.cache/sawtooth_twin/numba-<hash>``
(``$XDG_CACHE_HOME`` if set). A file's entries are valid for the folder's hash, so two clones of
the same sources share them, whatever their paths and file times. numba saves an entry by reading
the function's index, picking a free data file name and writing the index back, without a lock:
two processes saving different kernels of one function at once (sweep workers, the test
workers) can pick the same data file, so one plan's key names another plan's machine code
(``tests/engine/test_jit_cache.py`` shows it). The kernels' index is therefore updated under an
exclusive lock (:class:`LockedIndex`).

**Process settings** (:func:`configure`; numba has them per process, not per function):
vector width and loop versioning. LLVM's tuning for Intel's AVX-512 cores prefers 256-bit
vectors; the integrator passes are branch-free loops over flat rows that a side measurement on
an Intel Xeon (Emerald Rapids) ran up to twice as fast at 512 bits, so ``-prefer-256-bit`` turns
that preference off. It changes nothing on CPUs without AVX-512 (AVX2-only or AMD cores); a
user's ``NUMBA_CPU_FEATURES`` is left as it is, and so is numba's choice if a numba function was
built in this process before the engine's first (numba reads the features once, when it builds
its first function). gear5's one pass reads and writes ten arrays, more than LLVM's default
budget of run-time checks for a vector loop allows (16 SCEV assumptions: the loop then stays
scalar), so the budget is raised; a check that fails runs the scalar loop, so no result depends
on it. Both settings only change how LLVM generates code, never what it computes.
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import os
import platform
import statistics
from pathlib import Path
from typing import Any, Callable

import numba
from numba.core import caching
from numba.core.registry import CPUDispatcher, cpu_target

JIT_OPTIONS: dict = {
    "error_model": "numpy",
    "nogil": True,
    "boundscheck": False,
    # fused multiply-add only: no reassociation, so results stay bit-identical run to run
    "fastmath": {"contract"},
    # no C-callable wrapper (numba's first-class function values): no kernel is passed as one
    "no_cfunc_wrapper": True,
}
# numba releases whose cache internals (Cache, CompileResultCacheImpl, IndexDataCacheFile) this
# module builds on; another version is refused at the first kernel, naming this line.
SUPPORTED_NUMBA = ("0.68",)
KERNELS = Path(__file__).parent  # this folder: every kernel source, this file included
_configured = False


def _check_numba() -> None:
    if not numba.__version__.startswith(SUPPORTED_NUMBA):
        raise RuntimeError(
            f"sawtooth_twin's kernels were built against numba {', '.join(SUPPORTED_NUMBA)} "
            f"(its cache internals: kernels/jit.py); this is numba {numba.__version__}. Install "
            "the pinned version (requirements.lock) or check jit.py against this one.")


def cache_dir() -> Path:
    """The kernels' cache folder (see the module docstring)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "sawtooth_twin" / f"numba-{sources_digest()[:16]}"


def sources_digest() -> str:
    """sha256 of numba's version and every kernel source: what a cached kernel depends on."""
    digest = hashlib.sha256(numba.__version__.encode())
    for src in sorted(KERNELS.glob("*.py")):
        digest.update(src.read_bytes())
    return digest.hexdigest()


def configure() -> None:
    """Make the process settings the kernels need (module docstring), once: before the first
    kernel is built. Called by :func:`kernel`; the engine calls it explicitly before it loads
    the kernels."""
    global _configured
    if _configured:
        return
    _check_numba()
    # the settings' modules, touched only here
    import llvmlite.binding
    import numba.core.config

    target_built = "_toplevel_target_context" in vars(cpu_target)  # numba's first function
    if (platform.machine().lower() in ("x86_64", "amd64") and not target_built
            and numba.core.config.CPU_FEATURES is None):
        numba.core.config.CPU_FEATURES = (llvmlite.binding.get_host_cpu_features().flatten()
                                          + ",-prefer-256-bit")
    llvmlite.binding.set_option("sawtooth_twin", "-vectorize-scev-check-threshold=128")
    _configured = True


class LockedIndex(caching.IndexDataCacheFile):
    """numba's index and data files of one function, its index updated under an exclusive lock
    (``<index>.lock``, released when closed), so concurrent saves of different kernels keep
    every entry and each its own data file. The index and data files themselves are written
    atomically by numba (a temporary file renamed), so readers need no lock."""

    def save(self, key: Any, data: Any) -> None:
        """numba's save of ``data`` under ``key``, with the index locked."""
        with open(f"{self._index_path}.lock", "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            super().save(key, data)


class _KernelLocator(caching._CacheLocator):
    """Puts a kernel's entries in :func:`cache_dir`; its sources' freshness is that folder's
    hash, so no file time or path enters the key."""

    def __init__(self, py_func: Callable, py_file: str) -> None:
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = str(cache_dir())

    def get_cache_path(self) -> str:
        return self._cache_path

    def get_source_stamp(self) -> str:
        return Path(self._cache_path).name

    def get_disambiguator(self) -> str:
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func: Callable, py_file: str) -> "_KernelLocator | None":
        self = cls(py_func, py_file)
        try:
            self.ensure_cache_path()
        except OSError:  # no writable folder: the kernel compiles every time
            return None
        return self


class _KernelCacheImpl(caching.CompileResultCacheImpl):
    _locator_classes = [_KernelLocator]


class KernelCache(caching.FunctionCache):
    """numba's function cache in the kernels' folder, with the locked index."""
    _impl_class = _KernelCacheImpl

    def __init__(self, py_func: Callable) -> None:
        super().__init__(py_func)
        self._cache_file = LockedIndex(cache_path=self._cache_path,
                                       filename_base=self._impl.filename_base,
                                       source_stamp=self._impl.locator.get_source_stamp())


class _Kernel(CPUDispatcher):
    """numba's CPU dispatcher with the kernels' cache."""

    def enable_caching(self) -> None:
        self._cache = KernelCache(self.py_func)

    def ready_for(self, args: tuple) -> bool:
        """Whether a call with ``args`` runs without compiling: the kernel is compiled for
        their types in this process, or its disk cache holds it."""
        sig = tuple(self.typeof_pyval(a) for a in args)
        if sig in self.overloads:
            return True
        if not isinstance(self._cache, KernelCache):
            return False
        key = self._cache._index_key(sig, self.targetctx.codegen())
        return key in self._cache._cache_file._load_index()


# Compile times of step kernels on this machine [s], kept beside the cache, so that a program
# can say how long the next compile will take; before the first, the figure of the slowest
# CPU measured (bench/startup.py, README).
COMPILE_LOG = "compile_seconds.json"
FIRST_COMPILE_GUESS = 20.0


def record_compile(seconds: float) -> None:
    """Remember that a step kernel took ``seconds`` to compile (the last 20 are kept)."""
    path = cache_dir() / COMPILE_LOG
    try:
        with open(f"{path}.lock", "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            times = _compile_times(path)[-19:] + [round(seconds, 2)]
            tmp = path.with_suffix(f".{os.getpid()}")
            tmp.write_text(json.dumps(times))
            tmp.replace(path)
    except OSError:  # no writable cache: the estimate stays the guess
        pass


def compile_estimate() -> float:
    """Seconds a step kernel takes to compile here: the median of the recorded compiles, or
    FIRST_COMPILE_GUESS."""
    times = _compile_times(cache_dir() / COMPILE_LOG)
    return statistics.median(times) if times else FIRST_COMPILE_GUESS


def _compile_times(path: Path) -> list[float]:
    try:
        times = json.loads(path.read_text())
        return [float(t) for t in times if isinstance(t, (int, float)) and t > 0]
    except (OSError, ValueError, TypeError):  # none yet, or a file cut short: start afresh
        return []


def _build(fn: Callable, *, cache: bool, **options: Any) -> Callable:
    configure()  # before numba builds its target: the first kernel of the process may be this
    disp = _Kernel(py_func=fn, locals={}, targetoptions={**JIT_OPTIONS, "nopython": True,
                                                         **options})
    if cache:
        disp.enable_caching()
    return disp


def kernel(fn: Callable | None = None, *, cache: bool = True, internal: bool = False
           ) -> Callable:
    """Compile ``fn`` with the project's flags (use for every numba function); as
    ``kernel(cache=False)``, a decorator that compiles without the disk cache. ``internal``:
    called from other kernels only, never from Python, so numba builds no Python wrapper
    (whose unboxing of every array argument costs compile time)."""
    options = {"no_cpython_wrapper": True} if internal else {}
    if fn is None:
        return lambda f: _build(f, cache=cache, **options)
    return _build(fn, cache=cache, **options)


def inline_kernel(fn: Callable) -> Callable:
    """Like :func:`kernel`, inlined at numba IR level into its callers (small hot helpers), so
    compile-time constant flags of the caller prune the callee's branches too. Each call site
    copies the callee's IR: keep such helpers small, and call each from few places."""
    return _build(fn, cache=True, inline="always")
