"""One contact (particle-particle or particle-wall) through the sub-model chain.

``contact_interaction`` is a numba point function: geometry once (normal, gap h, reduced
radius and mass, relative velocity), then the near-contact sub-model (lubrication, slip, vdW)
for h below its cut-off, then, for h < h_min, the solid contact (normal law with damping,
tangential history with Coulomb limit, optional rolling resistance) with the overlap measured
from the roughness-set minimum gap: ``delta = h_min - h``. The loop kernels add the result to
the particles' force and torque sums (:func:`deposit_pair` for a pair) and keep the contact
history (:func:`store_elongation`, :func:`close_contact`).

Sign convention: the normal ``en`` points from j to i, ``v_n = (v_i - v_j) . en`` is negative
when approaching; ``f_n en + f_t`` is the force on i (j receives the opposite), the torque on
i is ``-R_i en x f_t + M_r`` and on j ``-R_j en x f_t - M_r`` (LIGGGHTS convention; M_r: rolling
resistance on i).
"""

from __future__ import annotations

import math

from numba import njit

from ..physics.contact import (
    P_BETA,
    P_DAMP_LIN,
    P_DAMP_T,
    P_FRICTION,
    P_GEFF,
    P_KN_LIN,
    P_KT_RATIO,
    P_ROLLING_FRICTION,
    P_YEFF,
    coulomb_tangential,
    normal_coeffs,
    rolling_torque,
)
from ..physics.near_contact import vdw_force
from .layout import H_SX, H_SY, H_SZ


@njit(cache=True, error_model="numpy", inline="always")
def solid_contact(normal, tangential, rolling, pp, row, delta, r_eff, m_eff, enx, eny, enz, vn,
                  vrx, vry, vrz, wrx, wry, wrz, wlx, wly, wlz, sx, sy, sz, dt, f_adh):
    """Solid contact at overlap ``delta`` > 0 (scalars only, so it inlines into the loops).

    ``pp[row]`` holds the material-pair constants (columns P_* of
    :mod:`cfddem.physics.contact`). ``f_adh`` >= 0 is the adhesive (van der Waals) force
    pulling the contact together [N]; it raises the Coulomb limit to friction |f_c + f_adh|:
    the critical normal force of an adhesive contact is the net normal force plus twice the
    pull-off force (Thornton & Yin 1991; Marshall 2009, J. Comput. Phys. 228, 1541, eq. 31;
    LAMMPS ``pair granular`` ``Fncrit = |F_ne + 2 F_pulloff|``), and the net normal force here
    is f_c - f_adh. Returns (f_c, f_el, ftx, fty, ftz, sx, sy, sz, mrx, mry,
    mrz): normal contact force along en (elastic + damping) and its elastic part [N],
    tangential force on i [N], updated spring elongation [m], rolling torque on i [N m]."""
    k_n, g_n, k_t, g_t = normal_coeffs(normal, pp[row, P_YEFF], pp[row, P_GEFF],
                                       pp[row, P_BETA], pp[row, P_KN_LIN],
                                       pp[row, P_KT_RATIO], pp[row, P_DAMP_LIN],
                                       pp[row, P_DAMP_T], delta, r_eff, m_eff)
    f_el = k_n * delta
    f_c = f_el - g_n * vn
    # tangential relative velocity at the contact point, incl. rotation (LIGGGHTS)
    vtx = vrx - vn * enx - (wry * enz - wrz * eny)
    vty = vry - vn * eny - (wrz * enx - wrx * enz)
    vtz = vrz - vn * enz - (wrx * eny - wry * enx)
    sx += vtx * dt
    sy += vty * dt
    sz += vtz * dt
    sn = sx * enx + sy * eny + sz * enz
    sx -= sn * enx
    sy -= sn * eny
    sz -= sn * enz
    ftx, fty, ftz, sx, sy, sz = coulomb_tangential(tangential, pp[row, P_FRICTION], k_t, g_t,
                                                   f_c + f_adh, sx, sy, sz, vtx, vty, vtz)
    mrx, mry, mrz = rolling_torque(rolling, pp[row, P_ROLLING_FRICTION], f_el, r_eff,
                                   wlx, wly, wlz)
    return f_c, f_el, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz


@njit(cache=True, error_model="numpy", inline="always")
def solid_normal_force(normal, pp, row, delta, r_eff, m_eff, vn):
    """Normal solid-contact force along en at overlap ``delta`` > 0 (elastic + damping) [N],
    the ``f_c`` of :func:`solid_contact` from the same formulas, so the two agree to the bit:
    the near-contact list's path scheme needs it as the contact's other normal force."""
    k_n, g_n, _k_t, _g_t = normal_coeffs(normal, pp[row, P_YEFF], pp[row, P_GEFF],
                                         pp[row, P_BETA], pp[row, P_KN_LIN],
                                         pp[row, P_KT_RATIO], pp[row, P_DAMP_LIN],
                                         pp[row, P_DAMP_T], delta, r_eff, m_eff)
    return k_n * delta - g_n * vn


@njit(cache=True, error_model="numpy", inline="always")
def contact_interaction(dx, dy, dz, d2, rsum, r_eff, m_eff, vrx, vry, vrz, wrx, wry, wrz,
                        wlx, wly, wlz, normal, tangential, rolling, pp, row, h_min, hamaker, z0,
                        sx, sy, sz, dt):
    """Geometry and solid contact of one contact within range (scalars only).

    Parameters
    ----------
    dx, dy, dz, d2 : float
        x_i - x_j [m] (a wall: twice the signed distance along its normal) and its square.
    rsum, r_eff, m_eff : float
        Sum of radii (wall: R + distance), reduced radius [m], reduced mass [kg] (wall: m).
    vr*, wr*, wl* : float
        v_i - v_j [m/s]; R_i w_i + R_j w_j [m/s]; w_i - w_j [rad/s].
    normal, tangential, rolling, pp, row : int, array, int
        Sub-model ids and the material-pair constants ``pp[row]`` (see :func:`solid_contact`).
    h_min : float
        Gap at which the solid contact engages [m] (0 when dry).
    hamaker, z0 : float
        Hamaker constant [J] (0: no adhesion) and vdW floor [m]: the attraction at the gap
        (held at its h_min value in contact, see :mod:`cfddem.dem.near`) enters the Coulomb
        limit of the solid contact (:func:`solid_contact`).
    sx, sy, sz : float
        Tangential spring elongation from the history [m].

    Returns
    -------
    (enx, eny, enz, h, vn, delta, fn, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz): unit normal
    (j to i), gap [m], normal velocity [m/s], overlap from h_min [m], normal contact force
    along en [N], tangential force on i [N], elongation (0 out of contact) [m], rolling torque
    on i [N m].
    """
    d = math.sqrt(d2)
    inv = 1.0 / d
    enx = dx * inv
    eny = dy * inv
    enz = dz * inv
    h = d - rsum
    vn = vrx * enx + vry * eny + vrz * enz
    delta = h_min - h
    if delta <= 0.0:
        return enx, eny, enz, h, vn, delta, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    f_adh = vdw_force(max(h, h_min), r_eff, hamaker, z0) if hamaker > 0.0 else 0.0
    fn, _f_el, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz = solid_contact(
        normal, tangential, rolling, pp, row, delta, r_eff, m_eff, enx, eny, enz, vn, vrx,
        vry, vrz, wrx, wry, wrz, wlx, wly, wlz, sx, sy, sz, dt, f_adh)
    return enx, eny, enz, h, vn, delta, fn, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz


@njit(cache=True, inline="always")
def deposit_normal(f, i, j, fnx, fny, fnz):
    """Add a central pair force (on i; j receives the opposite) to particles i and j."""
    f[i, 0] += fnx
    f[i, 1] += fny
    f[i, 2] += fnz
    f[j, 0] -= fnx
    f[j, 1] -= fny
    f[j, 2] -= fnz


@njit(cache=True, inline="always")
def deposit_pair(f, t, i, j, ri, rj, enx, eny, enz, fn, ftx, fty, ftz, mrx, mry, mrz):
    """Add one pair contact's force and torques to particles i and j (convention above)."""
    fx = fn * enx + ftx
    fy = fn * eny + fty
    fz = fn * enz + ftz
    cx = eny * ftz - enz * fty
    cy = enz * ftx - enx * ftz
    cz = enx * fty - eny * ftx
    f[i, 0] += fx
    f[i, 1] += fy
    f[i, 2] += fz
    f[j, 0] -= fx
    f[j, 1] -= fy
    f[j, 2] -= fz
    t[i, 0] += -ri * cx + mrx
    t[i, 1] += -ri * cy + mry
    t[i, 2] += -ri * cz + mrz
    t[j, 0] += -rj * cx - mrx
    t[j, 1] += -rj * cy - mry
    t[j, 2] += -rj * cz - mrz


@njit(cache=True, inline="always")
def store_elongation(hist, hrow, sx, sy, sz):
    """Write one contact's tangential spring elongation into ``hist[hrow]``."""
    hist[hrow, H_SX] = sx
    hist[hrow, H_SY] = sy
    hist[hrow, H_SZ] = sz


@njit(cache=True)
def close_contact(hist, hrow):
    """A contact out of range: clear its whole history row (state, elongation, passage)."""
    for k in range(hist.shape[1]):
        hist[hrow, k] = 0.0
