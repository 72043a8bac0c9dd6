"""One contact (particle-particle or particle-wall) through the sub-model chain.

``contact_interaction`` is a numba point function: geometry once (normal, gap h, reduced
radius and mass, relative velocity), then the near-contact sub-model (lubrication, slip, vdW)
for h below its cut-off, then, for h < h_min, the solid contact (normal law with damping,
tangential history with Coulomb limit, optional rolling resistance) with the overlap measured
from the roughness-set minimum gap: ``delta = h_min - h``. It writes the force on i and the
torque parts into row ``orow`` of ``out`` (:data:`OUT_WIDTH` floats) and updates the contact
history row ``hrow`` of ``hist``.

Sign convention: the normal ``en`` points from j to i, ``v_n = (v_i - v_j) . en`` is negative
when approaching, ``out[orow, 0:3]`` is the force on i (j receives the opposite),
``out[orow, 3:6] = en x f_t`` (torque on i is ``-R_i en x f_t``, on j ``-R_j en x f_t``, LIGGGHTS
convention) and ``out[orow, 6:9]`` the rolling torque on i (j receives the opposite).
"""

from __future__ import annotations

import math

from numba import njit

from ..physics.contact import coulomb_tangential, normal_coeffs, rolling_torque

OUT_WIDTH = 9

# contact history columns (per neighbour-list slot, per particle-wall pair)
H_SX, H_SY, H_SZ = 0, 1, 2   # tangential spring elongation [m]
H_HPREV = 3                  # gap at the previous evaluation [m] (near-contact schemes)
H_STATE = 4                  # 0 out of range, 1 inside h0, 2 reached h_min (solid contact)
H_VIN = 5                    # normal velocity on entry at h0 [m/s] (< 0: approaching)
H_VOUT = 6                   # normal velocity on exit at h0 [m/s]
H_EVENT = 7                  # set to 1 at the step the pair left the lubrication range
N_HIST = 8


@njit(cache=True)
def solid_contact(normal, tangential, rolling, p0, p1, p2, p3, p4, p5, p6, p7, delta, r_eff,
                  m_eff, enx, eny, enz, vn, vrx, vry, vrz, wrx, wry, wrz, wlx, wly, wlz,
                  sx, sy, sz, dt):
    """Solid contact at overlap ``delta`` > 0 (scalars only, so it inlines into the loops).

    ``p0..p7`` are the material-pair constants in P_* column order (Y*, G*, -beta, mu, mu_r,
    k_n linear, k_t ratio, linear damping factor). Returns (f_c, f_el, ftx, fty, ftz, sx, sy,
    sz, mrx, mry, mrz): normal contact force along en (elastic + damping) and its elastic
    part [N], tangential force on i [N], updated spring elongation [m], rolling torque on i
    [N m]."""
    k_n, g_n, k_t, g_t = normal_coeffs(normal, p0, p1, p2, p5, p6, p7, delta, r_eff, m_eff)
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
    ftx, fty, ftz, sx, sy, sz = coulomb_tangential(tangential, p3, k_t, g_t, f_c, sx, sy, sz,
                                                   vtx, vty, vtz)
    mrx, mry, mrz = rolling_torque(rolling, p4, f_el, r_eff, wlx, wly, wlz)
    return f_c, f_el, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz


@njit(cache=True)
def contact_interaction(dx, dy, dz, d2, rsum, r_eff, m_eff, vrx, vry, vrz, wrx, wry, wrz,
                        wlx, wly, wlz, normal, tangential, rolling, p0, p1, p2, p3, p4, p5, p6,
                        p7, h_min, sx, sy, sz, dt):
    """Geometry and solid contact of one contact within range (scalars only).

    Parameters
    ----------
    dx, dy, dz, d2 : float
        x_i - x_j [m] (a wall: twice the signed distance along its normal) and its square.
    rsum, r_eff, m_eff : float
        Sum of radii (wall: R + distance), reduced radius [m], reduced mass [kg] (wall: m).
    vr*, wr*, wl* : float
        v_i - v_j [m/s]; R_i w_i + R_j w_j [m/s]; w_i - w_j [rad/s].
    normal, tangential, rolling, p0..p7 : int, float
        Sub-model ids and material-pair constants (see :func:`solid_contact`).
    h_min : float
        Gap at which the solid contact engages [m] (0 when dry).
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
    fn, _f_el, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz = solid_contact(
        normal, tangential, rolling, p0, p1, p2, p3, p4, p5, p6, p7, delta, r_eff, m_eff,
        enx, eny, enz, vn, vrx, vry, vrz, wrx, wry, wrz, wlx, wly, wlz, sx, sy, sz, dt)
    return enx, eny, enz, h, vn, delta, fn, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz


@njit(cache=True)
def store_contact(hist, hrow, out, orow, enx, eny, enz, fn, ftx, fty, ftz, sx, sy, sz, mrx,
                  mry, mrz):
    """Write one contact's elongation into ``hist[hrow]`` and force/torque parts into
    ``out[orow]`` (layout in the module docstring)."""
    hist[hrow, H_SX] = sx
    hist[hrow, H_SY] = sy
    hist[hrow, H_SZ] = sz
    out[orow, 0] = fn * enx + ftx
    out[orow, 1] = fn * eny + fty
    out[orow, 2] = fn * enz + ftz
    out[orow, 3] = eny * ftz - enz * fty
    out[orow, 4] = enz * ftx - enx * ftz
    out[orow, 5] = enx * fty - eny * ftx
    out[orow, 6] = mrx
    out[orow, 7] = mry
    out[orow, 8] = mrz


@njit(cache=True)
def close_contact(hist, hrow, out, orow):
    """A contact out of range: clear its history state and elongation and its output row."""
    hist[hrow, H_STATE] = 0.0
    hist[hrow, H_SX] = 0.0
    hist[hrow, H_SY] = 0.0
    hist[hrow, H_SZ] = 0.0
    for k in range(OUT_WIDTH):
        out[orow, k] = 0.0
