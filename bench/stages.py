# SPDX-License-Identifier: MIT
"""Where a step's time goes: each stage of the step kernel timed alone on a frozen state.

The stages are the step kernel's own inline functions (``kernels/step.py`` and the kernels it
calls), each called many times inside a numba loop on a copy of a Simulator's current state (no
Python call overhead): predict (translation stacks), spins (the sliding spheres' spin
prediction), pairs, walls, accelerations (drive, base friction, forces -> accelerations),
correct (translation stacks), finish (spin correction, speed guards, periodic wrap, skin check),
settle (a settle plan's one pass in place of predict, accelerations, correct and finish:
``kernels/step.settle_spheres``), rebuild (one list build times the builds per step). The
whole step is timed by ``sim.run``; 'rest' is what the stages leave of it (force zeroing, the
loop around them, samples, the Python call per chunk). The minimum of the repetitions is kept:
other processes only ever add time.
Stages that mutate what they read (accelerations scales the forces, finish corrects the spin
stacks) run on state that is copied back before each repetition.
"""
from __future__ import annotations

import time
from functools import lru_cache

import numba
import numpy as np

from sawtooth_twin import Simulator
from sawtooth_twin.engine.kernels.cell_list import build_neighbours
from sawtooth_twin.engine.kernels.fpenv import FTZ_DAZ, read_mxcsr, write_mxcsr
from sawtooth_twin.engine.kernels.integrators import correct_all, predict_all
from sawtooth_twin.engine.kernels.jit import JIT_OPTIONS
from sawtooth_twin.engine.kernels.pairs import pair_forces
from sawtooth_twin.engine.kernels.step import (
    accelerations,
    finish_step,
    predict_spins,
    settle_spheres,
)
from sawtooth_twin.engine.kernels.walls import build_wall_items, wall_item_forces

PARTS = ("predict", "spins", "pairs", "walls", "accelerations", "correct", "finish", "settle",
         "rebuild")


@lru_cache(maxsize=8)
def _loops(gear: bool, base: bool, drive: bool, periodic: bool, stacked: bool):
    """numba loops that call one stage K times (inside numba: no call overhead); ``stacked``:
    the contact loops read the velocities from a verlet stack, as a verlet settle plan does."""
    opts = {**JIT_OPTIONS, "cache": False}
    GEAR, BASE, DRIVE, PERIODIC, STACKED = gear, base, drive, periodic, stacked

    @numba.njit(**opts)
    def predict(K, tr_f, v_f, inv_dt):
        for _ in range(K):
            predict_all(GEAR, tr_f, v_f, inv_dt)

    @numba.njit(**opts)
    def spins(K, rolling, rot_f, w_f, inv_dt):
        for _ in range(K):
            predict_spins(GEAR, rolling, rot_f, w_f, inv_dt)

    @numba.njit(**opts)
    def correct(K, tr_f, acc_f, half_dt2):
        for _ in range(K):
            correct_all(GEAR, tr_f, acc_f, half_dt2)

    @numba.njit(**opts)
    def pairs(K, pos, vel, force, pstart, pi, pj, period, d, k_n, gamma_m, inv_d, since, step,
              ev, nev, accel, inv_dt):
        for _ in range(K):
            pair_forces(pos, vel, force, pstart, pi, pj, period, PERIODIC, d, k_n, gamma_m,
                        inv_d, True, since, step, ev, nev, STACKED, accel, inv_dt)

    @numba.njit(**opts)
    def walls(K, pos, vel, force, w, wstart, wi, witem, radius, k_w, gamma_mw, inv_d, touched,
              since, last, step, ev, nev, accel, inv_dt):
        for _ in range(K):
            wall_item_forces(pos, vel, force, w, wstart, wi, witem, radius, k_w, gamma_mw,
                             inv_d, True, touched, since, last, step, ev, nev, STACKED, accel,
                             inv_dt)

    @numba.njit(**opts)
    def accel(K, step, spheres, scratch, force0, prm, drive):
        force = scratch[3]
        for _ in range(K):
            force[:] = force0  # accelerations() turns the forces into accelerations in place
            accelerations(BASE, DRIVE, PERIODIC, step, spheres, scratch, prm, drive)

    @numba.njit(**opts)
    def accel_copy(K, scratch, force0):
        force = scratch[3]
        for _ in range(K):
            force[:] = force0

    @numba.njit(**opts)
    def finish(K, spheres, rot_f, alpha_f, ref_pos, stale, prm):
        for _ in range(K):
            finish_step(GEAR, BASE, PERIODIC, True, spheres, rot_f, alpha_f, ref_pos, stale, prm)

    @numba.njit(**opts)
    def settle(K, tr, image, x_f, v_f, force_f, ref_f, stale, prm, step, drive):
        csr = read_mxcsr()
        write_mxcsr(csr | FTZ_DAZ)  # as the step kernel runs (gear5's corrector would go subnormal)
        for _ in range(K):
            settle_spheres(GEAR, DRIVE, PERIODIC, True, step, tr, image, x_f, v_f, force_f, ref_f,
                           stale, prm, drive)
        write_mxcsr(csr)

    @numba.njit(**opts)
    def rebuild(K, pos, cutoff, period, pairs, w, inv_bin, reach, wstart, wi, witem):
        pstart, pi, pj, since, spare_start, spare_j, spare_since = pairs
        for _ in range(K):
            build_neighbours(pos, cutoff, period, pstart, pi, pj, True, since, spare_start,
                             spare_j, spare_since)
            build_wall_items(pos, w, inv_bin, reach, wstart, wi, witem)

    return dict(predict=predict, spins=spins, correct=correct, pairs=pairs, walls=walls,
                accel=accel, accel_copy=accel_copy, finish=finish, settle=settle,
                rebuild=rebuild)


def stage_seconds(sim: Simulator, *, calls: int, repeats: int) -> dict[str, float]:
    """Seconds per call of each stage on a copy of ``sim``'s current state (best of
    ``repeats`` loops of ``calls`` calls); stages a scene does not have are left out."""
    plan = sim.plan
    stacked = plan.stacked_velocities
    loops = _loops(plan.method == "gear5", plan.base, plan.drive, plan.periodic, stacked)
    # the kernel's slot order: the neighbour lists name the spheres by slot
    s, nl, prm = sim.kernel_state, sim.neighbours.copy(), sim.kernel_params
    n = s.trans.shape[1]
    tr = s.trans.copy()
    tr_f = tr.reshape(tr.shape[0], 2 * n)
    pos = s.trans[0].copy()
    vel = s.trans[1] / sim.dt
    # the contact loops' velocity source: vel, or the stack's rows r_1, r_2 (accel)
    v_src, accel = (s.trans[1], s.trans[2]) if stacked else (vel, vel)
    force = np.zeros((n, 2))
    v_f = np.zeros(2 * n)
    acc_f = tr_f[2] / prm.half_dt2  # the current accelerations: stacks stay ordinary
    ev_p = np.zeros((max(1 << 16, 4 * nl.pair_capacity), 4))
    ev_w = np.zeros((max(1 << 14, 4 * n), 7))
    nev = np.zeros(1, np.int64)
    walls_arr = sim.geometry.walls.arrays
    since = s.wall_since.copy()
    last = s.wall_last.copy()
    step = sim.step_count
    touched = np.zeros(n, np.bool_)
    pair_arrays = (nl.pair_start, nl.pair_i, nl.pair_j, nl.pair_since, nl.spare_start,
                   nl.spare_j, nl.spare_since)
    # per-stage copies of the state that the stage may change
    fresh = s.copy()
    spheres = (fresh.trans, fresh.rot, fresh.anchor, fresh.image, fresh.rolling, fresh.slip_u,
               fresh.wall_since, fresh.wall_last)
    scratch = (fresh.trans[0], vel.copy(), sim.order.to_slots(sim.spins), np.zeros((n, 2)),
               np.zeros((n, 2)))
    force0 = np.zeros((n, 2))  # the contact forces of this state, for accelerations()
    loops["pairs"](1, pos, v_src, force0, nl.pair_start, nl.pair_i, nl.pair_j, prm.period,
                   prm.diameter, prm.k_n, prm.gamma_m, prm.inv_d, nl.pair_since.copy(), step,
                   ev_p, nev, accel, prm.inv_dt)
    loops["walls"](1, pos, v_src, force0, walls_arr, nl.wall_start, nl.wall_i, nl.wall_item,
                   prm.radius, prm.k_w, prm.gamma_mw, prm.inv_d, touched, since.copy(),
                   last.copy(), step, ev_w, nev, accel, prm.inv_dt)
    stale = np.zeros(1, np.bool_)
    alpha_f = np.zeros(2 * n)
    fresh_rot_f = fresh.rot.reshape(fresh.rot.shape[0], 2 * n)

    jobs = {
        "predict": lambda k: loops["predict"](k, tr_f, v_f, prm.inv_dt),
        "pairs": lambda k: loops["pairs"](k, pos, v_src, force, nl.pair_start, nl.pair_i,
                                          nl.pair_j, prm.period, prm.diameter, prm.k_n,
                                          prm.gamma_m, prm.inv_d, nl.pair_since, step, ev_p,
                                          nev, accel, prm.inv_dt),
        "walls": lambda k: loops["walls"](k, pos, v_src, force, walls_arr, nl.wall_start,
                                          nl.wall_i, nl.wall_item, prm.radius, prm.k_w,
                                          prm.gamma_mw, prm.inv_d, touched, since, last,
                                          step, ev_w, nev, accel, prm.inv_dt),
        "correct": lambda k: loops["correct"](k, tr_f, acc_f, prm.half_dt2),
        "finish": lambda k: loops["finish"](k, spheres, fresh_rot_f, alpha_f,
                                            nl.ref_positions, stale, prm),
        "rebuild": lambda k: loops["rebuild"](k, pos, prm.cutoff, prm.period, pair_arrays,
                                              walls_arr, prm.inv_bin, prm.wall_reach,
                                              nl.wall_start, nl.wall_i, nl.wall_item),
    }
    if plan.base:
        jobs["spins"] = lambda k: loops["spins"](k, fresh.rolling, fresh_rot_f, v_f, prm.inv_dt)
    drive = sim.drive_terms
    jobs["accelerations"] = lambda k: loops["accel"](k, step, spheres, scratch, force0, prm,
                                                     drive)
    jobs["accelerations: copy"] = lambda k: loops["accel_copy"](k, scratch, force0)
    if plan.settle:  # one pass in place of four
        for name in ("predict", "correct", "finish", "accelerations", "accelerations: copy"):
            del jobs[name]
        m = 2 * n
        flat = [np.zeros(m) for _ in range(3)]  # x_f, v_f, force_f
        jobs["settle"] = lambda k: loops["settle"](
            k, tr, fresh.image, *flat, nl.ref_positions.reshape(m), stale, prm, step, drive)
    out = {}
    for name, job in jobs.items():
        job(1)  # compile (once per process)
        best = np.inf
        for _ in range(repeats):
            tr_f[:] = s.trans.reshape(tr_f.shape)  # keep the stack's numbers ordinary
            fresh.restore(s)
            nev[0] = 0
            t0 = time.perf_counter()
            job(calls)
            best = min(best, time.perf_counter() - t0)
        out[name] = best / calls
    if "accelerations" in out:
        out["accelerations"] -= out.pop("accelerations: copy")
    return out
