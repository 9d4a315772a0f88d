# SPDX-License-Identifier: MIT
"""The step kernel, built per Plan: the Plan's flags are constants of the closure, so numba
prunes every branch of an absent term before it inlines the term's helpers (absent code, not
terms multiplied by zero), and an absent term costs no compile time either.

One call advances up to ``nsteps`` steps with no Python in between and no allocation except at a
neighbour-list rebuild. It stops early with a status (``layout.DONE`` ...) the Python wrapper
acts on.

Compile time is paid by every user on every new scene shape, so the kernel is built to compile
fast: every per-step stage is inlined at one call site only (numba copies a helper's IR at each
site it inlines), the rare paths (list rebuilds, re-sorts, drift samples) are kernels of their
own that numba compiles once and caches for every plan that shares their flags, and no array is
reshaped (``views.py``: numba's reshape compiles string formatting for its error message).
"""
import math

from . import layout as stage
from .base import anchor_spin, kondic_friction, slave_spin, slip_reversed, snap_to_rolling
from .cell_list import build_neighbours
from .cycles import lap, start
from .fpenv import FLUSH, flush_subnormals, keep_subnormals, restore_mxcsr
from .integrators import (
    correct,
    correct_all,
    evaluation_point,
    gear_evaluation_point,
    gear_settled,
    predict,
    predict_all,
    settled,
)
from .jit import inline_kernel, kernel
from .layout import DONE, EVENTS_FULL, NEIGHBOURS_FULL, NOT_FINITE, OVERLAP, RUNAWAY
from .pairs import pair_forces
from .reorder import resort_spheres
from .views import flat, rows
from .walls import build_wall_items, wall_item_forces

# A sphere's sum of two squares exceeds a bound only if one square exceeds half of it; the
# one pass flags columns above this fraction of the bound (rounding margin) for the exact check.
SUSPECT = 0.49


@inline_kernel
def drive_force(DRIVE, step, prm, drive):
    """The drive's force [N] along x on every sphere at step ``step`` (0 without a drive):
    -m X''(t) of the plate motion X(t) = -A cos(phase + omega t)."""
    if not DRIVE:
        return 0.0
    omega = drive.omega
    return -prm.mass * drive.amplitude * omega * omega * math.cos(
        drive.phase + omega * prm.dt * (step - drive.step))


@inline_kernel
def accelerations(BASE, DRIVE, PERIODIC, step, spheres, scratch, prm, drive):
    """Add the drive and the base friction to the contact forces in scratch's force (n, 2)
    [N] and turn them into translational accelerations [m/s^2], in place; the friction's
    angular accelerations [rad/s^2] go to alpha (n, 2). A sphere that starts to slide gets its
    spin stack written from its translation. spheres = (tr, rot, anchor, image, rolling,
    slip_u, wall_since, wall_last) state arrays; scratch = (x_ev, v_ev, w_ev, force, alpha) at
    the evaluation point (w_ev is read for sliding spheres only); prm: ``layout.Params``;
    drive: ``layout.DriveTerms``; BASE, DRIVE, PERIODIC: the caller's compile-time flags."""
    tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last = spheres
    x_ev, v_ev, w_ev, force, alpha = scratch
    period = prm.period if PERIODIC else 0.0
    drive_fx = drive_force(DRIVE, step, prm, drive)
    for i in range(x_ev.shape[0]):
        fox = force[i, 0]
        if DRIVE:
            fox += drive_fx
        foy = force[i, 1]
        if BASE:
            was_rolling = rolling[i]
            sx = 0.0
            sy = 0.0
            if not was_rolling:
                sx = v_ev[i, 0] - prm.radius * w_ev[i, 1]
                sy = v_ev[i, 1] + prm.radius * w_ev[i, 0]
            fx, fy, roll, ux, uy = kondic_friction(
                fox, foy, sx, sy, was_rolling, slip_u[i, 0], slip_u[i, 1], prm.mu_s_mg,
                prm.mu_d_mg, prm.slip_hold)
            rolling[i] = roll
            slip_u[i, 0] = ux
            slip_u[i, 1] = uy
            if was_rolling and not roll:
                slave_spin(tr, rot, anchor, i, tr[0, i, 1] + image[i] * period, prm.radius)
            fox += fx
            foy += fy
            # I dw/dt = (-R z) x f: dw_x/dt = R f_y / I, dw_y/dt = -R f_x / I
            alpha[i, 0] = prm.r_over_inertia * fy
            alpha[i, 1] = -prm.r_over_inertia * fx
        force[i, 0] = fox * prm.inv_m
        force[i, 1] = foy * prm.inv_m


@inline_kernel
def predict_spins(GEAR, rolling, rot_f, w_f, inv_dt):
    """Predict the spin stacks (K, 2n) of the sliding spheres; w_f (2n,) gets their predicted
    spins [rad/s]. Rolling spheres' spin stacks are slaved to their translation."""
    for i in range(rolling.shape[0]):
        if not rolling[i]:
            for j in range(2 * i, 2 * i + 2):
                w_f[j] = predict(GEAR, rot_f, j) * inv_dt


@inline_kernel
def finish_step(GEAR, BASE, PERIODIC, LISTS, spheres, rot_f, alpha_f, ref_pos, stale, prm):
    """After the translation's correction: correct the sliding spheres' spin stacks with
    alpha_f (2n,) [rad/s^2] and snap those whose slip passed through zero back to rolling;
    check every sphere's speed (NaN, runaway); wrap positions into the periodic corridor;
    mark the neighbour lists stale if a sphere wrapped or moved half the skin from ref_pos
    (n, 2) [m]. Returns -1, or the first sphere whose speed is NaN or above the runaway bound
    (see :func:`speed_status`)."""
    tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last = spheres
    period = prm.period if PERIODIC else 0.0
    for i in range(tr.shape[1]):
        if BASE and not rolling[i]:
            for j in range(2 * i, 2 * i + 2):
                correct(GEAR, rot_f, j, alpha_f[j], prm.half_dt2)
            if prm.mu_d_mg > 0.0 and slip_reversed(
                    tr[1, i, 0], tr[1, i, 1], rot[1, i, 0], rot[1, i, 1], slip_u[i, 0],
                    slip_u[i, 1], prm.radius):
                snap_to_rolling(tr, rot, i, prm.radius)
                anchor_spin(tr, rot, anchor, i, tr[0, i, 1] + image[i] * period, prm.radius)
                rolling[i] = True
        v2 = tr[1, i, 0] * tr[1, i, 0] + tr[1, i, 1] * tr[1, i, 1]
        if not v2 <= prm.vmax_dt2:
            return i
        if PERIODIC:
            # A wrapped sphere's wall list names the walls at its old image: rebuild.
            if tr[0, i, 1] >= period:
                tr[0, i, 1] -= period
                image[i] += 1
                stale[0] = True
            elif tr[0, i, 1] < 0.0:
                tr[0, i, 1] += period
                image[i] -= 1
                stale[0] = True
        if LISTS:
            dx = tr[0, i, 0] - ref_pos[i, 0]
            dy = tr[0, i, 1] - ref_pos[i, 1]
            if dx * dx + dy * dy > prm.half_skin2:
                stale[0] = True
    return -1


@inline_kernel
def stack_rows(tr):
    """The rows r0, r1, r2 of a stack tr (K, n, 2) as flat 1-D arrays (2n,). Each row is its
    own view: as rows of one flat (K, 2n) view, which LLVM treats as one object, a side
    measurement of settle_spheres' loop ran 70 % slower."""
    return flat(tr[0]), flat(tr[1]), flat(tr[2])


@inline_kernel
def gear_rows(tr):
    """The rows r3, r4, r5 of a gear5 stack tr (6, n, 2) as flat 1-D arrays (see
    :func:`stack_rows`)."""
    return flat(tr[3]), flat(tr[4]), flat(tr[5])


@inline_kernel
def write_evaluation_point(GEAR, x_f, v_f, j, a0, a1, a2, a3, a4, a5, inv_dt):
    """Write the evaluation point of the corrected column (a0 .. a5) to x_f[j] [m] and, for
    gear5, v_f[j] [m/s] (verlet reads only a0 .. a2, and its settle plan reads the velocities
    from the stack)."""
    if GEAR:
        x_f[j], v_f[j] = gear_evaluation_point(a0, a1, a2, a3, a4, a5, inv_dt)
    else:
        x_f[j] = evaluation_point(a0, a1, a2, inv_dt)[0]


@inline_kernel
def evaluation_points(GEAR, tr, x_f, v_f, force_f, inv_dt):
    """Write the evaluation point of the corrected stack tr (K, n, 2) to x_f [m] and, for
    gear5, v_f [m/s] (2n,) without changing the stack, and zero force_f (2n,)."""
    r0, r1, r2 = stack_rows(tr)
    r3, r4, r5 = gear_rows(tr) if GEAR else (r2, r2, r2)
    for j in range(x_f.shape[0]):
        write_evaluation_point(GEAR, x_f, v_f, j, r0[j], r1[j], r2[j], r3[j], r4[j], r5[j],
                               inv_dt)
        force_f[j] = 0.0


@inline_kernel
def settle_spheres(GEAR, DRIVE, PERIODIC, LISTS, step, tr, image, x_f, v_f, force_f, ref_f,
                   stale, prm, drive):
    """One pass over the columns (2n degrees of freedom) of a scene without base friction,
    whose stacks stay corrected between steps: turn the contact forces in force_f (2n,) [N]
    and the drive into accelerations, advance the stack tr (K, n, 2) by the step
    (``integrators.settled``, ``gear_settled``), do :func:`finish_step`'s checks, then write
    the next step's evaluation point to x_f [m] and, for gear5, v_f [m/s] (2n,) (verlet's
    velocities are read from its stack: ``integrators.evaluated_velocity``), and zero force_f.
    ref_f (2n,): the positions [m] at the last list build. The numbers are those of the
    separate passes bit for bit; one pass streams the arrays through the cache once instead
    of five times. So that LLVM vectorises the loop well, it walks the flat rows with unit
    stride (a loop over spheres, which reads every row as x, y pairs that the vector code
    must de-interleave, took gear5 12-23 % longer on an AMD EPYC, AVX2: bench/versus.py),
    has no branch, and reads nothing it has written (a load of a value just stored became a
    gather that waited for the store). The checks are per sphere, so the loop only counts the
    columns that could fail them (a sphere's |v|^2 or displacement^2 exceeds its bound only
    if one of its columns' squares exceeds half of it: ``SUSPECT``) and the exact checks run
    after it when some column was counted; a periodic wrap (y columns, rare) is counted and
    done after it too. Returns -1, or the first sphere whose speed is NaN or above the
    runaway bound."""
    r0, r1, r2 = stack_rows(tr)
    r3, r4, r5 = gear_rows(tr) if GEAR else (r2, r2, r2)
    period = prm.period if PERIODIC else 0.0
    drive_fx = drive_force(DRIVE, step, prm, drive)
    fast_col = SUSPECT * prm.vmax_dt2
    moved_col = SUSPECT * prm.half_skin2
    n = image.shape[0]
    fast = 0
    moved = 0
    wraps = 0
    for j in range(2 * n):
        is_y = j & 1
        f = force_f[j]
        if DRIVE and not is_y:
            f += drive_fx
        acc = f * prm.inv_m
        if GEAR:
            c0, c1, c2, c3, c4, c5 = gear_settled(r0[j], r1[j], r2[j], r3[j], r4[j], r5[j],
                                                  acc, prm.half_dt2)
            r3[j] = c3
            r4[j] = c4
            r5[j] = c5
        else:
            # verlet does not correct positions: the settled r_0 is the evaluation point's x
            c0 = evaluation_point(r0[j], r1[j], r2[j], prm.inv_dt)[0]
            c1, c2 = settled(r1[j], r2[j], acc, prm.half_dt2)
            c3 = c4 = c5 = 0.0  # no such rows
        write_evaluation_point(GEAR, x_f, v_f, j, c0, c1, c2, c3, c4, c5, prm.inv_dt)
        r0[j] = c0
        r1[j] = c1
        r2[j] = c2
        fast += not c1 * c1 <= fast_col
        if PERIODIC:  # counted here, wrapped after the loop
            wraps += is_y * ((c0 >= period) + (c0 < 0.0))
        if LISTS:
            d = c0 - ref_f[j]
            moved += d * d > moved_col
        force_f[j] = 0.0
    if LISTS and moved and not wraps:  # a wrap makes the lists stale anyway
        moved = 0
        for i in range(n):
            dx = r0[2 * i] - ref_f[2 * i]
            dy = r0[2 * i + 1] - ref_f[2 * i + 1]
            moved += dx * dx + dy * dy > prm.half_skin2
    if PERIODIC and wraps:
        for i in range(n):
            iy = 2 * i + 1
            if r0[iy] >= period:
                r0[iy] -= period
                image[i] += 1
            elif r0[iy] < 0.0:
                r0[iy] += period
                image[i] -= 1
            else:
                continue
            write_evaluation_point(GEAR, x_f, v_f, iy, r0[iy], r1[iy], r2[iy], r3[iy], r4[iy],
                                   r5[iy], prm.inv_dt)
    if moved or wraps:  # a wrapped sphere's wall list names its old image's walls
        stale[0] = True
    if fast:
        for i in range(n):
            if not r1[2 * i] * r1[2 * i] + r1[2 * i + 1] * r1[2 * i + 1] <= prm.vmax_dt2:
                return i
    return -1


@inline_kernel
def speed_status(tr, i, inv_dt):
    """(status, value) of sphere i that :func:`finish_step` found too fast: NOT_FINITE with
    its v^2 dt^2, or RUNAWAY with its speed [m/s]."""
    v2 = tr[1, i, 0] * tr[1, i, 0] + tr[1, i, 1] * tr[1, i, 1]
    if v2 != v2:
        return NOT_FINITE, v2
    return RUNAWAY, math.sqrt(v2) * inv_dt


@kernel
def write_sample(tr, image, period, mass, inv_dt, step, dt, samples, n_samples):
    """Append (time [s], mean unwrapped y [m], translational kinetic energy [J]) of the state
    after ``step`` to ``samples`` (cap, 3), counted in ``n_samples[0]``. A kernel of its own:
    the step kernel calls it once per sample interval."""
    n = tr.shape[1]
    y = 0.0
    v2 = 0.0
    for i in range(n):
        y += tr[0, i, 1] + image[i] * period
        v2 += tr[1, i, 0] * tr[1, i, 0] + tr[1, i, 1] * tr[1, i, 1]
    k = n_samples[0]
    samples[k, 0] = step * dt
    samples[k, 1] = y / n
    samples[k, 2] = 0.5 * mass * v2 * inv_dt * inv_dt
    n_samples[0] = k + 1


@kernel(internal=True)
def rebuild_lists(PAIRS, WALLS, OBSERVE, tr, period, prm, pairs, walls, wall_list, ref_pos):
    """Rebuild the pair and wall lists from the current positions and remember them [m] for
    the rebuild rule (as the state holds them, wrapped: a sphere that wraps forces a rebuild,
    so its image is the build's until the next one). pairs = (pair_start, pair_i, pair_j,
    pair_since, spare_start, spare_j, spare_since), wall_list = (wall_start, wall_i,
    wall_item). Returns False if a list overflowed. A kernel of its own (rare: every few
    hundred steps), compiled once for each combination of the literal flags PAIRS, WALLS,
    OBSERVE and shared by every plan that has it."""
    if PAIRS:
        pair_start, pair_i, pair_j, pair_since, spare_start, spare_j, spare_since = pairs
        if not build_neighbours(tr[0], prm.cutoff, period, pair_start, pair_i, pair_j, OBSERVE,
                                pair_since, spare_start, spare_j, spare_since):
            return False
    if WALLS:
        wall_start, wall_i, wall_item = wall_list
        if not build_wall_items(tr[0], walls, prm.inv_bin, prm.wall_reach, wall_start, wall_i,
                                wall_item):
            return False
    for i in range(ref_pos.shape[0]):
        ref_pos[i, 0] = tr[0, i, 0]
        ref_pos[i, 1] = tr[0, i, 1]
    return True


def make_step_kernel(plan, *, cache=True):
    """Compile (or load from the kernels' disk cache) the step kernel of ``plan``.
    ``cache=False`` compiles afresh, keeping the machine code to inspect (a cached kernel keeps
    none)."""
    GEAR = plan.method == "gear5"
    PAIRS = plan.pairs
    WALLS = plan.walls
    BASE = plan.base
    DRIVE = plan.drive
    PERIODIC = plan.periodic
    OBSERVE = plan.observe
    LISTS = PAIRS or WALLS  # neighbour structures with the skin rebuild rule
    RESORT = plan.resort and PAIRS  # spatial re-sort at a rebuild (engine/ordering.py)
    SETTLE = plan.settle  # stacks corrected between steps, one pass per step (settle_spheres)
    STACKED = plan.stacked_velocities  # the contact loops read the velocities from the stack
    PROFILE = plan.profile  # count each stage's cycles (cycles.py)
    # subnormal numbers flushed to zero while the kernel runs (fpenv.py), where the CPU can;
    # every exit puts the caller's environment back. (The closure holds plain values only:
    # numba keys a cached closure on its cells' pickle, which a function object would change
    # from process to process.)
    FLUSHED = plan.flush and FLUSH

    @kernel(cache=cache)
    def run_steps(nsteps, step0, state, neighbours, order, walls, buffers, workspace, sample_every,
                  prm, drive):
        """Advance from step ``step0``. Returns (status, steps done, particle, value).
        After every step that is a multiple of ``sample_every`` a sample is written (see
        :func:`write_sample`).
        ``nsteps = 0`` only sets the accelerations r_2 from the forces of the current state,
        as an integrator needs before its first step (one pass of the step's stages, the
        prediction and correction left out).

        state, neighbours, order, buffers, workspace, prm, drive: the named tuples of
        ``layout.py`` (StateArrays, ListArrays, OrderArrays, EventBuffers, WorkArrays, Params,
        DriveTerms); walls: ``layout.WallArrays``. The event buffers need room for a step's
        events, or the call returns EVENTS_FULL at once. Spheres are named by their slots
        (``order.ids`` gives the user's numbers), in the events and the particle returned too.
        """
        tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last = state
        (pair_start, pair_i, pair_j, pair_since, spare_start, spare_j, spare_since, wall_start,
         wall_i, wall_item, ref_pos, stale, builds) = neighbours
        pair_events, n_pair_events, wall_events, n_wall_events, samples, n_samples = buffers
        scratch, touched, positions, ticks = workspace
        ids, last_sort, sorts = order
        n = tr.shape[1]
        m = 2 * n
        period = prm.period if PERIODIC else 0.0
        # predict_all leaves the evaluation positions in r_0; settle_spheres writes them apart
        x_ev = positions if SETTLE else tr[0]
        v_ev = scratch[0]
        w_ev = scratch[1]
        force = scratch[2]
        alpha = scratch[3]
        # the velocities the contact loops read: the evaluation point's, or a verlet settle
        # plan's corrected stack (integrators.evaluated_velocity)
        vel = tr[1] if STACKED else v_ev
        accel = tr[2] if STACKED else v_ev
        spheres = (tr, rot, anchor, image, rolling, slip_u, wall_since, wall_last)
        pairs = (pair_start, pair_i, pair_j, pair_since, spare_start, spare_j, spare_since)
        wall_list = (wall_start, wall_i, wall_item)
        events = (pair_events, n_pair_events, wall_events, n_wall_events)
        work = (x_ev, v_ev, w_ev, force, alpha)
        # flat (K, 2n) / (2n,) views for the vectorised integrator loops
        tr_f = rows(tr)
        rot_f = rows(rot)
        x_f = flat(x_ev)
        v_f = flat(v_ev)
        ref_f = flat(ref_pos)
        w_f = flat(w_ev)
        force_f = flat(force)
        alpha_f = flat(alpha)
        csr = flush_subnormals() if FLUSHED else keep_subnormals()
        init = nsteps == 0  # the accelerations of the current state only
        fresh = True  # a settle plan's evaluation point is to be taken from the stack
        for s in range(max(nsteps, 1)):
            step = step0 if init else step0 + s + 1  # the step that ends at time step * dt
            t = start(PROFILE)
            if n_samples[0] >= samples.shape[0]:
                if FLUSHED:
                    restore_mxcsr(csr)
                return EVENTS_FULL, s, -1, 0.0
            if OBSERVE:
                if ((PAIRS and pair_events.shape[0] - n_pair_events[0] < pair_j.shape[0])
                        or (WALLS and wall_events.shape[0] - n_wall_events[0] < n)):
                    if FLUSHED:
                        restore_mxcsr(csr)
                    return EVENTS_FULL, s, -1, 0.0
            if LISTS and stale[0]:
                if RESORT and not init and step - last_sort[0] >= prm.resort_steps:
                    resort_spheres(spheres, ids, prm.cutoff, period, pairs, events)
                    last_sort[0] = step
                    sorts[0] += 1
                    fresh = True  # the positions array is in the old order
                if not rebuild_lists(PAIRS, WALLS, OBSERVE, tr, period, prm, pairs, walls,
                                     wall_list, ref_pos):
                    if FLUSHED:
                        restore_mxcsr(csr)
                    return NEIGHBOURS_FULL, s, -1, 0.0
                stale[0] = False
                builds[0] += 1
            t = lap(PROFILE, ticks, stage.LISTS, t)

            if init:  # the evaluation point is the state itself
                for j in range(m):
                    if SETTLE:
                        x_f[j] = tr_f[0, j]
                    v_f[j] = tr_f[1, j] * prm.inv_dt
                    w_f[j] = rot_f[1, j] * prm.inv_dt
                    force_f[j] = 0.0
                    if STACKED:  # the contact loops read (r_1 + 2 r_2) / dt: make it r_1 / dt
                        tr_f[2, j] = 0.0
            elif not SETTLE:
                predict_all(GEAR, tr_f, v_f, prm.inv_dt)
                for j in range(m):
                    force_f[j] = 0.0
                if BASE:
                    predict_spins(GEAR, rolling, rot_f, w_f, prm.inv_dt)
            elif fresh:
                evaluation_points(GEAR, tr, x_f, v_f, force_f, prm.inv_dt)
                fresh = False
            t = lap(PROFILE, ticks, stage.PREDICT, t)

            # the forces at the evaluation point (x_ev, vel, w_ev): contacts, then (unless a
            # settle plan's one pass does it) drive and base friction, as accelerations
            worst = 0.0
            worst_i = -1
            if PAIRS:
                worst, worst_i = pair_forces(
                    x_ev, vel, force, pair_start, pair_i, pair_j, period, PERIODIC,
                    prm.diameter, prm.k_n, prm.gamma_m, prm.inv_d, OBSERVE, pair_since, step,
                    pair_events, n_pair_events, STACKED, accel, prm.inv_dt)
            t = lap(PROFILE, ticks, stage.PAIRS, t)
            if WALLS:
                o, oi = wall_item_forces(
                    x_ev, vel, force, walls, wall_start, wall_i, wall_item, prm.radius,
                    prm.k_w, prm.gamma_mw, prm.inv_d, OBSERVE, touched, wall_since, wall_last,
                    step, wall_events, n_wall_events, STACKED, accel, prm.inv_dt)
                if o > worst:
                    worst = o
                    worst_i = oi
            t = lap(PROFILE, ticks, stage.WALLS, t)
            if not SETTLE:
                accelerations(BASE, DRIVE, PERIODIC, step, spheres, work, prm, drive)
                lap(PROFILE, ticks, stage.ACCELERATIONS, t)
            if worst > prm.max_overlap:
                if FLUSHED:
                    restore_mxcsr(csr)
                return OVERLAP, s, worst_i, worst
            if init:
                if SETTLE:  # the contact forces to accelerations, as settle_spheres does it
                    drive_fx = drive_force(DRIVE, step, prm, drive)
                    for j in range(m):
                        f = force_f[j]
                        if DRIVE and not j & 1:
                            f += drive_fx
                        tr_f[2, j] = prm.half_dt2 * (f * prm.inv_m)
                else:
                    for j in range(m):
                        tr_f[2, j] = prm.half_dt2 * force_f[j]
                        if BASE:
                            rot_f[2, j] = prm.half_dt2 * alpha_f[j]
                if FLUSHED:
                    restore_mxcsr(csr)
                return DONE, 0, -1, 0.0

            t = start(PROFILE)
            if SETTLE:
                bad = settle_spheres(GEAR, DRIVE, PERIODIC, LISTS, step, tr, image, x_f, v_f,
                                     force_f, ref_f, stale, prm, drive)
                t = lap(PROFILE, ticks, stage.SETTLE, t)
            else:
                correct_all(GEAR, tr_f, force_f, prm.half_dt2)
                t = lap(PROFILE, ticks, stage.CORRECT, t)
                bad = finish_step(GEAR, BASE, PERIODIC, LISTS, spheres, rot_f, alpha_f,
                                  ref_pos, stale, prm)
                t = lap(PROFILE, ticks, stage.FINISH, t)
            if bad >= 0:
                status, value = speed_status(tr, bad, prm.inv_dt)
                if FLUSHED:
                    restore_mxcsr(csr)
                return status, s, bad, value
            if step % sample_every == 0:
                write_sample(tr, image, period, prm.mass, prm.inv_dt, step, prm.dt, samples,
                             n_samples)
            lap(PROFILE, ticks, stage.SAMPLES, t)
        if FLUSHED:
            restore_mxcsr(csr)
        return DONE, nsteps, -1, 0.0

    return run_steps
