# SPDX-License-Identifier: MIT
"""``python -m sawtooth_twin.cli``: the ``sawtooth-twin`` console script."""
import sys

from . import main

sys.exit(main())
