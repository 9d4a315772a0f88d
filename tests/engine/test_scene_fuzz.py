# SPDX-License-Identifier: MIT
"""Seeded fuzz of the scene loader (tests/engine/scene_fuzz.py): several hundred mutations of the
standard scene, each built and run a few steps or refused with a clear error. The fuzz runs in
a child process with its address space limited (RLIMIT_AS), so a scene that allocates without
bound fails the test instead of taking the machine down."""
from __future__ import annotations

import json
import re
import subprocess
import sys

from tests.support import ROOT

MEMORY_GB = 3
# What a clear refusal says besides the key: what is allowed, or what is missing or needed.
ALLOWED = re.compile(r"allowed|must be|expected|missing|give|needs?\b|largest dt")


def names_a_mutated_key(result: dict) -> bool:
    """The message names the key that was changed (its own name, or for a block the block's),
    or, for the up-front time-step check, the dt and the largest dt that would work: a mass,
    stiffness or damping that dt cannot resolve is fixed with dt (e.g. a light sphere whose
    wall is given by restitution gets a high gamma_n)."""
    timestep = (result["error"] == "SimulationUnstable" and "integrator.dt" in result["message"]
                and "largest dt" in result["message"])
    return timestep or any(key[-1] in result["message"] for key in result["keys"])


def test_mutated_standard_scenes_run_or_are_refused_clearly():
    proc = subprocess.run(
        [sys.executable, "tests/engine/scene_fuzz.py", "--seed", "11", "--combos", "200",
         "--memory-gb", str(MEMORY_GB)],
        cwd=ROOT, capture_output=True, text=True, timeout=3600)
    lines = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    assert proc.returncode == 0 and lines and "summary" in lines[-1], (
        f"the fuzz process died (status {proc.returncode}) after {len(lines)} mutations, the "
        f"last: {lines[-1] if lines else None}; stderr: {proc.stderr[-3000:]}")
    results = lines[:-1]
    assert len(results) >= 600

    failures = [r for r in results if r["outcome"] == "FAIL"]
    assert not failures, "\n".join(f"{r['changes']}: {r['error']}: {r['message'][:300]}"
                                   for r in failures[:20])
    refused = [r for r in results if r["outcome"] == "refused"]
    unclear = [r for r in refused
               if "\n" in r["message"] or len(r["message"]) > 600 or not ALLOWED.search(
                   r["message"]) or not names_a_mutated_key(r)]
    assert not unclear, "\n".join(f"{r['changes']}: {r['error']}: {r['message']}"
                                  for r in unclear[:20])
    # Bad values are refused by the loader itself, not left to the engine's guards.
    bad = {repr(v) for v in (float("nan"), float("inf"), float("-inf"), "x", [1, 2], 1e308)}
    for r in results:
        if len(r["changes"]) == 1 and r["changes"][0][1] in bad:
            assert r["outcome"] == "refused" and r["error"] == "SceneError", r
    # Both ways out occur, and so do the untouched values and the deleted optional blocks.
    ran = [r for r in results if r["outcome"] in ("ran", "diverged")]
    assert len(ran) >= 20 and len(refused) >= 400
    ran_keys = {r["changes"][0][0] for r in ran if len(r["changes"]) == 1}
    assert {"drive", "base", "contacts.particle", "integrator", "seed"} <= ran_keys
