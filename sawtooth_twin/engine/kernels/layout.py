# SPDX-License-Identifier: MIT
"""The step kernel's arguments and results: named tuples of scalars and arrays, their fields
in one order fixed here (numba compiles them like positional arguments: a tuple of arrays costs
nothing per step), the statuses a call ends with and the stages a profile plan counts.
``Params`` are a scene's scalars; the others are views of the engine's arrays, built by
``State.kernel_arrays``, ``NeighbourList.kernel_arrays``, the channel geometry's walls and
the Simulator's buffers. Plain Python (no numba): the engine reads it without loading the kernels.
"""
from collections import namedtuple

import numpy as np

# How a call of the step kernel ends. DONE: all steps taken; EVENTS_FULL: an event or sample
# buffer is full (drain it and call again); NEIGHBOURS_FULL: a list outgrew its room (grow it
# and call again); NOT_FINITE, OVERLAP, RUNAWAY: the guards (engine/limits.py).
DONE, EVENTS_FULL, NEIGHBOURS_FULL, NOT_FINITE, OVERLAP, RUNAWAY = range(6)

# The profile's stages (Plan.profile, kernels/cycles.py): one entry each in WorkArrays.ticks, in
# this order. lists: the buffer checks, re-sorts and list rebuilds; predict: prediction and
# force zeroing (or a settle plan's fresh evaluation point); settle: a settle plan's one pass (in
# place of accelerations, correct and finish); samples: the drift samples.
STAGES = ("lists", "predict", "pairs", "walls", "accelerations", "correct", "finish", "settle",
          "samples")
(LISTS, PREDICT, PAIRS, WALLS, ACCELERATIONS, CORRECT, FINISH, SETTLE,
 SAMPLES) = range(len(STAGES))


def empty_cycles() -> np.ndarray:
    """A zeroed profile array: (len(STAGES),) int64 [counter ticks]."""
    return np.zeros(len(STAGES), np.int64)


Params = namedtuple("Params", [
    "dt", "inv_dt", "half_dt2", "period", "radius", "diameter", "inv_d", "inv_m", "mass",
    "r_over_inertia", "k_n", "gamma_m", "k_w", "gamma_mw", "mu_s_mg", "mu_d_mg",
    "max_overlap", "vmax_dt2", "cutoff", "half_skin2", "inv_bin", "wall_reach",
    "slip_hold", "resort_steps",
])
Params.__doc__ = """Scalars of a scene for the kernel, SI units; gamma_m = gamma_n m_eff [kg/s],
r_over_inertia = R / I [1/(kg m)], mu_*_mg = mu m g [N], vmax_dt2 = (v_max dt)^2 [m^2],
half_skin2 = (skin / 2)^2 [m^2], inv_bin: 1 / wall bin size [1/m], wall_reach = R + skin [m],
slip_hold: slip [m/s] below which the sliding friction keeps its direction (base.kondic_friction),
resort_steps: least steps between two spatial re-sorts (int; ``engine/ordering.py``)."""

StateArrays = namedtuple("StateArrays", [
    "trans", "rot", "anchor", "image", "rolling", "slip_u", "wall_since", "wall_last"])
StateArrays.__doc__ = """The dynamic state (see ``engine/state.py``): trans, rot (K, n, 2) stacks
of scaled derivatives, anchor (n, 2), image (n,) int64, rolling (n,) bool, slip_u (n, 2),
wall_since (n,) int64, wall_last (n, 4)."""

ListArrays = namedtuple("ListArrays", [
    "pair_start", "pair_i", "pair_j", "pair_since", "spare_start", "spare_j", "spare_since",
    "wall_start", "wall_i", "wall_item", "ref_positions", "stale", "builds"])
ListArrays.__doc__ = """The neighbour lists (see ``engine/neighbours.py``): the flat pair list
with its contact start steps and the spare buffers of a rebuild, the flat wall-item list, the
positions at the last build [m], and the flags stale (1,) bool and builds (1,) int64."""

OrderArrays = namedtuple("OrderArrays", ["ids", "last_sort", "sorts"])
OrderArrays.__doc__ = """The spheres' order (see ``engine/ordering.py``): ids (n,) int64 the
user's number of the sphere in each kernel slot, last_sort (1,) int64 the step of the last
re-sort, sorts (1,) int64 re-sorts so far."""

EventBuffers = namedtuple("EventBuffers", [
    "pair_events", "n_pair", "wall_events", "n_wall", "samples", "n_samples"])
EventBuffers.__doc__ = """What the kernel records between two drains: finished pair contacts
(cap, 4) and side-wall contacts (cap, 7) with their counts (1,) int64, and the samples (cap, 3)
(time [s], mean unwrapped y [m], translational kinetic energy [J]) with theirs. The pair buffer
must have room for one event per listed pair and step, the wall buffer for one per sphere, or a
call returns EVENTS_FULL at once."""

WorkArrays = namedtuple("WorkArrays", ["scratch", "touched", "positions", "ticks"])
WorkArrays.__doc__ = """Work arrays: scratch (4, n, 2) evaluated velocities (unused by verlet's
settle plans, whose contact loops read them from the stack), spins, forces (then
accelerations), angular accelerations; touched (n,) bool, all False between calls; positions
(n, 2) the evaluated positions of settle plans (``step.settle_spheres``; an array of its own:
as a plane of scratch, next to the forces the pair loop adds into, the kernel ran 24 % slower in
a side measurement on 126 spheres); ticks (len(STAGES),) int64 the cycle counts of a
profile plan's stages (``kernels/cycles.py``; untouched by other plans)."""

DriveTerms = namedtuple("DriveTerms", ["amplitude", "omega", "phase", "step"])
DriveTerms.__doc__ = """The drive X(t) = -amplitude cos(phase + omega dt (k - step)) at step k:
amplitude [m], omega = 2 pi f [rad/s], phase [rad] at step ``step`` (floats)."""
NO_DRIVE = DriveTerms(0.0, 0.0, 0.0, 0.0)

WallArrays = namedtuple("WallArrays", [
    "seg_a", "seg_e", "seg_n", "seg_len", "vert_p", "vert_e1", "vert_e2",
    "seg_start", "seg_items", "vert_start", "vert_items", "x_near"])
WallArrays.__doc__ = """Walls laid out for ``walls.wall_item_forces``.

seg_a: (m, 2) [m] segment starts; seg_e, seg_n: (m, 2) unit direction and normal; seg_len: (m,)
[m]; vert_p: (k, 2) [m] interior polyline vertices; vert_e1, vert_e2: (k, 2) unit directions from
each vertex along its two segments. Lookup lists are CSR over 2 * nbins slots (slot = side * nbins
+ y bin, side 0 for x >= 0): seg_start (2 nbins + 1,), seg_items; vert_start, vert_items.
x_near: (2 nbins,) [m] no listed wall point of a slot has |x| below it."""
