# SPDX-License-Identifier: MIT
"""Studies that run the engine on purpose-built cases and write the committed tables and
figures under docs/: sweeps on Dask into resumable CSVs, the accuracy study, the stability
report, the paper's figures and the contact-law tables. They import the engine, never ROS."""
