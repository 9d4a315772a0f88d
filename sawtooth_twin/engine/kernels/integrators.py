# SPDX-License-Identifier: MIT
"""Integrators on stacks of scaled derivatives r_k = dt^k / k! d^k x / dt^k.

The stacks are (K, n, 2) arrays seen here flat as (K, 2n) (column j = 2 i + c), so that the
loops over the 2n degrees of freedom vectorise. gear5 (K = 6): Gear's 5th-order predictor-corrector for second-order
equations, one corrector pass, coefficients for velocity-dependent forces (Allen & Tildesley;
Poeschel & Schwager). verlet (K = 3): velocity Verlet; forces that depend on velocity see
v(t) + dt a(t). Where an axis has no force, Gear's corrector shrinks r_3..r_5 geometrically:
the step kernel flushes what would become subnormal (``fpenv``). What Python needs to know of
each (stack depth, stability limits) is the table in ``engine/integrators.py``.

Two ways to walk a step. ``predict_all`` / ``correct_all`` write the predicted stack in place and
correct it after the forces (the stack is predicted while the forces are evaluated). The pure
``settled`` / ``evaluation_point`` (verlet) and ``gear_settled`` / ``gear_evaluation_point``
keep the stack corrected instead: the evaluation point goes to separate arrays, and the settled
functions recompute the prediction from the stack with the same arithmetic before they correct,
so both ways give the same numbers bit for bit (their multiplications are written out where
LLVM could fuse them differently in two loops: ``rounding.py``), while the second lets the step
kernel correct one step and predict the next in one pass (``step.settle_spheres``).
"""
from .jit import inline_kernel
from .rounding import fma, product

GEAR_ALPHA = (3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0)


@inline_kernel
def gear_predicted(a0, a1, a2, a3, a4, a5):
    """The Pascal-matrix prediction (p0 .. p5) of one column (a0 .. a5) of a gear5 stack. Every
    gear5 pass computes its prediction here, with explicit fused multiply-adds (``rounding.py``), so
    that all of them round alike."""
    return (a0 + (a1 + a2 + a3 + a4 + a5),
            fma(5.0, a5, fma(4.0, a4, fma(3.0, a3, fma(2.0, a2, a1)))),
            fma(10.0, a5, fma(6.0, a4, fma(3.0, a3, a2))),
            fma(10.0, a5, fma(4.0, a4, a3)),
            fma(5.0, a5, a4),
            a5)


@inline_kernel
def gear_corrected(p0, p1, p2, p3, p4, p5, acc, half_dt2):
    """The correction of a predicted gear5 column (p0 .. p5) with the acceleration acc
    [m/s^2] evaluated at the prediction."""
    a = product(half_dt2, acc)
    delta = a - p2
    return (fma(GEAR_ALPHA[0], delta, p0), fma(GEAR_ALPHA[1], delta, p1), a,
            fma(GEAR_ALPHA[3], delta, p3), fma(GEAR_ALPHA[4], delta, p4),
            fma(GEAR_ALPHA[5], delta, p5))


@inline_kernel
def gear_predict_column(r, j):
    """Pascal-matrix prediction of column j of r (K, m); r[0, j] is then the predicted x.
    Returns dt v predicted."""
    p0, p1, p2, p3, p4, p5 = gear_predicted(r[0, j], r[1, j], r[2, j], r[3, j], r[4, j],
                                            r[5, j])
    r[0, j] = p0
    r[1, j] = p1
    r[2, j] = p2
    r[3, j] = p3
    r[4, j] = p4
    return p1


@inline_kernel
def gear_correct_column(r, j, acc, half_dt2):
    """Correct column j of r with the acceleration acc evaluated at the prediction."""
    c0, c1, c2, c3, c4, c5 = gear_corrected(r[0, j], r[1, j], r[2, j], r[3, j], r[4, j],
                                            r[5, j], acc, half_dt2)
    r[0, j] = c0
    r[1, j] = c1
    r[2, j] = c2
    r[3, j] = c3
    r[4, j] = c4
    r[5, j] = c5


@inline_kernel
def verlet_predict_column(r, j):
    """Drift column j to x(t + dt) and kick half a step; returns dt (v(t) + dt a(t))."""
    r1 = r[1, j]
    r2 = r[2, j]
    r[0, j] += r1 + r2
    r[1, j] = r1 + r2
    return r1 + 2.0 * r2


@inline_kernel
def verlet_correct_column(r, j, acc, half_dt2):
    """Second half kick of column j with the new acceleration acc."""
    a = product(half_dt2, acc)
    r[1, j] += a
    r[2, j] = a


@inline_kernel
def predict(GEAR, r, j):
    """Predict column j with the integrator chosen by the compile-time flag GEAR."""
    if GEAR:
        return gear_predict_column(r, j)
    return verlet_predict_column(r, j)


@inline_kernel
def correct(GEAR, r, j, acc, half_dt2):
    """Correct column j with the integrator chosen by the compile-time flag GEAR."""
    if GEAR:
        gear_correct_column(r, j, acc, half_dt2)
    else:
        verlet_correct_column(r, j, acc, half_dt2)


@inline_kernel
def predict_all(GEAR, r, v_out, inv_dt):
    """Predict every column of r (K, m); v_out (m,) gets the velocities [m/s] to evaluate
    the forces with. The rows are taken as separate 1-D views so that LLVM vectorises the
    loop (through r[k, j] it does not)."""
    r0 = r[0]
    r1 = r[1]
    r2 = r[2]
    if GEAR:
        r3 = r[3]
        r4 = r[4]
        r5 = r[5]
        for j in range(r.shape[1]):
            p0, p1, p2, p3, p4, p5 = gear_predicted(r0[j], r1[j], r2[j], r3[j], r4[j], r5[j])
            r0[j] = p0
            r1[j] = p1
            r2[j] = p2
            r3[j] = p3
            r4[j] = p4
            v_out[j] = product(p1, inv_dt)
    else:
        for j in range(r.shape[1]):
            a1 = r1[j]
            a2 = r2[j]
            r0[j] += a1 + a2
            r1[j] = a1 + a2
            v_out[j] = verlet_velocity(a1, a2, inv_dt)


@inline_kernel
def correct_all(GEAR, r, acc, half_dt2):
    """Correct every column of r with the accelerations acc (m,) (rows as in predict_all)."""
    r0 = r[0]
    r1 = r[1]
    r2 = r[2]
    if GEAR:
        r3 = r[3]
        r4 = r[4]
        r5 = r[5]
        for j in range(r.shape[1]):
            c0, c1, c2, c3, c4, c5 = gear_corrected(r0[j], r1[j], r2[j], r3[j], r4[j], r5[j],
                                                    acc[j], half_dt2)
            r0[j] = c0
            r1[j] = c1
            r2[j] = c2
            r3[j] = c3
            r4[j] = c4
            r5[j] = c5
    else:
        for j in range(r.shape[1]):
            a = product(half_dt2, acc[j])
            r1[j] += a
            r2[j] = a


@inline_kernel
def verlet_velocity(a1, a2, inv_dt):
    """The velocity [m/s] at verlet's evaluation point of a corrected column (., a1, a2):
    v(t) + dt a(t), as :func:`predict_all` writes it."""
    return product(a1 + 2.0 * a2, inv_dt)


@inline_kernel
def evaluated_velocity(stacked, vel, accel, i, c, inv_dt):
    """Component c of sphere i's velocity [m/s] at the evaluation point: vel[i, c] (n, 2), or
    with ``stacked`` (a verlet settle plan, which writes no velocity array) from the corrected
    stack's rows vel = r_1, accel = r_2 (n, 2), as the predictor gives it."""
    if stacked:
        return verlet_velocity(vel[i, c], accel[i, c], inv_dt)
    return vel[i, c]


@inline_kernel
def evaluation_point(a0, a1, a2, inv_dt):
    """(x [m], v [m/s]) that verlet's predictor gives for one column (a0, a1, a2) of a
    corrected stack, without writing it: the numbers :func:`predict_all` writes."""
    return a0 + (a1 + a2), verlet_velocity(a1, a2, inv_dt)


@inline_kernel
def settled(a1, a2, acc, half_dt2):
    """The levels r1, r2 of a corrected verlet column (., a1, a2) one step later, given the
    acceleration acc [m/s^2] at its evaluation point, as :func:`correct_all` makes them. Its
    r0 is the evaluation point's x bit for bit: verlet drifts the position in the prediction
    and does not correct it."""
    a = product(half_dt2, acc)
    return a1 + a2 + a, a


@inline_kernel
def gear_settled(a0, a1, a2, a3, a4, a5, acc, half_dt2):
    """One column (a0 .. a5) of a corrected gear5 stack one step later, given the acceleration
    acc [m/s^2] at its evaluation point: predicted as :func:`predict_all` and corrected as
    :func:`correct_all` do it, with their arithmetic (the prediction is computed again here
    rather than stored: one pass reads and writes the stack once)."""
    p0, p1, p2, p3, p4, p5 = gear_predicted(a0, a1, a2, a3, a4, a5)
    return gear_corrected(p0, p1, p2, p3, p4, p5, acc, half_dt2)


@inline_kernel
def gear_evaluation_point(a0, a1, a2, a3, a4, a5, inv_dt):
    """(x [m], v [m/s]) that gear5's predictor gives for one column of a corrected stack,
    without writing it: the numbers :func:`predict_all` writes."""
    p0, p1, p2, p3, p4, p5 = gear_predicted(a0, a1, a2, a3, a4, a5)
    return p0, product(p1, inv_dt)
