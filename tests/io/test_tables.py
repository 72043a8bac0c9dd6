"""Parquet parts: every part is whole, a part being written is invisible to readers, and the
folder reads back as the concatenation of the written frames."""

import pandas as pd

from cfddem.io.tables import ParquetParts, read_parts


def test_parts_read_back_as_one_table(tmp_path):
    w = ParquetParts(tmp_path / "t")
    a = pd.DataFrame({"x": [1.0, 2.0], "k": [1, 2]})
    b = pd.DataFrame({"x": [3.0], "k": [3]})
    w.write(a)
    w.write(pd.DataFrame({"x": [], "k": []}))  # nothing
    w.write(b)
    (tmp_path / "t" / ".part-000002.parquet.tmp").write_bytes(b"half a file")
    back = read_parts(tmp_path / "t")
    assert back.equals(pd.concat([a, b], ignore_index=True))
    assert w.parts == 2 and w.rows == 3


def test_a_new_writer_clears_the_old_run(tmp_path):
    ParquetParts(tmp_path / "t").write(pd.DataFrame({"x": [1.0]}))
    ParquetParts(tmp_path / "t")
    assert read_parts(tmp_path / "t").empty
