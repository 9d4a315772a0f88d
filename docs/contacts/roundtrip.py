# SPDX-License-Identifier: MIT
# The restitution round trip: e given -> gamma_n solved -> the engine's own head-on collision (the set-up
# of tests/engine/test_collisions.py) at dt = 1e-5 s, both integrators (docs/contacts/README.md).
#   .venv/bin/python docs/contacts/roundtrip.py      (about 2 minutes with a cold numba cache)
import sys

sys.path.insert(0, ".")  # the repository root: the collision set-up of the tests
from tests.engine.test_collisions import sphere_sphere, sphere_wall  # noqa: E402
from tests.support import TABLE_I  # noqa: E402

cases = [("sphere-sphere", 0.9, 0.1), ("sphere-sphere", 0.3, 0.4), ("sphere-wall", 0.65, 0.1), ("sphere-wall", 0.15, 0.02),
         ("sphere-sphere", 0.5, 1.0), ("sphere-wall", 0.95, 0.05)]
print("| kind | e given | at_speed [m/s] | method | e measured | relative error |")
print("|---|---|---|---|---|---|")
for kind, e, v in cases:
    for method in ("gear5", "verlet"):
        law = {"k_n": TABLE_I["k_n"], "restitution": e, "at_speed": v}
        f = sphere_sphere if kind == "sphere-sphere" else sphere_wall
        got, _ = f(v, None, method, law=law)
        print(f"| {kind} | {e} | {v} | {method} | {got:.6f} | {(got-e)/e:+.2e} |", flush=True)
