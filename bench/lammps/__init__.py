# SPDX-License-Identifier: MIT
"""Cross-check and benchmark of the engine against LAMMPS on a shared workload.

workload: the one description (engine scene dict, LAMMPS data and input, the constant
translation); lammps_side / engine_side: run each code; analysis: the observables, their
errors, LAMMPS's log; profile: the engine's time by block; report: csv, md, png; run: the
driver (``python -m bench.lammps.run``).
"""
