"""Automatic DEM time step from the contact time and the near-contact stiffness.

Limits (the smallest wins; each is returned with its name so the choice can be explained):

- ``rayleigh``: ``RAYLEIGH_FRACTION`` x Rayleigh time of the smallest particle (Hertz);
- ``hertz``: Hertz contact time at the characteristic velocity / ``STEPS_PER_CONTACT``
  (linear: pi sqrt(m*/k_n) / ``STEPS_PER_CONTACT``);
- ``vdw``: van der Waals well: 2 pi sqrt(m*/k_vdw) / ``STEPS_PER_CONTACT`` with the curvature
  k_vdw = dF/dh = A r_eff / (3 h^3) at h = max(h_min, z0);
- ``lubrication``: only for the ``explicit`` scheme, whose stability needs g dt / m* < 2:
  ``EXPLICIT_FRACTION`` x 2 m* / g(h_min).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..physics.contact import P_KN_LIN, P_YEFF, hertz_contact_time, rayleigh_time
from ..physics.near_contact import LAW_IDS, lub_resistance

RAYLEIGH_FRACTION = 0.2
STEPS_PER_CONTACT = 50.0
EXPLICIT_FRACTION = 0.2


def time_step_limits(model, radius, mass, v_char: float, law_table=None) -> dict[str, float]:
    """Each time-step limit [s] for particles of these radii and masses (see module doc).

    ``v_char`` [m/s] is the largest expected impact velocity."""
    r = float(np.min(radius))
    m = float(np.min(mass))
    rho = m / (4.0 / 3.0 * math.pi * r ** 3)
    r_eff, m_eff = 0.5 * r, 0.5 * m
    limits = {}
    for a, mat in enumerate(model.materials):
        p = model.pp[a * model.n_mat + a]
        if model.names["normal"] == "hertz":
            limits["rayleigh"] = min(limits.get("rayleigh", math.inf), RAYLEIGH_FRACTION
                                     * rayleigh_time(r, rho, mat.young, mat.poisson))
            # the sphere-wall contact (r_eff = R, m_eff = m) is the shorter one
            t_h = min(hertz_contact_time(p[P_YEFF], r_eff, m_eff, v_char),
                      hertz_contact_time(model.pp[a * model.n_mat + model.wall_material][P_YEFF],
                                         r, m, v_char))
            limits["hertz"] = min(limits.get("hertz", math.inf), t_h / STEPS_PER_CONTACT)
        else:
            t_l = math.pi * math.sqrt(m_eff / p[P_KN_LIN])
            limits["linear"] = min(limits.get("linear", math.inf), t_l / STEPS_PER_CONTACT)
    nc = model.near
    if nc is not None:
        h_s = max(nc.h_min, nc.z0)
        if nc.hamaker > 0.0:
            k_vdw = nc.hamaker * r / (3.0 * h_s ** 3)  # sphere-wall r_eff = R: the stiffest
            limits["vdw"] = 2.0 * math.pi * math.sqrt(m / k_vdw) / STEPS_PER_CONTACT
        if nc.scheme == "explicit" and LAW_IDS[nc.law] != 0:
            table = np.zeros(1) if law_table is None else law_table[1]
            g = lub_resistance(LAW_IDS[nc.law], max(nc.h_min, nc.z0), r, r, nc.mu, nc.l0,
                               table)
            limits["lubrication"] = EXPLICIT_FRACTION * 2.0 * m / g
    return limits


def auto_time_step(model, radius, mass, v_char: float, law_table=None,
                   exclude=()) -> tuple[float, str]:
    """(dt, name of the limiting criterion) = the smallest of :func:`time_step_limits`, leaving
    out the criteria named in ``exclude`` (e.g. ``rayleigh`` for an isolated pair, which has
    no packing to carry Rayleigh waves)."""
    limits = {k: v for k, v in time_step_limits(model, radius, mass, v_char, law_table).items()
              if k not in exclude}
    name = min(limits, key=limits.get)
    return limits[name], name


def check_user_time_step(dt: float, dt_auto: float, reason: str) -> None:
    """Warn, naming both values, if a user-set dt exceeds the automatic one."""
    if dt > dt_auto * (1.0 + 1e-12):
        warnings.warn(f"dem.dt = {dt:.4g} s is larger than the automatic time step "
                      f"{dt_auto:.4g} s (limited by {reason}); results may be inaccurate "
                      "or unstable", stacklevel=3)
