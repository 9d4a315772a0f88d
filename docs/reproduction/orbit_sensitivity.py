# The claims of the calibration section of docs/reproduction/README.md about the 16 mm cell's
# periodic orbit and about spheres started at rest; run with (about 1 minute)
#   .venv/bin/python docs/reproduction/orbit_sensitivity.py
"""1. A lone sphere at rest (no initial_speed) in either cell, four seeds: its side-wall
contacts in 600 s. 2. A lone sphere in the 16 mm cell (fig2_w16's scene, initial_speed 0.1 m/s)
with one change at a time: its drift from 100 s to 300 s, four seeds."""

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.studies.spec import apply_changes, load_spec

spec = load_spec("config/sweeps/fig2_w16.yaml")
cell16 = next(t.scene for t in spec.tasks() if dict(t.values)["particles.count"] == 1)

print("| lone sphere at rest (no initial_speed) | side-wall contacts in 600 s, seeds 0-3 |\n"
      "|---|---|")
standard = load_spec("config/sweeps/fig2.yaml").base
for name, cell in (("standard cell (20 mm)", {}),
                   ("16 mm cell", {"channel.passage_width": 0.016, "channel.depth": 0.0254})):
    counts = []
    for seed in range(4):
        scene = apply_changes(standard, {**cell, "particles.fill": None, "particles.count": 1,
                                         "seed": seed, "integrator.method": "verlet",
                                         "integrator.dt": 2e-4})
        sim = Simulator(Scene.from_dict(scene))
        sim.run(600.0)
        counts.append(len(sim.post_collision_angles()))
    print(f"| {name} | " + ", ".join(map(str, counts)) + " |", flush=True)
print()

VARIANTS = {"16 mm cell as in fig2_w16": {},
            "wall damping halved": {"contacts.wall.gamma_n": 6.5e3},
            "sliding friction (mu_s 0.2, mu_d 0.15)": {"base.mu_s": 0.2, "base.mu_d": 0.15},
            "depth 22 mm": {"channel.depth": 0.022},
            "passage 18 mm": {"channel.passage_width": 0.018},
            "5.7 Hz": {"drive.frequency": 5.7}}
print("| lone sphere, 16 mm cell | -<v_y> from 100 s to 300 s, four seeds [mm/s] |\n|---|---|")
for name, change in VARIANTS.items():
    drifts = []
    for seed in range(4):
        sim = Simulator(Scene.from_dict(apply_changes(cell16, {**change, "seed": seed})))
        sim.run(300.0)
        drifts.append(-1e3 * sim.drift_velocity(since=100.0).mean)
    print(f"| {name} | " + ", ".join(f"{d:.2f}" for d in drifts) + " |", flush=True)
