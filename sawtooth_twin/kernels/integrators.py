"""Integrators on stacks of scaled derivatives r_k = dt^k / k! d^k x / dt^k.

The stacks are (K, n, 2) arrays seen here flat as (K, 2n), so that the loops over the 2n degrees
of freedom vectorise. gear5 (K = 6): Gear's 5th-order predictor-corrector for second-order
equations, one corrector pass, coefficients for velocity-dependent forces (Allen & Tildesley;
Poeschel & Schwager). verlet (K = 3): velocity Verlet; forces that depend on velocity see
v(t) + dt a(t).
"""
from ..jit import inline_kernel

GEAR_ALPHA = (3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0)
STACK_DEPTH = {"gear5": 6, "verlet": 3}


@inline_kernel
def gear_predict(r, v_out, inv_dt):
    """Pascal-matrix prediction of every column of r (K, m) (r[0] is then the predicted x);
    writes the predicted v [m/s] into v_out (m,)."""
    for j in range(r.shape[1]):
        r0 = r[0, j]
        r1 = r[1, j]
        r2 = r[2, j]
        r3 = r[3, j]
        r4 = r[4, j]
        r5 = r[5, j]
        x = r0 + r1 + r2 + r3 + r4 + r5
        v = r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5
        r[0, j] = x
        r[1, j] = v
        r[2, j] = r2 + 3.0 * r3 + 6.0 * r4 + 10.0 * r5
        r[3, j] = r3 + 4.0 * r4 + 10.0 * r5
        r[4, j] = r4 + 5.0 * r5
        v_out[j] = v * inv_dt


@inline_kernel
def gear_correct(r, acc, half_dt2):
    """Correct every column of r with the accelerations acc (m,) evaluated at the prediction."""
    for j in range(r.shape[1]):
        a = half_dt2 * acc[j]
        delta = a - r[2, j]
        r[0, j] += GEAR_ALPHA[0] * delta
        r[1, j] += GEAR_ALPHA[1] * delta
        r[2, j] = a
        r[3, j] += GEAR_ALPHA[3] * delta
        r[4, j] += GEAR_ALPHA[4] * delta
        r[5, j] += GEAR_ALPHA[5] * delta


@inline_kernel
def verlet_predict(r, v_out, inv_dt):
    """Drift r[0] to x(t + dt) and kick half a step; v_out gets v(t) + dt a(t)."""
    for j in range(r.shape[1]):
        r1 = r[1, j]
        r2 = r[2, j]
        x = r[0, j] + r1 + r2
        r[0, j] = x
        r[1, j] = r1 + r2
        v_out[j] = (r1 + 2.0 * r2) * inv_dt


@inline_kernel
def verlet_correct(r, acc, half_dt2):
    """Second half kick with the new accelerations acc (m,)."""
    for j in range(r.shape[1]):
        a = half_dt2 * acc[j]
        r[1, j] += a
        r[2, j] = a


@inline_kernel
def gear_predict_one(r, i, c):
    """:func:`gear_predict` for the single column r[:, i, c]; returns (x, dt v) predicted."""
    r0 = r[0, i, c]
    r1 = r[1, i, c]
    r2 = r[2, i, c]
    r3 = r[3, i, c]
    r4 = r[4, i, c]
    r5 = r[5, i, c]
    x = r0 + r1 + r2 + r3 + r4 + r5
    v = r1 + 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5
    r[0, i, c] = x
    r[1, i, c] = v
    r[2, i, c] = r2 + 3.0 * r3 + 6.0 * r4 + 10.0 * r5
    r[3, i, c] = r3 + 4.0 * r4 + 10.0 * r5
    r[4, i, c] = r4 + 5.0 * r5
    return x, v


@inline_kernel
def gear_correct_one(r, i, c, acc, half_dt2):
    """:func:`gear_correct` for the single column r[:, i, c] with acceleration acc."""
    a = half_dt2 * acc
    delta = a - r[2, i, c]
    r[0, i, c] += GEAR_ALPHA[0] * delta
    r[1, i, c] += GEAR_ALPHA[1] * delta
    r[2, i, c] = a
    r[3, i, c] += GEAR_ALPHA[3] * delta
    r[4, i, c] += GEAR_ALPHA[4] * delta
    r[5, i, c] += GEAR_ALPHA[5] * delta


@inline_kernel
def verlet_predict_one(r, i, c):
    """:func:`verlet_predict` for the single column r[:, i, c]; returns (x, dt v)."""
    r1 = r[1, i, c]
    r2 = r[2, i, c]
    x = r[0, i, c] + r1 + r2
    r[0, i, c] = x
    r[1, i, c] = r1 + r2
    return x, r1 + 2.0 * r2


@inline_kernel
def verlet_correct_one(r, i, c, acc, half_dt2):
    """:func:`verlet_correct` for the single column r[:, i, c] with acceleration acc."""
    a = half_dt2 * acc
    r[1, i, c] += a
    r[2, i, c] = a
