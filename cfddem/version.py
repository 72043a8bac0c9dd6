"""The cfddem version and the hash of its source (no heavy imports): what a checkpoint records
and what keys the numba kernel cache (:mod:`cfddem.kernel_cache`)."""

import hashlib
import importlib.metadata as _metadata
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent

try:  # the installed distribution's version (pyproject.toml), one number in one place
    __version__ = _metadata.version("cfddem")
except _metadata.PackageNotFoundError:  # a source tree on sys.path, not installed
    __version__ = "unknown"


def source_hash(root: str | Path = PACKAGE) -> str:
    """Hash of every ``.py`` file of the package at ``root`` (relative path and content)."""
    root = Path(root)
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


SOURCE_HASH = source_hash()
