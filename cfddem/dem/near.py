"""Near-contact sub-model of the DEM chain: lubrication (with slip), van der Waals, event record.

The force laws are those of :mod:`cfddem.physics.near_contact` (``lub_resistance``,
``lub_impulse``, ``vdw_force``); this module only decides where they act and how they are
integrated in time.

Range. Lubrication acts for h_min <= h < h0 with h0 = ``h0_over_r`` x r_cut (r_cut =
min(R1, R2), the lubrication-area radius: the default 1 is the paper's h0 = R, and R for a
sphere and a wall, as in :mod:`cfddem.pair.scene`). Below h_min (the roughness-set minimum gap) the solid contact
carries the load and lubrication is off (the laws are applied in h_min <= h < h0 only, as the
isolated-pair theory assumes). Van der Waals (eq. 17, A > 0) acts for h < h0, floored at z0.

Time integration of the lubrication force (``SCHEME_IDS``):

- ``explicit``: F_L = -g(h) v_n with the velocity at force time. Unstable once
  g dt / m_eff > 2 (the pair's relative velocity flips sign and grows).
- ``exponential``: F_L = -m_eff v_n (1 - exp(-g dt/m_eff)) / dt, the exact decay of the
  relative velocity over one step for g frozen; never reverses v_n, first-order in how g
  changes along the step.
- ``path`` (default): the exact path impulse m_eff dv = -g dh over the coming step, solved
  implicitly for the relative normal velocity v' of that step,
  ``m_eff (v' - v_pred) = -int_h^{h + dt v'} g dh`` (gaps clamped to [h_min, h0]),
  v_pred = v_n + dt F_other / m_eff (this contact's solid-contact and vdW forces). The root is
  unique (monotone function, bracketed between 0 and v_pred); when g dt/m_eff is small a
  Simpson step whose error bound is below ``PATH_FAST_TOL`` |v_pred| gives it, otherwise
  safeguarded Newton (``path_velocity``).
  For an isolated pair the discrete velocity-gap relation then equals the exact one,
  v(h) = v0 - (1/m_eff) int g dh, whatever the time step, so the lubrication loss (and e)
  does not depend on dt; it cannot reverse v_n.

Each scheme turns its result into a force over the step, so velocity Verlet applies it like
any other force (for an isolated pair the two half kicks sum to dt F).

Event record (``record`` on): per contact the history keeps the normal velocity on entry at
h0 (``H_VIN``), whether h_min was reached (``H_STATE`` = 2) and, on exit at h0, the exit
velocity (``H_VOUT``) and ``H_EVENT`` = 1 (left without touching) or 2 (left after touching).
A pair still inside h0 at the end is captured or still in passage: its state tells which.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..physics.near_contact import lub_impulse, lub_resistance, vdw_force

SCHEME_IDS = {"explicit": 0, "exponential": 1, "path": 2}
SCHEME_EXPLICIT, SCHEME_EXPONENTIAL, SCHEME_PATH = 0, 1, 2

# ncp columns
NC_HMIN = 0      # roughness-set minimum gap h_min [m]
NC_H0 = 1        # lubrication cut-off h0 in units of r_cut = min(R1, R2) [-]
NC_MU = 2        # fluid viscosity [Pa s]
NC_L0 = 3        # mean free path [m]
NC_HAMAKER = 4   # Hamaker constant A [J]
NC_Z0 = 5        # minimum molecular distance z0 [m]
N_NC = 6

# history columns shared with cfddem.dem.interaction (kept in sync there)
_H_HPREV, _H_STATE, _H_VIN, _H_VOUT, _H_EVENT = 3, 4, 5, 6, 7
_M_LAW, _M_SCHEME, _M_RECORD = 4, 5, 6

NEWTON_MAX_ITER = 60
PATH_TOL = 1e-13  # Newton correction / |v_pred| at which path_velocity stops
PATH_FAST_TOL = 1e-12  # error bound / |v_pred| below which the Simpson step is taken


def near_params(h_min, h0_over_r, mu, l0, hamaker, z0) -> np.ndarray:
    """The ncp array (see the NC_* columns), SI units."""
    ncp = np.zeros(N_NC)
    ncp[NC_HMIN] = h_min
    ncp[NC_H0] = h0_over_r
    ncp[NC_MU] = mu
    ncp[NC_L0] = l0
    ncp[NC_HAMAKER] = hamaker
    ncp[NC_Z0] = z0
    return ncp


@njit(cache=True)
def h0_gap(ncp, r_eff, r_cut):
    """Lubrication cut-off gap h0 = h0_over_r x r_cut [m] (``r_eff`` unused, kept so the
    cut-off rule can depend on the pair's shape)."""
    return ncp[NC_H0] * r_cut


@njit(cache=True)
def near_reach(near, ncp, r_eff, r_cut):
    """Gap below which this contact interacts at all: max(h0, h_min) [m]."""
    return max(h0_gap(ncp, r_eff, r_cut), ncp[NC_HMIN])


@njit(cache=True)
def clamped_impulse(law, ha, hb, h_lo, h_hi, r_eff, r_cut, mu, l0, table):
    """int_{hb}^{ha} g dh restricted to the lubrication area [h_lo, h_hi] [N s]."""
    a = min(max(ha, h_lo), h_hi)
    b = min(max(hb, h_lo), h_hi)
    if a == b:
        return 0.0
    return lub_impulse(law, a, b, r_eff, r_cut, mu, l0, table)


@njit(cache=True)
def path_velocity(law, h, v_pred, dt, m_eff, h_lo, h_hi, r_eff, r_cut, mu, l0, table):
    """Solve phi(v) = v - v_pred + int_h^{h + dt v} g dh / m_eff = 0 for v (relative normal
    velocity of the coming step, dh/dt sign; gaps clamped to [h_lo, h_hi]).

    phi is increasing (phi' = 1 + c g(h + dt v) >= 1, c = dt/m_eff), phi(0) = -v_pred and
    phi(v_pred) has the sign of v_pred: the root v* is unique, in [0, v_pred], and
    v* = v_pred / (1 + c gbar(s*)) with gbar(s) the mean of g over [h, h + s], s* = dt v*.

    Cheap step with an error bound (taken when the step stays inside [h_lo, h_hi]). With
    g0, g_m, g_1 = g at h, h + s/2, h + s for s = dt v_pred, the estimate is
    v_pred / (1 + c gS), gS = (g0 + 4 g_m + g_1)/6 (Simpson). Its error is bounded by
    |v_pred| c (E1 + E2):

    - E2 = (2/3) w, w = (g0 + g_1)/2 - g_m, bounds |gbar(s) - gS|: for g convex on the step
      the mean lies between the midpoint and trapezoid values (Hermite-Hadamard inequality),
      an interval of width w that contains gS. Every law of :mod:`cfddem.physics.near_contact`
      is convex in h except at the points where ``k1`` clamps K1 (h = 0.01 and 1 times a_cut);
      a step with w < 0 is not convex and is solved by Newton.
    - E1 = a (1 + a) |g_1 - g0|, a = c max(g0, g_1), bounds |gbar(s*) - gbar(s)|: g is
      monotone (all laws decrease with h), so |d gbar/ds| <= |g_1 - g0| / |s*| on [s*, s] and
      |s - s*| <= a |s|, |s| / |s*| <= 1 + a.

    Both are second order (E1 ~ (c g)^2 |dg/dh| |s|, E2 ~ |d2g/dh2| s^2 / 8). The estimate is
    returned when c (E1 + E2) <= ``PATH_FAST_TOL``; otherwise Newton's method, safeguarded by
    the bracket [0, v_pred], solves phi = 0 until its correction is below ``PATH_TOL``
    |v_pred| (the bracket only rejects a Newton step that leaves it, never replaces a
    converged one)."""
    if v_pred == 0.0:
        return 0.0
    h_end = h + dt * v_pred  # any root lies between h and h_end
    if (h <= h_lo and h_end <= h_lo) or (h >= h_hi and h_end >= h_hi):
        return v_pred
    c = dt / m_eff
    g0 = lub_resistance(law, min(max(h, h_lo), h_hi), r_eff, r_cut, mu, l0, table)
    lo = min(0.0, v_pred)
    hi = max(0.0, v_pred)
    v = v_pred / (1.0 + c * g0)  # backward-Euler guess, inside the bracket
    if h_lo <= h <= h_hi and h_lo <= h_end <= h_hi:
        g_m = lub_resistance(law, 0.5 * (h + h_end), r_eff, r_cut, mu, l0, table)
        g_1 = lub_resistance(law, h_end, r_eff, r_cut, mu, l0, table)
        w = 0.5 * (g0 + g_1) - g_m
        if w >= 0.0:
            v = v_pred / (1.0 + c * (g0 + 4.0 * g_m + g_1) / 6.0)
            a = c * max(g0, g_1)
            if c * (a * (1.0 + a) * abs(g_1 - g0) + 2.0 / 3.0 * w) <= PATH_FAST_TOL:
                return v
    tol = PATH_TOL * abs(v_pred)
    for _ in range(NEWTON_MAX_ITER):
        hn = h + dt * v
        phi = v - v_pred + clamped_impulse(law, hn, h, h_lo, h_hi, r_eff, r_cut, mu, l0,
                                           table) / m_eff
        if phi == 0.0:
            return v
        if phi > 0.0:
            hi = v
        else:
            lo = v
        if h_lo <= hn <= h_hi:
            dphi = 1.0 + c * lub_resistance(law, hn, r_eff, r_cut, mu, l0, table)
        else:
            dphi = 1.0
        step = phi / dphi
        if abs(step) <= tol:
            return min(max(v - step, lo), hi)
        vn = v - step
        if not (lo < vn < hi):
            vn = 0.5 * (lo + hi)
            if hi - lo <= tol:
                return vn
        v = vn
    return v


@njit(cache=True)
def near_contact_normal(ids, ncp, table, h, vn, r_eff, r_cut, m_eff, dt, f_other, hist,
                        hrow):
    """Normal near-contact force on i along en (positive = repulsive) [N] for gap h, relative
    normal velocity vn (= dh/dt) and this contact's other normal force ``f_other``; updates the
    passage record in row ``hrow`` of ``hist``."""
    h_min = ncp[NC_HMIN]
    h0 = h0_gap(ncp, r_eff, r_cut)
    if hist[hrow, _H_STATE] == 0.0:
        hist[hrow, _H_STATE] = 1.0
        hist[hrow, _H_VIN] = vn
        hist[hrow, _H_EVENT] = 0.0
    if h < h_min:
        hist[hrow, _H_STATE] = 2.0
    hist[hrow, _H_HPREV] = h
    f = 0.0
    if ncp[NC_HAMAKER] > 0.0 and h < h0:
        f -= vdw_force(h, r_eff, ncp[NC_HAMAKER], ncp[NC_Z0])
    law = ids[_M_LAW]
    if law == 0:
        return f
    mu = ncp[NC_MU]
    l0 = ncp[NC_L0]
    scheme = ids[_M_SCHEME]
    if scheme == SCHEME_PATH:
        v_pred = vn + dt * (f + f_other) / m_eff
        v_new = path_velocity(law, h, v_pred, dt, m_eff, h_min, h0, r_eff, r_cut, mu, l0,
                              table)
        return f + m_eff * (v_new - v_pred) / dt
    if h < h_min or h >= h0:
        return f
    g = lub_resistance(law, h, r_eff, r_cut, mu, l0, table)
    if scheme == SCHEME_EXPONENTIAL:
        return f - m_eff * vn * (1.0 - math.exp(-g * dt / m_eff)) / dt
    return f - g * vn


@njit(cache=True)
def record_exit(ids, hist, hrow, dx, dy, dz, vrx, vry, vrz, d2):
    """Store the exit velocity and close the passage record (if recording is on)."""
    if ids[_M_RECORD] != 0:
        inv = 1.0 / math.sqrt(d2)
        hist[hrow, _H_VOUT] = (vrx * dx + vry * dy + vrz * dz) * inv
        hist[hrow, _H_EVENT] = 2.0 if hist[hrow, _H_STATE] == 2.0 else 1.0
