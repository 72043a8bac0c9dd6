"""cfddem: two-way coupled CFD-DEM for gas-solid fluidized beds.

Layers (dependencies point one way): ``physics`` <- ``dem``, ``cfd``, ``coupling``
<- ``simulation`` <- ``cli``. All quantities are SI.

Numba threading layer: OpenMP first. On the 2-core reference machine a parallel region
costs about 6 us to launch under OpenMP and about 400 us under TBB with two threads
(``validation/bench/threading_layers.py``); the DEM launches two or three per step. Set
``NUMBA_THREADING_LAYER`` to choose another.
"""

import hashlib
import importlib.metadata as _metadata
import os
from pathlib import Path

import numba

from .cachedir import cache_dir

if "NUMBA_THREADING_LAYER" not in os.environ:
    numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]

# OpenMP wait policy: libgomp's default is kept (a waiting thread spins about 20 ms before it
# sleeps). A shorter bound made region launches cheap beside other CPU-bound processes (17 ms
# with the default, 1.3 ms with GOMP_SPINCOUNT=10000, 0.2 ms with 1000, beside 5-7 processes:
# validation/bench/threading_layers.py) but cost quiet speed (the README's main job: DEM 18.2 s
# with the default, 26.9 s with 10000, 30.0 s on one thread; settle 8,000 x 5,000 on two
# threads 2.15-2.73 s with 1000, 1.4-1.7 s with the default). What keeps a shared machine safe
# is the thread choice (cfddem.dem.threads: one thread while another process holds a core):
# beside one busy loop, default wait policy, settle 8,000 x 5,000 took 2.30-2.75 s on the
# automatic choice against 3.06-3.69 s on one thread, and the main job to 0.1 s 11.7 s either
# way. Fixed two threads beside a busy loop stay slow (2.6-3.1x one thread): set
# GOMP_SPINCOUNT (e.g. 1000) or OMP_WAIT_POLICY=passive if you force a thread count there.


def source_hash() -> str:
    """Hash of every ``.py`` file of the package (relative path and content)."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


# Numba cache keyed on the package source. Numba's own freshness check looks only at the file
# of the cached function, but kernels inline point functions and module constants from other
# files (a drag constant in physics/drag.py is baked into coupling/forces.py's kernels): a
# kernel compiled from older source would be served. A cache directory per source hash can
# only hold kernels compiled from exactly this source, in every subpackage. Numba reads
# numba.config.CACHE_DIR when each @njit(cache=True) function is defined, so it is set here,
# before any submodule defines one. The root: $NUMBA_CACHE_DIR if the user set it, else
# cfddem's user cache (cfddem.cachedir). Old hash directories are not pruned.
SOURCE_HASH = source_hash()
_numba_root = os.environ.get("NUMBA_CACHE_DIR") or str(cache_dir("numba"))
numba.config.CACHE_DIR = os.path.join(_numba_root, f"cfddem-{SOURCE_HASH}")

try:  # the installed distribution's version (pyproject.toml), one number in one place
    __version__ = _metadata.version("cfddem")
except _metadata.PackageNotFoundError:  # a source tree on sys.path, not installed
    __version__ = "unknown"


def sweep(case, vary=None, **kwargs):
    """Run ``case`` over the product (or ``zip=True``) of ``vary = {key: [values]}`` on
    dask.distributed; returns a pandas.DataFrame. See :func:`cfddem.sweeps.runner.sweep`."""
    from .sweeps import sweep as _sweep  # lazy: dask and pandas only when sweeping

    return _sweep(case, vary, **kwargs)


def plot_sweep(table, y, **kwargs):
    """Plot a sweep column against the varied keys. See :func:`cfddem.sweeps.plot_sweep`."""
    from .sweeps import plot_sweep as _plot

    return _plot(table, y, **kwargs)
