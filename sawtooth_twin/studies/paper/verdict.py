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
    "fig2_dilute": "collisions between spheres: with the sphere-sphere contacts switched off the "
                   "dilute drift is flat (fig2_ghosts, below); the twin's spheres meet each other "
                   "often enough below 0.08 to speed the drift up, where the paper takes such "
                   "collisions to be rare",
    "fig2_exponent": "the cooperative curve is not one power law (the local exponents of the Fig 2 "
                     "table), so the fitted number depends on how the fit weighs its two halves",
    "fig2_maximum": "the maximum lies between two grid fills (the Fig 2 table has both speeds)",
    "fig8": "the contacts lengthen only near full packing (the Fig 8 table)",
    "kinetic_energy": "the channel locks solid towards full packing: the spheres stand nearly "
                      "still in the container frame, where the energy falls about 25 % only at the "
                      "start of the jamming regime, while in the lab frame it rises "
                      "(kinetic_energy_frames.py, README.md); the paper names neither its fills "
                      "nor its frame",
    "fig4": "a drift remains with symmetric teeth, beyond its errors (the Fig 4 table)",
    "fig5": "the tooth tips: 6-11 % of the side-wall contacts touch a tooth's tip, and only "
            "19-40 % of those leave along the drift; the contacts with the teeth's faces alone "
            "give the paper's shares at all three fills (the faces-only numbers here; the "
            "caption's 90-198 deg is the range a sphere leaving a long face can take). The "
            "paper does not say whether a tip touch counted as a side-wall collision. Not the "
            "spheres' collisions: without them the dilute share stays (fig5_ghosts). The wall's "
            "restitution moves the shares too (fig5_wall; README.md, Fig 5)",
    "fig6_maximum": "the amplitude itself sets the dilute maximum, not the passage width: it "
                    "stays at A = 5 mm in 14-20 mm cells (fig6_width) and at 4, 5 and 6.4 Hz "
                    "(fig6_frequency), so neither w/2 nor a fixed A f or A f^2 (below)",
    "fig6_growing": "at this fill the speed grows with the amplitude up to the sliding "
                    "threshold (17.4 mm), the paper's own \"increases systematically\" of the "
                    "cooperative regime, so it has no maximum near w/2 (the Fig 6 table)",
    "fig6_growth": "the fills where the speed grows with the amplitude are not the cooperative "
                   "ones alone (the Fig 6 table)",
    "fig6_width": "the passage width does not set it: at the dilute fill the peak stays at one "
                  "amplitude in every cell and at every frequency; at the cooperative fill the "
                  "speed grows with the amplitude, levelling off only in the widest cells "
                  "(fig6_width, fig6_frequency, below)",
    "fig7_gain": "the gain is the ratio of two dilute speeds that depend on the contacts (the "
                 "slower the unshifted dilute channel, the larger the gain: fig7's three "
                 "readings), and collisions between spheres speed the unshifted channel up with "
                 "the fill, so the gain falls there (fig2_ghosts, fig7_ghosts; README.md, Fig 7)",
    "fig7_flat": "collisions between spheres, as in Fig 2's dilute regime: with the sphere-sphere "
                 "contacts switched off the shifted channel's drift is flat across the fills "
                 "(fig7_ghosts, below)",
    "undamped": "without damping the dilute drift is not resolved from zero at some fill (the "
                "table of the undamped runs)",
    "not_run": "its standard runs are not in the CSV yet (the sweep resumes: make reproduce); "
               "the other readings' numbers are in its table below",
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
