"""The sweep's records: one ``result.json`` per point folder and the table ``DIR/sweep.csv``.

Both are written atomically (:mod:`cfddem.io.atomic`), so a crash or Ctrl-C leaves either the
old file or the new one, never half of one. The table is
rewritten after every finished point: its columns are the varied keys, the run columns
(:data:`RUN_COLUMNS`) and every scalar of the run's summary flattened to dotted names
(``exact.e``, ``dem.e_dem``); lists and long texts stay in ``result.json``.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..io.atomic import write_text

RUN_COLUMNS = ("status", "wall_s", "attempts", "error", "point")
RESULT = "result.json"
TABLE = "sweep.csv"
META = "sweep.json"


def read_result(folder: Path) -> dict | None:
    """The point's ``result.json``, or None when absent or unreadable."""
    try:
        return json.loads((Path(folder) / RESULT).read_text())
    except (OSError, ValueError):
        return None


def flatten(summary: dict, prefix: str = "") -> dict:
    """Scalar leaves of a nested summary as ``{dotted name: value}`` (numbers, bools, short
    strings, None); lists and texts longer than 80 characters are left out."""
    out = {}
    for k, v in (summary or {}).items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, name + "."))
        elif isinstance(v, bool) or v is None or isinstance(v, (int, float)):
            out[name] = v
        elif isinstance(v, str) and len(v) <= 80:
            out[name] = v
    return out


def row_of(result: dict) -> dict:
    """One table row from a point's result record."""
    row = dict(result["values"])
    row.update({c: result.get(c) for c in RUN_COLUMNS})
    for k, v in flatten(result.get("summary") or {}).items():
        row[f"summary.{k}" if k in row else k] = v  # a summary 'status' is not the run's
    return row


def write_table(out_dir: Path, results: list[dict], keys: list[str]) -> "pandas.DataFrame":  # noqa: F821
    """Rewrite ``DIR/sweep.csv`` from the result records (point order); return the DataFrame."""
    import pandas as pd

    rows = [row_of(r) for r in sorted(results, key=lambda r: r["index"])]
    df = pd.DataFrame(rows)
    lead = [c for c in list(keys) + list(RUN_COLUMNS) if c in df.columns]
    df = df[lead + [c for c in df.columns if c not in lead]] if len(df) else df
    write_text(Path(out_dir) / TABLE, df.to_csv(index=False))
    df.attrs["vary"] = list(keys)
    df.attrs["out"] = str(out_dir)
    return df


def read_table(out_dir: Path) -> "pandas.DataFrame":  # noqa: F821
    """``DIR/sweep.csv`` with ``attrs['vary']`` (the varied keys) from ``DIR/sweep.json``."""
    import pandas as pd

    out_dir = Path(out_dir)
    df = pd.read_csv(out_dir / TABLE)
    df.attrs["out"] = str(out_dir)
    try:
        df.attrs["vary"] = json.loads((out_dir / META).read_text())["vary"]
    except (OSError, ValueError, KeyError):
        df.attrs["vary"] = []
    return df

