"""The cfddem version and the hash of its source (no heavy imports): what a checkpoint records
and what keys the numba kernel cache (``cfddem/__init__.py``)."""

import hashlib
from pathlib import Path

__version__ = "0.1.0"


def source_hash() -> str:
    """Hash of every ``.py`` file of the package (relative path and content)."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


SOURCE_HASH = source_hash()
