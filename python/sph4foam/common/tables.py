"""The validation tables: CSV with '#' comment lines, a header line and numeric rows."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .cli import InputError

__all__ = ["read_table", "write_table", "columns"]


def read_table(path, required=(), blank=None) -> dict:
    """``{column: float array}`` of a CSV table; ``comments``: its '#' lines (text after '#').

    ``required``: column names that must be present (a tuple inside names alternatives,
    the first present is used as given). ``blank``: the value of an empty cell (None: an
    empty cell is an error). Every fault names the file: a missing file (OSError), no
    header, a missing column, a row of the wrong length or a value that is not a number.
    """
    path = Path(path)
    comments, lines = [], []
    with open(path) as fh:
        for n, ln in enumerate(fh, 1):
            s = ln.strip()
            if not s:
                continue
            if s.startswith("#"):
                comments.append(s.lstrip("#").strip())
            else:
                lines.append((n, s))
    if not lines:
        raise InputError("no header line (an empty table)", path, "give the validation CSV of the case")
    names = [c.strip() for c in lines[0][1].split(",")]
    for need in required:
        alts = need if isinstance(need, tuple) else (need,)
        if not any(a in names for a in alts):
            raise InputError(f"no column {' or '.join(alts)}", path, f"the table has columns {names}")
    rows = []
    for n, s in lines[1:]:
        cells = s.split(",")
        if len(cells) != len(names):
            raise InputError(f"line {n} has {len(cells)} values for {len(names)} columns", path,
                             "fix or remove the line")
        try:
            rows.append([float(c) if c.strip() or blank is None else blank for c in cells])
        except ValueError:
            raise InputError(f"line {n} holds a value that is not a number: {s!r}", path,
                             "fix or remove the line") from None
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    out = {c: data[:, i] for i, c in enumerate(names)}
    out["comments"] = comments
    return out


def write_table(path, columns: dict, comments=()) -> Path:
    """Write ``{column: array}`` as the CSV that read_table reads: '#' comment lines, a header, rows."""
    path = Path(path)
    names = list(columns)
    data = np.column_stack([np.asarray(columns[c], dtype=float) for c in names]) if names else np.zeros((0, 0))
    with open(path, "w") as fh:
        fh.writelines(f"# {c}\n" for c in comments)
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, data.reshape(-1, len(names)), delimiter=",", fmt="%.17g")
    return path


def columns(header, rows) -> dict:
    """``{name: column}`` of rows (tuples in the order of header), for write_table."""
    data = np.asarray(rows, dtype=float).reshape(-1, len(header))
    return {name: data[:, k] for k, name in enumerate(header)}
