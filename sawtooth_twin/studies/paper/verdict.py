# SPDX-License-Identifier: MIT
"""summary.md's opening table: each claim of the paper the figures check (a
:class:`~.figures.Check`), the standard scene's number, whether it is within the paper's
stated error, and where it is not, the cause, named with the run that shows it (CAUSES)."""
from __future__ import annotations

from typing import Mapping, Sequence

from ..markdown import table
from .figures import Check

# Check.cause -> why the standard differs from the paper there, and the run that backs it
# (docs/reproduction/README.md has each in full)
CAUSES: Mapping[str, str] = {
    "fig2_dilute": "TODO",
    "fig2_exponent": "TODO",
    "fig2_maximum": "TODO",
    "fig8": "TODO",
    "kinetic_energy": "TODO",
    "fig4": "TODO",
    "fig5": "TODO",
    "fig6_maximum": "TODO",
    "fig6_growth": "TODO",
    "fig6_width": "TODO",
    "fig7_gain": "TODO",
    "fig7_flat": "TODO",
    "undamped": "TODO",
}


def verdict_table(checks: Sequence[Check]) -> list[str]:
    """The table's lines (a heading, then one row per check, in the figures' order)."""
    return ["## The paper against the standard scene", "",
            "One row per claim the paper's text makes; *within* means inside the paper's stated "
            "error, or where it states none, inside the tolerance named in the paper column.", "",
            *table(("figure", "paper", "twin (standard)", "within the paper's error",
                    "why not"),
                   ((c.figure, c.paper, c.twin, "yes" if c.within else "**no**",
                     "" if c.within else CAUSES.get(c.cause, "(cause not named)"))
                    for c in checks))]
