# SPDX-License-Identifier: MIT
"""The optional dependencies: Python packages that only some commands need and that rosdep has
no key for (neither rosdistro's ``rosdep/base.yaml`` nor its ``python.yaml``), so an install
from ``package.xml`` alone (``rosdep install --from-paths``) may lack them. Each is imported
through :func:`require`, which fails with one line naming the package and what needs it; the
rest of the twin runs without it. ``requirements.txt`` pins every one of them, so ``make venv``
installs them all. Every other third-party import has an ``exec_depend`` in ``package.xml``
(``tests/test_dependencies.py`` holds the code to both).
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from types import ModuleType


class MissingDependency(RuntimeError):
    """An optional package is not installed; the message names it and what needs it."""


@dataclass(frozen=True)
class Optional:
    """An optional dependency: the pip distributions that provide the module, and what of the
    twin needs it."""
    distributions: tuple[str, ...]
    needed_by: str


OPTIONAL: dict[str, Optional] = {
    "rerun": Optional(("rerun-sdk",), "the rerun view (the replay, the live stream, the demo)"),
    "dask.distributed": Optional(("dask", "distributed"),
                                 "sweeps and the accuracy study's worker processes"),
    "threadpoolctl": Optional(("threadpoolctl",), "packing a channel's cells (a scene given "
                                                  "by fill or count, before it is cached)"),
}


def require(module: str) -> ModuleType:
    """Import the optional ``module`` (a key of OPTIONAL); MissingDependency naming the
    package and what needs it when it is not installed."""
    dep = OPTIONAL[module]
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        names = " and ".join(dep.distributions)
        raise MissingDependency(
            f"{dep.needed_by} needs the Python package{'s' * (len(dep.distributions) > 1)} "
            f"{names}, which is not installed ({exc}): pip install {' '.join(dep.distributions)} "
            "(versions: requirements.txt)") from None
