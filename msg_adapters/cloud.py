# SPDX-License-Identifier: MIT
"""Particle state <-> sensor_msgs/PointCloud2.

Written layout (one point per sphere, height 1, little-endian, each field count 1):

    x, y, z, vx, vy   FLOAT32   offsets 0, 4, 8, 12, 16   [m], [m/s]
    id                UINT32    offset 20                 sphere index
    tracer            UINT8     offset 24                 1 for a tracer sphere, else 0

point_step is 28: the record is padded to a multiple of 4 bytes so every field is naturally
aligned. Reading (``cloud_arrays``) goes by msg.fields, so it also decodes clouds written by
others (any offsets, datatypes, counts, endianness, row padding). sensor_msgs_py is not in the
environment; numpy structured dtypes do both directions without a per-point Python loop.
"""
from __future__ import annotations

import array

import numpy as np
from sensor_msgs.msg import PointCloud2, PointField

from ._checks import finite, frame, points
from .stamps import header_msg

# PointField datatype -> numpy type (sensor_msgs/PointField constants).
DATATYPES: dict[int, np.dtype] = {
    PointField.INT8: np.dtype(np.int8),
    PointField.UINT8: np.dtype(np.uint8),
    PointField.INT16: np.dtype(np.int16),
    PointField.UINT16: np.dtype(np.uint16),
    PointField.INT32: np.dtype(np.int32),
    PointField.UINT32: np.dtype(np.uint32),
    PointField.FLOAT32: np.dtype(np.float32),
    PointField.FLOAT64: np.dtype(np.float64),
}

_LAYOUT = [("x", PointField.FLOAT32, 0), ("y", PointField.FLOAT32, 4),
           ("z", PointField.FLOAT32, 8), ("vx", PointField.FLOAT32, 12),
           ("vy", PointField.FLOAT32, 16), ("id", PointField.UINT32, 20),
           ("tracer", PointField.UINT8, 24)]
POINT_STEP = 28
_DTYPE = np.dtype({"names": [name for name, _, _ in _LAYOUT],
                   "formats": [DATATYPES[dt].newbyteorder("<") for _, dt, _ in _LAYOUT],
                   "offsets": [offset for _, _, offset in _LAYOUT],
                   "itemsize": POINT_STEP})


def particle_cloud(positions, velocities, ids, tracers, *, z: float, stamp_ns: int,
                   frame_id: str) -> PointCloud2:
    """PointCloud2 of n spheres (layout in the module docstring).

    positions: (n, 2) [m]; velocities: (n, 2) [m/s]; ids: (n,) integers in [0, 2^32);
    tracers: (n,) bool; z: height of the points [m]; stamp_ns: header stamp [ns].
    Values are stored as float32 (about 7 significant digits).
    """
    pos = points("positions", positions)
    n = len(pos)
    vel = points("velocities", velocities, n=n)
    ids = np.asarray(ids)
    if ids.shape != (n,) or not (ids.size == 0 or np.issubdtype(ids.dtype, np.integer)):
        raise ValueError(f"ids must be an integer array of shape ({n},), got {ids.dtype} "
                         f"{ids.shape}")
    if n and (ids.min() < 0 or ids.max() > np.iinfo(np.uint32).max):
        raise ValueError("ids must be in [0, 2^32)")
    tracers = np.asarray(tracers)
    if tracers.shape != (n,) or not (tracers.size == 0 or tracers.dtype == np.bool_):
        raise ValueError(f"tracers must be a bool array of shape ({n},), got {tracers.dtype} "
                         f"{tracers.shape}")
    z = finite("z", z)

    rec = np.zeros(n, dtype=_DTYPE)  # zeros: the 3 padding bytes are defined
    with np.errstate(over="ignore"):  # beyond float32: inf, reported by is_dense
        rec["x"], rec["y"] = pos[:, 0], pos[:, 1]
        rec["z"] = z
        rec["vx"], rec["vy"] = vel[:, 0], vel[:, 1]
    rec["id"] = ids
    rec["tracer"] = tracers
    data = rec.tobytes()
    dense = bool(all(np.all(np.isfinite(rec[k])) for k in ("x", "y", "z", "vx", "vy")))
    return PointCloud2(
        header=header_msg(stamp_ns, frame(frame_id)),
        height=1, width=n,
        fields=[PointField(name=name, offset=offset, datatype=dt, count=1)
                for name, dt, offset in _LAYOUT],
        is_bigendian=False, point_step=POINT_STEP, row_step=POINT_STEP * n,
        data=array.array("B", data), is_dense=dense)


def cloud_dtype(msg: PointCloud2) -> np.dtype:
    """The numpy structured dtype of one point of ``msg``, built from msg.fields.

    A field with count > 1 becomes a sub-array. Unknown datatypes, overlapping or out-of-step
    fields, and duplicate names raise ValueError.
    """
    order = ">" if msg.is_bigendian else "<"
    names, formats, offsets = [], [], []
    for f in msg.fields:
        if f.datatype not in DATATYPES:
            raise ValueError(f"field {f.name!r} has datatype {f.datatype}; known: "
                             f"{sorted(DATATYPES)} (sensor_msgs/PointField)")
        if f.name in names:
            raise ValueError(f"field {f.name!r} appears twice")
        base = DATATYPES[f.datatype].newbyteorder(order)
        count = max(int(f.count), 1)
        fmt = base if count == 1 else np.dtype((base, (count,)))
        if f.offset + fmt.itemsize > msg.point_step:
            raise ValueError(f"field {f.name!r} (offset {f.offset}, {fmt.itemsize} bytes) runs "
                             f"past point_step {msg.point_step}")
        names.append(f.name)
        formats.append(fmt)
        offsets.append(int(f.offset))
    try:
        return np.dtype({"names": names, "formats": formats, "offsets": offsets,
                         "itemsize": int(msg.point_step)})
    except ValueError as err:  # numpy refuses overlapping fields
        raise ValueError(f"PointCloud2 fields do not form a valid layout: {err}") from None


def cloud_arrays(msg: PointCloud2) -> dict[str, np.ndarray]:
    """Field name -> array of the points of ``msg``, decoded generically from msg.fields.

    Arrays are native-endian copies of shape (height * width,) (row-major for organised
    clouds), or (height * width, count) for a field with count > 1. Row padding
    (row_step > width * point_step) is skipped. Data shorter than height * row_step raises
    ValueError.
    """
    dtype = cloud_dtype(msg)
    h, w, step, row = int(msg.height), int(msg.width), int(msg.point_step), int(msg.row_step)
    raw = np.frombuffer(msg.data, dtype=np.uint8)
    if h * w == 0:
        return {name: np.zeros((0,) + dtype[name].shape, dtype[name].base.newbyteorder("="))
                for name in dtype.names}
    if row < w * step:
        raise ValueError(f"row_step {row} is less than width {w} x point_step {step}")
    if raw.size < h * row:
        raise ValueError(f"data has {raw.size} bytes; height {h} x row_step {row} needs "
                         f"{h * row}")
    rows = raw[:h * row].reshape(h, row)[:, :w * step]
    pts = np.ascontiguousarray(rows).view(dtype).reshape(-1)
    return {name: pts[name].astype(dtype[name].base.newbyteorder("="), copy=True)
            for name in dtype.names}
