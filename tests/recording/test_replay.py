# SPDX-License-Identifier: MIT
"""MCAP -> rerun replay, against MCAPs written here with mcap_ros2's own writer (and, for files
cut short, with the twin's McapRecorder killed by SIGKILL or truncated on purpose) and .rrd files
read back with rerun's own reader."""
from __future__ import annotations

import re
import struct
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.writer import Writer

import msg_adapters as ma
from sawtooth_twin.cli import main
from sawtooth_twin.recording.replay import ReplayError, replay
from sawtooth_twin.viz.sink import ARROW_SECONDS
from tests.support import ROOT, kill_writer_when, read_rrd

R = 0.006
N = 5
T0 = 2_000_000_000                     # first frame at 2 s simulated [ns]
DT = 50_000_000                        # frames every 0.05 s [ns]
FRAMES = 4
IDS = np.array([3, 0, 4, 1, 2])        # published out of id order on purpose
TRACER_IDS = {1, 3}
WALLS = [np.array([[0.0, 0.0], [0.01, 0.02], [0.0, 0.04]]),
         np.array([[0.03, 0.0], [0.02, 0.02], [0.03, 0.04]])]
WALL_OFFSET = (0.001, -0.002)          # the second wall's marker pose translation [m]
CELLS = np.array([[0.0, 0.0], [0.03, 0.0], [0.0, 0.04], [0.03, 0.04]])   # two segments
DRIFT = {T0: -0.001, T0 + DT: -0.002, T0 + 3 * DT: -0.0015}
AMPLITUDE = {T0 + DT: 0.005}
FREQUENCY = {T0: 5.0, T0 + 2 * DT: 6.4}

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
              "int32", "uint32", "int64", "uint64", "string", "wstring"}


# ----------------------------------------------------------------------------- MCAP writing
def msgdef(full_name: str) -> str:
    """rosbag2-style schema text: the .msg file, then each dependency after a '=' line."""
    share = Path(sys.prefix) / "share"
    done: list[str] = []
    parts: list[str] = []

    def visit(pkg: str, name: str) -> None:
        if f"{pkg}/{name}" in done:
            return
        done.append(f"{pkg}/{name}")
        text = (share / pkg / "msg" / f"{name}.msg").read_text()
        parts.append(text if len(done) == 1 else f"{'=' * 80}\nMSG: {pkg}/msg/{name}\n{text}")
        for line in text.splitlines():
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            ftype = re.sub(r"\[.*\]|<=\d+", "", line.split()[0])
            if ftype in PRIMITIVES:
                continue
            dep_pkg, dep = ftype.split("/") if "/" in ftype else (pkg, ftype)
            visit(dep_pkg, dep)

    pkg, _, name = full_name.split("/")
    visit(pkg, name)
    return "\n".join(parts)


def positions(frame: int) -> np.ndarray:
    """Sphere centres [m] of a frame, row i for sphere IDS[i] (float32 exact)."""
    rng = np.random.default_rng(frame)
    return rng.uniform(0.0, 0.04, (N, 2)).astype(np.float32)


def velocities(frame: int) -> np.ndarray:
    rng = np.random.default_rng(100 + frame)
    return rng.uniform(-0.3, 0.3, (N, 2)).astype(np.float32)


def cloud(xy: np.ndarray, v: np.ndarray) -> dict:
    """PointCloud2 with fields out of name order and padding, packed point by point."""
    fields = [("id", 0, 6), ("x", 4, 7), ("y", 8, 7), ("z", 12, 7), ("vx", 16, 7),
              ("vy", 20, 7), ("tracer", 24, 2)]
    step = 28                                             # 25 bytes used, 3 padding
    data = b"".join(struct.pack("<IfffffB3x", int(i), x, y, 0.0, vx, vy, int(i in TRACER_IDS))
                    for i, (x, y), (vx, vy) in zip(IDS, xy, v))
    return {"header": {"frame_id": "channel"}, "height": 1, "width": N,
            "fields": [{"name": n, "offset": o, "datatype": d, "count": 1} for n, o, d in fields],
            "is_bigendian": False, "point_step": step, "row_step": step * N, "data": data,
            "is_dense": True}


def marker(ns: str, mid: int, mtype: int, pts: np.ndarray, offset=(0.0, 0.0)) -> dict:
    return {"header": {"frame_id": "channel"}, "ns": ns, "id": mid, "type": mtype, "action": 0,
            "pose": {"position": {"x": offset[0], "y": offset[1], "z": 0.0},
                     "orientation": {"w": 1.0}},
            "scale": {"x": 0.0005}, "color": {"r": 0.2, "g": 0.2, "b": 0.2, "a": 1.0},
            "points": [{"x": float(x), "y": float(y), "z": 0.0} for x, y in pts]}


def write_mcap(path: Path, namespaces=("/twin",), metadata=True, cloud_topic=True) -> None:
    with open(path, "wb") as f, Writer(f) as w:
        schema = {n: w.register_msgdef(n, msgdef(n)) for n in (
            "sensor_msgs/msg/PointCloud2", "visualization_msgs/msg/MarkerArray",
            "std_msgs/msg/Float64", "diagnostic_msgs/msg/DiagnosticArray")}
        f64 = schema["std_msgs/msg/Float64"]
        if metadata:
            w.add_metadata("sawtooth_twin", {"radius": str(R), "scene_yaml": "seed: 0\n"})
        for k, ns in enumerate(namespaces):
            w.write_message(f"{ns}/channel/markers", schema["visualization_msgs/msg/MarkerArray"],
                            {"markers": [marker("walls", 0, 4, WALLS[0]),
                                         marker("walls", 1, 4, WALLS[1], WALL_OFFSET),
                                         marker("cells", 0, 5, CELLS)]}, log_time=T0)
            for frame in range(FRAMES if cloud_topic else 0):
                w.write_message(f"{ns}/particles/cloud", schema["sensor_msgs/msg/PointCloud2"],
                                cloud(positions(frame) + k, velocities(frame)),
                                log_time=T0 + frame * DT)
            for topic, values in (("drift_speed", DRIFT), ("shaker/amplitude", AMPLITUDE),
                                  ("shaker/frequency", FREQUENCY)):
                for t, value in values.items():
                    w.write_message(f"{ns}/{topic}", f64, {"data": value + k}, log_time=t)
        w.write_message("/diagnostics", schema["diagnostic_msgs/msg/DiagnosticArray"],
                        {"status": [{"level": 1, "name": "twin", "message": "slow",
                                     "values": []}]},  # else the writer finds dict.values
                        log_time=T0 + DT)


# ----------------------------------------------------------------------------- .rrd reading
def at(rows: list, t: int | None) -> dict:
    """The components of one entity logged at time t (merged over chunks)."""
    merged: dict = {}
    for stamp, comps in rows:
        if stamp == t:
            merged.update(comps)
    assert merged, f"nothing logged at {t}"
    return merged


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One recording replayed once with velocities: (mcap path, summary, rrd contents)."""
    d = tmp_path_factory.mktemp("replay")
    write_mcap(d / "run.mcap")
    # 4 frames, 3 per send: two columnar sends
    summary = replay(d / "run.mcap", rrd=d / "run.rrd", velocities=True, progress=False,
                     flush_frames=3)
    return d / "run.mcap", summary, read_rrd(d / "run.rrd")


# ----------------------------------------------------------------------------- tests
def test_entities_and_summary(run):
    _, summary, rrd = run
    expected = {"/channel/walls", "/channel/cells", "/spheres", "/spheres/velocity",
                "/plots/drift_speed", "/plots/amplitude", "/plots/frequency", "/scene",
                "/diagnostics"}
    assert expected <= set(rrd)
    assert {"/" + e for e in summary.entities} == expected
    assert summary.frames == FRAMES and summary.namespace == "/twin"
    assert summary.recovered is False                     # the indexed read, not the fallback
    assert summary.t_start == pytest.approx(T0 * 1e-9)
    assert summary.t_end == pytest.approx((T0 + 3 * DT) * 1e-9)


def test_spheres_positions_radii_and_tracer_colours(run):
    rows = run[2]["/spheres"]
    order = np.argsort(IDS)                  # the replay lists spheres by id
    tracer = np.isin(IDS[order], list(TRACER_IDS))
    for frame in range(FRAMES):
        comps = at(rows, T0 + frame * DT)
        np.testing.assert_array_equal(np.array(comps["Points2D:positions"]),
                                      positions(frame)[order])
        np.testing.assert_allclose(comps["Points2D:radii"], np.full(N, R), rtol=1e-7)
        colors = np.array(comps["Points2D:colors"])
        assert len(set(colors[tracer])) == 1 and len(set(colors[~tracer])) == 1
        assert colors[tracer][0] != colors[~tracer][0]
    assert len(rows) == FRAMES


def test_velocity_arrows_start_at_the_spheres(run):
    rows = run[2]["/spheres/velocity"]
    order = np.argsort(IDS)
    for frame in range(FRAMES):
        comps = at(rows, T0 + frame * DT)
        np.testing.assert_array_equal(np.array(comps["Arrows2D:origins"]), positions(frame)[order])
        np.testing.assert_allclose(np.array(comps["Arrows2D:vectors"]),
                                   velocities(frame)[order] * ARROW_SECONDS, rtol=1e-6)


def test_walls_and_cells_are_static_strips(run):
    rrd = run[2]
    walls = at(rrd["/channel/walls"], None)["LineStrips2D:strips"]
    np.testing.assert_allclose(walls[0], WALLS[0], atol=1e-7)
    np.testing.assert_allclose(walls[1], WALLS[1] + WALL_OFFSET, atol=1e-7)
    cells = at(rrd["/channel/cells"], None)["LineStrips2D:strips"]
    np.testing.assert_allclose(cells, [CELLS[:2], CELLS[2:]], atol=1e-7)
    assert all(t is None for t, _ in rrd["/channel/walls"] + rrd["/channel/cells"])


@pytest.mark.parametrize("entity,values", [("/plots/drift_speed", DRIFT),
                                           ("/plots/amplitude", AMPLITUDE),
                                           ("/plots/frequency", FREQUENCY)])
def test_scalar_series_values_at_their_times(run, entity, values):
    rows = run[2][entity]
    got = {t: comps["Scalars:scalars"] for t, comps in rows}
    assert got == {t: [v] for t, v in values.items()}


def test_scene_and_diagnostics(run):
    rrd = run[2]
    assert at(rrd["/scene"], None)["TextDocument:text"] == ["```yaml\nseed: 0\n```"]
    log = at(rrd["/diagnostics"], T0 + DT)
    assert log["TextLog:text"] == ["twin: slow"] and log["TextLog:level"] == ["WARN"]


def test_cli_replay_and_namespaces(tmp_path, capsys):
    write_mcap(tmp_path / "two.mcap", namespaces=("/a", "/b/c"))
    assert main(["replay", str(tmp_path / "two.mcap"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--namespace" in err and "/a" in err and "/b/c" in err
    out = tmp_path / "b.rrd"
    assert main(["replay", str(tmp_path / "two.mcap"), "--namespace", "b/c", "--rrd", str(out),
                 "--quiet"]) == 0
    assert str(FRAMES) in capsys.readouterr().out
    comps = at(read_rrd(out)["/spheres"], T0)     # namespace b/c was written with offset +1
    np.testing.assert_array_equal(np.array(comps["Points2D:positions"]),
                                  positions(0)[np.argsort(IDS)] + 1)
    assert main(["replay", str(tmp_path / "two.mcap"), "--namespace", "/x", "--quiet"]) == 2
    assert "allowed: /a, /b/c" in capsys.readouterr().err


def test_default_output_sits_next_to_the_mcap(tmp_path):
    write_mcap(tmp_path / "run.mcap", namespaces=("",))
    summary = replay(tmp_path / "run.mcap", progress=False)
    assert summary.rrd == tmp_path / "run.rrd" and summary.namespace == ""
    assert "/spheres" in read_rrd(tmp_path / "run.rrd")


def test_radius_from_the_command_line_when_metadata_is_absent(tmp_path, capsys):
    write_mcap(tmp_path / "bare.mcap", metadata=False)
    assert main(["replay", str(tmp_path / "bare.mcap"), "--quiet"]) == 2
    assert "--radius" in capsys.readouterr().err
    replay(tmp_path / "bare.mcap", rrd=tmp_path / "bare.rrd", radius=0.004, progress=False)
    radii = at(read_rrd(tmp_path / "bare.rrd")["/spheres"], T0)["Points2D:radii"]
    np.testing.assert_allclose(radii, np.full(N, 0.004), rtol=1e-7)
    with pytest.raises(ReplayError, match="radius"):
        replay(tmp_path / "bare.mcap", rrd=tmp_path / "x.rrd", radius=-1.0)


@pytest.mark.parametrize("case,message", [("missing", "no such file"),
                                          ("text", "not a readable MCAP"),
                                          ("empty", "not a readable MCAP"),
                                          ("nocloud", "particles/cloud"),
                                          ("nodir", "no directory"),
                                          ("cut", "cut short (no summary)"),
                                          ("cutheader", "cut short inside its MCAP header")])
def test_bad_input_exits_2_with_a_clear_message(tmp_path, capsys, case, message):
    path, out = tmp_path / "in.mcap", tmp_path / "o.rrd"
    if case == "text":
        path.write_text("this is not an mcap file\n" * 10)
    elif case == "empty":
        path.write_bytes(b"")
    elif case == "nocloud":
        write_mcap(path, cloud_topic=False)
    elif case == "nodir":
        write_mcap(path)
        out = tmp_path / "missing" / "o.rrd"
    elif case == "cut":               # a recorder that died inside its first (only) chunk
        write_mcap(tmp_path / "full.mcap")
        (chunk,) = chunk_indexes(tmp_path / "full.mcap")
        path.write_bytes((tmp_path / "full.mcap").read_bytes()[:chunk.chunk_start_offset
                                                                + chunk.chunk_length // 2])
    elif case == "cutheader":         # ... or before its header record was complete
        write_mcap(tmp_path / "full.mcap")
        path.write_bytes((tmp_path / "full.mcap").read_bytes()[:12])
    assert main(["replay", str(path), "--rrd", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_recorded_cloud_decodes_big_endian_rows_with_padding():
    """The replay decodes clouds with msg_adapters.cloud_arrays, also as a recording gives
    them (plain objects, bytes): two rows of 3 points, big-endian float64/int16 fields, row
    padding of 5 bytes."""
    class Obj:
        def __init__(self, **kw):
            self.__dict__.update(kw)
    pts = [(1.5 * i, -2.0 * i, i - 3) for i in range(6)]
    step, row_step = 20, 3 * 20 + 5
    rows = [b"".join(struct.pack(">hxxdd", k, x, y) for x, y, k in pts[3 * r:3 * r + 3])
            + b"\xff" * 5 for r in range(2)]
    msg = Obj(fields=[Obj(name="k", offset=0, datatype=3, count=1),
                      Obj(name="x", offset=4, datatype=8, count=1),
                      Obj(name="y", offset=12, datatype=8, count=1)],
              width=3, height=2, point_step=step, row_step=row_step, is_bigendian=True,
              data=b"".join(rows))
    cols = ma.cloud_arrays(msg)
    np.testing.assert_array_equal(cols["x"], [p[0] for p in pts])
    np.testing.assert_array_equal(cols["y"], [p[1] for p in pts])
    np.testing.assert_array_equal(cols["k"], [p[2] for p in pts])
    msg.data = msg.data[:-1]
    with pytest.raises(ValueError, match="height 2 x row_step 65 needs 130"):
        ma.cloud_arrays(msg)


def test_simulate_does_not_import_rerun():
    code = ("import sys, sawtooth_twin.cli as c; c.build_parser(); "
            "assert not any(m.split('.')[0] in ('rerun', 'mcap') for m in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr


# ----------------------------------------------------------------------------- files cut short
KILLED_WRITER = textwrap.dedent("""
    import sys, time
    import numpy as np
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import PointCloud2
    import msg_adapters as ma
    from sawtooth_twin.ros.recorder import McapRecorder

    R, N, T0, DT = {R!r}, {N!r}, {T0!r}, {DT!r}
    IDS, TRACER_IDS = np.array({ids!r}), {tracers!r}
    # 1 MiB chunks never fill here: only the timed flushes (every 0.05 s) end chunks.
    rec = McapRecorder(sys.argv[1], chunk_size=1 << 20, flush_interval=0.05,
                       metadata={{"sawtooth_twin": {{"radius": str(R), "scene_yaml": "seed: 7"}}}})
    rec.add_topic("/twin/particles/cloud", PointCloud2, QoSProfile(depth=5))
    frame = 0
    while True:
        rng = np.random.default_rng(frame)          # = positions(frame) of the test
        xy = rng.uniform(0.0, 0.04, (N, 2)).astype(np.float32)
        v = np.full((N, 2), 0.01 * frame, np.float32)
        rec.write("/twin/particles/cloud",
                  ma.particle_cloud(xy, v, IDS, np.isin(IDS, list(TRACER_IDS)), z=0.0,
                                    stamp_ns=T0 + frame * DT, frame_id="channel"),
                  log_time_ns=T0 + frame * DT)
        frame += 1
        print(rec.flushed_count, flush=True)
        time.sleep(0.005)
""").format(R=R, N=N, T0=T0, DT=DT, ids=IDS.tolist(), tracers=TRACER_IDS)


def chunk_indexes(path: Path) -> list:
    """The chunk index of a cleanly closed MCAP (mcap's indexed reader)."""
    return index_of(path)[0]


def index_of(path: Path) -> tuple[list, dict[int, str]]:
    """(chunk indexes, channel id -> topic) of a cleanly closed MCAP, from its summary."""
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    return summary.chunk_indexes, {c.id: c.topic for c in summary.channels.values()}


def frames_by_time(rows: list) -> dict[int, np.ndarray]:
    """sim_time [ns] -> sphere positions of the /spheres rows of an .rrd."""
    out: dict[int, np.ndarray] = {}
    for t, comps in rows:
        if "Points2D:positions" in comps:
            out[t] = np.array(comps["Points2D:positions"])
    return out


def test_sigkilled_recording_replays_every_flushed_frame(tmp_path, capsys):
    """A McapRecorder killed mid-run: every frame flushed before the kill is replayed with its
    positions, the radius comes from the metadata written at the start, recovered is True."""
    script, path = tmp_path / "writer.py", tmp_path / "killed.mcap"
    script.write_text(KILLED_WRITER)
    # several timed flushes, i.e. several chunks; start-up included
    flushed = kill_writer_when(script, path, lambda n, _: n >= 12, timeout=60.0)

    from rerun.chunk import McapReader as RerunMcapReader  # an independent recovery
    info = RerunMcapReader(path, recover=True).info()
    assert info.summary_source == "reconstructed"             # no summary: really cut short
    complete = info.message_count

    summary = replay(path, rrd=tmp_path / "killed.rrd", progress=False)
    assert summary.recovered is True
    assert flushed <= summary.frames == complete    # the writer may have flushed more since
    err = capsys.readouterr().err
    assert "cut short" in err and f"{complete} complete messages" in err
    assert f"t = {(T0 + (complete - 1) * DT) * 1e-9:.6g} s" in err

    rrd = read_rrd(tmp_path / "killed.rrd")
    got = frames_by_time(rrd["/spheres"])
    assert sorted(got) == [T0 + k * DT for k in range(complete)]   # every one, none twice
    order = np.argsort(IDS)
    for k in range(complete):
        np.testing.assert_array_equal(got[T0 + k * DT], positions(k)[order])
    radii = at(rrd["/spheres"], T0)["Points2D:radii"]
    np.testing.assert_allclose(radii, np.full(N, R), rtol=1e-7)     # from the metadata
    assert at(rrd["/scene"], None)["TextDocument:text"] == ["```yaml\nseed: 7\n```"]
    assert summary.t_start == pytest.approx(T0 * 1e-9)
    assert summary.t_end == pytest.approx((T0 + (complete - 1) * DT) * 1e-9)


@pytest.mark.parametrize("where", ["mid-chunk", "after-chunk"])
def test_truncated_clean_file_replays_what_is_complete(tmp_path, where):
    """A cleanly closed recording of one chunk per frame, cut at a byte offset in the middle:
    the frames of the chunks wholly before the cut are replayed (chunk extents from the full
    file's own index), the later ones are not."""
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import Float64

    import msg_adapters as ma
    from sawtooth_twin.ros.recorder import McapRecorder

    full, frames = tmp_path / "full.mcap", 12
    tracers = np.isin(IDS, list(TRACER_IDS))
    with McapRecorder(full, chunk_size=1,           # every message ends its chunk
                      metadata={"sawtooth_twin": {"radius": str(R)}}) as rec:
        rec.add_topic("/particles/cloud", PointCloud2, QoSProfile(depth=5))
        rec.add_topic("/drift_speed", Float64, QoSProfile(depth=5))
        for k in range(frames):
            t = T0 + k * DT
            rec.write("/particles/cloud", ma.particle_cloud(
                positions(k), velocities(k), IDS, tracers, z=0.0, stamp_ns=t,
                frame_id="channel"), log_time_ns=t)
            rec.write("/drift_speed", Float64(data=-0.001 * k), log_time_ns=t)
    chunks, topic_of = index_of(full)
    assert len(chunks) == 2 * frames and all(len(c.message_index_offsets) == 1 for c in chunks)

    def topic(chunk) -> str:                        # of the one message in the chunk
        return topic_of[next(iter(chunk.message_index_offsets))]

    mid = chunks[len(chunks) // 2]
    assert topic(mid) == "/particles/cloud"
    cut = (mid.chunk_start_offset + mid.chunk_length // 2 if where == "mid-chunk"
           else mid.chunk_start_offset + mid.chunk_length + 3)   # into its message index
    path = tmp_path / "cut.mcap"
    path.write_bytes(full.read_bytes()[:cut])
    whole = [c for c in chunks if c.chunk_start_offset + c.chunk_length <= cut]
    expected = sorted(c.message_start_time for c in whole if topic(c) == "/particles/cloud")
    drift_times = sorted(c.message_start_time for c in whole if topic(c) == "/drift_speed")
    assert 0 < len(expected) < frames and drift_times
    assert (T0 + (frames // 2) * DT in expected) == (where == "after-chunk")

    summary = replay(path, rrd=tmp_path / "cut.rrd", progress=False)
    assert summary.recovered is True and summary.namespace == ""
    rrd = read_rrd(tmp_path / "cut.rrd")
    got = frames_by_time(rrd["/spheres"])
    assert sorted(got) == expected and summary.frames == len(expected)
    for t in expected:
        np.testing.assert_array_equal(got[t], positions((t - T0) // DT)[np.argsort(IDS)])
    drift = {t: comps["Scalars:scalars"] for t, comps in rrd["/plots/drift_speed"]}
    assert sorted(drift) == drift_times
    for t, value in drift.items():
        assert value == [pytest.approx(-0.001 * ((t - T0) // DT))]

    clean = replay(full, rrd=tmp_path / "full.rrd", progress=False)   # the indexed path
    assert clean.recovered is False and clean.frames == frames
