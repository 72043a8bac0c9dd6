"""cfddem: two-way coupled CFD-DEM for gas-solid fluidized beds.

Layers (dependencies point one way): ``physics`` <- ``dem``, ``cfd``, ``coupling``
<- ``simulation`` <- ``cli``. All quantities are SI.

Numba threading layer: OpenMP first. On the 2-core reference machine a parallel region
costs about 6 us to launch under OpenMP and about 400 us under TBB with two threads
(``validation/bench/threading_layers.py``); the DEM launches two or three per step. Set
``NUMBA_THREADING_LAYER`` to choose another.
"""

import os

import numba

if "NUMBA_THREADING_LAYER" not in os.environ:
    numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]

__version__ = "0.1.0"


def sweep(case, vary=None, **kwargs):
    """Run ``case`` over the product (or ``zip=True``) of ``vary = {key: [values]}`` on
    dask.distributed; returns a pandas.DataFrame. See :func:`cfddem.sweeps.runner.sweep`."""
    from .sweeps import sweep as _sweep  # lazy: dask and pandas only when sweeping

    return _sweep(case, vary, **kwargs)


def plot_sweep(table, y, **kwargs):
    """Plot a sweep column against the varied keys. See :func:`cfddem.sweeps.plot_sweep`."""
    from .sweeps import plot_sweep as _plot

    return _plot(table, y, **kwargs)
