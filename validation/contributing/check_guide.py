"""Carry out the two examples of docs/contributing.md on a scratch copy of the package.

Copies ``cfddem/`` to a temporary folder, makes exactly the guide's edits (a normal law
``hooke_modulus`` in ``physics/submodels.py`` and ``physics/contact.py``, a drag closure
``stokes`` in ``physics/submodels.py`` and ``physics/drag.py``) and runs, in a subprocess on
that copy: the ``bed`` schema with both names, ``drag_beta_p`` of ``stokes`` against 3 pi mu d,
and a head-on DEM collision whose contact time is compared with pi sqrt(m*/k_n).

Run: ``python validation/contributing/check_guide.py`` (1-3 min: numba compiles the copy's
kernels). Exit status 0 when every check passes.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

EDITS = {
    "physics/submodels.py": [
        ('''             limits=("linear",)),
])
''', '''             limits=("linear",)),
    SubModel("normal", "hooke_modulus", 2,
             "linear spring k_n = Y* R*, k_t = kt_ratio k_n",
             params=(Param("young", "Pa", "Young's modulus of each material"),
                     Param("kt_ratio", "-", "tangential / normal stiffness",
                           default=2.0 / 7.0)),
             limits=("hooke_modulus",)),
])
NORMAL_HOOKE_MODULUS = NORMAL_IDS["hooke_modulus"]
'''),
        ('''    SubModel("drag", "beetstra", 3, "Beetstra, van der Hoef & Kuipers (2007), eq. 11",
             reach=REACH_NONE),
])
''', '''    SubModel("drag", "beetstra", 3, "Beetstra, van der Hoef & Kuipers (2007), eq. 11",
             reach=REACH_NONE),
    SubModel("drag", "stokes", 4, "Stokes drag of an isolated sphere, 3 pi mu d",
             reach=REACH_NONE),
])
STOKES = DRAG_LAWS["stokes"]
'''),
    ],
    "physics/contact.py": [
        ("    NORMAL_HERTZ,\n", "    NORMAL_HERTZ,\n    NORMAL_HOOKE_MODULUS,\n"),
        ("    if normal == NORMAL_LINEAR:\n", '''    if normal == NORMAL_HOOKE_MODULUS:
        k_n = y_eff * r_eff
        g_n = 2.0 * math.sqrt(m_eff * k_n) * damp_lin
        return k_n, g_n, kt_ratio * k_n, 0.0
    if normal == NORMAL_LINEAR:
'''),
        ('''TIME_SCALES = {"hertz": hertz_time_scales, "linear": linear_time_scales}''',
         '''def hooke_modulus_time_scales(row, r_eff, m_eff, v_char):
    k_n = row[P_YEFF] * r_eff
    return (math.pi * math.sqrt(m_eff / k_n),
            linear_damping_time(k_n, row[P_DAMP_LIN], m_eff))


TIME_SCALES = {"hertz": hertz_time_scales, "linear": linear_time_scales,
               "hooke_modulus": hooke_modulus_time_scales}'''),
    ],
    "physics/drag.py": [
        ("from .submodels import BEETSTRA, DI_FELICE, DRAG_LAWS, GIDASPOW, WEN_YU",
         "from .submodels import BEETSTRA, DI_FELICE, DRAG_LAWS, GIDASPOW, STOKES, WEN_YU"),
        ("@njit(cache=True)\ndef drag_beta_p(", '''@njit(cache=True)
def stokes_beta_p(eps, slip, d, rho_f, mu):
    """Stokes (1851) drag of an isolated sphere [kg/s]: beta_p = 3 pi mu d."""
    return 3.0 * math.pi * mu * d


@njit(cache=True)
def drag_beta_p('''),
        ("    if law == BEETSTRA:\n", '''    if law == STOKES:
        return stokes_beta_p(eps, slip, d, rho_f, mu)
    if law == BEETSTRA:
'''),
    ],
}

CHECK = r'''
import math
import numpy as np
from cfddem.bed.schema import SCHEMA
from cfddem.config.keys import resolve
from cfddem.dem import ContactModel, DEMSystem, ParticleState, SolidMaterial, Walls
from cfddem.physics.contact import effective_moduli
from cfddem.physics.drag import drag_beta_p
from cfddem.physics.submodels import DRAG_LAWS

cfg = resolve({"contact": {"normal": "hooke_modulus"}, "coupling": {"drag": "stokes"}}, SCHEMA)
assert (cfg["contact"]["normal"], cfg["coupling"]["drag"]) == ("hooke_modulus", "stokes")
beta = drag_beta_p(DRAG_LAWS["stokes"], 0.5, 1.0, 1e-3, 1.2, 1.8e-5)
assert math.isclose(beta, 3 * math.pi * 1.8e-5 * 1e-3, rel_tol=1e-15), beta
Y, NU, R, RHO, V = 1e7, 0.3, 5e-4, 2500.0, 0.2
model = ContactModel([SolidMaterial(Y, NU)], 1.0, 0.0, normal="hooke_modulus",
                     tangential="none")
x = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2 * R * 1.0001]])
v = np.array([[0.0, 0.0, V / 2], [0.0, 0.0, -V / 2]])
dem = DEMSystem(ParticleState.spheres(x, R, RHO, v=v), model, Walls.none(), np.full(3, -0.01),
                np.full(3, 0.01), gravity=(0, 0, 0), v_char=V)
m = RHO * 4 / 3 * math.pi * R ** 3
t_c = math.pi * math.sqrt(m / 2 / (effective_moduli(Y, NU, Y, NU)[0] * R / 2))
assert dem.dt_reason == "hooke_modulus", dem.dt_reason
t_in = t_out = None
while dem.time < 10 * t_c and t_out is None:
    dem.advance(1)
    gap = np.linalg.norm(dem.state.x[0] - dem.state.x[1]) - 2 * R
    if t_in is None and gap < 0:
        t_in = dem.time
    elif t_in is not None and gap >= 0:
        t_out = dem.time
steps = (t_out - t_in) / dem.dt
print(f"dt = {dem.dt:.4g} s ({dem.dt_reason}), contact {steps:.0f} steps = {t_out - t_in:.5g} s, "
      f"pi sqrt(m*/k_n) = {t_c:.5g} s")
assert abs(t_out - t_in - t_c) <= dem.dt * (1 + 1e-9)
print("all checks passed")
'''


def main() -> int:
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        pkg = Path(tmp) / "cfddem"
        shutil.copytree(ROOT / "cfddem", pkg, ignore=shutil.ignore_patterns("__pycache__"))
        for rel, edits in EDITS.items():
            path = pkg / rel
            text = path.read_text()
            for old, new in edits:
                if old not in text:
                    print(f"{rel}: the guide's anchor is gone:\n{old}")
                    return 1
                text = text.replace(old, new, 1)
            path.write_text(text)
        env = dict(os.environ, PYTHONPATH=tmp, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
        return subprocess.run([sys.executable, "-c", CHECK], env=env, cwd=tmp,
                              check=False).returncode


if __name__ == "__main__":
    sys.exit(main())
