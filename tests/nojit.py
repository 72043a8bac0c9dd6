"""Run a test helper uncompiled: ``run_uncompiled(func, *args)`` calls ``func(*args)`` in a fresh
interpreter with ``NUMBA_DISABLE_JIT=1``, so every ``@njit`` function of the whole call chain
(not only the outer kernel, as ``kernel.py_func`` would) runs as plain Python, and returns the
result. ``func`` must be a module-level function of a test file; arguments and result are
pickled. Used where "compiled == interpreted" is the point (a numba typing or parallel-loop
bug), with tiny inputs: interpreted kernels are about 1000x slower."""

from __future__ import annotations

import inspect
import os
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_SCRIPT = r"""
import importlib.util, pickle, sys
file, name, args_path, out_path = sys.argv[1:5]
spec = importlib.util.spec_from_file_location("_uncompiled_module", file)
mod = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mod)
import numba
assert numba.config.DISABLE_JIT, "NUMBA_DISABLE_JIT not seen"
with open(args_path, "rb") as f:
    args = pickle.load(f)
res = getattr(mod, name)(*args)
with open(out_path, "wb") as f:
    pickle.dump(res, f)
"""


def run_uncompiled(func, *args, timeout: float = 600.0):
    """``func(*args)`` evaluated with numba's JIT disabled, in a subprocess."""
    file = inspect.getfile(func)
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1",
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    with tempfile.TemporaryDirectory() as tmp:
        a, out = Path(tmp) / "args.pkl", Path(tmp) / "out.pkl"
        a.write_bytes(pickle.dumps(args))
        p = subprocess.run([sys.executable, "-c", _SCRIPT, file, func.__name__, str(a),
                            str(out)], env=env, cwd=ROOT, capture_output=True, text=True,
                           timeout=timeout)
        assert p.returncode == 0, p.stderr[-4000:]
        return pickle.loads(out.read_bytes())
