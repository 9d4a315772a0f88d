# SPDX-License-Identifier: MIT
# The gamma_n the restitution solver gives for Table I's k_n and the 6 mm steel sphere (docs/contacts/README.md).
#   .venv/bin/python docs/contacts/reachable_gamma.py      (about 15 s)
import math

from sawtooth_twin.engine.contact_reference import hertz_collision
from sawtooth_twin.engine.restitution import E_MAX, E_MIN, damping_for_restitution, damping_scale

R=0.006; rho=7870; m=rho*4/3*math.pi*R**3; d=2*R; k=1e4
es = (E_MIN, 0.01, 0.1, 0.5, 0.9, 0.99, E_MAX)
print("| kind | v [m/s] | gamma_scale [1/s] | " + " | ".join(f"gamma_n for e = {e:g}" for e in es) + " |")
print("|---|---|---|" + "---|"*len(es))
for kind, meff in (("sphere-sphere", m/2), ("sphere-wall", m)):
    for v in (0.02, 0.1, 0.4, 1.0):
        gs = [damping_for_restitution(e, at_speed=v, k_n=k, m_eff=meff, d=d) for e in es]
        print(f"| {kind} | {v:g} | {damping_scale(at_speed=v, k_n=k, m_eff=meff, d=d):.4g} | " + " | ".join(f"{g:.4g}" for g in gs) + " |")
print()
for kind, meff in (("sphere-sphere", m/2), ("sphere-wall", m)):
    for e in (0.01, E_MIN):
        g = damping_for_restitution(e, at_speed=0.1, k_n=k, m_eff=meff, d=d)
        print(kind, e, "duration at 0.1 m/s:", hertz_collision(0.1, k_n=k, gamma_n=g, m_eff=meff, d=d)[1])
