"""The numba cache never serves a kernel compiled from older source (issue 12): the cache
directory is keyed on a hash of the package's sources (cfddem/kernel_cache.py). A module
constant of physics/drag.py is inlined into the coupling kernel of coupling/forces.py; after
editing it in a copy of the package, the kernel returns the new value; an unchanged copy
reuses the on-disk cache."""

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).parents[1] / "cfddem"

PROBE = r"""
import json, numpy as np, cfddem
from cfddem.coupling.forces import drag_coefficients
from cfddem.physics.drag import DRAG_LAWS, GIDASPOW_SWITCH_EPS
out = np.empty(1)
args = (np.array([0.5]), np.array([1.0]), np.array([0.0]), np.zeros((1, 3)), 0, 1, 2,
        np.array([5e-4]), 1.2, 1.8e-5)
drag_coefficients(DRAG_LAWS["gidaspow"], *args, out)
print(json.dumps({"kernel": out[0], "switch": GIDASPOW_SWITCH_EPS,
                  "hits": sum(drag_coefficients.stats.cache_hits.values()),
                  "dir": str(cfddem.kernel_cache.kernel_cache_dir())}))
"""


EPS, SLIP, D, RHO_F, MU = 0.5, 1.0, 1e-3, 1.2, 1.8e-5
V_P = math.pi * D ** 3 / 6
# the probe's particle, written out (Gidaspow 1994, two-fluid beta times v_p / (1 - eps)):
ERGUN = (150 * (1 - EPS) ** 2 * MU / (EPS * D ** 2) + 1.75 * (1 - EPS) * RHO_F * SLIP / D) \
    * V_P / (1 - EPS)
_RE = EPS * RHO_F * D * SLIP / MU
WEN_YU = 0.75 * 24 / _RE * (1 + 0.15 * _RE ** 0.687) * EPS * RHO_F * SLIP / D * EPS ** -2.65 \
    * V_P


def _probe(root, cache):
    env = {**os.environ, "PYTHONPATH": str(root), "CFDDEM_CACHE_DIR": str(cache)}
    env.pop("NUMBA_CACHE_DIR", None)
    p = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env,
                       cwd=root, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_edited_constant_is_seen_and_unchanged_source_reuses_the_cache(tmp_path):
    root = tmp_path / "src"
    shutil.copytree(PKG, root / "cfddem", ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "cache"
    first = _probe(root, cache)
    assert first["switch"] == 0.8 and first["kernel"] == pytest.approx(ERGUN, rel=1e-12)
    again = _probe(root, cache)
    assert again["hits"] >= 1 and again["kernel"] == first["kernel"]  # cache=True reuse
    drag = root / "cfddem" / "physics" / "drag.py"
    text = drag.read_text()
    assert "GIDASPOW_SWITCH_EPS = 0.8" in text
    drag.write_text(text.replace("GIDASPOW_SWITCH_EPS = 0.8", "GIDASPOW_SWITCH_EPS = 0.4"))
    edited = _probe(root, cache)
    assert edited["switch"] == 0.4 and edited["dir"] != first["dir"]
    # eps = 0.5 is now above the switch: Wen & Yu instead of Ergun, a different beta_p
    assert edited["kernel"] == pytest.approx(WEN_YU, rel=1e-12)
