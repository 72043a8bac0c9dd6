"""Tabular and JSON records of a run: ``monitors.csv``, ``summary.json``, the resolved
configuration."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np


class MonitorLog:
    """Appends one row per call to a CSV file with a fixed header (the file is closed after
    every row, so it is complete whenever the run stops)."""

    def __init__(self, path: str | Path, columns: list[str]):
        self.path = Path(path)
        self.columns = list(columns)
        with open(self.path, "w", newline="") as f:
            csv.writer(f).writerow(self.columns)

    def write(self, row: dict) -> None:
        """Append ``row`` (a dict holding every column)."""
        missing = set(self.columns) - set(row)
        if missing:
            raise KeyError(f"monitors row lacks {sorted(missing)}")
        with open(self.path, "a", newline="") as f:
            csv.writer(f).writerow([f"{row[c]:.10g}" if isinstance(row[c], float) else row[c]
                                    for c in self.columns])


def read_monitors(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a ``MonitorLog`` file, each as a float array (rows in time order)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {c: np.array([float(r[c]) for r in rows]) for c in rows[0]}


def _plain(obj):
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return obj


def write_json(path: str | Path, data: dict) -> Path:
    """Write ``data`` (numpy scalars and arrays converted) as indented JSON."""
    path = Path(path)
    path.write_text(json.dumps(_plain(data), indent=2, sort_keys=False) + "\n")
    return path
