# SPDX-License-Identifier: MIT
"""The live stream against a rerun server started here (the venv's ``rerun`` binary, headless,
saving what it receives), its .rrd read back with rerun's own reader: what is offered arrives
exactly; with no viewer, or a viewer killed, nothing blocks, nothing piles up, and every lost
frame is counted; a viewer that comes back gets the static data again."""
from __future__ import annotations

import signal
import time

import numpy as np
import pytest
from std_msgs.msg import Float64

import msg_adapters as ma
from sawtooth_twin.viz.live import LiveStream
from sawtooth_twin.viz.server import free_port, serve
from tests.support import read_rrd

R = 0.003
N = 7
DT_NS = 33_333_333
WALLS = [np.array([[0.0, 0.0], [0.01, 0.02], [0.0, 0.04]])]


def cloud(k: int) -> object:
    """Frame k: N spheres at seeded positions (float64, as the engine gives them)."""
    rng = np.random.default_rng(k)
    return ma.particle_cloud(rng.uniform(0, 0.04, (N, 2)), rng.uniform(-0.1, 0.1, (N, 2)),
                             list(range(N)), np.arange(N) % 3 == 0, z=R, stamp_ns=k * DT_NS,
                             frame_id="channel")


def offer_frames(live: LiveStream, ks: range) -> None:
    for k in ks:
        live.offer("cloud", cloud(k), k * DT_NS)
        live.offer("drift", Float64(data=1e-3 * k), k * DT_NS)
        live.offer("poses", b"not shown", k * DT_NS)   # a key the view leaves out


def wait_until(condition, what: str, timeout: float = 60.0) -> None:
    give_up = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < give_up, f"gave up waiting: {what}"
        time.sleep(0.05)


def markers():
    return ma.channel_markers(WALLS, [], stamp_ns=0, frame_id="channel", z=0.0,
                              line_width=0.001)


def saved_frames(path) -> int:
    """The sphere frames in the server's file so far (0 while it cannot be read yet)."""
    try:
        return len(read_rrd(path).get("/spheres", []))
    except Exception:   # a chunk still being written: not yet
        return 0


def test_offered_frames_arrive_exactly(tmp_path):
    with serve(tmp_path / "live.rrd") as server:
        live = LiveStream(server.url, name="t", radius=R, scene_yaml="seed: 1\n")
        live.offer("markers", markers(), 0)
        offer_frames(live, range(40))
        counts = live.close(timeout=30)
        # the server saves a little after it receives (seen under load in a clean-clone run:
        # 5 of 40 frames in the file when it was stopped at once)
        wait_until(lambda: saved_frames(tmp_path / "live.rrd") >= 40, "40 frames saved")
    assert (counts.frames_sent, counts.frames_dropped, counts.messages_dropped) == (40, 0, 0)
    rows = read_rrd(tmp_path / "live.rrd")
    assert {"/spheres", "/plots/drift_speed", "/channel/walls", "/scene"} <= set(rows)
    spheres = dict(rows["/spheres"])
    assert sorted(spheres) == [k * DT_NS for k in range(40)]
    for k in (0, 17, 39):
        want = ma.cloud_arrays(cloud(k))
        got = np.array(spheres[k * DT_NS]["Points2D:positions"], np.float32)
        np.testing.assert_array_equal(got, np.column_stack([want["x"], want["y"]]))
        assert spheres[k * DT_NS]["Points2D:radii"] == [pytest.approx(R)] * N
    drift = {t: c["Scalars:scalars"] for t, c in rows["/plots/drift_speed"]}
    assert drift == {k * DT_NS: [pytest.approx(1e-3 * k)] for k in range(40)}


def test_without_a_viewer_nothing_blocks_or_piles_up_and_every_frame_is_counted():
    """Nobody listens on the port: the stream never holds more than its queue, marks itself
    disconnected, and every frame offered is counted as dropped."""
    live = LiveStream(f"rerun+http://127.0.0.1:{free_port()}/proxy", name="t", radius=R,
                      queue=16, flush_timeout=0.3, retry=0.3)
    most = 0
    for k in range(300):
        offer_frames(live, range(k, k + 1))
        most = max(most, len(live._queue))
    wait_until(lambda: not live.counts().connected, "the stream sees that no viewer is there")
    counts = live.close(timeout=30)
    assert most <= 16
    assert counts.frames_sent == 0
    assert counts.frames_dropped == 300 and counts.messages_dropped == 300
    assert counts.error is None


def test_a_viewer_killed_and_restarted_gets_the_static_data_again(tmp_path):
    port = free_port()
    with serve(tmp_path / "first.rrd", port=port) as server:
        live = LiveStream(server.url, name="t", radius=R, scene_yaml="seed: 1\n",
                          flush_timeout=0.5, retry=0.3)
        live.offer("markers", markers(), 0)
        offer_frames(live, range(0, 20))
        wait_until(lambda: live.counts().frames_sent == 20, "the first 20 frames arrive")
        server.stop(signal.SIGKILL)
    k = 20
    while live.counts().connected:   # frames offered after the kill, until it notices
        offer_frames(live, range(k, k + 1))
        k += 1
        time.sleep(0.01)
    offer_frames(live, range(k, k + 10))      # offered while disconnected: dropped
    k += 10
    wait_until(lambda: live.counts().frames_dropped >= 10, "frames dropped while gone")
    with serve(tmp_path / "second.rrd", port=port):
        wait_until(lambda: live.counts().connected, "the stream reconnects")
        offer_frames(live, range(k, k + 20))
        counts = live.close(timeout=30)
    assert counts.connections == 2
    assert counts.frames_sent + counts.frames_dropped == k + 20
    assert counts.frames_dropped >= 10
    second = read_rrd(tmp_path / "second.rrd")
    assert "/channel/walls" in second and "/scene" in second    # sent again on reconnecting
    times = {t for t, _ in second["/spheres"]}
    assert {j * DT_NS for j in range(k, k + 20)} <= times
    first = {t for t, _ in read_rrd(tmp_path / "first.rrd")["/spheres"]}
    assert {j * DT_NS for j in range(20)} <= first


def test_a_bad_url_is_refused_with_what_is_allowed():
    with pytest.raises(ValueError, match=r"rerun URL 'http://x:1/proxy': allowed rerun://"):
        LiveStream("http://x:1/proxy", name="t", radius=R)
