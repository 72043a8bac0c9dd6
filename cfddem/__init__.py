"""cfddem: two-way coupled CFD-DEM for gas-solid fluidized beds.

Layers (dependencies point one way): ``physics`` <- ``dem``, ``cfd``, ``coupling``
<- ``simulation`` <- ``cli``. All quantities are SI.

Importing cfddem changes no setting of numba, numpy / BLAS or the environment: the numba
kernels of this package are cached in a directory keyed on its source
(:mod:`cfddem.kernel_cache`, a cache locator for this package's files), and the settings for a
run (threading layer, BLAS threads) are applied by the ``cfddem`` command and by each sweep
point (:mod:`cfddem.runtime`).
"""

from . import kernel_cache as _kernel_cache
from .version import SOURCE_HASH, __version__, source_hash

# before any submodule defines an @njit(cache=True) function (numba picks the locator then)
_kernel_cache.register()

_API = {"Case": "cfddem.case", "CheckReport": "cfddem.case", "Run": "cfddem.case",
        "Frames": "cfddem.results"}
__all__ = ["SOURCE_HASH", "__version__", "source_hash", "sweep", "plot_sweep", *_API]


def __getattr__(name):
    """The Python API (:class:`cfddem.case.Case`, :class:`cfddem.case.Run`), imported on
    first use so that ``import cfddem`` stays light."""
    if name in _API:
        import importlib

        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'cfddem' has no attribute {name!r}")


def sweep(case, vary=None, **kwargs):
    """Run ``case`` over the product (or ``zip=True``) of ``vary = {key: [values]}`` on
    dask.distributed; returns a pandas.DataFrame. See :func:`cfddem.sweeps.runner.sweep`."""
    from .sweeps import sweep as _sweep  # lazy: dask and pandas only when sweeping

    return _sweep(case, vary, **kwargs)


def plot_sweep(table, y, **kwargs):
    """Plot a sweep column against the varied keys. See :func:`cfddem.sweeps.plot_sweep`."""
    from .sweeps import plot_sweep as _plot

    return _plot(table, y, **kwargs)
