"""Reports that run the engine on purpose-built cases and write committed tables under docs/.

stability: the hard cases (stiff, undamped, over-driven, over-filled, dt at the limit, ...).
"""
