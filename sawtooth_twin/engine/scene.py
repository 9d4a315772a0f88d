# SPDX-License-Identifier: MIT
"""Scene files: YAML or dict -> frozen dataclasses in SI units, with every check of bad input.

A block that is absent from the scene is ``None`` here, and the engine compiles no code for it
(see ``plan.py``). Degrees exist only in keys ending in ``_deg``; they are converted once, here.
The channel block is read by its shape (``channels/``), the bounds of every number are
``BOUNDS`` (read by ``bounds.py``), the integrators are ``integrators.INTEGRATORS``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import SceneError
from ..resources import load_yaml
from .bounds import DRIVE_BOUNDS, Bound, Reader, check_keys
from .channels import SHAPES, Channel
from .geometry import channel_geometry
from .integrators import INTEGRATORS
from .proximity import closest_pair
from .restitution import REACHABLE, UnreachableRestitution, damping_for_restitution


@dataclass(frozen=True)
class Particles:
    """Equal spheres. ``count`` is always resolved; explicit initial state is optional.

    radius [m], density [kg/m^3], tracer_fraction [-]; positions, velocities: (n, 2) [m], [m/s];
    spins: (n, 2) [rad/s] (horizontal components w_x, w_y). initial_speed [m/s]: without explicit
    velocities, every sphere starts rolling at this speed in a seeded random direction (0: at
    rest; spheres at rest away from every wall never move on a plate that they roll on).
    """
    radius: float
    density: float
    count: int | None = None
    fill: float | None = None
    tracer_fraction: float = 0.0
    initial_speed: float = 0.0
    positions: np.ndarray | None = field(default=None, compare=False)
    velocities: np.ndarray | None = field(default=None, compare=False)
    spins: np.ndarray | None = field(default=None, compare=False)

    @property
    def diameter(self) -> float:
        """Sphere diameter [m]."""
        return 2.0 * self.radius

    @property
    def mass(self) -> float:
        """[kg]"""
        return self.density * 4.0 / 3.0 * math.pi * self.radius ** 3

    @property
    def inertia(self) -> float:
        """Moment of inertia of a solid sphere [kg m^2]."""
        return 0.4 * self.mass * self.radius ** 2


@dataclass(frozen=True)
class ContactLaw:
    """Hertz with viscoelastic damping: k_n [N/m], gamma_n [1/s].

    A law given by restitution keeps what the user gave: ``restitution`` e [-] of a head-on
    collision at approach speed ``at_speed`` [m/s]; gamma_n is then the damping that gives it
    (``restitution.py``), solved again whenever the scene is validated (it depends on the
    particles' mass and diameter). Both None: gamma_n was given.
    """
    k_n: float
    gamma_n: float
    restitution: float | None = None
    at_speed: float | None = None


@dataclass(frozen=True)
class Base:
    """Kondic base friction: mu_s, mu_d [-], gravity [m/s^2]."""
    mu_s: float
    mu_d: float
    gravity: float


@dataclass(frozen=True)
class Drive:
    """Container displacement X(t) = -amplitude cos(2 pi frequency t): amplitude [m], frequency [Hz]."""
    amplitude: float
    frequency: float


@dataclass(frozen=True)
class Integrator:
    """method: 'gear5' or 'verlet'; dt [s]."""
    method: str
    dt: float


@dataclass(frozen=True)
class Scene:
    """A validated scene in SI units. ``None`` blocks are absent from the simulation."""
    seed: int
    particles: Particles
    integrator: Integrator
    particle_contacts: ContactLaw | None = None
    wall_contacts: ContactLaw | None = None
    base: Base | None = None
    drive: Drive | None = None
    channel: Channel | None = None

    @classmethod
    def from_yaml(cls, path: str | Path) -> "Scene":
        """The scene of a YAML file (SceneError naming the file for a bad one)."""
        path = Path(path)
        try:
            text = path.read_text()
        except OSError as exc:
            raise SceneError(f"cannot read scene file {path}: {exc.strerror}") from exc
        return cls.from_yaml_text(text, source=str(path))

    @classmethod
    def from_yaml_text(cls, text: str, *, source: str = "scene") -> "Scene":
        """A scene from YAML text (as a recording's metadata keeps it); ``source`` names it in
        errors."""
        return cls.from_dict(load_yaml(text, source=source))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "Scene":
        """The scene of a plain dict (the YAML file's structure; SceneError for bad input)."""
        return _parse_scene(data)

    def with_changes(self, **blocks: Any) -> "Scene":
        """A copy with whole blocks replaced (dataclasses or None); re-validated."""
        return _validate(replace(self, **blocks))


# ----------------------------------------------------------------------------- bounds

# Every length, rate and count a scene holds is bounded to what the engine can hold and still
# mean something: finite products everywhere (k_n delta^1.5, m v^2, 1/m), arrays that fit in
# memory, set-up work of at most a few seconds. Each range is decades wider than any scene in
# config/, the reports and the tests. The channel shapes bound what depends on several keys
# (the cell in sphere areas, the corridor in radii); _validate the rest (sphere count, drive vs
# dt). A channel shape adds the bounds of its own lengths. The parser gives a range only to
# keys without one here.
# about 2 kB of engine arrays per sphere: 0.2 GB; 7 ns per sphere and step: 1/70 of real time
MAX_SPHERES = 100_000
MAX_CELLS = 1_000      # 4 wall segments per cell; the largest benchmarked corridor has 800
MAX_SPEED = 100.0      # [m/s] for velocities, spins' rim speed and initial_speed
MAX_COORDINATE = 1e3   # [m] |x|, |y| of explicit positions
STEPS_PER_DRIVE_PERIOD = 50  # at least: the inertial force -m X''(t) is sampled by dt
BOUNDS: dict[str, Bound] = {
    "particles.radius": Bound(1e-6, 1.0, "m", "a micron to a metre; smaller grains are "
                              "colloids, with Brownian motion and cohesion the model lacks"),
    "particles.density": Bound(1.0, 1e5, "kg/m^3", "aerogel to beyond osmium's 22,590"),
    "particles.initial_speed": Bound(0.0, MAX_SPEED, "m/s", "beyond any shaken-plate impact"),
    "contacts.*.k_n": Bound(0.0, 1e12, "N/m", "up to 1000 x real steel's 1e9 N/m", lo_open=True),
    "contacts.*.gamma_n": Bound(0.0, 1e8, "1/s", "4 decades above Table I's 1.3e4 1/s"),
    "contacts.*.at_speed": Bound(0.0, MAX_SPEED, "m/s", "beyond any shaken-plate impact",
                                 lo_open=True),
    "base.mu_s": Bound(0.0, 10.0, "", "real surfaces stay below 2"),
    "base.mu_d": Bound(0.0, 10.0, "", "real surfaces stay below 2"),
    "base.gravity": Bound(0.0, 1e3, "m/s^2", "up to 100 g", lo_open=True),
    **{f"drive.{key}": b for key, b in DRIVE_BOUNDS.items()},
    "channel.cells": Bound(1, MAX_CELLS, "", "4 wall segments each; the benchmarks go "
                           "to 800"),
    **{key: b for shape in SHAPES.values() for key, b in shape.bounds.items()},
    "integrator.dt": Bound(1e-9, 1e-2, "s", "below 1e-9 s a simulated second takes 1e9 "
                           "steps; the accuracy study's finest reference is 1e-7 s"),
}


READ = Reader(BOUNDS)  # reads every number of a scene against BOUNDS
check_bound = READ.check


# ----------------------------------------------------------------------------- parsing helpers

_TOP_KEYS = ("seed", "particles", "contacts", "base", "drive", "channel", "integrator")
_CHANNEL_KEYS = ("shape", *dict.fromkeys(k for s in SHAPES.values() for k in s.keys))


def _array(block: Mapping[str, Any], key: str, where: str) -> np.ndarray | None:
    """A (n, 2) float array of finite numbers, 1 <= n <= MAX_SPHERES (checked before it is
    converted: a huge list is refused, not copied)."""
    if key not in block:
        return None
    value = block[key]
    if isinstance(value, (list, tuple)) and len(value) > MAX_SPHERES:
        raise SceneError(f"{where}.{key} has {len(value)} rows; allowed: 1..{MAX_SPHERES} "
                         f"(spheres the engine holds, about 2 kB of arrays each)")
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as exc:
        raise SceneError(f"{where}.{key} must be a list of [a, b] number pairs") from exc
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) == 0 or len(arr) > MAX_SPHERES:
        raise SceneError(f"{where}.{key} must be a list of 1..{MAX_SPHERES} [a, b] pairs, "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise SceneError(f"{where}.{key} contains a non-finite value")
    return arr


def _parse_scene(data: Mapping[str, Any]) -> Scene:
    data = check_keys(data, "scene", _TOP_KEYS)
    seed = READ.integer(data, "seed", "scene", lo=0, default=0)

    if "particles" not in data:
        raise SceneError("scene.particles is missing: radius, density and fill, count or positions")
    p = check_keys(data["particles"], "particles",
                    ("radius", "density", "fill", "count", "tracer_fraction",
                     "initial_speed", "positions", "velocities", "spins"))
    given = [k for k in ("fill", "count", "positions") if k in p]
    if len(given) != 1:
        raise SceneError("particles: give exactly one of fill, count or positions "
                         f"(got {', '.join(given) or 'none'})")
    positions = _array(p, "positions", "particles")
    if "initial_speed" in p and ("velocities" in p or "spins" in p):
        raise SceneError("particles: give either initial_speed or explicit velocities/spins, "
                         "not both")
    particles = Particles(
        radius=READ.number(p, "radius", "particles"),
        density=READ.number(p, "density", "particles"),
        fill=READ.number(p, "fill", "particles", lo=0.0, hi=1.0, lo_open=True, required=False),
        count=READ.integer(p, "count", "particles", lo=1),
        tracer_fraction=READ.number(p, "tracer_fraction", "particles", lo=0.0, hi=1.0, default=0.0),
        initial_speed=READ.number(p, "initial_speed", "particles", default=0.0),
        positions=positions,
        velocities=_array(p, "velocities", "particles"),
        spins=_array(p, "spins", "particles"),
    )

    contacts = check_keys(data.get("contacts", {}), "contacts", ("particle", "wall"))
    laws = {kind: _contact_law(contacts[kind], f"contacts.{kind}")
            for kind in ("particle", "wall") if kind in contacts}

    base = None
    if "base" in data:
        b = check_keys(data["base"], "base", ("mu_s", "mu_d", "gravity"))
        base = Base(mu_s=READ.number(b, "mu_s", "base"),
                    mu_d=READ.number(b, "mu_d", "base"),
                    gravity=READ.number(b, "gravity", "base", default=9.81))

    drive = read_drive(data["drive"]) if "drive" in data else None

    channel = None
    if "channel" in data:
        channel = _channel(data["channel"])

    integ = check_keys(data.get("integrator", {}), "integrator", ("method", "dt"))
    method = integ.get("method", "gear5")
    if not isinstance(method, str) or method not in INTEGRATORS:
        raise SceneError(f"integrator.method = {method!r}; allowed: {', '.join(INTEGRATORS)}")
    integrator = Integrator(method=method,
                            dt=READ.number(integ, "dt", "integrator", default=1e-5))

    return _validate(Scene(seed=seed, particles=particles, integrator=integrator,
                           particle_contacts=laws.get("particle"), wall_contacts=laws.get("wall"),
                           base=base, drive=drive, channel=channel))


def read_drive(block: Any) -> Drive:
    """The Drive of a drive block (amplitude [m], frequency [Hz]), each number read against
    DRIVE_BOUNDS (SceneError naming the key and its range): a scene's drive block and
    ``Simulator.set_drive`` are read alike."""
    d = check_keys(block, "drive", tuple(DRIVE_BOUNDS))
    return Drive(**{key: READ.number(d, key, "drive") for key in DRIVE_BOUNDS})


def _channel(block: Any) -> Channel:
    """The channel of its shape's dataclass; a key of another shape is refused naming both."""
    c = check_keys(block, "channel", _CHANNEL_KEYS)
    shape = c.get("shape", "sawtooth")
    if not isinstance(shape, str) or shape not in SHAPES:
        raise SceneError(f"channel.shape = {shape!r}; allowed: {', '.join(SHAPES)}")
    kind = SHAPES[shape]
    for key in c:
        if key != "shape" and key not in kind.keys:
            owner = next(s.shape for s in SHAPES.values() if key in s.keys)
            raise SceneError(f"channel.{key} belongs to shape: {owner}; a {shape} channel "
                             f"takes {', '.join(kind.keys)}")
    return kind.from_block(c, READ)


def _contact_law(block: Any, where: str) -> ContactLaw:
    """{k_n, gamma_n} or {k_n, restitution, at_speed}; gamma_n of the latter is solved in
    :func:`_validate` (it needs the particles)."""
    c = check_keys(block, where, ("k_n", "gamma_n", "restitution", "at_speed"))
    k_n = READ.number(c, "k_n", where)
    by_e = [k for k in ("restitution", "at_speed") if k in c]
    if not by_e:
        return ContactLaw(k_n=k_n, gamma_n=READ.number(c, "gamma_n", where, default=0.0))
    if "gamma_n" in c:
        raise SceneError(f"{where}: give either gamma_n [1/s] or restitution with at_speed "
                         f"[m/s], not both (got gamma_n and {' and '.join(by_e)})")
    if len(by_e) == 1:
        missing = ({"restitution", "at_speed"} - set(by_e)).pop()
        raise SceneError(f"{where}.{by_e[0]} needs {where}.{missing}: a restitution e [-] "
                         "holds at one approach speed at_speed [m/s] (e of this law falls with "
                         "the speed)")
    return ContactLaw(k_n=k_n, gamma_n=math.nan,
                      restitution=READ.number(c, "restitution", where),  # range: in _solved
                      at_speed=READ.number(c, "at_speed", where))


def _solved(law: ContactLaw | None, where: str, m_eff: float, d: float) -> ContactLaw | None:
    """A law given by restitution with its gamma_n solved for m_eff [kg] and d [m]."""
    if law is None or law.restitution is None:
        return law
    try:
        gamma_n = damping_for_restitution(law.restitution, at_speed=law.at_speed, k_n=law.k_n,
                                          m_eff=m_eff, d=d)
    except UnreachableRestitution as exc:
        raise SceneError(f"{where}.restitution = {law.restitution!r} is outside the allowed "
                         f"range: {REACHABLE}") from exc
    return replace(law, gamma_n=gamma_n)


def _validate(scene: Scene) -> Scene:
    """Checks that span blocks; resolves ``particles.count`` and the gamma_n of contacts
    given by restitution (from the particles' mass and diameter, every time: a law with
    ``restitution`` set always has its gamma_n derived)."""
    _check_bounds(scene)
    p, ch = scene.particles, scene.channel
    if scene.base is not None and scene.base.mu_d > scene.base.mu_s:
        raise SceneError(f"base.mu_d = {scene.base.mu_d} exceeds base.mu_s = {scene.base.mu_s}; "
                         "allowed: 0 <= mu_d <= mu_s")
    if ch is not None and scene.wall_contacts is None:
        raise SceneError("a channel needs contacts.wall (k_n, gamma_n): without it spheres would "
                         "pass through the side walls")
    if ch is None and scene.wall_contacts is not None:
        raise SceneError("contacts.wall is given but there is no channel block")
    scene = replace(
        scene,
        particle_contacts=_solved(scene.particle_contacts, "contacts.particle", p.mass / 2.0,
                                  p.diameter),
        wall_contacts=_solved(scene.wall_contacts, "contacts.wall", p.mass, p.diameter))

    if ch is None:
        if p.positions is None:
            raise SceneError("particles.fill and particles.count need a channel; on an open plate "
                             "give particles.positions")
        count = len(p.positions)
    else:
        geom = channel_geometry(ch, p.radius)
        if p.positions is not None:
            count = len(p.positions)
            geom.check_inside(p.positions)
        elif p.fill is None:
            count = p.count
            if count > geom.capacity:
                raise SceneError(f"particles.count = {count} exceeds the channel's capacity of "
                                 f"{geom.capacity} spheres ({geom.max_per_cell} per cell); "
                                 f"allowed: 1..{geom.capacity}")
        else:  # a resolved count follows the fill again if the channel changed
            count = max(1, round(p.fill * geom.capacity))
    if count > MAX_SPHERES:
        given = "fill" if p.fill is not None else "count"
        raise SceneError(f"particles.{given} asks for {count} spheres; allowed: at most "
                         f"{MAX_SPHERES} (about 2 kB of engine arrays each)")
    for key in ("velocities", "spins"):
        arr = getattr(p, key)
        if arr is not None and len(arr) != count:
            raise SceneError(f"particles.{key} has {len(arr)} rows for {count} particles")
    if p.positions is not None:
        _check_no_overlap(p.positions, p.diameter, ch.period if ch is not None else None)
    return replace(scene, particles=replace(p, count=count))


def _check_bounds(scene: Scene) -> None:
    """Every number against BOUNDS (the parser has checked them already; Scene.with_changes
    has not), and the bounds that span blocks: explicit state, and the drive against dt."""
    p, ch, dt = scene.particles, scene.channel, scene.integrator.dt

    def law_keys(law: ContactLaw | None) -> tuple[str, ...]:
        # a law given by restitution has its gamma_n solved later, from a checked e
        return ("k_n", "gamma_n") if law is None or law.restitution is None else ("k_n", "at_speed")

    numbers = [("particles", p, ("radius", "density", "initial_speed")),
               ("contacts.particle", scene.particle_contacts, law_keys(scene.particle_contacts)),
               ("contacts.wall", scene.wall_contacts, law_keys(scene.wall_contacts)),
               ("base", scene.base, ("mu_s", "mu_d", "gravity")),
               ("drive", scene.drive, ("amplitude", "frequency")),
               ("integrator", scene.integrator, ("dt",))]
    if ch is not None:
        numbers.append(("channel", ch, ch.number_keys))
    for where, block, keys in numbers:
        if block is not None:
            for key in keys:
                value = getattr(block, key, None)
                if value is not None:
                    check_bound(f"{where}.{key}", value)
    if p.positions is not None and np.max(np.abs(p.positions)) > MAX_COORDINATE:
        i = int(np.argmax(np.max(np.abs(p.positions), axis=1)))
        raise SceneError(f"particles.positions[{i}] = {p.positions[i].tolist()}; allowed: "
                         f"|x|, |y| <= {MAX_COORDINATE:g} m")
    for key, scale, what in (("velocities", 1.0, "speed"), ("spins", p.radius, "rim speed")):
        arr = getattr(p, key)
        if arr is not None:
            speed = np.hypot(arr[:, 0], arr[:, 1]) * scale
            if speed.max() > MAX_SPEED:
                i = int(np.argmax(speed))
                raise SceneError(f"particles.{key}[{i}] = {arr[i].tolist()} gives a {what} "
                                 f"of {speed[i]:.3g} m/s; allowed: at most {MAX_SPEED:g} m/s")
    f = scene.drive.frequency if scene.drive is not None else 0.0
    if f * dt > 1.0 / STEPS_PER_DRIVE_PERIOD:
        raise SceneError(f"drive.frequency = {f:g} Hz at integrator.dt = {dt:g} s leaves "
                         f"{1.0 / (f * dt):.3g} steps per drive period; allowed: frequency x dt "
                         f"<= 1/{STEPS_PER_DRIVE_PERIOD} (a dt of at most "
                         f"{1.0 / (STEPS_PER_DRIVE_PERIOD * f):.3g} s)")


def _check_no_overlap(pos: np.ndarray, diameter: float, period: float | None) -> None:
    """Explicit positions must not overlap."""
    close = closest_pair(pos, diameter * (1.0 - 1e-9), period)
    if close is not None:
        i, j, r = close
        raise SceneError(f"particles.positions: spheres {i} and {j} overlap (centres {r:.6g} m "
                         f"apart, diameter {diameter:.6g} m); allowed: centres at least one "
                         "diameter apart")
