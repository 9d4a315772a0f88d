# SPDX-License-Identifier: MIT
"""Base-plate friction by Kondic's rolling/sliding method (one sphere at a time).

A rolling sphere's spin is slaved to its translation (no slip at any derivative level), so the
step kernel integrates the spin stack of sliding spheres only and writes a rolling sphere's
stack from its translation when it starts to slide.
"""
import math

from .jit import inline_kernel, kernel


@inline_kernel
def kondic_friction(fox, foy, sx, sy, rolling, ux, uy, mu_s_mg, mu_d_mg, hold):
    """Friction force of the plate on one sphere.

    fox, foy: every other horizontal force [N]; (sx, sy): the contact-point slip
    v_w = (vx - R wy, vy + R wx) (any positive scale: only its direction is used; zero for a
    rolling sphere); rolling: the sphere's current mode; (ux, uy) the slip direction used last.
    Rolling keeps v_w = 0 with f = -(2/7) F_o while |f| <= mu_s m g; otherwise the sphere slides
    with f = -mu_d m g v_w/|v_w|. Returns (fx, fy, rolling, ux, uy).

    hold: the slip [in the units of (sx, sy)] below which the direction used last is kept.
    Friction damps the slip across its direction at the rate (7/2) mu_d g / |v_w|, which
    diverges as the slip goes to zero; below (7/2) mu_d g dt / damping_stable_h (``engine/integrators.py``) the
    integrator cannot follow that direction (gear5 swings it sideways, period 2, and the slip
    settles near the hold value instead of reaching zero). With the direction held, the slip
    moves smoothly and ``slip_reversed`` sees it cross zero.
    """
    if rolling:
        fx = -2.0 / 7.0 * fox
        fy = -2.0 / 7.0 * foy
        if fx * fx + fy * fy <= mu_s_mg * mu_s_mg:
            return fx, fy, True, ux, uy
        # Static friction just failed: the slip grows along the net force.
        fo = math.sqrt(fox * fox + foy * foy)
        ux = fox / fo
        uy = foy / fo
    else:
        s = math.sqrt(sx * sx + sy * sy)
        if s > hold:
            inv_s = 1.0 / s
            ux = sx * inv_s
            uy = sy * inv_s
    return -mu_d_mg * ux, -mu_d_mg * uy, False, ux, uy


@inline_kernel
def slip_reversed(vx, vy, wx, wy, ux, uy, radius):
    """True when the slip has passed through zero against the direction (ux, uy) it had."""
    return (vx - radius * wy) * ux + (vy + radius * wx) * uy <= 0.0


@inline_kernel
def snap_to_rolling(tr, rot, i, radius):
    """Make sphere i roll: remove the slip from every derivative level k >= 1 of its stacks
    (tr, rot: (K, n, 2), scaled), 2/7 from the translation and 5/7 from the spin, which
    conserves the angular momentum about the contact point. Clearing the higher levels too
    keeps the integrator from carrying the sliding history into the rolling motion."""
    for k in range(1, tr.shape[0]):
        sx = tr[k, i, 0] - radius * rot[k, i, 1]
        sy = tr[k, i, 1] + radius * rot[k, i, 0]
        tr[k, i, 0] -= 2.0 / 7.0 * sx
        tr[k, i, 1] -= 2.0 / 7.0 * sy
        rot[k, i, 0] -= 5.0 / 7.0 * sy / radius
        rot[k, i, 1] += 5.0 / 7.0 * sx / radius


@inline_kernel
def slave_spin(tr, rot, anchor, i, y_unwrapped, radius):
    """Write the spin stack of a rolling sphere i from its translation: rolling means
    w = (-v_y / R, v_x / R) at every derivative level, and a spin angle that differs from
    (-y / R, x / R) by the constant ``anchor[i]`` [rad] (y unwrapped, [m])."""
    rot[0, i, 0] = anchor[i, 0] - y_unwrapped / radius
    rot[0, i, 1] = anchor[i, 1] + tr[0, i, 0] / radius
    for k in range(1, tr.shape[0]):
        rot[k, i, 0] = -tr[k, i, 1] / radius
        rot[k, i, 1] = tr[k, i, 0] / radius


@inline_kernel
def anchor_spin(tr, rot, anchor, i, y_unwrapped, radius):
    """Store the constant that :func:`slave_spin` adds to a rolling sphere's spin angle."""
    anchor[i, 0] = rot[0, i, 0] + y_unwrapped / radius
    anchor[i, 1] = rot[0, i, 1] - tr[0, i, 0] / radius


@kernel
def slave_rolling_spins(tr, rot, anchor, image, period, rolling, radius):
    """Apply :func:`slave_spin` to every rolling sphere (for readers of the state)."""
    for i in range(tr.shape[1]):
        if rolling[i]:
            slave_spin(tr, rot, anchor, i, tr[0, i, 1] + image[i] * period, radius)
