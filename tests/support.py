"""What tests share besides fixtures: the repository's root, the paper's Table I steel spheres
(radius, density, mass and contact constants, the numbers the physics checks are written
against) and a minimal scene dict. Plain values and one builder, imported by the tests that
need them at import time (parametrize lists, module constants) as well as in their bodies."""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent  # the repository
R = 0.006  # [m]
RHO = 7870.0  # [kg/m^3]
MASS = RHO * 4.0 / 3.0 * np.pi * R ** 3  # [kg]
TABLE_I = {"k_n": 1.0e4, "gamma_n": 5.0e3, "k_nw": 1.0e4, "gamma_nw": 1.3e4,
           "mu_s": 0.5, "mu_d": 0.4}  # [N/m], [1/s], friction


def scene_dict(**blocks) -> dict:
    """A minimal scene dict: steel spheres, gear5 at 1e-5 s, plus the given blocks."""
    d = {"seed": 0, "particles": {"radius": R, "density": RHO},
         "integrator": {"method": "gear5", "dt": 1.0e-5}}
    for key, value in blocks.items():
        if key == "particles":
            d["particles"] = {**d["particles"], **value}
        elif key == "integrator":
            d["integrator"] = {**d["integrator"], **value}
        else:
            d[key] = copy.deepcopy(value)
    return d
