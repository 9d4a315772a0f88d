# SPDX-License-Identifier: MIT
"""The live stream: the running twin's messages to a rerun viewer, from a worker thread, so
that a slow or absent viewer never holds up the physics.

The node offers every message it publishes (topic key, message, simulated time [ns]) to
:meth:`LiveStream.offer`, which never blocks: the message joins a bounded queue of ``queue``
messages, and when the queue is full its oldest message is dropped and counted. The worker
takes what has queued (at most every ``batch_period`` seconds), logs it through ``feed.py`` (the
replay's road, so live and replay show the same thing) and flushes the stream, waiting at most
``flush_timeout`` for the viewer.

A flush that fails (the viewer too slow, gone, or never there) marks the stream disconnected.
The worker then drops what it takes (counted), so nothing piles up in rerun's own buffers
either, and every ``retry`` seconds it checks whether the viewer's port takes a TCP connection;
once it does, the worker connects anew (rerun's gRPC client, once severed, stays so) and sends
the static data again (scene, walls).
"""
from __future__ import annotations

import socket
import threading
import time
from collections import deque
from dataclasses import dataclass
from typing import Any

from .feed import SHOWN, feed
from .sink import SERIES, RerunSink, blueprint, open_stream
from .url import checked_url, host_port

QUEUE = 256            # messages waiting for the worker (~4 s of frames at 30 Hz)
BATCH_PERIOD = 0.05    # [s wall] at least this between batches: 20 updates a second, and the
                       # worker's CPU (which slows the kernel's core too) a third of unbatched
FLUSH_TIMEOUT = 2.0    # [s wall] longest wait for the viewer to take a batch
RETRY = 2.0            # [s wall] between connection attempts while disconnected
STATIC = ("markers",)  # topic keys whose latest message a new connection gets again


@dataclass(frozen=True)
class LiveCounts:
    """What the stream did so far: sphere frames confirmed by the viewer, sphere frames and
    other messages dropped (queue full or viewer not taking them), connections made, and
    whether the last flush succeeded."""

    frames_sent: int
    frames_dropped: int
    messages_dropped: int
    connections: int
    connected: bool
    error: str | None = None


class LiveStream:
    """Streams the twin's messages to the rerun viewer or server at ``url`` (see
    :func:`url.host_port`, ValueError otherwise).

    name: the recording's name in the viewer; radius [m]: the spheres' radius; velocities:
    add velocity arrows; scene_yaml: shown as a text document. ``queue``, ``batch_period``
    [s], ``flush_timeout`` [s] and ``retry`` [s]: see the module docstring. Call :meth:`close`
    at the end.
    """

    def __init__(self, url: str, *, name: str, radius: float, velocities: bool = False,
                 scene_yaml: str | None = None, queue: int = QUEUE,
                 batch_period: float = BATCH_PERIOD, flush_timeout: float = FLUSH_TIMEOUT,
                 retry: float = RETRY) -> None:
        self.url = checked_url(url)
        self.batch_period, self.flush_timeout, self.retry = batch_period, flush_timeout, retry
        self._layout = blueprint(SERIES.values())
        self._rec = open_stream(name, url=self.url, layout=self._layout)
        self._name = name
        self._sink = RerunSink(self._rec, radius=radius, velocities=velocities)
        self._scene_yaml = scene_yaml
        self._static: dict[str, tuple[Any, int]] = {}   # key -> latest (message, t_ns)
        self._queue: deque[tuple[str, Any, int]] = deque()
        self._capacity = queue
        self._wake = threading.Condition()
        self._closing = False
        self._frames_sent = self._frames_dropped = self._messages_dropped = 0
        self._connections, self._connected = 1, True
        self._next_try = 0.0   # [s, monotonic] the next check of the viewer's port
        self.error: str | None = None   # what stopped the worker, if something did
        self._send_static()
        self._worker = threading.Thread(target=self._work, name="rerun-live", daemon=True)
        self._worker.start()

    # ------------------------------------------------------------------ node side
    def offer(self, key: str, msg: Any, t_ns: int) -> None:
        """Queue one message (topic key, message, simulated time [ns]); keys that the view does
        not show are ignored. Never blocks: a full queue drops its oldest message."""
        if key not in SHOWN or self._closing:
            return
        with self._wake:
            if len(self._queue) >= self._capacity:
                self._count_dropped(self._queue.popleft())
            self._queue.append((key, msg, t_ns))
            self._wake.notify()

    def counts(self) -> LiveCounts:
        """The counters so far (see LiveCounts)."""
        with self._wake:
            return LiveCounts(self._frames_sent, self._frames_dropped, self._messages_dropped,
                              self._connections, self._connected, self.error)

    def close(self, *, timeout: float | None = None) -> LiveCounts:
        """Send what is queued (if the viewer takes it) and disconnect, waiting at most
        ``timeout`` [s wall] (default: twice the flush timeout); returns the final counts."""
        with self._wake:
            self._closing = True
            self._wake.notify()
        self._worker.join(2 * self.flush_timeout if timeout is None else timeout)
        if not self._worker.is_alive():
            self._rec.disconnect()
        return self.counts()

    # ------------------------------------------------------------------ worker side
    def _count_dropped(self, item: tuple[str, Any, int]) -> None:
        if item[0] == "cloud":
            self._frames_dropped += 1
        else:
            self._messages_dropped += 1

    def _take(self) -> tuple[list[tuple[str, Any, int]], bool]:
        """Everything queued (waiting for something, at most ``retry`` s) and whether the
        stream is closing."""
        with self._wake:
            if not self._queue and not self._closing:
                self._wake.wait(self.retry)
            batch = list(self._queue)
            self._queue.clear()
            return batch, self._closing

    def _work(self) -> None:
        try:
            self._stream()
        except Exception as exc:  # noqa: BLE001 - a bug must not pass silently, nor stop the twin
            with self._wake:
                self.error = f"{type(exc).__name__}: {exc}"
                self._connected = False

    def _stream(self) -> None:
        last = -float("inf")
        while True:
            if not self._closing:
                time.sleep(max(0.0, last + self.batch_period - time.monotonic()))
            last = time.monotonic()
            batch, closing = self._take()
            for key, msg, t_ns in batch:
                if key in STATIC:
                    self._static[key] = (msg, t_ns)
            if not self._connected:
                with self._wake:
                    for item in batch:
                        self._count_dropped(item)
                if closing:
                    return
                if self.error is None and self._check_due() and self._reachable():
                    self._reconnect()
                continue
            frames = sum(feed(self._sink, *item) for item in batch)
            self._sink.flush()
            ok = self._flushed()
            with self._wake:
                if ok:
                    self._frames_sent += frames
                else:
                    for item in batch:
                        self._count_dropped(item)
            if closing:
                return

    def _flushed(self) -> bool:
        """Wait for the viewer to take what was logged; False (and disconnected) if it did
        not within the flush timeout."""
        try:
            self._rec.flush(timeout_sec=self.flush_timeout)
        except RuntimeError:   # timed out, or rerun's client gave up on the connection
            with self._wake:
                self._connected = False
            # Drop the dead client here, in the worker: its goodbye waits ~5 s for the viewer,
            # which the node's shutdown should not.
            self._rec.disconnect()
            return False
        return True

    def _check_due(self) -> bool:
        """True once every ``retry`` seconds."""
        now = time.monotonic()
        if now < self._next_try:
            return False
        self._next_try = now + self.retry
        return True

    def _reachable(self) -> bool:
        """Whether the viewer's host takes a TCP connection on its port."""
        try:
            with socket.create_connection(host_port(self.url), timeout=self.flush_timeout):
                return True
        except OSError:
            return False

    def _reconnect(self) -> None:
        """A new connection to the viewer, which gets the static data again."""
        self._rec.connect_grpc(self.url, default_blueprint=self._layout)
        self._rec.send_recording_name(self._name)
        with self._wake:
            self._connections += 1
        self._send_static()
        if self._flushed():
            with self._wake:
                self._connected = True

    def _send_static(self) -> None:
        if self._scene_yaml is not None:
            self._sink.scene(self._scene_yaml)
        for key, (msg, t_ns) in self._static.items():
            feed(self._sink, key, msg, t_ns)
        self._sink.flush()
