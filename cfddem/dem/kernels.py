"""Loop kernels of the DEM step: pair forces into neighbour-list slots, gather + walls + kick,
kick + drift. Only these loop over particles; the per-contact maths is in
:mod:`cfddem.dem.interaction` (point functions).

Race freedom: ``pair_forces`` runs ``prange`` over particles i and writes only the slots of
i's half list; ``gather_kick`` runs ``prange`` over particles and each iteration reads the
slots where its particle is i (own slots) or j (reverse index) and writes only its own rows.
No shared array is ever incremented from parallel iterations.
"""

from __future__ import annotations

import math

from numba import njit, prange

from .flags import FLAG_LEFT_DOMAIN, FLAG_NAN, FLAG_OVERLAP, raise_flag
from .interaction import (
    H_STATE,
    H_SX,
    H_SY,
    H_SZ,
    OUT_WIDTH,
    close_contact,
    contact_interaction,
    store_contact,
)
from .near import NC_HMIN, near_contact_normal, near_reach, record_exit

# model_ids columns
M_NORMAL, M_TANGENTIAL, M_ROLLING, M_NEAR, M_LAW, M_SCHEME, M_RECORD = range(7)
N_MODEL_IDS = 7


@njit(cache=True, parallel=True)
def pair_forces(x, v, w, radius, mass, mat, nl_start, nl_j, hist, out, pp, n_mat,
                model_ids, ncp, nct, dt, max_overlap, flags, fvals):
    """Evaluate every half-list pair (i < j); write the force on i and torque parts into
    ``out[slot]`` (see :data:`cfddem.dem.interaction.OUT_WIDTH`) and update ``hist[slot]``."""
    n = x.shape[0]
    table = nct[0]
    normal, tangential, rolling = model_ids[M_NORMAL], model_ids[M_TANGENTIAL], \
        model_ids[M_ROLLING]
    near = model_ids[M_NEAR]
    h_min = ncp[NC_HMIN] if near != 0 else 0.0
    for i in prange(n):
        ri = radius[i]
        for s in range(nl_start[i], nl_start[i + 1]):
            j = nl_j[s]
            rj = radius[j]
            r_eff = ri * rj / (ri + rj)
            r_cut = min(ri, rj)
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            dz = x[i, 2] - x[j, 2]
            d2 = dx * dx + dy * dy + dz * dz
            lim = ri + rj + (near_reach(near, ncp, r_eff, r_cut) if near != 0 else 0.0)
            vrx = v[i, 0] - v[j, 0]
            vry = v[i, 1] - v[j, 1]
            vrz = v[i, 2] - v[j, 2]
            if d2 >= lim * lim:
                if hist[s, H_STATE] != 0.0:
                    if near != 0:
                        record_exit(model_ids, hist, s, dx, dy, dz, vrx, vry, vrz, d2)
                    close_contact(hist, s, out, s)
                else:
                    for k in range(OUT_WIDTH):
                        out[s, k] = 0.0
                continue
            m_eff = mass[i] * mass[j] / (mass[i] + mass[j])
            row = mat[i] * n_mat + mat[j]
            enx, eny, enz, h, vn, delta, fn, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz = \
                contact_interaction(
                    dx, dy, dz, d2, ri + rj, r_eff, m_eff, vrx, vry, vrz,
                    ri * w[i, 0] + rj * w[j, 0], ri * w[i, 1] + rj * w[j, 1],
                    ri * w[i, 2] + rj * w[j, 2], w[i, 0] - w[j, 0], w[i, 1] - w[j, 1],
                    w[i, 2] - w[j, 2], normal, tangential, rolling, pp[row, 0], pp[row, 1],
                    pp[row, 2], pp[row, 3], pp[row, 4], pp[row, 5], pp[row, 6], pp[row, 7],
                    h_min, hist[s, H_SX], hist[s, H_SY], hist[s, H_SZ], dt)
            if delta > max_overlap * r_cut:
                raise_flag(flags, fvals, FLAG_OVERLAP, i, j, delta / r_cut)
            if near != 0:
                fn += near_contact_normal(model_ids, ncp, table, h, vn, r_eff, r_cut, m_eff, dt,
                                          fn, hist, s)
            else:
                hist[s, H_STATE] = 2.0
            store_contact(hist, s, out, s, enx, eny, enz, fn, ftx, fty, ftz, sx, sy, sz, mrx,
                          mry, mrz)


@njit(cache=True, parallel=True)
def gather_kick(x, v, w, f, t, radius, mass, inertia, mat, nl_start, rev_start, rev_slot, out,
                wall_n, wall_d, wall_mat, whist, wout, pp, n_mat, model_ids, ncp, nct, f_ext,
                has_ext, gx, gy, gz, tmask, rmask, dt, kick, max_overlap, flags, fvals):
    """Sum pair slots, wall contacts, gravity and external forces into ``f``, ``t``; then the
    closing half kick ``v += kick dt/2 f/m``, ``w += kick dt/2 t/I`` (masked by the mode's
    DOFs; ``kick`` = 0 evaluates forces only, e.g. at set-up).
    ``whist`` and ``wout`` have one row per (particle i, wall k): i * n_walls + k.
    A wall acts as partner j at twice the signed distance (mirror image): r_eff = r_cut = R_i,
    m_eff = m_i."""
    n = x.shape[0]
    n_walls = wall_d.shape[0]
    half = 0.5 * dt * kick
    table = nct[1]
    normal, tangential, rolling = model_ids[M_NORMAL], model_ids[M_TANGENTIAL], \
        model_ids[M_ROLLING]
    near = model_ids[M_NEAR]
    h_min = ncp[NC_HMIN] if near != 0 else 0.0
    for i in prange(n):
        ri = radius[i]
        mi = mass[i]
        fx = mi * gx
        fy = mi * gy
        fz = mi * gz
        tx = 0.0
        ty = 0.0
        tz = 0.0
        if has_ext:
            fx += f_ext[i, 0]
            fy += f_ext[i, 1]
            fz += f_ext[i, 2]
        for s in range(nl_start[i], nl_start[i + 1]):
            fx += out[s, 0]
            fy += out[s, 1]
            fz += out[s, 2]
            tx += -ri * out[s, 3] + out[s, 6]
            ty += -ri * out[s, 4] + out[s, 7]
            tz += -ri * out[s, 5] + out[s, 8]
        for k in range(rev_start[i], rev_start[i + 1]):
            s = rev_slot[k]
            fx -= out[s, 0]
            fy -= out[s, 1]
            fz -= out[s, 2]
            tx += -ri * out[s, 3] - out[s, 6]
            ty += -ri * out[s, 4] - out[s, 7]
            tz += -ri * out[s, 5] - out[s, 8]
        reach = near_reach(near, ncp, ri, ri) if near != 0 else 0.0
        for k in range(n_walls):
            dist = x[i, 0] * wall_n[k, 0] + x[i, 1] * wall_n[k, 1] + x[i, 2] * wall_n[k, 2] \
                - wall_d[k]
            row = i * n_walls + k
            if dist - ri >= reach:
                if whist[row, H_STATE] != 0.0:
                    if near != 0:
                        record_exit(model_ids, whist, row, wall_n[k, 0], wall_n[k, 1],
                                    wall_n[k, 2], v[i, 0], v[i, 1], v[i, 2], 1.0)
                    close_contact(whist, row, wout, row)
                continue
            prow = mat[i] * n_mat + wall_mat
            enx, eny, enz, h, vn, delta, fn, ftx, fty, ftz, sx, sy, sz, mrx, mry, mrz = \
                contact_interaction(
                    2.0 * dist * wall_n[k, 0], 2.0 * dist * wall_n[k, 1],
                    2.0 * dist * wall_n[k, 2], 4.0 * dist * dist, ri + dist, ri, mi,
                    v[i, 0], v[i, 1], v[i, 2], ri * w[i, 0], ri * w[i, 1], ri * w[i, 2],
                    w[i, 0], w[i, 1], w[i, 2], normal, tangential, rolling, pp[prow, 0],
                    pp[prow, 1], pp[prow, 2], pp[prow, 3], pp[prow, 4], pp[prow, 5],
                    pp[prow, 6], pp[prow, 7], h_min, whist[row, H_SX], whist[row, H_SY],
                    whist[row, H_SZ], dt)
            if delta > max_overlap * ri:
                raise_flag(flags, fvals, FLAG_OVERLAP, i, -2 - k, delta / ri)
            if near != 0:
                fn += near_contact_normal(model_ids, ncp, table, h, vn, ri, ri, mi, dt, fn,
                                          whist, row)
            else:
                whist[row, H_STATE] = 2.0
            store_contact(whist, row, wout, row, enx, eny, enz, fn, ftx, fty, ftz, sx, sy, sz,
                          mrx, mry, mrz)
            fx += wout[row, 0]
            fy += wout[row, 1]
            fz += wout[row, 2]
            tx += -ri * wout[row, 3] + wout[row, 6]
            ty += -ri * wout[row, 4] + wout[row, 7]
            tz += -ri * wout[row, 5] + wout[row, 8]
        if not (math.isfinite(fx) and math.isfinite(fy) and math.isfinite(fz)
                and math.isfinite(tx) and math.isfinite(ty) and math.isfinite(tz)):
            raise_flag(flags, fvals, FLAG_NAN, i, -1, fx + fy + fz)
        f[i, 0] = fx
        f[i, 1] = fy
        f[i, 2] = fz
        t[i, 0] = tx
        t[i, 1] = ty
        t[i, 2] = tz
        a = half / mi
        v[i, 0] += a * fx * tmask[0]
        v[i, 1] += a * fy * tmask[1]
        v[i, 2] += a * fz * tmask[2]
        b = half / inertia[i]
        w[i, 0] += b * tx * rmask[0]
        w[i, 1] += b * ty * rmask[1]
        w[i, 2] += b * tz * rmask[2]


@njit(cache=True, parallel=True)
def kick_drift(x, v, w, f, t, mass, inertia, x_ref, tmask, rmask, dt, lo, hi, flags, fvals):
    """Opening half kick and drift of velocity Verlet; returns the largest squared
    displacement since the last neighbour build (``x_ref``) and flags particles whose centre
    left the box [lo, hi]."""
    n = x.shape[0]
    half = 0.5 * dt
    d2max = 0.0
    for i in prange(n):
        a = half / mass[i]
        b = half / inertia[i]
        vx = v[i, 0] + a * f[i, 0] * tmask[0]
        vy = v[i, 1] + a * f[i, 1] * tmask[1]
        vz = v[i, 2] + a * f[i, 2] * tmask[2]
        v[i, 0] = vx
        v[i, 1] = vy
        v[i, 2] = vz
        w[i, 0] += b * t[i, 0] * rmask[0]
        w[i, 1] += b * t[i, 1] * rmask[1]
        w[i, 2] += b * t[i, 2] * rmask[2]
        px = x[i, 0] + dt * vx
        py = x[i, 1] + dt * vy
        pz = x[i, 2] + dt * vz
        x[i, 0] = px
        x[i, 1] = py
        x[i, 2] = pz
        if not (lo[0] <= px <= hi[0] and lo[1] <= py <= hi[1] and lo[2] <= pz <= hi[2]):
            raise_flag(flags, fvals, FLAG_LEFT_DOMAIN, i, -1, 0.0)
        ex = px - x_ref[i, 0]
        ey = py - x_ref[i, 1]
        ez = pz - x_ref[i, 2]
        d2max = max(d2max, ex * ex + ey * ey + ez * ez)
    return d2max


@njit(cache=True)
def run_steps(n_steps, x, v, w, f, t, radius, mass, inertia, mat, nl_start, nl_j, hist, out,
              rev_start, rev_slot, wall_n, wall_d, wall_mat, whist, wout, pp, n_mat, model_ids,
              ncp, nct, f_ext, has_ext, gx, gy, gz, tmask, rmask, dt, lo, hi, x_ref,
              half_skin2, max_overlap, flags, fvals):
    """Up to ``n_steps`` velocity-Verlet steps without returning to Python.

    Returns (steps done, rebuild needed). It stops early after a drift that moved a particle
    more than half the skin (the caller rebuilds the list, then evaluates the forces of that
    step) or when a kernel set a failure flag."""
    for k in range(n_steps):
        d2 = kick_drift(x, v, w, f, t, mass, inertia, x_ref, tmask, rmask, dt, lo, hi, flags,
                        fvals)
        if flags[0] != 0:
            return k + 1, False
        if d2 > half_skin2:
            return k + 1, True
        pair_forces(x, v, w, radius, mass, mat, nl_start, nl_j, hist, out, pp, n_mat,
                    model_ids, ncp, nct, dt, max_overlap, flags, fvals)
        gather_kick(x, v, w, f, t, radius, mass, inertia, mat, nl_start, rev_start, rev_slot,
                    out, wall_n, wall_d, wall_mat, whist, wout, pp, n_mat, model_ids, ncp, nct,
                    f_ext, has_ext, gx, gy, gz, tmask, rmask, dt, 1.0, max_overlap, flags,
                    fvals)
        if flags[0] != 0:
            return k + 1, False
    return n_steps, False
