"""The single-collision references, now in :mod:`sawtooth_twin.engine.contact_reference` (the scene
loader solves restitution-given contacts with them, and the engine must not import reports);
re-exported here for the reports and tests that import them from this path."""
from ..engine.contact_reference import (ATOL, RTOL, hertz_collision,  # noqa: F401
                                 undamped_hertz_duration)
