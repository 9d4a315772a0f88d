# SPDX-License-Identifier: MIT
"""Multiplications whose rounding is written out: ``fma(a, b, c)`` = a b + c rounded once
(LLVM's llvm.fma), ``product(a, b)`` = a b rounded on its own, never fused into an add.

The kernels let LLVM fuse a multiply and an add (``jit.py``: fastmath ``contract``), and LLVM
fuses a product only where it has one use. The same formula can therefore round differently in
two loops: gear5's predictor shares products between its rows (3 r_3 in v and r_2), so
``predict_all`` did not fuse them while the one pass, which needs only v, did; and a velocity
computed from the stack inside the pair loop was fused into the velocity difference, while
one stored by the predictor and loaded was not. The last bits differed. A formula that several
loops must round alike writes its multiplications with these two.
"""
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

_F64 = types.float64


@intrinsic
def fma(typingctx, a, b, c):
    """a * b + c with one rounding (float64)."""
    def codegen(context, builder, signature, args):
        f64 = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(f64, [f64] * 3),
                                            "llvm.fma.f64")
        return builder.call(fn, args)
    return _F64(_F64, _F64, _F64), codegen


@intrinsic
def product(typingctx, a, b):
    """a * b rounded (float64), as a multiplication without the ``contract`` flag: LLVM never
    fuses it into the add or subtraction that uses it. (numba gives its fastmath flags to every
    float instruction that has none, so this one carries ``afn``, which means nothing for a
    multiplication.)"""
    def codegen(context, builder, signature, args):
        return builder.fmul(args[0], args[1], flags=("afn",))
    return _F64(_F64, _F64), codegen
