"""Integrators on stacks of scaled derivatives r_k = dt^k / k! d^k x / dt^k.

The stacks are (K, n, 2) arrays seen here flat as (K, 2n) (column j = 2 i + c), so that the
loops over the 2n degrees of freedom vectorise. gear5 (K = 6): Gear's 5th-order predictor-corrector for second-order
equations, one corrector pass, coefficients for velocity-dependent forces (Allen & Tildesley;
Poeschel & Schwager). verlet (K = 3): velocity Verlet; forces that depend on velocity see
v(t) + dt a(t). Where an axis has no force, Gear's corrector shrinks r_3..r_5 geometrically:
the step kernel flushes what would become subnormal (``fpenv``). What Python needs to know of
each (stack depth, stability limits) is the table in ``engine/integrators.py``.

Two ways to walk a step. ``predict_all`` / ``correct_all`` write the predicted stack in place and
correct it after the forces (the stack is predicted while the forces are evaluated). For
verlet, the pure ``settled`` and ``evaluation_point`` keep the stack corrected instead: the
evaluation point goes to separate arrays, and ``settled`` recomputes the prediction from the
stack with the same arithmetic before it corrects, so both ways give the same numbers bit for
bit, while the second lets the step kernel correct one step and predict the next in one pass
(``step.settle_spheres``). gear5 has no such pair: done this way its pass, which predicts twice,
was slower than its separate passes.
"""
from .jit import inline_kernel

GEAR_ALPHA = (3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0)


@inline_kernel
def gear_predict_column(r, j):
    """Pascal-matrix prediction of column j of r (K, m); r[0, j] is then the predicted x.
    Returns dt v predicted."""
    r1 = r[1, j]
    r2 = r[2, j]
    r3 = r[3, j]
    r4 = r[4, j]
    r5 = r[5, j]
    v = r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5
    r[0, j] += r1 + r2 + r3 + r4 + r5
    r[1, j] = v
    r[2, j] = r2 + 3.0 * r3 + 6.0 * r4 + 10.0 * r5
    r[3, j] = r3 + 4.0 * r4 + 10.0 * r5
    r[4, j] = r4 + 5.0 * r5
    return v


@inline_kernel
def gear_correct_column(r, j, acc, half_dt2):
    """Correct column j of r with the acceleration acc evaluated at the prediction."""
    a = half_dt2 * acc
    delta = a - r[2, j]
    r[0, j] += GEAR_ALPHA[0] * delta
    r[1, j] += GEAR_ALPHA[1] * delta
    r[2, j] = a
    r[3, j] += GEAR_ALPHA[3] * delta
    r[4, j] += GEAR_ALPHA[4] * delta
    r[5, j] += GEAR_ALPHA[5] * delta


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
    a = half_dt2 * acc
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
            a1 = r1[j]
            a2 = r2[j]
            a3 = r3[j]
            a4 = r4[j]
            a5 = r5[j]
            v = a1 + 2.0 * a2 + 3.0 * a3 + 4.0 * a4 + 5.0 * a5
            r0[j] += a1 + a2 + a3 + a4 + a5
            r1[j] = v
            r2[j] = a2 + 3.0 * a3 + 6.0 * a4 + 10.0 * a5
            r3[j] = a3 + 4.0 * a4 + 10.0 * a5
            r4[j] = a4 + 5.0 * a5
            v_out[j] = v * inv_dt
    else:
        for j in range(r.shape[1]):
            a1 = r1[j]
            a2 = r2[j]
            r0[j] += a1 + a2
            r1[j] = a1 + a2
            v_out[j] = (a1 + 2.0 * a2) * inv_dt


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
            a = half_dt2 * acc[j]
            delta = a - r2[j]
            r0[j] += GEAR_ALPHA[0] * delta
            r1[j] += GEAR_ALPHA[1] * delta
            r2[j] = a
            r3[j] += GEAR_ALPHA[3] * delta
            r4[j] += GEAR_ALPHA[4] * delta
            r5[j] += GEAR_ALPHA[5] * delta
    else:
        for j in range(r.shape[1]):
            a = half_dt2 * acc[j]
            r1[j] += a
            r2[j] = a


@inline_kernel
def evaluation_point(a0, a1, a2, inv_dt):
    """(x [m], v [m/s]) that verlet's predictor gives for one column (a0, a1, a2) of a
    corrected stack, without writing it: the numbers :func:`predict_all` writes."""
    return a0 + (a1 + a2), (a1 + 2.0 * a2) * inv_dt


@inline_kernel
def settled(a0, a1, a2, acc, half_dt2):
    """One column (a0, a1, a2) of a corrected verlet stack one step later, given the
    acceleration acc [m/s^2] at its evaluation point: predicted as :func:`predict_all` and
    corrected as :func:`correct_all` do it, with their arithmetic."""
    a = half_dt2 * acc
    return a0 + (a1 + a2), a1 + a2 + a, a
