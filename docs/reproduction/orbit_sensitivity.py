# SPDX-License-Identifier: MIT
# The claims of docs/reproduction/README.md about the periodic orbit of a lone sphere under
# Table I's literal wall damping and about spheres started at rest; run with (about 3 minutes)
#   .venv/bin/python docs/reproduction/orbit_sensitivity.py
"""1. A lone sphere at rest (no initial_speed) in the standard scene and under Table I's literal
wall damping, four seeds: its side-wall contacts in 600 s. 2. A lone sphere under Table I read
literally (fig2's reading (a), initial_speed 0.1 m/s) with one change at a time: its drift from
100 s to 300 s, four seeds. (A lone sphere has no sphere to collide with: the standard's and
table1_wall_decade's spheres give it the same run.)"""

from sawtooth_twin import Scene, Simulator
from sawtooth_twin.studies.spec import apply_changes, load_spec

spec = load_spec("config/sweeps/fig2.yaml")
literal = next(t.scene for t in spec.tasks()
               if dict(t.values) == {"scene": "paper_table1", "particles.count": 1})

print("| lone sphere at rest (no initial_speed) | side-wall contacts in 600 s, seeds 0-3 |\n"
      "|---|---|")
standard = spec.bases["standard"]
for name, wall in (("standard (e_w = 0.65)", {}),
                   ("Table I literally (e_w = 0.09)",
                    {"contacts.wall": {"k_n": 1.0e4, "gamma_n": 1.3e4}})):
    counts = []
    for seed in range(4):
        scene = apply_changes(standard, {**wall, "particles.fill": None, "particles.count": 1,
                                         "seed": seed, "integrator.method": "verlet",
                                         "integrator.dt": 2e-4})
        sim = Simulator(Scene.from_dict(scene))
        sim.run(600.0)
        counts.append(len(sim.post_collision_angles()))
    print(f"| {name} | " + ", ".join(map(str, counts)) + " |", flush=True)
print()

VARIANTS = {"Table I literally, as in fig2's reading (a)": {},
            "wall damping halved": {"contacts.wall.gamma_n": 6.5e3},
            "sliding friction (mu_s 0.2, mu_d 0.15)": {"base.mu_s": 0.2, "base.mu_d": 0.15},
            "depth 22 mm": {"channel.depth": 0.022},
            "passage 18 mm": {"channel.passage_width": 0.018},
            "5.7 Hz": {"drive.frequency": 5.7}}
print("| lone sphere, Table I literally | -<v_y> from 100 s to 300 s, four seeds [mm/s] |\n|---|---|")
for name, change in VARIANTS.items():
    drifts = []
    for seed in range(4):
        sim = Simulator(Scene.from_dict(apply_changes(literal, {**change, "seed": seed})))
        sim.run(300.0)
        drifts.append(-1e3 * sim.drift_velocity(since=100.0).mean)
    print(f"| {name} | " + ", ".join(f"{d:.2f}" for d in drifts) + " |", flush=True)
