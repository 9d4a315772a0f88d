# SPDX-License-Identifier: MIT
"""ament_python package that also installs with plain pip."""
from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "sawtooth_twin"


def tree(folder: str) -> list[tuple[str, list[str]]]:
    """data_files entries installing ``folder`` under share/<package>/ with its layout."""
    entries = {}
    for path in sorted(Path(folder).rglob("*")):
        if path.is_file():
            entries.setdefault(f"share/{PACKAGE}/{path.parent}", []).append(str(path))
    return sorted(entries.items())


setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*", "msg_adapters", "msg_adapters.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        *tree("config"),
        *tree("launch"),
    ],
    python_requires=">=3.10",
    install_requires=["numpy", "numba", "scipy", "PyYAML", "tqdm", "threadpoolctl", "mcap",
                      "mcap-ros2-support", "rerun-sdk", "dask", "distributed"],
    zip_safe=True,
    maintainer="sawtooth_twin developers",
    description="Digital twin of a horizontally shaken granular ratchet",
    license="MIT",
    entry_points={
        "console_scripts": [
            "sawtooth-twin = sawtooth_twin.cli:main",
            "twin_node = sawtooth_twin.ros.node:main",
            "shaker_commander = sawtooth_twin.ros.commander:main",
        ],
    },
)
