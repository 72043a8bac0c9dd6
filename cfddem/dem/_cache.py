"""Numba cache invalidation that follows dependencies, for the DEM kernels.

Numba's on-disk cache checks only the source file of the cached function itself, but the DEM
loop kernels inline point functions from other files (``interaction.py``, ``near.py``,
``cfddem/physics/*.py``): after an edit there, a stale cached kernel with an old argument
layout would run and corrupt memory. This locator (registered before any kernel is defined)
adds a stamp of the files the kernels depend on (``_DEPENDENCIES``; extend it when a kernel
calls into a new file) to the freshness check of kernels defined in ``cfddem/dem``; other
packages keep numba's default behaviour.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from numba.core import caching

_DEM = Path(__file__).resolve().parent
# every source file whose numba functions the DEM kernels call (and so compile inline)
_DEPENDENCIES = tuple(_DEM / f for f in ("flags.py", "interaction.py", "kernels.py", "near.py",
                                         "neighbour.py")) + \
    tuple(_DEM.parent / "physics" / f for f in ("constants.py", "contact.py", "near_contact.py"))


def _tree_stamp() -> str:
    digest = hashlib.sha1()
    for f in _DEPENDENCIES:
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
