# SPDX-License-Identifier: MIT
"""The kernels' disk cache (kernels/jit.py): concurrent saves keep every entry, and importing
the package changes nothing in numba for other code."""
import json
import subprocess
import sys
import threading
import time

import pytest
from numba.core.caching import IndexDataCacheFile

from sawtooth_twin.engine.kernels.jit import LockedIndex
from tests.support import ROOT


def _two_concurrent_saves(index_class, folder, monkeypatch) -> IndexDataCacheFile:
    """Two saves of different keys into one empty index, each pausing between reading the
    index and writing it back, as two sweep workers finishing different plans' compiles at
    once would. Returns the index to read back."""
    cache = index_class(str(folder), "run_steps-1.py311", source_stamp="stamp")
    load_index = IndexDataCacheFile._load_index

    def slow_load_index(self):
        index = load_index(self)
        time.sleep(0.2)
        return index

    monkeypatch.setattr(IndexDataCacheFile, "_load_index", slow_load_index)
    saves = [threading.Thread(target=cache.save, args=(key, f"code of {key}"))
             for key in ("plan A", "plan B")]
    for t in saves:
        t.start()
    for t in saves:
        t.join()
    monkeypatch.setattr(IndexDataCacheFile, "_load_index", load_index)
    return cache


def test_numba_alone_loses_an_entry_to_concurrent_saves(tmp_path, monkeypatch):
    # The race the lock exists for. If a numba release fixes it, this fails: the lock (and
    # LockedIndex) can then go.
    cache = _two_concurrent_saves(IndexDataCacheFile, tmp_path, monkeypatch)
    found = {cache.load("plan A"), cache.load("plan B")}
    assert found != {"code of plan A", "code of plan B"}, "numba's save no longer races"


def test_the_locked_index_keeps_each_kernel_its_own_data(tmp_path, monkeypatch):
    cache = _two_concurrent_saves(LockedIndex, tmp_path, monkeypatch)
    assert cache.load("plan A") == "code of plan A"
    assert cache.load("plan B") == "code of plan B"


PROBE = """
import json, sys
import llvmlite.binding, numba, numba.core.caching as caching, numba.core.config as config
from numba.core.registry import cpu_target
def snapshot():
    return {"cache_dir": config.CACHE_DIR, "cpu_features": config.CPU_FEATURES,
            "save": caching.IndexDataCacheFile.save.__qualname__,
            "locators": [c.__name__ for c in caching.CacheImpl._locator_classes],
            "target_built": "_toplevel_target_context" in vars(cpu_target)}
before = snapshot()
import sawtooth_twin, sawtooth_twin.engine.simulator, sawtooth_twin.studies.sweep
from sawtooth_twin import Scene, Simulator
after_import = snapshot()
import numpy as np
@numba.njit(cache=True)
def other(x):
    return 2 * x
other(1)
from sawtooth_twin.engine.simulator import kernel_module
step = kernel_module("step")
print(json.dumps({"before": before, "after_import": after_import, "after_use": snapshot(),
                  "other_cache": other._cache._cache_path,
                  "kernel_cache": step.write_sample._cache._cache_path}))
"""


def _env(tmp_path) -> dict:
    """A clean environment: this tree's code, caches under tmp_path."""
    return {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "XDG_CACHE_HOME": str(tmp_path),
            "PYTHONPATH": str(ROOT)}


def test_importing_the_package_changes_nothing_in_numba(tmp_path):
    probe = tmp_path / "probe.py"  # a file: numba caches functions of files only
    probe.write_text(PROBE)
    out = subprocess.run([sys.executable, str(probe)], cwd=tmp_path, env=_env(tmp_path),
                         check=True, capture_output=True, text=True).stdout
    seen = json.loads(out)
    assert seen["after_import"] == seen["before"]
    # the kernels loaded after another numba function was built: numba's settings stay its own
    after = {k: v for k, v in seen["after_use"].items() if k != "target_built"}
    assert after == {k: v for k, v in seen["before"].items() if k != "target_built"}
    assert seen["kernel_cache"].startswith(f"{tmp_path}/sawtooth_twin/numba-")
    assert not seen["other_cache"].startswith(f"{tmp_path}/sawtooth_twin")


@pytest.mark.parametrize("features", [None, "+avx2"])
def test_the_engine_sets_the_vector_width_only_for_a_process_it_starts_first(tmp_path,
                                                                             features):
    env = _env(tmp_path)
    if features:
        env["NUMBA_CPU_FEATURES"] = features
    probe = ("import platform, numba.core.config as config\n"
             "from sawtooth_twin.engine.simulator import kernel_module\n"
             "kernel_module('step')\n"
             "print(config.CPU_FEATURES if platform.machine() == 'x86_64' else 'skip')")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, env=env, check=True,
                         capture_output=True, text=True).stdout.strip()
    if out == "skip":
        pytest.skip("the vector-width setting is for x86-64 only")
    if features:
        assert out == features  # a user's choice is left as it is
    else:
        assert out.endswith(",-prefer-256-bit")


def test_a_program_is_told_before_a_kernel_compiles_and_not_when_it_loads(tmp_path,
                                                                          monkeypatch):
    from sawtooth_twin import Scene, Simulator
    from sawtooth_twin.engine import simulator
    from sawtooth_twin.engine.simulator import kernel_module
    from tests.support import scene_dict

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))  # an empty cache for the step kernel
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(simulator, "_KERNELS", {})  # no kernel built in this process either
    jit = kernel_module("jit")
    assert jit.compile_estimate() == jit.FIRST_COMPILE_GUESS  # nothing measured here yet
    scene = Scene.from_dict(scene_dict(particles={"positions": [[0.0, 0.0], [0.013, 0.0]],
                                                  "velocities": [[0.1, 0.0], [0.0, 0.0]]},
                                       contacts={"particle": {"k_n": 1e4, "gamma_n": 5e3}}))
    told = []
    Simulator(scene, on_compile=told.append)
    assert told == [jit.FIRST_COMPILE_GUESS]
    (measured,) = json.loads((jit.cache_dir() / jit.COMPILE_LOG).read_text())
    assert measured > 0 and jit.compile_estimate() == measured  # this compile, recorded
    Simulator(scene, on_compile=told.append)  # built in this process
    monkeypatch.setattr(simulator, "_KERNELS", {})
    Simulator(scene, on_compile=told.append)  # a new dispatcher: loaded from the disk cache
    assert told == [jit.FIRST_COMPILE_GUESS]
