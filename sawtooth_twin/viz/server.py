# SPDX-License-Identifier: MIT
"""A headless rerun server: the venv's ``rerun`` binary listening for live streams on a port
and saving what it receives to an .rrd file, without a viewer window (a lab machine without a
display, a benchmark, a test). Watch the file later with ``rerun FILE.rrd``."""
from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from .sink import viewer_executable


def free_port() -> int:
    """A TCP port nobody listens on now (the OS's pick)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# Stopping: the server saves what it receives a little later than the stream reports it sent
# (on a loaded machine a SIGTERM right after a stream's close once left 5 of its 40 frames in
# the file). So a stop first waits until the saved file has not grown for QUIET seconds (at
# most DRAIN_TIMEOUT).
QUIET = 1.0           # [s]
DRAIN_TIMEOUT = 30.0  # [s]


@dataclass
class Server:
    """A running server: its process (the leader of its own process group: the ``rerun``
    script runs the real binary as a child), the URL to stream to and the file it saves to."""

    proc: subprocess.Popen
    url: str
    save: Path | None = None

    def drain(self, *, quiet: float = QUIET, timeout: float = DRAIN_TIMEOUT) -> bool:
        """Wait until the saved file has not grown for ``quiet`` seconds [s], at most
        ``timeout`` [s]; True if it settled (or there is no file to wait for)."""
        if self.save is None:
            return True
        give_up = time.monotonic() + timeout
        size, since = -1, time.monotonic()
        while self.proc.poll() is None and time.monotonic() < give_up:
            now = self.save.stat().st_size if self.save.exists() else -1
            if now != size:
                size, since = now, time.monotonic()
            elif time.monotonic() - since >= quiet:
                return True
            time.sleep(0.05)
        return self.proc.poll() is not None

    def stop(self, sig: int = signal.SIGTERM) -> None:
        """Send ``sig`` (default SIGTERM, after :meth:`drain`; SIGKILL: as if it crashed, at
        once) to the whole group and reap it."""
        if sig != signal.SIGKILL:
            self.drain()
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.proc.pid, sig)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()


@contextlib.contextmanager
def serve(save: Path, *, port: int | None = None, timeout: float = 60.0) -> Iterator[Server]:
    """A server on ``port`` (default: a free one) saving to ``save``, listening when this
    returns (RuntimeError if it dies or does not listen within ``timeout`` [s]); stopped at
    the end, once what it received is saved (:meth:`Server.drain`)."""
    port = port or free_port()
    exe = viewer_executable() or "rerun"
    proc = subprocess.Popen([exe, "--port", str(port), "--save", str(save)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True,
                            env={**os.environ, "RERUN_TELEMETRY_ENABLED": "false"})
    server = Server(proc, f"rerun+http://127.0.0.1:{port}/proxy", Path(save))
    try:
        give_up = time.monotonic() + timeout
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"{exe} --port {port} exited with status {proc.returncode}")
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
                break
            except OSError:
                if time.monotonic() > give_up:
                    raise RuntimeError(f"{exe} did not listen on port {port} within "
                                       f"{timeout:g} s") from None
                time.sleep(0.1)
        yield server
    finally:
        server.stop()
