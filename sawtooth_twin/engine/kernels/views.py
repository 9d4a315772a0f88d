# SPDX-License-Identifier: MIT
"""Views of C-contiguous arrays with fewer axes, for the kernels' flat loops.

numba's ``reshape`` checks the new shape at run time and, for the message of a failed check,
compiles string formatting (``str``, ``repr``, ``join``) into every kernel that calls it: a
seventh of a step kernel's compile time, for a check that cannot fail on a C-contiguous array
(its type guarantees the layout). These views take the same memory without the check: the
element count is the product of the shape, the strides follow from the item size.
"""
from numba.core import cgutils, types
from numba.extending import intrinsic
from numba.np.arrayobj import make_array


def _view(context, builder, src_type, dst_type, value, keep: int):
    """The array ``value`` (C layout) as ``dst_type``: its first ``keep`` axes, then one axis
    of all the remaining elements."""
    src = make_array(src_type)(context, builder, value=value)
    dst = make_array(dst_type)(context, builder)
    shape = cgutils.unpack_tuple(builder, src.shape)
    rest = shape[keep]
    for extent in shape[keep + 1:]:
        rest = builder.mul(rest, extent)
    new_shape = [*shape[:keep], rest]
    strides = [src.itemsize]  # C order: each axis strides over the extents after it
    for extent in reversed(new_shape[1:]):
        strides.insert(0, builder.mul(strides[0], extent))
    context.populate_array(dst, data=src.data, shape=new_shape, strides=strides,
                           itemsize=src.itemsize, meminfo=src.meminfo, parent=src.parent)
    out = dst._getvalue()
    context.nrt.incref(builder, dst_type, out)  # a new reference to the same memory
    return out


@intrinsic
def flat(typingctx, a):
    """``a`` (C-contiguous, any shape) as a 1-D view of all its elements: a.reshape(a.size)
    without the run-time check."""
    if not isinstance(a, types.Array) or a.layout != "C":
        return None
    view = a.copy(ndim=1, layout="C")

    def codegen(context, builder, signature, args):
        return _view(context, builder, signature.args[0], view, args[0], keep=0)
    return view(a), codegen


@intrinsic
def rows(typingctx, a):
    """``a`` (C-contiguous, shape (K, ...)) as a 2-D view (K, rest): a.reshape(K, -1) without
    the run-time check."""
    if not isinstance(a, types.Array) or a.layout != "C" or a.ndim < 2:
        return None
    view = a.copy(ndim=2, layout="C")

    def codegen(context, builder, signature, args):
        return _view(context, builder, signature.args[0], view, args[0], keep=1)
    return view(a), codegen
