# SPDX-License-Identifier: MIT
"""The paper's figures from sweep CSVs: ``sawtooth-twin figures``.

Each figure has a sweep spec in ``config/sweeps`` (``fig2``, ``fig4``, ...) whose CSV the
``sweep`` command writes. The study joins every CSV row with its run's scene (by ``run_id``,
through the spec), pools the seeds of each grid point, draws one PNG per figure and writes
``summary.md``: the numbers the paper quotes beside the twin's. It runs nothing: a missing CSV
is reported and its figure skipped.

The modules, along the study's seams: ``runs.py`` (CSV rows joined with their scenes, seeds
pooled into points; the conventions of drift and phi/phi_c), ``readings.py`` (the three readings
of Table I the figures compare, and the note on the runs under every plot), ``fits.py`` (power
laws and Fig 2's regimes), ``figures.py`` (the pieces every figure draws with, and a check of
one of the paper's claims), the paper's figures in ``fill.py`` (2 and 8, with the kinetic
energy), ``walls.py`` (4 and 5), ``amplitude.py`` (6, and where its maximum lies) and
``shift.py`` (7), ``calibration.py`` (the figures that calibrate and check the twin),
``verdict.py`` (summary.md's opening table of the paper's claims) and ``report.py`` (the table
of figures and ``make_figures``, which writes them and summary.md).
"""
