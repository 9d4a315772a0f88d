# SPDX-License-Identifier: MIT
"""The CSV store of a sweep: one tidy row per run, appended and flushed as runs finish, so a
killed sweep resumes (a half-written last line is cut off; finished runs are skipped by their
``run_id``)."""
from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Collection, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .spec import SpecError


def csv_cell(value: Any) -> str:
    """CSV text of a value: floats round-trip exactly (repr; numpy 2 would write np.float64(x)),
    booleans lower case, None empty, lists and mappings as JSON."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value)).lower()
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)
    return str(value)


def prepare_csv(path: Path, fieldnames: Sequence[str], *, addable: Collection[str] = ()
                ) -> set[str]:
    """Make ``path`` ready to append to and return the run_ids already in it: a new file gets
    the header, a half-written last line is cut off, a header from another spec is refused.
    A file from before the ``addable`` columns existed (``protocol.ADDED_COLUMNS``: the
    per-face columns, the signed angles, the kinetic energy), that lacks only some of them, is rewritten with this header and those
    cells empty (not measured), so its runs resume."""
    path.parent.mkdir(parents=True, exist_ok=True)
    header = _csv_text(fieldnames)
    original = path.read_text() if path.exists() else ""
    text = original
    if not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]  # drops a partial line (or a partial header)
    if not text:
        path.write_text(header + "\n")
        return set()
    if text != original:
        path.write_text(text)
    rows = list(csv.reader(io.StringIO(text)))
    gained = [c for c in fieldnames if c not in rows[0]]
    if rows[0] != list(fieldnames) and set(rows[0]) < set(fieldnames) \
            and set(gained) <= set(addable):
        _check_lengths(path, rows, len(rows[0]))
        rows = _add_columns(path, rows, fieldnames)
    if rows[0] != list(fieldnames):
        raise SpecError(f"{path} was written by another spec (its columns: {', '.join(rows[0])}; "
                        f"this spec's: {', '.join(fieldnames)}); choose another output file")
    rid = rows[0].index("run_id")
    _check_lengths(path, rows, len(fieldnames))
    return {row[rid] for row in rows[1:]}


def _check_lengths(path: Path, rows: list[list[str]], width: int) -> None:
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            raise SpecError(f"{path}, line {n}: {len(row)} fields, the header has "
                            f"{width}; the file is damaged (delete that line)")


def _add_columns(path: Path, rows: list[list[str]], fieldnames: Sequence[str]
                 ) -> list[list[str]]:
    """Rewrite ``path`` (atomically) with ``fieldnames`` as header; columns the old header
    lacks are empty. Returns the new rows."""
    old = rows[0]
    out = [list(fieldnames)] + [[dict(zip(old, r)).get(c, "") for c in fieldnames]
                                for r in rows[1:]]
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(_csv_text(r) + "\n" for r in out))
    os.replace(tmp, path)
    return out


def _csv_text(values: Iterable[str]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="").writerow(values)
    return buf.getvalue()


def read_rows(path: str | Path) -> list[dict[str, str]]:
    """The rows of a sweep CSV as dicts of strings (complete lines only)."""
    text = Path(path).read_text()
    text = text[:text.rfind("\n") + 1]
    return list(csv.DictReader(io.StringIO(text)))


