"""Run sweep points on dask.distributed: a LocalCluster by default, or any running scheduler.

Each point runs ``cfddem.case.run_case`` into ``DIR/<hash>/`` in a worker process, like
``cfddem run``; what the scene reports (the ``cfddem`` loggers, INFO and above), its warnings
and a failing point's traceback go to ``DIR/<hash>/log.txt`` (a handler per point that takes
only the records of the point's thread, so points side by side in one worker keep their logs
apart). A progress bar (``run.progress = true``) stays on the worker's stderr.

Threads: a LocalCluster gets ``threads_per_worker=1`` (one point at a time per process) and each
point sets numba to ``cores // workers`` threads (``NUMBA_NUM_THREADS`` and
``OPENBLAS_NUM_THREADS=1`` in the workers' environment), so workers x threads <= cores. On an
existing cluster each point takes the cores of its host divided by the task slots dask runs on that
host, unless ``threads`` is given.

Numba's on-disk cache (:mod:`cfddem.kernel_cache`) is shared by the workers: numba
writes each cache file to a temporary name and renames it into place, so two workers that
compile the same kernel cold both end with a valid file (checked with two workers on an empty
cache: both compiled and saved, the next two loaded all kernels, results bitwise unchanged).
What numba does not guard is two processes saving *different* signatures of one function at
once: each picks the data file's name from the index it read (``IndexDataCacheFile.save``,
numba 0.68), so they can pick the same name. On an empty cache the sweep therefore runs its
first point alone and starts the others once it has finished.

Resume: a point whose folder holds ``result.json`` with status ``done`` and the same
configuration hash is not run again. A point that raises is run once more (``retries``), then
recorded as ``failed`` with its error; a later sweep tries failed points again. Ctrl-C cancels
the futures and closes the cluster; the finished points are on disk and a re-run resumes.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
import threading
import time
from pathlib import Path

from ..config import ConfigError
from ..io.atomic import plain, write_json
from . import table as tb
from .points import combine, resolve_points


def cores() -> int:
    """CPU cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


logger = logging.getLogger(__name__)
_LOGGERS = ("cfddem", "py.warnings")  # what a point reports, and its warnings
_ROUTE_LOCK = threading.Lock()
_routing = {"points": 0, "levels": None}


@contextlib.contextmanager
def _log_to(path: Path):
    """Append this thread's records of the ``cfddem`` loggers (INFO and above) and its warnings
    to ``path`` for the block. While any point runs in the process the loggers pass INFO and
    warnings are routed to logging; the first point in saves the settings, the last one out
    puts them back."""
    handler = logging.FileHandler(path, encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(message)s"))
    thread = threading.get_ident()
    handler.addFilter(lambda record: record.thread == thread)
    with _ROUTE_LOCK:
        if _routing["points"] == 0:
            _routing["levels"] = [logging.getLogger(n).level for n in _LOGGERS]
            for n in _LOGGERS:
                logging.getLogger(n).setLevel(logging.INFO)
            logging.captureWarnings(True)
        _routing["points"] += 1
        for n in _LOGGERS:
            logging.getLogger(n).addHandler(handler)
    try:
        yield
    finally:
        with _ROUTE_LOCK:
            for n in _LOGGERS:
                logging.getLogger(n).removeHandler(handler)
            _routing["points"] -= 1
            if _routing["points"] == 0:
                logging.captureWarnings(False)
                for n, level in zip(_LOGGERS, _routing["levels"]):
                    logging.getLogger(n).setLevel(level)
        handler.close()


def numba_cache_cold() -> bool:
    """True when no numba cache index of cfddem's kernels exists yet (a fresh checkout, or an
    empty ``NUMBA_CACHE_DIR``)."""
    from ..kernel_cache import kernel_cache_dir

    root = kernel_cache_dir()
    return not (root.is_dir() and any(True for _ in root.rglob("*.nbi")))


def run_point(case_dir: str, config: dict, folder: str, threads) -> dict:
    """Run one point in a worker (module-level so that dask pickles it by reference), through
    :func:`cfddem.case.run_case` like ``cfddem run`` (so the folder is an ordinary run folder:
    ``cfddem.Run.open`` reads it).

    ``threads`` is an int, or a dict {host: threads} resolved against this worker's host.
    Returns {status, wall_s, summary, error}; exceptions of the run are caught and returned.
    """
    import numba

    from ..case import Case, run_case
    from ..runtime import configure_for_run

    configure_for_run()  # this worker runs cfddem: its threading layer and BLAS threads
    if isinstance(threads, dict):
        from distributed import get_worker
        from distributed.comm import get_address_host

        threads = threads.get(get_address_host(get_worker().address), 1)
    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "config.resolved.json", config)
    t0, started = time.perf_counter(), time.time()
    load_start = os.getloadavg()  # the machine's load beside the point's timing
    status, error, summary = "done", None, None
    with _log_to(out / "log.txt"):
        try:
            summary = run_case(Case(case_dir, config), out)
            if isinstance(summary, dict) and summary.get("status") == "paused":
                # a sweep point is not continued: a run limit leaves it unfinished
                status, error = "failed", (f"{summary['message']} (a sweep runs each point "
                                           "to run.end_time: drop run.max_steps / "
                                           "run.max_wall_time)")
        except Exception as exc:  # one failing point never stops the sweep
            logger.exception("point %s failed", out.name)
            status, error = "failed", f"{type(exc).__name__}: {exc}"
    return {"status": status, "wall_s": time.perf_counter() - t0,
            "summary": plain(summary), "error": error,
            "threads": numba.get_num_threads(), "started": started, "ended": time.time(),
            "load_start": list(load_start), "load_end": list(os.getloadavg())}


LOOPBACK = "127.0.0.1"  # the only interface a local sweep listens on


def _local_cluster(n_workers: int, threads: int):
    """LocalCluster of ``n_workers`` single-slot processes whose numba pool has ``threads``."""
    import dask
    from distributed import LocalCluster

    pkg_parent = str(Path(__file__).resolve().parents[2])  # this cfddem, also in the workers
    path = os.pathsep.join(p for p in (pkg_parent, os.environ.get("PYTHONPATH")) if p)
    # before the worker process starts: numba and OpenBLAS read these once, at import
    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    env.update({"NUMBA_NUM_THREADS": str(threads), "OPENBLAS_NUM_THREADS": "1",
                "PYTHONPATH": path})
    # the workers start with SIGINT ignored (kept across exec): Ctrl-C at a terminal reaches
    # the whole process group, and only this process should act on it (it closes the cluster)
    handler = signal.getsignal(signal.SIGINT)
    ignore = handler is not None and threading.current_thread() is threading.main_thread()
    if ignore:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    # the nanny lets a variable already in os.environ win over pre-spawn-environ, and it
    # writes pre-spawn-environ into os.environ when it spawns: without this, a second cluster
    # in the same process (a 2-thread sweep after a 1-thread one) would inherit the first
    # one's NUMBA_NUM_THREADS. Set them here for the spawn, and put the old values back after.
    spawn_env = {k: str(v) for k, v in env.items() if v is not None}  # None: unset, for dask
    saved = {k: os.environ.get(k) for k in spawn_env}
    os.environ.update(spawn_env)
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": env}):
            # everything on the loopback interface (the scheduler, the workers and their
            # HTTP servers: health, metrics, cluster state), nothing another machine can
            # reach; the scheduler's HTTP server on a free port rather than 8787, which
            # another cluster on the machine may hold
            return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                host=LOOPBACK, dashboard_address=None,
                                worker_dashboard_address=f"{LOOPBACK}:0",
                                scheduler_kwargs={"dashboard_address": f"{LOOPBACK}:0"},
                                silence_logs=logging.ERROR)
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        if ignore:
            signal.signal(signal.SIGINT, handler)


def _threads_by_host(client) -> dict:
    """{host: cores of that host // task slots dask runs there} for an existing cluster."""
    from distributed.comm import get_address_host

    info = client.scheduler_info()["workers"]
    slots, host_cores = {}, client.run(cores)
    for addr, w in info.items():
        host = get_address_host(addr)
        slots[host] = slots.get(host, 0) + int(w.get("nthreads", 1))
    out = {}
    for addr, n in host_cores.items():
        host = get_address_host(addr)
        out[host] = max(1, n // max(1, slots.get(host, 1)))
    return out


def sweep(case, vary: dict | None = None, *, points: list[dict] | None = None,
          zip: bool = False, out=None, overrides=(), client=None, scheduler: str | None = None,
          workers: int | None = None, threads: int | None = None, retries: int = 1,
          progress: bool = True):
    """Run a case over a set of points; return the results table (pandas.DataFrame).

    Parameters
    ----------
    case : path
        Case directory (or its case.toml).
    vary : dict
        ``{dotted key: [values]}``; the points are the product of the lists (``zip=True``: the
        lists side by side). Alternatively ``points``: a list of ``{dotted key: value}``.
    out : path
        Sweep directory (default ``CASE/sweep``): ``DIR/<hash>/`` per point, ``DIR/sweep.csv``.
    overrides : list of str
        ``section.key=value`` applied to every point (as ``cfddem run --set``).
    client, scheduler, workers, threads
        A ``distributed.Client`` to use, or a scheduler address to connect to; otherwise a
        LocalCluster of ``workers`` processes (default: one per core, at most one per point).
        ``threads``: numba threads per point (default: cores // workers).
    retries : int
        Extra attempts for a point that raises before it is recorded as failed.
    progress : bool
        A tqdm bar over the points (done, running, failed, ETA) on stderr.

    Returns
    -------
    pandas.DataFrame
        One row per point in point order: the varied keys, ``status`` (done or failed),
        ``wall_s``, ``attempts``, ``error``, ``point`` (folder name) and the summary scalars.
        ``df.attrs['vary']`` lists the varied keys, ``df.attrs['out']`` the sweep directory.
    """
    if (vary is None) == (points is None):
        raise ConfigError("sweep: give exactly one of vary={key: [values]} or points=[...]")
    if retries < 0:
        raise ConfigError(f"--retries = {retries}: out of range; allowed: an integer >= 0")
    pts = combine(vary, zip) if vary is not None else [dict(p) for p in points]
    if not pts:
        raise ConfigError("sweep: points is empty")
    keys = list(dict.fromkeys(k for p in pts for k in p))
    case_dir, resolved = resolve_points(case, pts, overrides)
    out = Path(out) if out is not None else case_dir / "sweep"
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / tb.META, {"case": str(case_dir), "vary": keys, "zip": bool(zip),
                                  "overrides": list(overrides), "n_points": len(resolved)})
    results, todo = [], []
    for p in resolved:
        old = tb.read_result(out / p.name)
        if old and old.get("status") == "done" and old.get("hash") == p.hash:
            results.append(old | {"index": p.index, "values": p.values})
        else:
            todo.append(p)
    df = tb.write_table(out, results, keys)
    if not todo:
        if progress:
            logger.info(f"cfddem sweep: all {len(resolved)} points already done in {out}")
        return df
    own_cluster = None
    if client is None:
        if scheduler:
            from distributed import Client

            try:
                client = Client(scheduler, timeout="20s")
            except (OSError, TimeoutError) as exc:
                raise ConfigError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        else:
            n = workers or min(cores(), len(todo))
            if n < 1:
                raise ConfigError(f"--workers = {n}: out of range; allowed: an integer >= 1")
            own_cluster = _local_cluster(n, threads or max(1, cores() // n))
            from distributed import Client

            client = Client(own_cluster)
    owns_client = own_cluster is not None or scheduler is not None
    if threads is None:
        threads = (max(1, cores() // len(own_cluster.workers)) if own_cluster
                   else _threads_by_host(client))
    try:
        results += _drive(client, case_dir, todo, out, keys, results, threads, retries,
                          progress)
    finally:
        if owns_client:
            with contextlib.suppress(Exception):
                client.close()
            if own_cluster is not None:
                with contextlib.suppress(Exception):
                    own_cluster.close()
    return tb.write_table(out, results, keys)


def _drive(client, case_dir, todo, out, keys, done_before, threads, retries, progress):
    """Submit the points, collect results as they finish, resubmit failures; Ctrl-C cancels."""
    from distributed import as_completed
    from tqdm.auto import tqdm  # the notebook bar in Jupyter

    by_key, attempts, new = {}, {}, []

    def submit(p):
        attempts[p.hash] = attempts.get(p.hash, 0) + 1
        fut = client.submit(run_point, str(case_dir), p.config, str(out / p.name),
                            threads, key=f"cfddem-point-{p.hash[:16]}-{attempts[p.hash]}",
                            pure=False)
        by_key[fut.key] = p
        return fut

    # on an empty numba cache the first point runs alone: it compiles and saves the kernels,
    # and the others load them instead of compiling side by side (numba picks a cache data
    # file name from the index it read, so two processes saving different signatures of one
    # function at once can collide)
    rest = list(todo[1:]) if numba_cache_cold() else []
    futures = [submit(p) for p in (todo[:1] if rest else todo)]
    n_total = len(done_before) + len(todo)
    bar = tqdm(total=n_total, initial=len(done_before), unit="point", disable=not progress,
               file=sys.stderr, dynamic_ncols=True)
    n_failed = 0
    slots = max(1, sum(client.nthreads().values()))
    pending = set(futures)
    bar.set_postfix_str(f"done {len(done_before)}, running {min(len(pending), slots)}, failed 0")
    ac = as_completed(futures)
    try:
        for fut in ac:
            p = by_key.pop(fut.key)
            pending.discard(fut)
            for q in rest:  # the cache is warm now
                nf = submit(q)
                pending.add(nf)
                ac.add(nf)
            rest = []
            try:
                res = fut.result()
            except Exception as exc:  # the worker died (segfault, killed) or the task errored
                res = {"status": "failed", "wall_s": None, "summary": None,
                       "error": f"{type(exc).__name__}: {exc}"}
            if res["status"] == "failed" and attempts[p.hash] <= retries:
                nf = submit(p)
                pending.add(nf)
                ac.add(nf)
                continue
            record = {"index": p.index, "values": p.values, "hash": p.hash, "point": p.name,
                      "attempts": attempts[p.hash], **res,
                      "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
            write_json(out / p.name / tb.RESULT, record)
            new.append(record)
            tb.write_table(out, done_before + new, keys)
            n_failed += res["status"] == "failed"
            bar.update(1)
            bar.set_postfix_str(f"done {len(done_before) + len(new) - n_failed}, running "
                                f"{min(len(pending), slots)}, failed {n_failed}")
    except KeyboardInterrupt:
        with contextlib.suppress(Exception):
            client.cancel(list(pending), force=True)
        bar.close()
        raise
    bar.close()
    return new
