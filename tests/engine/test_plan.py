"""A scene leaves out what it does not need: the compiled kernel has no code for it."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from sawtooth_twin import Scene
from sawtooth_twin.engine.plan import Plan
from tests.engine.plan_asm import BLOCKS, FULL, compared_plans
from tests.support import ROOT, scene_dict


def test_plan_follows_the_blocks():
    full = Plan.of(Scene.from_dict(FULL))
    assert full == Plan("gear5", True, True, True, True, True, True)
    bare = Plan.of(Scene.from_dict(scene_dict(particles={"positions": [[0, 0], [0.1, 0]]},
                                              integrator={"method": "verlet"})))
    assert bare == Plan("verlet", False, False, False, False, False, True)


class PlanAsm:
    """tests/engine/plan_asm.py in a child process with a private, empty numba cache (see
    there). tests/conftest.py starts it at collection, so that its compiles overlap the tests
    before this file; ``sizes()`` waits for it, ``stop()`` ends it and removes its folder."""

    def __init__(self) -> None:
        self.folder = Path(tempfile.mkdtemp(prefix="plan-asm-"))
        self.stderr = open(self.folder / "stderr", "w+")
        self.proc = subprocess.Popen(
            [sys.executable, "tests/engine/plan_asm.py"], cwd=ROOT, text=True,
            env={**os.environ, "NUMBA_CACHE_DIR": str(self.folder / "numba")},
            stdout=subprocess.PIPE, stderr=self.stderr)

    def sizes(self) -> dict[Plan, int]:
        """Plan -> lines of assembly of its step kernel compiled afresh."""
        out = self.proc.communicate(timeout=1800)[0]
        self.stderr.seek(0)
        assert self.proc.returncode == 0, (
            f"plan_asm.py failed (status {self.proc.returncode}): {self.stderr.read()[-3000:]}")
        rows = [json.loads(line) for line in out.splitlines()]
        return {Plan(**row["plan"]): row["lines"] for row in rows}

    def stop(self) -> None:
        if self.stderr.closed:
            return
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()
        self.proc.stdout.close()
        self.stderr.close()
        shutil.rmtree(self.folder, ignore_errors=True)


@pytest.fixture(scope="module")
def machine_code_sizes(request) -> dict[Plan, int]:
    """Plan -> lines of assembly of its step kernel compiled afresh (plan_asm.py's output),
    from the child tests/conftest.py started, or one started now."""
    child = getattr(request.config, "plan_asm", None) or PlanAsm()
    try:
        yield child.sizes()
    finally:
        child.stop()


@pytest.mark.parametrize("block", BLOCKS)
def test_absent_block_is_absent_code(block, machine_code_sizes):
    without, full = compared_plans(block)
    assert machine_code_sizes[without] < machine_code_sizes[full]
