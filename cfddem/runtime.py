"""Process settings for running cfddem, applied by the ``cfddem`` command and by each sweep
point, never by ``import cfddem``: importing the package leaves numba, numpy / BLAS and the
environment as the user set them (``tests/test_import_side_effects.py``).

- Numba threading layer: OpenMP first. On the 2-core reference machine a parallel region
  costs about 6 us to launch under OpenMP and about 400 us under TBB with two threads
  (``validation/bench/threading_layers.py``); the DEM launches two or three per step. Set
  ``NUMBA_THREADING_LAYER`` (or ``NUMBA_THREADING_LAYER_PRIORITY``) to choose another. The
  layer is chosen at the first parallel launch, so this applies if no parallel kernel ran yet.
- One BLAS thread (threadpoolctl, which works after numpy has loaded its BLAS): the solvers'
  BLAS work is small vectors inside Krylov loops, where a multi-threaded OpenBLAS on 2 shared
  cores made each dot product ~50x slower (measured, validation/cfd/README.md); numba's own
  threads do the parallel work. Set ``OPENBLAS_NUM_THREADS`` (or ``OMP_NUM_THREADS``) to
  choose another count.

OpenMP wait policy: libgomp's default is kept (a waiting thread spins about 20 ms before it
sleeps). A shorter bound made region launches cheap beside other CPU-bound processes (17 ms
with the default, 1.3 ms with GOMP_SPINCOUNT=10000, 0.2 ms with 1000, beside 5-7 processes:
validation/bench/threading_layers.py) but cost quiet speed (the README's main job: DEM 18.2 s
with the default, 26.9 s with 10000, 30.0 s on one thread; settle 8,000 x 5,000 on two
threads 2.15-2.73 s with 1000, 1.4-1.7 s with the default). What keeps a shared machine safe
is the thread choice (cfddem.dem.threads: one thread while another process holds a core):
beside one busy loop, default wait policy, settle 8,000 x 5,000 took 2.30-2.75 s on the
automatic choice against 3.06-3.69 s on one thread, and the main job to 0.1 s 11.7 s either
way. Fixed two threads beside a busy loop stay slow (2.6-3.1x one thread): set
GOMP_SPINCOUNT (e.g. 1000) or OMP_WAIT_POLICY=passive if you force a thread count there.
"""

from __future__ import annotations

import os

THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]


def configure_for_run() -> None:
    """Apply the settings above to this process, except those the user set."""
    import numba
    from threadpoolctl import threadpool_limits

    if not ({"NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY"} & set(os.environ)):
        numba.config.THREADING_LAYER_PRIORITY = list(THREADING_LAYER_PRIORITY)
    if not ({"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"} & set(os.environ)):
        threadpool_limits(limits=1, user_api="blas")
