"""Numba cache invalidation that follows dependencies, for the DEM kernels.

Numba's on-disk cache checks only the source file of the cached function itself, but the DEM
loop kernels inline point functions from other files (``interaction.py``, ``near.py``,
``cfddem/physics/*.py``): after an edit there, a stale cached kernel with an old argument
layout would run and corrupt memory. This locator (registered before any kernel is defined)
adds a stamp of every source file in ``cfddem/dem`` and ``cfddem/physics`` to the freshness
check of kernels defined in ``cfddem/dem``; other packages keep numba's default behaviour.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from numba.core import caching

_DEM = Path(__file__).resolve().parent
_ROOTS = (_DEM, _DEM.parent / "physics")


def _tree_stamp() -> str:
    digest = hashlib.sha1()
    for root in _ROOTS:
        for f in sorted(root.glob("*.py")):
            st = f.stat()
            digest.update(f"{f.name}:{st.st_mtime_ns}:{st.st_size};".encode())
    return digest.hexdigest()


class DependencyStampLocator(caching.InTreeCacheLocator):
    """In-tree cache whose freshness stamp covers the DEM and physics sources."""

    def get_source_stamp(self):
        return (super().get_source_stamp(), _tree_stamp())

    @classmethod
    def from_function(cls, py_func, py_file):
        if not Path(py_file).resolve().is_relative_to(_DEM):
            return None
        return super().from_function(py_func, py_file)


if DependencyStampLocator not in caching.CacheImpl._locator_classes:
    caching.CacheImpl._locator_classes.insert(0, DependencyStampLocator)
