"""Where numba caches cfddem's kernels: one directory per hash of the package source.

Numba's own freshness check looks only at the file of the cached function, but kernels inline
point functions and module constants from other files (a drag constant in physics/drag.py is
baked into coupling/forces.py's kernels): a kernel compiled from older source would be served.
A cache directory per source hash, ``<root>/cfddem-<SOURCE_HASH>/``, can only hold kernels
compiled from exactly this source, in every subpackage. The root is numba's ``CACHE_DIR``
(``$NUMBA_CACHE_DIR``) if the user set one, else cfddem's user cache (:mod:`cfddem.cachedir`).
Old hash directories are not pruned.

The directory is given to numba through a cache locator that answers for the files of this
package only (numba asks its locators in turn when a ``cache=True`` function is defined), so
numba's settings stay as the user left them: ``numba.config.CACHE_DIR`` is read, never
written, and functions of other packages are cached where numba would cache them anyway. A
user's ``NUMBA_CACHE_LOCATOR_CLASSES`` replaces numba's list, this locator included.
"""

from __future__ import annotations

import os
from pathlib import Path

import numba
from numba.core import caching

from .cachedir import cache_dir
from .version import PACKAGE, SOURCE_HASH


def kernel_cache_dir() -> Path:
    """The directory numba caches this source's kernels in (not created)."""
    root = numba.config.CACHE_DIR or str(cache_dir("numba"))
    return Path(root, f"cfddem-{SOURCE_HASH}")


class SourceHashLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
    """Numba cache locator for the functions defined in this package's files: the layout of
    numba's ``UserProvidedCacheLocator`` (a sub-directory per source folder), under
    :func:`kernel_cache_dir` instead of ``CACHE_DIR``."""

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = os.path.join(kernel_cache_dir(),
                                        self.get_suitable_cache_subpath(py_file))

    def get_cache_path(self):
        return self._cache_path

    @classmethod
    def from_function(cls, py_func, py_file):
        if not Path(py_file).resolve().is_relative_to(PACKAGE):
            return None  # another package's function: numba's own locators decide
        return super().from_function(py_func, py_file)


def register() -> None:
    """Put :class:`SourceHashLocator` first in numba's locators (once); it must run before
    any kernel module of the package is imported."""
    locators = caching.CacheImpl._locator_classes
    if SourceHashLocator not in locators:
        locators.insert(0, SourceHashLocator)
