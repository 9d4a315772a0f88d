# SPDX-License-Identifier: MIT
"""The accuracy study: error against run time for each integrator (``sawtooth-twin accuracy``).

Three studies, each over a range of dt per integrator (gear5, verlet):

- **a**, single head-on collisions (sphere-sphere and sphere-wall, Table I contacts of the
  standard scene, impact speeds :data:`COLLISION_SPEEDS`): restitution coefficient and contact
  duration against ``engine/contact_reference.py`` (scipy DOP853 at rtol 1e-12, written apart from the
  engine). Error: the largest relative error over the cases. dt from 1e-6 s to the largest dt
  ``limits.check_scene`` accepts for every case.
- **b**, trajectory error of a short dense run: :data:`TRAJECTORY` spheres in a two-cell
  sawtooth channel, started at random velocities and rolling, run for a few collisions. Error:
  the largest distance [m] of any sphere from a gear5 run at 1e-7 s, over evenly spaced
  checkpoints; the reference's own uncertainty is its distance from gear5 at 2e-7 s.
- **c**, the drift speed of the standard scene: several seeds per dt (each a warm-up then a
  measured span, as a sweep run: ``protocol.run_one``), against gear5 at 2.5e-6 s. The
  standard error of a setting's mean drift is the spread of one run, pooled over all finished
  checked settings, over sqrt(seeds); a difference combines the setting's and the
  reference's. dt runs past the check's limit too, with the check off
  (``Simulator(check=False)``: the run-time guards still apply); those rows say
  ``checked = false``.

Work is measured as wall seconds of the engine's run (set-up and compilation excluded): a, the
whole set of collisions (best of ``repeats``); b, the run; c, wall seconds per simulated second
(median over seeds). Runs execute as Dask tasks on a local cluster (one single-threaded worker
per core) or, with ``workers=0``, in this process.

:func:`conclude` picks the cheapest checked setting whose drift is within the tolerance of the
reference, a difference counting as an error only when it is larger than the tolerance *and*
resolved (more than 2 standard errors) at that dt and at every finer dt of the integrator, and
whose single collisions (study a) keep their restitution within the tolerance;
:data:`FAST_INTEGRATOR` is that setting (``sawtooth-twin sweep --fast``).

The modules, along the study's seams: ``cases.py`` (what is run: the setups, the collision
cases, the tasks), ``analysis.py`` (the studies' rows from their results, the comparison with the
reference, the conclusion and ``FAST_INTEGRATOR``), ``run.py`` (the tasks on Dask or in this
process), ``report.py`` (accuracy.csv and accuracy.md) and ``plot.py`` (work_precision.png).
"""
