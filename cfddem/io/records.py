"""Tabular and JSON records of a run: ``monitors.csv``, ``summary.json``, the resolved
configuration."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from ..errors import OutputError
from .atomic import append_line, write_text


class MonitorLog:
    """Appends one row per call to a CSV file with a fixed header (each row is one ``write`` on
    an append-only descriptor, closed after every row, so the file ends at a complete row
    whenever the run stops, even by SIGKILL).

    ``resume_rows`` (restart): keep the header and the first ``resume_rows`` data rows of an
    existing file and append after them, so a restarted run's file equals the uninterrupted
    run's."""

    def __init__(self, path: str | Path, columns: list[str], resume_rows: int | None = None):
        self.path = Path(path)
        self.columns = list(columns)
        self.rows = 0
        if resume_rows is not None and self.path.is_file():
            lines = self.path.read_text().splitlines(keepends=True)
            if lines and lines[0].rstrip("\r\n") == ",".join(self.columns) \
                    and len(lines) - 1 >= resume_rows:
                write_text(self.path, "".join(lines[:1 + resume_rows]))
                self.rows = resume_rows
                return
            raise OutputError(f"{self.path}: has {max(len(lines) - 1, 0)} rows, fewer than the "
                              f"{resume_rows} the checkpoint expects (or another header)",
                              where=str(self.path))
        write_text(self.path, _csv_line(self.columns))

    def write(self, row: dict) -> None:
        """Append ``row`` (a dict holding every column)."""
        missing = set(self.columns) - set(row)
        if missing:
            raise KeyError(f"monitors row lacks {sorted(missing)}")
        append_line(self.path, _csv_line([f"{row[c]:.10g}" if isinstance(row[c], float)
                                          else row[c] for c in self.columns]))
        self.rows += 1


def _csv_line(values) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(values)
    return buf.getvalue()


def read_monitors(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a ``MonitorLog`` file, each as a float array (rows in time order)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {c: np.array([float(r[c]) for r in rows]) for c in rows[0]}


