# SPDX-License-Identifier: MIT
"""The shared workload: one description -> the engine's scene dict and the LAMMPS input.

Spheres in a straight corridor along y (periodic over ``length``) between two flat side walls
at x = +-width/2, shaken along x by the inertial drive force F = -m A (2 pi f)^2 cos(2 pi f t),
no base friction, no tangential forces, walls undamped, 2-D. The corridor is as wide for every
size and its length grows with the sphere count, so the area fraction (and every intensive
observable) is the same at every size. Both codes start from the same seeded positions (a
random subset of a lattice with room to spare) and velocities.

Translation of the contact constants (the force law is the same, the conventions differ):

    engine: F = sqrt(delta / d) (k_n delta + gamma_n m_eff d(delta)/dt), clamped at 0
    LAMMPS gran/hertz/history and fix wall/gran hertz/history (flat wall):
            F = sqrt(delta R_eff) (K_n delta + gamma_N m_eff d(delta)/dt), with
            R_eff = R_i R_j / (R_i + R_j) between spheres (= d/4 for equal spheres) and
            R_eff = R_i against a flat wall (= d/2)

so K_n = k_n / sqrt(d R_eff) and gamma_N = gamma_n / sqrt(d R_eff): sphere-sphere
K_n = 2 k_n / d, gamma_N = 2 gamma_n / d; sphere-wall K_n = sqrt(2) k_n / d (and
gamma_N = sqrt(2) gamma_n / d, zero here). m_eff is m/2 between spheres and m against a wall
in both codes. LAMMPS's K_n is in N/m^2 and gamma_N in 1/(s m^0.5) (units si).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from sawtooth_twin.engine.scene import Particles

# A lattice site is this much more than one diameter from its neighbours: the start is
# overlap-free with room for round-off in both codes.
_SITE_GAP = 1.002
_ENGINE_CELL = 1.0  # [m] longest straight cell handed to the engine


@dataclass(frozen=True)
class Workload:
    """One benchmark case. SI units: radius, width [m]; density [kg/m^3]; k_n, k_w [N/m];
    gamma_n, gamma_w [1/s]; amplitude [m]; frequency [Hz]; dt [s]; v0 [m/s] standard deviation
    of each initial velocity component; area_fraction [-] of the corridor covered by spheres;
    start: optional explicit initial state, one (x, y, vx, vy) per sphere (SI), instead of the
    seeded lattice draw."""
    count: int
    seed: int = 0
    radius: float = 0.006
    density: float = 7870.0
    k_n: float = 1.0e4
    gamma_n: float = 5.0e3
    k_w: float = 1.0e4
    gamma_w: float = 0.0
    amplitude: float = 0.0075
    frequency: float = 5.0
    dt: float = 1.0e-5
    width: float = 0.048
    area_fraction: float = 0.35
    v0: float = 0.05
    start: tuple | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.count, int) or self.count < 2:
            raise ValueError(f"Workload.count = {self.count!r}; allowed: an integer >= 2")
        if self.start is not None and (len(self.start) != self.count
                                       or any(len(s) != 4 for s in self.start)):
            raise ValueError(f"Workload.start must hold count = {self.count} rows of "
                             "(x, y, vx, vy)")
        if self.gamma_w != 0.0:
            raise ValueError(f"Workload.gamma_w = {self.gamma_w!r}; allowed: 0 (LAMMPS's fix "
                             "wall/gran takes no limit_damping here, so damped walls would pull)")
        if not 0.0 < self.area_fraction <= 0.5:
            raise ValueError(f"Workload.area_fraction = {self.area_fraction!r}; allowed: (0, 0.5]")
        if self.width <= 2.0 * self.diameter * _SITE_GAP:
            raise ValueError(f"Workload.width = {self.width!r} m; allowed: more than two "
                             f"diameters ({2 * self.diameter * _SITE_GAP:.4g} m)")

    # ------------------------------------------------------------------ derived quantities
    @property
    def diameter(self) -> float:
        return self._particles.diameter

    @property
    def mass(self) -> float:
        """[kg] of a (3-D) sphere: the engine's own formula."""
        return self._particles.mass

    @property
    def _particles(self) -> Particles:
        return Particles(radius=self.radius, density=self.density)

    @property
    def length(self) -> float:
        """Periodic length [m] of the corridor: count spheres at ``area_fraction``."""
        return self.count * math.pi * self.radius ** 2 / (self.area_fraction * self.width)

    @property
    def omega(self) -> float:
        return 2.0 * math.pi * self.frequency

    @property
    def drive_force_amplitude(self) -> float:
        """m A omega^2 [N]."""
        return self.mass * self.amplitude * self.omega ** 2

    def describe(self) -> dict:
        return {**asdict(self), "length": self.length, "mass": self.mass}

    # ------------------------------------------------------------------ initial state
    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(positions, velocities), each (count, 2), SI: ``count`` sites drawn (seeded) from a
        lattice of columns across the corridor, y in [0, length), numbered by y; Gaussian
        velocities with standard deviation ``v0`` per component and zero mean. ``start``
        overrides both."""
        if self.start is not None:
            s = np.array(self.start, dtype=np.float64)
            return s[:, :2].copy(), s[:, 2:].copy()
        d = self.diameter
        margin = self.radius * _SITE_GAP
        span = self.width - 2.0 * margin
        cols = int(span / (d * _SITE_GAP)) + 1
        xs = np.linspace(-0.5 * span, 0.5 * span, cols)
        rows = int(self.length / (d * _SITE_GAP))
        if cols * rows < self.count or rows < 3:
            raise ValueError(f"Workload: {self.count} spheres do not fit the start lattice "
                             f"({cols} x {rows} sites)")
        pitch = self.length / rows
        ys = (np.arange(rows) + 0.5) * pitch
        # columns at least d apart; odd ones shifted by half a pitch (a staggered start)
        grid = [(x, (y + 0.5 * pitch * (c % 2)) % self.length)
                for c, x in enumerate(xs) for y in ys]
        sites = np.array(grid)
        rng = np.random.default_rng(self.seed)
        pos = sites[np.sort(rng.choice(len(sites), size=self.count, replace=False))]
        # numbered along the corridor, as the engine numbers its own placements (by y)
        pos = pos[np.argsort(pos[:, 1], kind="stable")]
        vel = rng.normal(0.0, self.v0, size=(self.count, 2))
        vel -= vel.mean(axis=0)
        return pos, vel

    # ------------------------------------------------------------------ the engine
    def scene_dict(self, method: str) -> dict:
        """The engine's scene (``Scene.from_dict``) with the integrator ``method``."""
        pos, vel = self.initial_state()
        # The same corridor as ``cells`` straight cells: the engine computes a dense packing of
        # one cell (checked pair by pair), so one cell of the whole length would not fit in
        # memory at 10,000 spheres.
        cells = max(1, math.ceil(self.length / _ENGINE_CELL))
        return {
            "seed": self.seed,
            "particles": {"radius": self.radius, "density": self.density,
                          "positions": pos.tolist(), "velocities": vel.tolist()},
            "contacts": {"particle": {"k_n": self.k_n, "gamma_n": self.gamma_n},
                         "wall": {"k_n": self.k_w, "gamma_n": self.gamma_w}},
            "drive": {"amplitude": self.amplitude, "frequency": self.frequency},
            "channel": {"shape": "straight", "width": self.width, "length": self.length / cells,
                        "cells": cells},
            "integrator": {"method": method, "dt": self.dt},
        }

    # ------------------------------------------------------------------ LAMMPS
    def lammps_constants(self) -> dict:
        """LAMMPS's Hertz constants (see the module docstring): pair and wall K_n [N/m^2],
        gamma_N [1/(s m^0.5)]."""
        d = self.diameter
        pair = 1.0 / math.sqrt(d * (self.radius * self.radius / (2.0 * self.radius)))
        wall = 1.0 / math.sqrt(d * self.radius)
        return {"pair_kn": self.k_n * pair, "pair_gamma_n": self.gamma_n * pair,
                "wall_kn": self.k_w * wall, "wall_gamma_n": self.gamma_w * wall}

    def lammps_data(self) -> str:
        """A ``read_data`` file (atom_style sphere: id type diameter density x y z). The
        density column is a placeholder: the input sets every mass explicitly."""
        pos, vel = self.initial_state()
        lines = ["sawtooth_twin LAMMPS cross-check workload", "",
                 f"{self.count} atoms", "1 atom types", "",
                 f"{-0.5 * self.width!r} {0.5 * self.width!r} xlo xhi",
                 f"0.0 {self.length!r} ylo yhi",
                 f"{-self.radius!r} {self.radius!r} zlo zhi", "", "Atoms # sphere", ""]
        lines += [f"{i + 1} 1 {self.diameter!r} {self.density!r} {x!r} {y!r} 0.0"
                  for i, (x, y) in enumerate(pos.tolist())]
        lines += ["", "Velocities", ""]
        lines += [f"{i + 1} {vx!r} {vy!r} 0.0 0.0 0.0 0.0"
                  for i, (vx, vy) in enumerate(vel.tolist())]
        return "\n".join(lines) + "\n"

    def lammps_input(self, *, data_file: str, dump_file: str, warmup_steps: int,
                     steps: int, sample_every: int, burst: int) -> str:
        """The LAMMPS input: ``warmup_steps`` without output, then ``steps`` with a dump of
        (id, x, y, vx, vy) at every step k * sample_every and k * sample_every + burst."""
        c = self.lammps_constants()
        skin = 0.1 * self.diameter  # the engine's skin, and the same half-skin rebuild rule
        return "\n".join([
            "# generated by bench/lammps/workload.py: the engine's straight-channel workload",
            "units si",
            "dimension 2",
            "atom_style sphere",
            "atom_modify map array",
            "boundary f p p",
            "newton off",
            "comm_modify vel yes",
            f"read_data {data_file}",
            # the mass of a 3-D sphere, as in the engine (not LAMMPS's 2-D density convention)
            f"set group all mass {self.mass!r}",
            f"neighbor {skin!r} bin",
            "neigh_modify delay 0 every 1 check yes",
            # frictionless Hertz contacts: Kt = 0, gamma_t = 0, xmu = 0, no tangential damping
            f"pair_style gran/hertz/history {c['pair_kn']!r} 0.0 {c['pair_gamma_n']!r} 0.0 0.0 0"
            " limit_damping",
            "pair_coeff * *",
            f"fix walls all wall/gran hertz/history {c['wall_kn']!r} 0.0 {c['wall_gamma_n']!r} "
            f"0.0 0.0 0 xplane {-0.5 * self.width!r} {0.5 * self.width!r}",
            "fix integrate all nve/sphere",
            # the engine's drive: -m A omega^2 cos(omega t), t = step * dt
            f"variable drive equal -{self.drive_force_amplitude!r}*cos({self.omega!r}*time)",
            "fix drive all addforce v_drive 0.0 0.0",
            "fix flat all enforce2d",
            f"timestep {self.dt!r}",
            "thermo 0",
            f"run {warmup_steps}",
            f"variable when equal stagger({sample_every},{burst})",
            f"dump snap all custom {sample_every} {dump_file} id x y vx vy",
            "dump_modify snap every v_when sort id format float %.17g",
            f"run {steps}",
            "",
        ])
