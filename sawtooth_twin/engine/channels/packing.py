# SPDX-License-Identifier: MIT
"""Dense packing of one channel cell: the sites that define ``max_per_cell`` (and so phi_c).

A packing of cell 0 (centres with y in [0, L), L = ``channel.cell_length``) is valid when every
centre is at least the radius R from every wall (``clearance(p) >= R``) and every pair of centres,
periodic images along y with period L included, is at least 2R apart: the cell's packing then
tiles the whole corridor. :func:`cell_packing` checks whatever a shape's packer returns against
that; the packers are the shapes' (``Channel.packed_sites``): the straight channel's rows are
analytic (``straight.py``), the sawtooth's come from the swelling search here.

"Grow and compress" (a Lubachevsky-Stillinger-like swelling): for a candidate count N, random
centres are relaxed with L-BFGS-B on the soft overlap energy

    E = sum_pairs max(0, 2r - r_ij)^2 + sum_i sum_segments max(0, r - d_ik)^2

(pairs with their periodic images; d_ik the distance of centre i to wall segment k, see
``_Cell.energies``), and r is raised step by step, warm-started, while E still relaxes to zero.
N fits when r reaches R (times 1 + 1e-6); the packing is then verified strictly. Counts are
tried upwards from an area-based guess (downwards if that already fails) until no seeded
restart fits. The result is deterministic: every restart has a fixed seed. It works for any
shape whose walls ``geometry.build_walls`` builds; only the sawtooth uses it.
"""
from __future__ import annotations

import hashlib
import math
import os
from contextlib import contextmanager
from dataclasses import fields, replace
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterator

import numpy as np
import scipy
from scipy.optimize import minimize

from ...dependencies import require
from ...errors import SceneError
from ..geometry import build_walls, wall_clearance
from ..proximity import closest_pair

if TYPE_CHECKING:  # a type only: the shapes import this module
    from .base import Channel

# The final relaxation uses r = R (1 + _SAFETY): the packing is then strictly valid at R with
# room for round-off, and the sites never sit exactly in contact.
_SAFETY = 1e-6
# Relaxed energy [R^2] below which a configuration counts as overlap-free. sqrt(_E_TOL) = 1e-8 R
# is far below the safety margin, so an accepted configuration always passes the strict check.
_E_TOL = 1e-16
_ROUND_OFF = 1e-12  # relative slack of the validity check, for exact lattice contacts
_SEED = 0x5A77  # fixed: the packing (and so a scene's capacity) must not change between runs
_RESTARTS = 8  # seeded restarts before a count is declared not to fit
_R_START = 0.5  # initial radius [R]: random centres are then nearly free of overlaps
# Relative radius increments of the swelling: the first, the widest, and the narrowest before a
# configuration counts as jammed (its largest radius is then known to about _STEP_MIN).
_STEP0, _STEP_MAX, _STEP_MIN = 0.04, 0.08, 5e-3
# A relaxation has jammed when its energy fell by less than _JAM_DROP (relative) over the last
# _JAM_WINDOW iterations.
_JAM_WINDOW, _JAM_DROP = 10, 1e-2
_START_FRACTION = 0.65  # first count tried: this fraction of (cell area) / (pi R^2)
# The work budget of one cell's packing, so that no scene takes long to build: every energy
# evaluation of K configurations of n spheres costs K n (n images + segments) terms plus
# _EVAL_OVERHEAD (the Python and L-BFGS-B bookkeeping of one call weighs about as much), about
# 50 ns per term here. Measured: the standard cell 4e7 (2 s), fig4's alpha = 66 and 72 deg
# cells (49 and 56 sphere areas) 1.5e8 and 1.4e8 (7 and 9 s), random cells of 30 to 45 sphere
# areas 5e7 to 1.2e8, of 45 to 55 up to 1.9e8; short deep cells far more (5e8 at 40 sphere
# areas with beta = 5 deg). Counted, not timed: a cell is accepted or refused the same way on
# every run (and the result is kept on disk, see cache_dir).
_EVAL_OVERHEAD = 6000
PACKING_BUDGET = 2e8


def cell_packing(channel: Channel, radius: float,
                 clearance: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """(n, 2) [m] sphere centres of a dense packing of ONE cell (cell 0, y in [0, L) with
    L = channel.cell_length), as many spheres as the shape's packer can fit.

    radius [m]: sphere radius R. clearance: (k, 2) [m] points -> (k,) [m] signed distance to the
    nearest wall (negative outside), L-periodic in y. The result satisfies clearance >= R and
    all pair distances (y-periodic images with period L included) >= 2R; it is checked against
    ``clearance`` and a ValueError is raised if that callable disagrees with the channel's walls.
    Results are cached per cell shape and radius (the number of cells plays no part); the
    returned array is a fresh copy. A cell whose packing would exceed PACKING_BUDGET raises
    SceneError.
    """
    sites = np.array(channel.packed_sites(float(radius)), dtype=np.float64)  # a fresh copy
    problem = packing_violation(sites, channel.cell_length, radius, clearance)
    if problem:
        raise ValueError(f"cell_packing: the packing is not valid for the given clearance: "
                         f"{problem}")
    return sites


def packing_violation(sites: np.ndarray, period: float, radius: float,
                      clearance: Callable[[np.ndarray], np.ndarray]) -> str:
    """'' if ``sites`` (n, 2) [m] is a valid packing of spheres of ``radius`` [m] in a cell of
    length ``period`` [m] (y-periodic), else a description of the first violation found.

    Exact contacts count as valid up to round-off (relative 1e-12): the straight channel's
    lattice touches the walls and its neighbours exactly.
    """
    if len(sites) == 0:
        return ""
    lo = 1.0 - _ROUND_OFF
    if np.any(sites[:, 1] < 0.0) or np.any(sites[:, 1] >= period):
        return "a centre has y outside [0, L)"
    if period < 2.0 * radius * lo:
        return f"the cell length {period:g} m is shorter than a diameter: a sphere meets its image"
    c = clearance(sites)
    i = int(np.argmin(c))
    if c[i] < radius * lo:
        return f"site {i} is {c[i]:.9g} m from a wall (radius {radius:g} m)"
    if len(sites) == 1:
        return ""
    d_min = 2.0 * radius * lo
    if period >= 2.0 * d_min:
        close = closest_pair(sites, d_min, period)
        if close is not None:
            return f"sites {close[0]} and {close[1]} are {close[2]:.9g} m apart (diameter " \
                   f"{2 * radius:g} m)"
        return ""
    # A cell shorter than two diameters holds few sites: brute force over three images.
    d = sites[:, None, :] - sites[None, :, :]
    d[..., 1] -= period * np.round(d[..., 1] / period)
    r2 = np.min([d[..., 0] ** 2 + (d[..., 1] + k * period) ** 2 for k in (-1, 0, 1)], axis=0)
    np.fill_diagonal(r2, np.inf)
    i, j = np.unravel_index(np.argmin(r2), r2.shape)
    if r2[i, j] < d_min ** 2:
        return (f"sites {min(i, j)} and {max(i, j)} are {math.sqrt(r2[i, j]):.9g} m apart "
                f"(diameter {2 * radius:g} m)")
    return ""


# ----------------------------------------------------------------------------- the swelling search


@contextmanager
def _single_thread_blas() -> Iterator[None]:
    """Run the block with one BLAS thread: L-BFGS-B calls BLAS on tiny matrices, and a
    multi-threaded OpenBLAS then spends milliseconds per call waking its threads."""
    with require("threadpoolctl").threadpool_limits(limits=1, user_api="blas"):
        yield


class _Cell:
    """Soft-sphere model of one periodic cell, lengths in units of the radius R.

    Works on a batch of K independent configurations at once (the seeded restarts): for such
    small systems numpy's per-call overhead dominates, so K restarts cost little more than one.
    The walls come from ``geometry.build_walls`` on a three-cell copy of the channel, and
    centres are moved into its middle cell, so the nearest wall point is among the segments
    whatever the shift (the geometry is L-periodic: this changes no distance).
    """

    def __init__(self, ch: Channel, radius: float, budget: float = math.inf) -> None:
        self.ch, self.R = ch, radius
        self.budget, self.spent = budget, 0.0  # work terms (see PACKING_BUDGET)
        self.L = ch.cell_length / radius
        walls = build_walls(replace(ch, cells=3), radius)
        a, e, ln = walls.seg_a / radius, walls.seg_e, walls.seg_len / radius
        b = a + ln[:, None] * e
        # Only segments that can be within reach of a centre in the middle cell (radii up to
        # 1.25 R are probed; 2 R is margin).
        keep = (np.maximum(a[:, 1], b[:, 1]) >= self.L - 2.0) & \
               (np.minimum(a[:, 1], b[:, 1]) <= 2.0 * self.L + 2.0)
        self.ax, self.ay = a[keep, 0], a[keep, 1]
        self.ex, self.ey = e[keep, 0], e[keep, 1]
        self.seg_len = ln[keep]
        self.shift_m = ch.left_shift
        self.x_max = float(np.max(np.abs(a[:, 0])))
        self._eye: dict[int, np.ndarray] = {}
        # The minimum image suffices while L > 4r; shorter cells also need the next images.
        self.images = (-1, 0, 1) if self.L < 4.0 * 1.25 else (0,)

    # --- energy ------------------------------------------------------------------------------
    def _to_segments(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, ...]:
        """Vectors (dx, dy) from the nearest point of every segment to each centre (x, y) [R]
        (any equal shapes; a trailing segment axis is added), their squared lengths, and the
        geometry's inside test of the centres."""
        y = np.mod(y, self.L) + self.L  # into the middle cell of the three
        rx = x[..., None] - self.ax
        ry = y[..., None] - self.ay
        t = np.minimum(np.maximum(rx * self.ex + ry * self.ey, 0.0), self.seg_len)
        dx = rx - t * self.ex
        dy = ry - t * self.ey
        return dx, dy, dx * dx + dy * dy, self._inside(x, y)

    def clearance(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Signed distance [R] of centres (x, y) [R] to the nearest wall (negative outside)."""
        _, _, d2, inside = self._to_segments(x, y)
        return np.where(inside, 1.0, -1.0) * np.sqrt(d2.min(axis=-1))

    def _inside(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The geometry's own inside test (as in ``geometry.wall_clearance``), in units of R."""
        ym = y * self.R
        return (x * self.R < self.ch.right_profile(ym)) & \
            (x * self.R > -self.ch.right_profile(ym - self.shift_m))

    def energies(self, p: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Soft overlap energy [R^2] of each configuration p (K, n, 2) [R] at its radius r (K,)
        [R], and the gradient (K, n, 2).

        Wall term: a centre inside the channel pays max(0, r - d_k)^2 for EVERY segment k, not
        just the nearest. It vanishes exactly where the clearance is >= r, like the nearest-wall
        form, but is smooth where a sphere touches two faces (a corner), which the minimum of
        the distances is not; L-BFGS-B's line search fails on such kinks. A centre outside the
        channel (rare: the swelling starts from inside) pays (r + d_nearest)^2 and is pulled
        back through the nearest wall.
        """
        K, n, _ = p.shape
        self.spent += K * n * (n * len(self.images) + len(self.ax)) + _EVAL_OVERHEAD
        if self.spent > self.budget:
            raise _OverBudget
        x, y = p[..., 0], p[..., 1]
        rr = r[:, None]
        dx, dy, d2, inside = self._to_segments(x, y)
        dist = np.sqrt(d2)
        ov = np.where(inside[..., None], np.maximum(rr[..., None] - dist, 0.0), 0.0)
        e = (ov * ov).sum(axis=(1, 2))
        f = -2.0 * ov / np.maximum(dist, 1e-300)
        g = np.empty_like(p)
        g[..., 0] = (f * dx).sum(axis=-1)
        g[..., 1] = (f * dy).sum(axis=-1)
        if not inside.all():
            kb, ib = np.nonzero(~inside)
            near = np.argmin(d2[kb, ib], axis=-1)
            dn = dist[kb, ib, near]
            wo = rr[kb, 0] + dn
            e += np.bincount(kb, wo * wo, K)
            s = 2.0 * wo / np.maximum(dn, 1e-300)
            g[kb, ib, 0] = s * dx[kb, ib, near]
            g[kb, ib, 1] = s * dy[kb, ib, near]
        if n > 1:
            if n not in self._eye:
                self._eye[n] = np.eye(n) * 1e6  # keeps a centre from pairing with itself
            dx = x[:, :, None] - x[:, None, :]
            dy0 = y[:, :, None] - y[:, None, :]
            dy0 -= self.L * np.floor(dy0 / self.L + 0.5)  # minimum image along y
            for img in self.images:
                dy = dy0 + img * self.L if img else dy0
                dist = np.sqrt(dx * dx + dy * dy + self._eye[n])
                ov = np.maximum(2.0 * rr[..., None] - dist, 0.0)
                # Each pair appears twice in the full matrix: E counts it once, and row i of
                # the gradient is dE/dp_i = sum_j -2 ov_ij (p_i - p_j) / r_ij.
                e = e + 0.5 * (ov * ov).sum(axis=(1, 2))
                f = -2.0 * ov / dist
                g[..., 0] += (f * dx).sum(axis=2)
                g[..., 1] += (f * dy).sum(axis=2)
        return e, g

    # --- relaxation and swelling ---------------------------------------------------------------
    def relax(self, p: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Minimise every configuration p (K, n, 2) [R] at its radius r (K,) [R] with one
        L-BFGS-B run on the (separable) sum; returns (p, energies (K,))."""
        e0, _ = self.energies(p, r)
        if np.all(e0 <= _E_TOL):
            return p, e0
        shape = p.shape
        last: dict[str, np.ndarray] = {}

        def fun(z: np.ndarray) -> tuple[float, np.ndarray]:
            e, g = self.energies(z.reshape(shape), r)
            last["z"], last["e"] = z.copy(), e  # L-BFGS-B may reuse the array of z
            return float(e.sum()), g.ravel()

        hist: list[np.ndarray] = []

        def stop(intermediate_result) -> None:
            # Stop when every configuration is (numerically) free of overlaps or has stalled
            # above zero (jammed: no number of iterations will bring it to zero).
            z = intermediate_result.x
            e = last["e"] if np.array_equal(z, last["z"]) else self.energies(z.reshape(shape), r)[0]
            hist.append(e)
            if np.all(e <= _E_TOL):
                raise StopIteration
            if len(hist) > _JAM_WINDOW:
                stalled = hist[-1 - _JAM_WINDOW] - e < _JAM_DROP * e
                if np.all((e <= _E_TOL) | stalled):
                    raise StopIteration

        # ftol = 0: near jamming the energy is tiny and L-BFGS-B's test on its relative decrease
        # would stop far too early; the callback decides instead.
        res = minimize(fun, p.ravel(), jac=True, method="L-BFGS-B", callback=stop,
                       options={"maxiter": 3000, "ftol": 0.0, "gtol": 1e-14})
        q = res.x.reshape(shape)
        return q, self.energies(q, r)[0]

    def random_points(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n uniform random centres (n, 2) [R] inside the cell (overlaps allowed)."""
        out = np.zeros((0, 2))
        for _ in range(100):
            cand = np.column_stack([rng.uniform(-self.x_max, self.x_max, 4 * n),
                                    rng.uniform(0.0, self.L, 4 * n)])
            out = np.concatenate([out, cand[self.clearance(cand[:, 0], cand[:, 1]) > 0.0]])
            if len(out) >= n:
                return out[:n]
        raise ValueError("cell_packing: the cell has no room inside its walls")

    def grow(self, n: int, seeds: list[int], r_stop: float, first_only: bool,
             step_min: float = _STEP_MIN) -> tuple[np.ndarray, np.ndarray]:
        """Swell n spheres from random centres, one configuration per seed.

        Each configuration's radius grows by a relative step that widens after a success and
        narrows after a jam (relaxation back from its last overlap-free state). A configuration
        stops at ``r_stop`` or when its step falls below ``step_min`` (jammed). With ``first_only``
        everything stops as soon as one reaches ``r_stop``. Returns (centres (K, n, 2) [R],
        largest overlap-free radius (K,) [R]).
        """
        K = len(seeds)
        p = np.stack([self.random_points(n, np.random.default_rng([_SEED, n, s])) for s in seeds])
        r = np.full(K, _R_START)
        for _ in range(20):
            p, e = self.relax(p, r)
            crowded = e > _E_TOL
            if not crowded.any():
                break
            r[crowded] *= 0.7  # a crowded cell: begin smaller
        else:
            return p, np.zeros(K)
        step = np.full(K, _STEP0)
        active = np.ones(K, dtype=bool)
        while active.any():
            idx = np.flatnonzero(active)
            r_new = np.minimum(r[idx] * (1.0 + step[idx]), r_stop)
            q, e = self.relax(p[idx], r_new)
            ok = e <= _E_TOL
            p[idx[ok]], r[idx[ok]] = q[ok], r_new[ok]
            step[idx[ok]] = np.minimum(step[idx[ok]] * 1.5, _STEP_MAX)
            step[idx[~ok]] *= 0.35  # jammed: retry from the last free state, smaller step
            done = r >= r_stop
            if first_only and done.any():
                break
            active = ~done & (step >= step_min)
        return p, r

    def to_sites(self, p: np.ndarray) -> np.ndarray:
        """Centres (n, 2) [R] -> sites [m] with y wrapped into [0, L), in a stable (y, x) order."""
        s = p * self.R
        s[:, 1] = np.mod(s[:, 1], self.ch.cell_length)
        s[s[:, 1] >= self.ch.cell_length, 1] = 0.0  # np.mod can round up to exactly L
        return s[np.lexsort((s[:, 0], s[:, 1]))]


def _try_count(cell: _Cell, n: int) -> np.ndarray | None:
    """A strictly valid packing [m] of n spheres in the cell, or None if no restart fits."""
    ch, R = cell.ch, cell.R
    walls = build_walls(ch, R)
    p, r = cell.grow(n, list(range(_RESTARTS)), 1.0 + _SAFETY, first_only=True)
    for k in np.flatnonzero(r >= 1.0 + _SAFETY):  # lowest seed first: deterministic
        sites = cell.to_sites(p[k])
        if not packing_violation(sites, ch.cell_length, R, lambda q: wall_clearance(ch, walls, q)):
            return sites
    return None


def max_radius(channel: Channel, radius: float, n: int, restarts: int = _RESTARTS) -> float:
    """Largest sphere radius [m] (to ~0.1 %) at which the swelling method fits n spheres in one
    cell, probed up to 1.25 * radius [m]: a diagnostic for calibrations (how far a count is from
    fitting, or how much room it has)."""
    cell = _Cell(channel, radius)
    with _single_thread_blas():
        _, r = cell.grow(n, list(range(restarts)), 1.25, first_only=False, step_min=1e-3)
    return float(r.max()) * radius


class _OverBudget(Exception):
    """The packing has spent PACKING_BUDGET."""


def swelling_packing(ch: Channel, radius: float, *, what: str, advice: str,
                     budget: float = PACKING_BUDGET) -> np.ndarray:
    """The densest packing [m] (read only) the swelling search finds for one cell of ``ch``
    (its number of cells plays no part), kept in memory and on disk (see :func:`cache_dir`):
    a big cell costs its search once per machine, and a refused one its budget. A cell over
    ``budget`` work terms raises SceneError, describing the cell as ``what`` and the way out
    as ``advice``. A packing kept on disk is returned whatever the budget (the budget bounds
    a search, and none is needed); a refusal is kept per budget."""
    sites, refusal = _swelling_packing(replace(ch, cells=1), float(radius), what, advice,
                                       float(budget))
    if refusal:
        raise SceneError(refusal)
    return sites


def forget_packings() -> None:
    """Drop the packings this process keeps in memory; the next one asked for is read from
    disk (or searched)."""
    _swelling_packing.cache_clear()


@lru_cache(maxsize=64)
def _swelling_packing(ch: Channel, radius: float, what: str, advice: str, budget: float
                      ) -> tuple[np.ndarray | None, str]:
    """(sites, '') or (None, why it is refused) for one cell (cells = 1)."""
    path = cache_dir() / f"{_cache_key(ch, radius)}.npy"
    cached = _load(path, ch, radius, budget)
    if cached is not None:
        return cached
    try:
        result = swelling_search(ch, radius, budget), ""
    except _OverBudget:
        result = None, (
            f"channel: packing one cell ({what}; cell length {ch.cell_length / radius:.3g} "
            f"sphere radii) exceeds the packer's work budget of {budget:.3g} terms "
            f"(packing.PACKING_BUDGET); allowed: cells it settles within it ({advice})")
    _store(path, result, budget)
    return result


def _refusal_path(path: Path, budget: float) -> Path:
    """Where the refusal of the cell stored at ``path`` under ``budget`` is kept."""
    return path.with_name(f"{path.stem}.over-{budget:.6g}.txt")


def cache_dir() -> Path:
    """The packings kept between processes: ``$XDG_CACHE_HOME`` (default ``~/.cache``)
    ``/sawtooth_twin/packing-<hash>``, the hash of the sources a packing depends on and of the
    numpy and scipy versions, so a changed packer never reads an old result."""
    here = Path(__file__).parent  # channels/
    digest = hashlib.sha256(f"numpy {np.__version__} scipy {scipy.__version__}".encode())
    for src in [*sorted(here.glob("*.py")), here.parent / "geometry.py",
                here.parent / "proximity.py"]:
        digest.update(src.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "sawtooth_twin" / f"packing-{digest.hexdigest()[:16]}"


def _cache_key(ch: Channel, radius: float) -> str:
    """The cell's shape exactly (float.hex of every field but the number of cells)."""
    values = [ch.shape, *(float(getattr(ch, f.name)).hex() for f in fields(ch)
                          if f.name != "cells"), float(radius).hex()]
    return hashlib.sha256(" ".join(values).encode()).hexdigest()[:32]


def _load(path: Path, ch: Channel, radius: float, budget: float
          ) -> tuple[np.ndarray | None, str] | None:
    """A stored result, checked again (a damaged file is ignored), or None. A valid packing
    wins over a refusal stored for this budget (a larger budget may have found it since)."""
    sites = _load_sites(path, ch, radius)
    if sites is not None:
        return sites, ""
    try:
        refused = _refusal_path(path, budget)
        return (None, refused.read_text()) if refused.is_file() else None
    except OSError:
        return None


def _load_sites(path: Path, ch: Channel, radius: float) -> np.ndarray | None:
    """The packing stored at ``path`` if it is one (read-only), else None."""
    try:
        if not path.is_file():
            return None
        sites = np.load(path, allow_pickle=False)
    except (OSError, ValueError):
        return None
    if sites.dtype != np.float64 or sites.ndim != 2 or sites.shape[1] != 2 \
            or not np.all(np.isfinite(sites)):
        return None
    walls = build_walls(ch, radius)
    if packing_violation(sites, ch.cell_length, radius, lambda q: wall_clearance(ch, walls, q)):
        return None
    sites.setflags(write=False)
    return sites


def _store(path: Path, result: tuple[np.ndarray | None, str], budget: float) -> None:
    """Write atomically (concurrent workers may pack the same cell); a read-only cache is no
    error."""
    sites, refusal = result
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp")
        if sites is None:
            tmp.write_text(refusal)
            os.replace(tmp, _refusal_path(path, budget))
        else:
            with open(tmp, "wb") as fh:
                np.save(fh, sites, allow_pickle=False)
            os.replace(tmp, path)
    except OSError:
        pass


def swelling_search(ch: Channel, radius: float, budget: float = PACKING_BUDGET) -> np.ndarray:
    """The densest packing [m] the swelling search finds for one cell (cells = 1), searched
    afresh (neither cache is read), within ``budget`` work terms (else _OverBudget)."""
    cell = _Cell(ch, radius, budget=budget)
    if cell.L < 2.0:  # a sphere would overlap its own periodic image
        return np.zeros((0, 2))
    # Start below what the area allows (the sharp tooth corners waste room: dense cells reach
    # about 0.75 of the cell area over the sphere area), go up while a count fits, down if even
    # the start does not.
    area = ch.cell_area
    n = max(1, int(_START_FRACTION * area / (math.pi * radius ** 2)))
    with _single_thread_blas():
        best = _try_count(cell, n)
        if best is None:
            while n > 1 and best is None:
                n -= 1
                best = _try_count(cell, n)
            if best is None:
                best = np.zeros((0, 2))
        else:
            while True:
                nxt = _try_count(cell, n + 1)
                if nxt is None:
                    break
                best, n = nxt, n + 1
    best.setflags(write=False)
    return best
