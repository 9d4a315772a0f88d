# SPDX-License-Identifier: MIT
"""Markdown tables, written one way for every report: a header, its rule, a row per line."""
from __future__ import annotations

from collections.abc import Iterable, Sequence


def cell(value: object) -> str:
    """Text of one cell: a ``|`` in it is escaped (it would end the cell)."""
    return str(value).replace("|", "\\|")


def table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    """The lines of a markdown table: ``| a | b |``, ``|---|---|``, then each row."""
    return [row(header), "|" + "---|" * len(header), *(row(r) for r in rows)]


def row(values: Sequence[object]) -> str:
    """One line of a table: ``| a | b |``."""
    return "| " + " | ".join(cell(v) for v in values) + " |"
