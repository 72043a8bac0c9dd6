"""cfddem: two-way coupled CFD-DEM for gas-solid fluidized beds.

Layers (dependencies point one way): ``physics`` <- ``dem``, ``cfd``, ``coupling``
<- ``simulation`` <- ``cli``. All quantities are SI.

Importing cfddem changes no setting of numba, numpy / BLAS or the environment: the numba
kernels of this package are cached in a directory keyed on its source
(:mod:`cfddem.kernel_cache`, a cache locator for this package's files), and the settings for a
run (threading layer, BLAS threads) are applied by the ``cfddem`` command and by each sweep
point (:mod:`cfddem.runtime`).
"""

import importlib.metadata as _metadata

from . import kernel_cache as _kernel_cache
from .kernel_cache import SOURCE_HASH, source_hash

# before any submodule defines an @njit(cache=True) function (numba picks the locator then)
_kernel_cache.register()

try:  # the installed distribution's version (pyproject.toml), one number in one place
    __version__ = _metadata.version("cfddem")
except _metadata.PackageNotFoundError:  # a source tree on sys.path, not installed
    __version__ = "unknown"

__all__ = ["SOURCE_HASH", "__version__", "plot_sweep", "source_hash", "sweep"]


def sweep(case, vary=None, **kwargs):
    """Run ``case`` over the product (or ``zip=True``) of ``vary = {key: [values]}`` on
    dask.distributed; returns a pandas.DataFrame. See :func:`cfddem.sweeps.runner.sweep`."""
    from .sweeps import sweep as _sweep  # lazy: dask and pandas only when sweeping

    return _sweep(case, vary, **kwargs)


def plot_sweep(table, y, **kwargs):
    """Plot a sweep column against the varied keys. See :func:`cfddem.sweeps.plot_sweep`."""
    from .sweeps import plot_sweep as _plot

    return _plot(table, y, **kwargs)
