"""Crash-safe file writes, the one way cfddem writes a file: aside, flushed, then renamed.

Every file is written to a temporary sibling, its data flushed to disk (``os.fsync``) and the
sibling renamed onto the target with ``os.replace``, which is atomic on POSIX within one file
system: a reader, or a run killed at any moment (even by SIGKILL or a power cut after the
rename), sees either the old complete file or the new complete file, never a truncated one.
The temporary name starts with ``.`` and ends with ``.tmp`` (so that readers and listings skip
it), is unique per call (two threads of one process may write side by side), and is removed
when the write fails. Appending one line (:func:`append_line`) is the other crash-safe write.
"""

from __future__ import annotations

import itertools
import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

_serial = itertools.count()  # unique temporary names within a process (next() holds the GIL)


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` for any writer (numpy, meshio, pyarrow, ...); on
    success flush it to disk and rename it onto ``path``.

    On an exception the temporary file is removed and ``path`` is left as it was."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}-{next(_serial)}.tmp")
    try:
        yield tmp
        _fsync(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return write_bytes(path, text.encode("utf-8"))


def plain(obj):
    """``obj`` with numpy scalars and arrays as Python numbers and lists, paths as strings and
    dict keys as strings: what :mod:`json` can write."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_json(path: str | Path, data, allow_nan: bool = True) -> Path:
    """Write ``data`` (converted by :func:`plain`) as indented JSON, atomically. Non-finite
    floats are written as ``NaN`` / ``Infinity`` unless ``allow_nan`` is false (then they
    raise ``ValueError``, for files read by strict JSON parsers)."""
    return write_text(path, json.dumps(plain(data), indent=2, allow_nan=allow_nan) + "\n")


def save_figure(fig, path: str | Path, **savefig_kwargs) -> Path:
    """Save a matplotlib figure atomically (its format from ``path``'s suffix)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".") or "png", **savefig_kwargs)
    return path


def append_line(path: str | Path, line: str) -> None:
    """Append one line with a single ``write`` on an O_APPEND descriptor: a kill leaves the
    file ending at a complete line (the line is one small write, not split by buffering)."""
    data = (line.rstrip("\n") + "\n").encode("utf-8")
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, data)
    finally:
        os.close(fd)
