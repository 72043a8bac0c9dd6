"""Importing cfddem changes no setting of numba, numpy / BLAS or the environment; the run
settings (cfddem.runtime) apply where the user asks cfddem to run, and not over what the user
set. Each check runs in a fresh interpreter, which imports numba, numpy and threadpoolctl
first, records their settings, imports cfddem and a kernel module, and records them again."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

PROBE = r"""
import json, os, sys
import numba, numpy
from threadpoolctl import threadpool_info

def settings():
    return {"cache_dir": numba.config.CACHE_DIR,
            "layer": numba.config.THREADING_LAYER,
            "priority": list(numba.config.THREADING_LAYER_PRIORITY),
            "blas_threads": sorted(i["num_threads"] for i in threadpool_info()
                                   if i["user_api"] == "blas"),
            "environ": dict(os.environ)}

before = settings()
import cfddem, cfddem.dem.system  # the package and a module that defines cached kernels
if sys.argv[1] == "run":
    from cfddem.runtime import configure_for_run
    configure_for_run()
after = settings()
kernel_dir = str(cfddem.kernel_cache.kernel_cache_dir())
print(json.dumps({"before": before, "after": after, "kernel_dir": kernel_dir}))
"""


def _probe(mode, **env):
    full = {k: v for k, v in os.environ.items()
            if k not in ("NUMBA_CACHE_DIR", "NUMBA_THREADING_LAYER",
                         "NUMBA_THREADING_LAYER_PRIORITY", "OPENBLAS_NUM_THREADS",
                         "OMP_NUM_THREADS")}
    full.update(env, PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-c", PROBE, mode], capture_output=True, text=True,
                       env=full, cwd=ROOT, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_import_leaves_numba_numpy_and_the_environment_as_the_user_set_them(tmp_path):
    for env in ({}, {"NUMBA_CACHE_DIR": str(tmp_path / "numba")}):
        r = _probe("import", **env)
        assert r["after"] == r["before"]
        # the kernels are still cached on the package source, under the user's root if any
        root = env.get("NUMBA_CACHE_DIR")
        assert Path(r["kernel_dir"]).name == f"cfddem-{_source_hash()}"
        if root:
            assert Path(r["kernel_dir"]).parent == Path(root)


def test_run_settings_apply_except_where_the_user_set_them():
    r = _probe("run")
    assert r["after"]["priority"][0] == "omp" and r["after"]["blas_threads"] == [1] * len(
        r["after"]["blas_threads"])
    assert r["after"]["environ"] == r["before"]["environ"]
    mine = _probe("run", NUMBA_THREADING_LAYER_PRIORITY="workqueue omp tbb",
                  OPENBLAS_NUM_THREADS="2")
    assert mine["after"]["priority"] == mine["before"]["priority"]
    assert mine["after"]["blas_threads"] == mine["before"]["blas_threads"]


def _source_hash():
    from cfddem.version import source_hash

    return source_hash(ROOT / "cfddem")
