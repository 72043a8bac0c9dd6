"""Failure flags set by kernels (which raise nothing) and turned into errors in Python.

``flags`` is an int64 array ``[code, particle, partner, step]`` and ``fvals`` a float64 array
``[value]`` (the overlap, the force sum, or the position sum of a particle out of the box: not
finite when the particle blew up rather than left). The first failure seen wins (parallel
iterations may race to write a *valid* failing particle; which of several simultaneous failures
is reported is unspecified).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..errors import NumericalFailure

FLAG_OK = 0
FLAG_NAN = 1
FLAG_OVERLAP = 2
FLAG_LEFT_DOMAIN = 3

MAX_OVERLAP = 0.1
"""Default overlap limit (from h_min, over the smaller radius) of ``DEMSystem`` and of
``contact.max_overlap``: beyond it ``FLAG_OVERLAP`` stops the run."""


class DEMFailure(NumericalFailure):
    """The DEM stopped: the message names the particle, the step and the setting to change."""


def new_flags() -> tuple[np.ndarray, np.ndarray]:
    return np.zeros(4, dtype=np.int64), np.zeros(1)


@njit(cache=True)
def raise_flag(flags, fvals, code, i, j, value):
    """Record a failure (code, particle i, partner j: >= 0 particle, -2-k wall k, -1 none)."""
    if flags[0] == FLAG_OK:
        flags[0] = code
        flags[1] = i
        flags[2] = j
        fvals[0] = value


def check_flags(flags, fvals, pid, step: int, dt: float, max_overlap: float) -> None:
    """Raise :class:`DEMFailure` if a kernel set a flag; ``pid`` maps storage rows to ids."""
    code = int(flags[0])
    if code == FLAG_OK:
        return
    i = int(pid[flags[1]])
    j = int(flags[2])
    partner = f"particle {int(pid[j])}" if j >= 0 else (f"wall {-2 - j}" if j <= -2 else "")
    where = f"particle {i}" + (f" (with {partner})" if partner else "") + f" at step {step}"
    key = "contact.dt_dem"
    if code == FLAG_NAN:
        msg = (f"non-finite force on {where}; reduce the time step contact.dt_dem (now "
               f"{dt:.3g} s) or check the material constants")
    elif code == FLAG_OVERLAP:
        key = "contact.max_overlap"
        msg = (f"overlap {fvals[0]:.3g} x radius exceeds contact.max_overlap = {max_overlap:g} "
               f"on {where}; reduce contact.dt_dem (now {dt:.3g} s), raise the stiffness "
               "(particles.young) or the allowed contact.max_overlap")
    elif code == FLAG_LEFT_DOMAIN and not np.isfinite(fvals[0]):
        msg = (f"position of {where} is not finite (its velocity blew up: the run is "
               f"unstable); reduce the time step contact.dt_dem (now {dt:.3g} s) or check the "
               "material constants")
    elif code == FLAG_LEFT_DOMAIN:
        msg = (f"{where} left the domain (through a wall or the box); reduce contact.dt_dem "
               f"(now {dt:.3g} s) or enlarge the domain box")
    else:
        key = None
        msg = f"unknown DEM failure code {code} on {where}"
    raise DEMFailure(msg, key=key, where=where)
