# SPDX-License-Identifier: MIT
"""The CPU's cycle counter, for the step kernel's profile of its own stages (``Plan.profile``).

Timing each stage alone on a frozen state (``bench/stages.py``) misses what the running kernel
pays: the cost of a step follows the drive's phase, and branches and caches behave otherwise
when the state moves. A profile plan reads ``llvm.readcyclecounter`` (x86-64: the time-stamp
counter, which ticks at a constant rate on the CPUs this project runs on) at each stage's
boundary and adds the difference to that stage's entry of ``WorkArrays.ticks`` (the stages:
``layout.STAGES``). The counter is not serialising, so a few tens of cycles can land in the
neighbouring stage: small against a stage's thousands a step. Without the flag none of this code is compiled in.
"""
import time

from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

from .jit import inline_kernel, kernel


@intrinsic
def read_cycles(typingctx):
    """The cycle counter (int64)."""
    def codegen(context, builder, signature, args):
        fn = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.IntType(64), []), "llvm.readcyclecounter")
        return builder.call(fn, [])
    return types.int64(), codegen


@inline_kernel
def lap(PROFILE, cycles, stage, since):
    """With PROFILE, add the cycles from ``since`` to now to ``cycles[stage]`` and return now
    (the next stage's start); without, do nothing (return 0)."""
    if not PROFILE:
        return 0
    now = read_cycles()
    cycles[stage] += now - since
    return now


@inline_kernel
def start(PROFILE):
    """The counter now with PROFILE, else 0."""
    if not PROFILE:
        return 0
    return read_cycles()


@kernel
def _counter() -> int:
    return read_cycles()


def counter_hz(seconds: float = 0.2) -> float:
    """The cycle counter's rate [1/s], measured against ``time.perf_counter`` over ``seconds``."""
    _counter()  # compiled (or loaded) before the interval
    t0, c0 = time.perf_counter(), _counter()
    time.sleep(seconds)
    t1, c1 = time.perf_counter(), _counter()
    return (c1 - c0) / (t1 - t0)
