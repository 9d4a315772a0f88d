"""numba's disk cache under concurrent saves (kernels/jit.py locks the index's update)."""
import threading
import time

from numba.core.caching import IndexDataCacheFile

import sawtooth_twin.engine.kernels.jit  # noqa: F401  (installs the locked save)


def test_concurrent_saves_of_different_kernels_keep_each_its_own_data(tmp_path, monkeypatch):
    # Two saves into one empty index, each pausing between reading the index and writing it
    # back, as two sweep workers finishing different plans' compiles at once would: unlocked,
    # both read an empty index, pick the same data file and one key names the other's data.
    cache = IndexDataCacheFile(str(tmp_path), "run_steps-1.py311", source_stamp="stamp")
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
    assert cache.load("plan A") == "code of plan A"
    assert cache.load("plan B") == "code of plan B"
