"""Base-plate friction by Kondic's rolling/sliding method (one sphere at a time)."""
import math

from ..jit import inline_kernel

# Below this slip speed [m/s] a sphere that starts to slide takes its direction from the force.
SLIP_EPS = 1e-9


@inline_kernel
def kondic_friction(fox, foy, vx, vy, wx, wy, rolling, ux, uy, radius, mu_s_mg, mu_d_mg):
    """Friction force of the plate on one sphere.

    fox, foy: every other horizontal force [N]; v [m/s] and w [rad/s] the sphere's velocity and
    horizontal spin; rolling: its current mode; (ux, uy) the slip direction used last.
    Contact-point slip v_w = (vx - R wy, vy + R wx). Rolling keeps v_w = 0 with f = -(2/7) F_o
    while |f| <= mu_s m g; otherwise the sphere slides with f = -mu_d m g v_w/|v_w|.
    Returns (fx, fy, rolling, ux, uy).
    """
    if rolling:
        fx = -2.0 / 7.0 * fox
        fy = -2.0 / 7.0 * foy
        if fx * fx + fy * fy <= mu_s_mg * mu_s_mg:
            return fx, fy, True, ux, uy
    sx = vx - radius * wy
    sy = vy + radius * wx
    s = math.sqrt(sx * sx + sy * sy)
    if s > SLIP_EPS:
        ux = sx / s
        uy = sy / s
    elif rolling:
        # Static friction just failed: the slip grows along the net force.
        fo = math.sqrt(fox * fox + foy * foy)
        ux = fox / fo
        uy = foy / fo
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
