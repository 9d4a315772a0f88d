# SPDX-License-Identifier: MIT
"""The headless server's stop waits until what it received is saved: drain() returns when the
saved file has stopped growing and not before, and gives up (False) after its timeout."""
from __future__ import annotations

import subprocess
import sys
import threading
import time

from sawtooth_twin.viz.server import Server


def appender(path, times: int, every: float) -> threading.Thread:
    """A server still writing what it received: ``times`` appends of 100 bytes, ``every`` s
    apart."""
    def write():
        for _ in range(times):
            with open(path, "ab") as fh:
                fh.write(b"x" * 100)
            time.sleep(every)
    return threading.Thread(target=write)


def test_drain_waits_for_the_file_to_stop_growing(tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        save = tmp_path / "settles.rrd"
        writer = appender(save, 10, 0.2)
        writer.start()
        assert Server(proc, "rerun+http://127.0.0.1:1/proxy", save).drain(quiet=1.5,
                                                                            timeout=20)
        size = save.stat().st_size
        writer.join()
        assert size == 1000   # drain returned only after the last of the ten appends

        busy = tmp_path / "busy.rrd"
        writer = appender(busy, 30, 0.1)
        writer.start()
        assert not Server(proc, "u", busy).drain(quiet=0.5, timeout=1.0)   # never settled
        assert busy.stat().st_size < 3000   # it gave up while the file still grew
        writer.join()
    finally:
        proc.kill()
        proc.wait()
    # a server that has exited has nothing left to write
    assert Server(proc, "u", tmp_path / "settles.rrd").drain(quiet=5.0, timeout=5.0)
