"""Parameter sweeps of a case on dask.distributed (``cfddem sweep``, :func:`cfddem.sweep`).

``points`` builds and hashes the points, ``runner`` runs them on a cluster with resume,
``table`` keeps the per-point records and ``DIR/sweep.csv``, ``plot`` draws a column against
the varied keys.
"""

from .plot import plot_sweep
from .runner import sweep

__all__ = ["plot_sweep", "sweep"]
