"""The output folder of a run: a lock against a second run into it, and clearing what an
earlier run left there.

Lock: ``<out>/.cfddem.lock`` held with ``fcntl.flock`` (exclusive, non-blocking) for the whole
run and holding the owner's pid. The kernel drops the lock when the process ends, however it
ends (SIGKILL included), so a stale lock file never blocks a later run.

Reuse: a folder that holds an earlier run's outputs is *cleared* of them (only the files that
runs write: the names in ``RUN_OUTPUTS``; anything else is left alone), and the run says so on
screen. A ``--restart`` keeps them (it continues them).
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

from ..config import ConfigError

LOCK_NAME = ".cfddem.lock"
# every file a run writes into its output folder (glob patterns)
RUN_OUTPUTS = ("config.resolved.json", "summary.json", "monitors.csv", "*.pvd",
               "*_[0-9][0-9][0-9][0-9][0-9][0-9].vtu", "bed.png", "pair.json",
               "pair_fig9.png", "checkpoint_*.npz", ".*.tmp", "agglomerate*.csv",
               "passages.png", "passages/part-*.parquet", "passages/.*.tmp")


class OutputLock:
    """An exclusive lock on an output folder (``with OutputLock(out): ...``)."""

    def __init__(self, out_dir: str | Path):
        self.dir = Path(out_dir)
        self.path = self.dir / LOCK_NAME
        self._fd = None

    def acquire(self) -> None:
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
        except FileExistsError:
            raise ConfigError(f"--out {self.dir}: exists and is not a folder") from None
        except OSError as exc:
            raise ConfigError(f"--out {self.dir}: cannot create the output folder "
                              f"({exc.strerror})") from None
        if not self.dir.is_dir():
            raise ConfigError(f"--out {self.dir}: exists and is not a folder")
        try:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise ConfigError(f"--out {self.dir}: cannot write there ({exc.strerror})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                other = os.pread(fd, 64, 0).decode(errors="replace").strip() or "unknown"
            finally:
                os.close(fd)
            raise ConfigError(f"--out {self.dir}: in use by another cfddem run (pid {other}); "
                              "wait for it to finish or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing drops the flock
            self._fd = None

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc):
        self.release()


def previous_outputs(out_dir: str | Path) -> list[Path]:
    """The files of an earlier run in ``out_dir`` (``RUN_OUTPUTS``)."""
    out = Path(out_dir)
    found = set()
    for pattern in RUN_OUTPUTS:
        found.update(p for p in out.glob(pattern) if p.is_file())
    return sorted(found)


def clear_previous(out_dir: str | Path) -> int:
    """Delete an earlier run's outputs from ``out_dir``; returns how many files."""
    files = previous_outputs(out_dir)
    for p in files:
        p.unlink()
    return len(files)
