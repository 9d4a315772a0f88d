# SPDX-License-Identifier: MIT
"""matplotlib for the reports, set up once: the file backend (no display), and a figure saved
and closed the same way everywhere."""
from __future__ import annotations

from pathlib import Path
from typing import Any


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend."""
    # matplotlib is heavy and only the reports that draw need it
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the backend is chosen

    return plt


def save(fig: Any, path: Path, *, dpi: int = 110, tight: bool = True) -> Path:
    """Lay out (``tight``), write and close ``fig``; returns ``path``."""
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return path
