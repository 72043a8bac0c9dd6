"""Tables that grow during a run, written so that memory stays bounded and a killed run
leaves only complete files.

:class:`ParquetParts` writes each chunk of rows as one Parquet file ``part-NNNNNN.parquet``
in a folder (written aside, then renamed: a part is either whole or absent), so that
``pandas.read_parquet(folder)`` reads the whole table in one call, however long the run.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .atomic import atomic_path


class ParquetParts:
    """A table written as numbered Parquet parts in ``folder`` (created; earlier parts of
    this table are removed so that the folder holds one run). ``keep`` (restart): keep the
    first ``keep`` parts, holding ``rows`` rows, remove the later ones and go on after them."""

    def __init__(self, folder: str | Path, keep: int = 0, rows: int = 0):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        for old in self.folder.glob("part-*.parquet"):
            if int(old.stem.split("-")[1]) >= keep:
                old.unlink()
        self.parts = keep
        self.rows = rows

    def write(self, frame: pd.DataFrame) -> None:
        """Append the rows of ``frame`` as one new part (nothing for an empty frame)."""
        if frame.empty:
            return
        path = self.folder / f"part-{self.parts:06d}.parquet"
        with atomic_path(path) as tmp:  # a leading dot: readers skip the temporary part
            pq.write_table(pa.Table.from_pandas(frame, preserve_index=False), tmp)
        self.parts += 1
        self.rows += len(frame)


def read_parts(folder: str | Path) -> pd.DataFrame:
    """The whole table of a :class:`ParquetParts` folder (an empty frame if it has none)."""
    folder = Path(folder)
    if not any(folder.glob("part-*.parquet")):
        return pd.DataFrame()
    return pd.read_parquet(folder)
