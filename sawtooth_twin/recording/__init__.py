# SPDX-License-Identifier: MIT
"""Reading the twin's MCAP recordings: ``reader`` (one reader for every command, also of files
cut short by a kill), ``recover`` (such a file made whole and indexed), ``verify`` (a recording
re-run through the twin's logic, compared pose by pose), ``replay`` (into rerun) and
``picture`` (one frame as a PNG). The writer is the node's (``ros/recorder.py``)."""
