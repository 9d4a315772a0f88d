# SPDX-License-Identifier: MIT
"""The step kernel's floating-point environment: subnormal numbers flushed to zero.

Where an axis has no force, Gear's corrector shrinks r_3..r_5 geometrically every step, and
without a flush they spend thousands of steps as subnormal numbers (below 2.2e-308), which
cost about a hundred times a normal operation on Intel cores (a microcode assist; AMD cores
pay little). The step kernel therefore runs with the SSE control register's FTZ (results that
would be subnormal are zero) and DAZ (subnormal inputs read as zero) bits set, and puts the
caller's register back when it returns: no entry the kernel writes can be subnormal, at no
cost per operation. A value that small is 290 orders of magnitude below any position or
velocity of the model, so nothing a user can see changes.

MXCSR exists on x86-64 only (the machines this project runs on: AMD EPYC, Intel Xeon); on
other CPUs ``FLUSH`` is False and the kernel runs in the caller's environment (ARM cores handle
subnormals in hardware).
"""
import platform

import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

from .jit import inline_kernel

FLUSH = platform.machine().lower() in ("x86_64", "amd64")
FTZ_DAZ = 0x8040  # MXCSR bit 15: flush to zero; bit 6: denormals are zero


def _mxcsr_call(builder, name: str, slot) -> None:
    i8p = ir.IntType(8).as_pointer()
    fn = cgutils.get_or_insert_function(builder.module,
                                        ir.FunctionType(ir.VoidType(), [i8p]), name)
    builder.call(fn, [builder.bitcast(slot, i8p)])


@intrinsic
def read_mxcsr(typingctx):
    """The SSE control and status register (uint32)."""
    def codegen(context, builder, signature, args):
        slot = cgutils.alloca_once(builder, ir.IntType(32))
        _mxcsr_call(builder, "llvm.x86.sse.stmxcsr", slot)
        return builder.load(slot)
    return types.uint32(), codegen


@intrinsic
def write_mxcsr(typingctx, value):
    """Load ``value`` (uint32) into the SSE control and status register."""
    def codegen(context, builder, signature, args):
        slot = cgutils.alloca_once(builder, ir.IntType(32))
        builder.store(args[0], slot)
        _mxcsr_call(builder, "llvm.x86.sse.ldmxcsr", slot)
        return context.get_dummy_value()
    return types.void(types.uint32), codegen


@inline_kernel
def flush_subnormals():
    """Set the FTZ and DAZ bits; returns the caller's MXCSR, for :func:`restore_mxcsr`."""
    csr = read_mxcsr()
    write_mxcsr(csr | FTZ_DAZ)
    return csr


@inline_kernel
def restore_mxcsr(csr):
    """Put the caller's MXCSR ``csr`` back."""
    write_mxcsr(csr)


@inline_kernel
def keep_subnormals():
    """The environment as it is (a kernel that does not flush, or a CPU without MXCSR): 0."""
    return np.uint32(0)
