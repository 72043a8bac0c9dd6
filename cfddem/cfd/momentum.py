"""Assembly of the staggered momentum equations (numba loop kernel + point functions).

One kernel serves both components. It works in a frame ``(a, b)``: ``a`` is the direction
of the velocity component ``q`` being assembled, ``b`` the other one, and ``w`` is the
other component. For ``u``: ``a = x``, ``q = u`` (``(nx+1, ny)``), ``w = v``. For ``v`` the
caller passes every array transposed (``a = y``), so ``q = v.T`` and ``w = u.T``.

Discretisation of model A (volume-averaged, pressure shared between phases) on the face
control volume of ``q`` (volume ``V``, the half cell on an outlet face):

    (eps^n rho V / dt) (q - q^n) + sum_f F_f (q_f - q_P)
        = sum_f eps_f mu A_f dq/dn - eps_P A (p_+ - p_-) + eps_P rho g_a V
          - beta V q + src V

i.e. Patankar's non-conservative form of d(eps rho q)/dt + div(eps rho u q) (the
conservative form minus q_P times the discrete continuity of the control volume), with
``F_f = rho eps_f u_f A_f`` interpolated from the pressure-cell fluxes. The viscous term is
div(eps mu grad q) (the transpose part of the stress is dropped; it vanishes for eps = 1 and
a divergence-free field). Convection is first-order upwind in the matrix; the van Leer TVD
face value (a bounded second-order scheme) enters by deferred correction
``-sum_f F_f (q_f^TVD - q_f^UD)`` on the right-hand side, falling back to upwind where the
far-upwind node is outside the grid.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .boundary import INLET, OUTLET, PERIODIC, WALL
from .options import CONVECTION_SCHEMES

CONVECTION_IDS = {name: i for i, name in enumerate(CONVECTION_SCHEMES)}
"""Convection scheme name (``SolverOptions.convection``, one of ``CONVECTION_SCHEMES``) ->
kernel id."""
VANLEER = CONVECTION_IDS["vanleer"]


@njit(cache=True)
def van_leer_excess(flux, q_up, q_c_pos, q_d_pos, q_up_neg, has_up_pos, has_up_neg):
    """TVD minus upwind face value ``q_f^TVD - q_f^UD`` on a face between two nodes.

    ``q_c_pos`` / ``q_d_pos`` are the nodes behind / ahead of the face in the + direction,
    ``q_up`` the node behind ``q_c_pos`` and ``q_up_neg`` the node ahead of ``q_d_pos``.
    Van Leer (1974) limiter psi(r) = (r + |r|) / (1 + |r|); face value
    q_C + psi(r) (q_D - q_C) / 2 with r = (q_C - q_U) / (q_D - q_C).
    """
    pos = flux >= 0.0
    up = (q_c_pos - q_up) if pos else (q_d_pos - q_up_neg)       # q_C - q_U
    down = (q_d_pos - q_c_pos) if pos else (q_c_pos - q_d_pos)   # q_D - q_C
    ok = has_up_pos if pos else has_up_neg
    # psi(r) (q_D - q_C) / 2 with r = up / down equals, for r > 0, the harmonic form
    # up down / (up + down), and 0 for r <= 0; written with selects instead of branches
    # (the signs are data-dependent and mispredict)
    prod = up * down
    den = up + down
    val = max(prod, 0.0) / (den if den != 0.0 else 1.0)
    return val if ok else 0.0


@njit(cache=True)
def assemble_momentum(q, w, p, step, frame, bcs, choice, rows):
    """Fill the 5-point rows ``vals[r] = [a_P/alpha, -a_W, -a_E, -a_S, -a_N]`` and ``rhs``
    in one pass: the reference of :func:`momentum_static` + :func:`momentum_rows`, which the
    solver runs (tests/cfd/test_cfd_kernels.py checks they agree).

    Row ``r = i * nb + j`` is face ``(i, j)`` of ``q`` (``(na+1, nb)``); ``w`` is the other
    component, ``p`` the pressure. Blocks (:mod:`cfddem.cfd.blocks`): ``step`` (StepTerms),
    ``frame`` (Frame), ``bcs`` (MomentumBC: codes ``[lo_a, hi_a, lo_b, hi_b]``, fixed normal
    values on the a-sides, tangential values on the b-sides, outlet pressures), ``choice``
    (SchemeChoice) and the outputs ``rows`` (MomentumRows): also the pressure-correction
    coefficient ``d`` (m^2 s / kg, zero on fixed faces) and the unrelaxed diagonal ``ap0``
    (kg/s, zero on fixed rows; normalises residuals).
    """
    na1, nb = q.shape
    na = na1 - 1
    bc = bcs.bc
    per_a = bc[0] == PERIODIC
    vals, rhs, d, ap0 = rows.vals, rows.rhs, rows.d, rows.ap0
    for i in range(na1):
        for j in range(nb):
            r = i * nb + j
            for s in range(5):
                vals[r, s] = 0.0
            d[r] = 0.0
            lo_out = (not per_a) and i == 0 and bc[0] == OUTLET
            hi_out = (not per_a) and i == na and bc[1] == OUTLET
            fixed = (not per_a) and ((i == 0 and not lo_out) or (i == na and not hi_out))
            if fixed:
                vals[r, 0] = 1.0
                rhs[r] = bcs.qn_lo[j] if i == 0 else bcs.qn_hi[j]
                ap0[r] = 0.0
                continue
            if per_a and i == na:
                # periodic twin of face 0: q[na] - q[0] = 0 (W slot points at face 0)
                vals[r, 0] = 1.0
                vals[r, 1] = -1.0
                rhs[r] = 0.0
                ap0[r] = 0.0
                continue
            # cells west (iw) and east (ie) of the face; -1 when outside (outlet half-CV)
            iw = i - 1
            ie = i
            if per_a and i == 0:
                iw = na - 1
            if lo_out:
                iw = -1
            if hi_out:
                ie = -1
            _free_row(q, w, p, step, frame, bcs, choice, rows, i, j, iw, ie, lo_out or hi_out)


@njit(cache=True, inline="always")
def _free_row(q, w, p, step, frame, bcs, choice, rows, i, j, iw, ie, half):
    """Row of the free face ``(i, j)`` between cells ``iw`` and ``ie`` (-1: outside, the
    half control volume at an outlet) for :func:`assemble_momentum`: upwind coefficients
    from the fluxes and conductances, transient and drag diagonal, sources, pressure force,
    deferred correction and under-relaxation."""
    na1, nb = q.shape
    na = na1 - 1
    bc = bcs.bc
    per_a = bc[0] == PERIODIC
    per_b = bc[2] == PERIODIC
    eps, rho = step.eps, frame.rho
    ab = frame.db * frame.depth   # face area normal to a
    vol_full = frame.da * frame.db * frame.depth
    vol = 0.5 * vol_full if half else vol_full
    frac = 0.5 if half else 1.0
    eps_f = _eps_aface(eps, i, j, per_a)
    eps_fo = _eps_aface(step.eps_old, i, j, per_a)
    fw, fe, dw, de = _a_fluxes(q, eps, frame, i, j, iw, ie, per_a)
    fs, fn, ds, dn, a_sb, a_nb, south_bnd, north_bnd = _b_fluxes(w, eps, frame, bc, j, iw, ie,
                                                                 frac, per_b)
    # upwind neighbour coefficients (zero gradient across an outlet face)
    aw = dw + max(fw, 0.0) if iw >= 0 else 0.0
    ae = de + max(-fe, 0.0) if ie >= 0 else 0.0
    as_ = ds + max(fs, 0.0) if not south_bnd else 0.0
    an = dn + max(-fn, 0.0) if not north_bnd else 0.0
    a_tr = rho * eps_fo * vol * step.inv_dt
    ap = aw + ae + as_ + an + a_sb + a_nb + a_tr + step.beta[i, j] * vol
    b = a_tr * step.q_old[i, j] + step.src[i, j] * vol + eps_f * rho * step.g_a * vol
    b += a_sb * bcs.qt_lo[i] + a_nb * bcs.qt_hi[i]
    p_minus = p[iw, j] if iw >= 0 else bcs.p_lo
    p_plus = p[ie, j] if ie >= 0 else bcs.p_hi
    b += eps_f * ab * (p_minus - p_plus)
    if choice.scheme == VANLEER:
        b -= _dc_a(q, i, j, fe, fw, iw, ie, na, per_a)
        b -= _dc_b(q, i, j, fn, fs, nb, per_b)
    alpha = choice.alpha
    ap_r = ap / alpha
    b += (1.0 - alpha) * ap_r * q[i, j]
    r = i * nb + j
    vals, rhs = rows.vals, rows.rhs
    vals[r, 0] = ap_r
    vals[r, 1] = -aw
    vals[r, 2] = -ae
    vals[r, 3] = -as_
    vals[r, 4] = -an
    rhs[r] = b
    rows.ap0[r] = ap
    denom = ap_r - (aw + ae + as_ + an) if choice.simplec else ap_r
    rows.d[r] = eps_f * ab / denom


@njit(cache=True, inline="always")
def _a_fluxes(q, eps, frame, i, j, iw, ie, per_a):
    """Mass fluxes (positive along +a) through the west and east faces of the control
    volume of ``q[i, j]`` and their diffusion conductances: (f_w, f_e, d_w, d_e)."""
    na = q.shape[0] - 1
    rho, mu, da = frame.rho, frame.mu, frame.da
    ab = frame.db * frame.depth
    # neighbour q-node indices along a (wrapping for periodic)
    im = i - 1
    ip = i + 1
    if per_a:
        im = (i - 1) % na
        ip = (i + 1) % na
    fq_p = rho * _eps_aface(eps, i, j, per_a) * q[i, j] * ab
    dw = 0.0
    de = 0.0
    if iw >= 0:
        fw = 0.5 * (rho * _eps_aface(eps, im, j, per_a) * q[im, j] * ab + fq_p)
        dw = mu * eps[iw, j] * ab / da
    else:
        fw = fq_p
    if ie >= 0:
        fe = 0.5 * (fq_p + rho * _eps_aface(eps, ip, j, per_a) * q[ip, j] * ab)
        de = mu * eps[ie, j] * ab / da
    else:
        fe = fq_p
    return fw, fe, dw, de


@njit(cache=True, inline="always")
def _b_fluxes(w, eps, frame, bc, j, iw, ie, frac, per_b):
    """Mass fluxes through the south (j) and north (j+1) faces of the control volume, their
    diffusion conductances (corner void fraction) and the conductances to a wall or inlet
    on the b-sides: (f_s, f_n, d_s, d_n, a_sb, a_nb, south boundary, north boundary)."""
    nb = eps.shape[1]
    rho, mu, db = frame.rho, frame.mu, frame.db
    aa = frame.da * frame.depth   # face area normal to b
    fs = 0.0
    fn = 0.0
    for ic in (iw, ie):
        if ic >= 0:
            fs += 0.5 * rho * _eps_bface(eps, ic, j, per_b) * w[ic, j] * aa
            fn += 0.5 * rho * _eps_bface(eps, ic, j + 1, per_b) * w[ic, j + 1] * aa
    jm = j - 1
    jp = j + 1
    if per_b:
        jm = (j - 1) % nb
        jp = (j + 1) % nb
    ds = 0.0
    dn = 0.0
    a_sb = 0.0
    a_nb = 0.0
    south_bnd = (not per_b) and j == 0
    north_bnd = (not per_b) and j == nb - 1
    eps_s, eps_n = _eps_corners(eps, iw, ie, j, jm, jp, south_bnd, north_bnd)
    if south_bnd:
        if bc[2] == WALL or bc[2] == INLET:
            a_sb = 2.0 * mu * eps_s * aa * frac / db + max(fs, 0.0)
    else:
        ds = mu * eps_s * aa * frac / db
    if north_bnd:
        if bc[3] == WALL or bc[3] == INLET:
            a_nb = 2.0 * mu * eps_n * aa * frac / db + max(-fn, 0.0)
    else:
        dn = mu * eps_n * aa * frac / db
    return fs, fn, ds, dn, a_sb, a_nb, south_bnd, north_bnd


# row kinds and flags of momentum_static / momentum_rows
ROW_FREE, ROW_FIXED, ROW_TWIN = 0, 1, 2
HAS_W, HAS_E, S_BND, N_BND, S_WALL, N_WALL = 1, 2, 4, 8, 16, 32
N_STATIC = 9


@njit(cache=True)
def momentum_static(step, frame, bcs, tables):
    """The parts of :func:`assemble_momentum` that stay fixed over a time step's iterations.

    Writes into ``tables`` (MomentumTables of :mod:`cfddem.cfd.blocks`; ``step``, ``frame``,
    ``bcs`` as in :func:`assemble_momentum`) per row ``r``: ``kind`` (free, fixed value, periodic
    twin), ``flags`` (neighbour cells, b-boundaries) and ``stat[r] = [d_w, d_e, d_s, d_n, d_sb,
    d_nb, a_tr + beta V, b_0, eps_f A]``: the diffusion conductances (``d_sb``, ``d_nb``: to a wall
    or inlet on the b-sides), the transient and drag diagonal, the source ``b_0 = a_tr q_tr +
    src V + eps_f rho g_a V + d_sb q_t,lo + d_nb q_t,hi`` (the fixed value on fixed rows) and the
    pressure-force area. ``ga`` ``(na+1, nb)``: ``rho eps A`` on the a-faces (mass flux per
    unit velocity); ``gb`` ``(na, nb+1)``: half of ``rho eps A`` on the b-faces.

    The blocks are unpacked once here, not per row: an array taken from a named tuple costs
    a reference-count update each time (measured 10x slower when the rows were split into
    per-row functions reading the blocks).
    """
    eps, eps_old, q_old, inv_dt, g_a, beta, src = step
    da, db, depth, rho, mu = frame
    bc, qn_lo, qn_hi, qt_lo, qt_hi = bcs.bc, bcs.qn_lo, bcs.qn_hi, bcs.qt_lo, bcs.qt_hi
    kind, flags, stat, ga, gb = tables.kind, tables.flags, tables.stat, tables.ga, tables.gb
    na1, nb = q_old.shape
    na = na1 - 1
    per_a = bc[0] == PERIODIC
    per_b = bc[2] == PERIODIC
    ab = db * depth
    aa = da * depth
    vol_full = da * db * depth
    for i in range(na1):
        for j in range(nb):
            ga[i, j] = rho * _eps_aface(eps, i, j, per_a) * ab
    for i in range(na):
        for j in range(nb + 1):
            gb[i, j] = 0.5 * rho * _eps_bface(eps, i, j, per_b) * aa
    for i in range(na1):
        for j in range(nb):
            r = i * nb + j
            for s in range(N_STATIC):
                stat[r, s] = 0.0
            flags[r] = 0
            lo_out = (not per_a) and i == 0 and bc[0] == OUTLET
            hi_out = (not per_a) and i == na and bc[1] == OUTLET
            fixed = (not per_a) and ((i == 0 and not lo_out) or (i == na and not hi_out))
            if fixed:
                kind[r] = ROW_FIXED
                stat[r, 7] = qn_lo[j] if i == 0 else qn_hi[j]
                continue
            if per_a and i == na:
                kind[r] = ROW_TWIN
                continue
            kind[r] = ROW_FREE
            iw = na - 1 if (per_a and i == 0) else i - 1
            ie = i
            fl = 0
            if lo_out:
                iw = -1
            else:
                fl |= HAS_W
            if hi_out:
                ie = -1
            else:
                fl |= HAS_E
            half = lo_out or hi_out
            vol = 0.5 * vol_full if half else vol_full
            frac = 0.5 if half else 1.0
            eps_f = _eps_aface(eps, i, j, per_a)
            eps_fo = _eps_aface(eps_old, i, j, per_a)
            if iw >= 0:
                stat[r, 0] = mu * eps[iw, j] * ab / da
            if ie >= 0:
                stat[r, 1] = mu * eps[ie, j] * ab / da
            jm = (j - 1) % nb if per_b else j - 1
            jp = (j + 1) % nb if per_b else j + 1
            south_bnd = (not per_b) and j == 0
            north_bnd = (not per_b) and j == nb - 1
            eps_s, eps_n = _eps_corners(eps, iw, ie, j, jm, jp, south_bnd, north_bnd)
            if south_bnd:
                fl |= S_BND
                if bc[2] == WALL or bc[2] == INLET:
                    fl |= S_WALL
                    stat[r, 4] = 2.0 * mu * eps_s * aa * frac / db
            else:
                stat[r, 2] = mu * eps_s * aa * frac / db
            if north_bnd:
                fl |= N_BND
                if bc[3] == WALL or bc[3] == INLET:
                    fl |= N_WALL
                    stat[r, 5] = 2.0 * mu * eps_n * aa * frac / db
            else:
                stat[r, 3] = mu * eps_n * aa * frac / db
            flags[r] = fl
            a_tr = rho * eps_fo * vol * inv_dt
            stat[r, 6] = a_tr + beta[i, j] * vol
            b = a_tr * q_old[i, j] + src[i, j] * vol + eps_f * rho * g_a * vol
            stat[r, 7] = b + stat[r, 4] * qt_lo[i] + stat[r, 5] * qt_hi[i]
            stat[r, 8] = eps_f * ab


@njit(cache=True)
def momentum_rows(q, w, p, bcs, choice, tables, rows):
    """Rows of :func:`assemble_momentum` from the current ``q, w, p`` and the step's
    :func:`momentum_static` ``tables`` (the same arithmetic; only the fluxes, the deferred
    correction, the pressure force and the relaxation are recomputed per iteration), into
    ``rows``. Blocks: :mod:`cfddem.cfd.blocks`, unpacked once here (see
    :func:`momentum_static`).

    ``tables.ea`` (``(na+1, nb)``), ``eb`` (``(na+1, nb+1)``) scratch: the van Leer correction
    ``F (q^TVD - q^UD)`` of every face between two q-nodes, computed once per face
    (``ea[m, j]``: between nodes m and m+1 along a; ``eb[i, jf]``: between nodes jf-1 and jf
    along b) and then taken by the two control volumes that share it.
    """
    qt_lo, qt_hi, p_lo, p_hi = bcs.qt_lo, bcs.qt_hi, bcs.p_lo, bcs.p_hi
    per_a = bcs.bc[0] == PERIODIC
    per_b = bcs.bc[2] == PERIODIC
    alpha, scheme, simplec = choice
    kind, flags, stat, ga, gb, ea, eb = tables
    vals, rhs, d, ap0 = rows
    na1, nb = q.shape
    na = na1 - 1
    if scheme == VANLEER:
        _face_corrections(q, w, ga, gb, flags, kind, per_a, per_b, ea, eb)
    for i in range(na1):
        for j in range(nb):
            r = i * nb + j
            k = kind[r]
            if k != ROW_FREE:
                vals[r, 0] = 1.0
                vals[r, 1] = -1.0 if k == ROW_TWIN else 0.0
                vals[r, 2] = 0.0
                vals[r, 3] = 0.0
                vals[r, 4] = 0.0
                rhs[r] = stat[r, 7]
                ap0[r] = 0.0
                d[r] = 0.0
                continue
            fl = flags[r]
            has_w = (fl & HAS_W) != 0
            has_e = (fl & HAS_E) != 0
            iw = -1
            ie = -1
            if has_w:
                iw = na - 1 if (per_a and i == 0) else i - 1
            if has_e:
                ie = i
            im = (i - 1) % na if per_a else i - 1
            ip = (i + 1) % na if per_a else i + 1
            fq_p = ga[i, j] * q[i, j]
            fw = 0.5 * (ga[im, j] * q[im, j] + fq_p) if has_w else fq_p
            fe = 0.5 * (fq_p + ga[ip, j] * q[ip, j]) if has_e else fq_p
            fs = 0.0
            fn = 0.0
            if has_w:
                fs += gb[iw, j] * w[iw, j]
                fn += gb[iw, j + 1] * w[iw, j + 1]
            if has_e:
                fs += gb[ie, j] * w[ie, j]
                fn += gb[ie, j + 1] * w[ie, j + 1]
            aw = stat[r, 0] + max(fw, 0.0) if has_w else 0.0
            ae = stat[r, 1] + max(-fe, 0.0) if has_e else 0.0
            as_ = 0.0
            an = 0.0
            a_sb = 0.0
            a_nb = 0.0
            b = stat[r, 7]
            if (fl & S_BND) == 0:
                as_ = stat[r, 2] + max(fs, 0.0)
            elif (fl & S_WALL) != 0:
                a_sb = stat[r, 4] + max(fs, 0.0)
                b += max(fs, 0.0) * qt_lo[i]
            if (fl & N_BND) == 0:
                an = stat[r, 3] + max(-fn, 0.0)
            elif (fl & N_WALL) != 0:
                a_nb = stat[r, 5] + max(-fn, 0.0)
                b += max(-fn, 0.0) * qt_hi[i]
            ap = aw + ae + as_ + an + a_sb + a_nb + stat[r, 6]
            p_minus = p[iw, j] if has_w else p_lo
            p_plus = p[ie, j] if has_e else p_hi
            b += stat[r, 8] * (p_minus - p_plus)
            if scheme == VANLEER:
                dc = 0.0
                if has_e:
                    dc += ea[i, j]
                if has_w:
                    dc -= ea[im, j]
                if per_b or j + 1 <= nb - 1:
                    dc += eb[i, j + 1]
                if per_b or j >= 1:
                    dc -= eb[i, j]
                b -= dc
            ap_r = ap / alpha
            b += (1.0 - alpha) * ap_r * q[i, j]
            vals[r, 0] = ap_r
            vals[r, 1] = -aw
            vals[r, 2] = -ae
            vals[r, 3] = -as_
            vals[r, 4] = -an
            rhs[r] = b
            ap0[r] = ap
            denom = ap_r - (aw + ae + as_ + an) if simplec else ap_r
            d[r] = stat[r, 8] / denom


@njit(cache=True)
def _face_corrections(q, w, ga, gb, flags, kind, per_a, per_b, ea, eb):
    """Face values of the deferred correction for :func:`momentum_rows` (same operands as
    :func:`_dc_a` / :func:`_dc_b`, so the same results)."""
    na1, nb = q.shape
    na = na1 - 1
    for m in range(na):
        mp = (m + 1) % na if per_a else m + 1
        for j in range(nb):
            f = 0.5 * (ga[m, j] * q[m, j] + ga[mp, j] * q[mp, j])
            if per_a:
                ex = van_leer_excess(f, q[(m - 1) % na, j], q[m, j], q[mp, j],
                                     q[(m + 2) % na, j], True, True)
            else:
                ok_p = m - 1 >= 0
                ok_n = m + 2 <= na
                ex = van_leer_excess(f, q[m - 1, j] if ok_p else 0.0, q[m, j], q[mp, j],
                                     q[m + 2, j] if ok_n else 0.0, ok_p, ok_n)
            ea[m, j] = f * ex
    for i in range(na1):
        fl = flags[i * nb]
        if kind[i * nb] != ROW_FREE:
            continue
        has_w = (fl & HAS_W) != 0
        has_e = (fl & HAS_E) != 0
        iw = na - 1 if (per_a and i == 0) else i - 1
        # b-face jf lies between the q-nodes jf - 1 and jf (modulo nb when periodic: faces 0
        # and nb are then the same face, kept apart as the two CVs' own fluxes see it)
        jf_lo = 0 if per_b else 1
        jf_hi = nb if per_b else nb - 1
        for jf in range(jf_lo, jf_hi + 1):
            f = 0.0
            if has_w:
                f += gb[iw, jf] * w[iw, jf]
            if has_e:
                f += gb[i, jf] * w[i, jf]
            if per_b:
                ex = van_leer_excess(f, q[i, (jf - 2) % nb], q[i, (jf - 1) % nb],
                                     q[i, jf % nb], q[i, (jf + 1) % nb], True, True)
            else:
                ok_p = jf - 2 >= 0
                ok_n = jf + 1 <= nb - 1
                ex = van_leer_excess(f, q[i, jf - 2] if ok_p else 0.0, q[i, jf - 1], q[i, jf],
                                     q[i, jf + 1] if ok_n else 0.0, ok_p, ok_n)
            eb[i, jf] = f * ex


@njit(cache=True)
def _eps_aface(eps, i, j, per_a):
    """Void fraction on the a-face ``i`` of row ``j`` (one-sided at a non-periodic boundary)."""
    na = eps.shape[0]
    if per_a:
        return 0.5 * (eps[(i - 1) % na, j] + eps[i % na, j])
    if i == 0:
        return eps[0, j]
    if i == na:
        return eps[na - 1, j]
    return 0.5 * (eps[i - 1, j] + eps[i, j])


@njit(cache=True)
def _eps_corners(eps, iw, ie, j, jm, jp, south_bnd, north_bnd):
    """Void fraction at the south and north corners of the a-face control volume between cells
    ``iw`` and ``ie`` (-1: absent) of row ``j``: the mean over its cells and their neighbours
    in rows ``jm`` / ``jp`` (the row itself on a b-boundary), for the b-side conductances."""
    eps_s = 0.0
    eps_n = 0.0
    nc = 0
    for ic in (iw, ie):
        if ic >= 0:
            nc += 1
            if not south_bnd:
                eps_s += 0.25 * (eps[ic, j] + eps[ic, jm])
            else:
                eps_s += 0.5 * eps[ic, j]
            if not north_bnd:
                eps_n += 0.25 * (eps[ic, j] + eps[ic, jp])
            else:
                eps_n += 0.5 * eps[ic, j]
    if nc == 1:
        eps_s *= 2.0
        eps_n *= 2.0
    return eps_s, eps_n


@njit(cache=True)
def _eps_bface(eps, ic, jf, per_b):
    """Void fraction on the b-face ``jf`` of cell column ``ic`` (one-sided at a boundary)."""
    nb = eps.shape[1]
    if per_b:
        return 0.5 * (eps[ic, (jf - 1) % nb] + eps[ic, jf % nb])
    if jf == 0:
        return eps[ic, 0]
    if jf == nb:
        return eps[ic, nb - 1]
    return 0.5 * (eps[ic, jf - 1] + eps[ic, jf])


@njit(cache=True)
def _dc_a(q, i, j, fe, fw, iw, ie, na, per_a):
    """Deferred-correction source along a: outward sum of F (q^TVD - q^UD)."""
    out = 0.0
    if ie >= 0:
        # east face between q[i] and q[i+1]
        if per_a:
            ok_p, ok_n = True, True
            qu, qc, qd, qn = q[(i - 1) % na, j], q[i, j], q[(i + 1) % na, j], q[(i + 2) % na, j]
        else:
            ok_p, ok_n = i - 1 >= 0, i + 2 <= na
            qu = q[i - 1, j] if ok_p else 0.0
            qn = q[i + 2, j] if ok_n else 0.0
            qc, qd = q[i, j], q[i + 1, j]
        out += fe * van_leer_excess(fe, qu, qc, qd, qn, ok_p, ok_n)
    if iw >= 0:
        # west face between q[i-1] and q[i]
        if per_a:
            ok_p, ok_n = True, True
            qu, qc, qd, qn = q[(i - 2) % na, j], q[(i - 1) % na, j], q[i, j], q[(i + 1) % na, j]
        else:
            ok_p, ok_n = i - 2 >= 0, i + 1 <= na
            qu = q[i - 2, j] if ok_p else 0.0
            qn = q[i + 1, j] if ok_n else 0.0
            qc, qd = q[i - 1, j], q[i, j]
        out -= fw * van_leer_excess(fw, qu, qc, qd, qn, ok_p, ok_n)
    return out


@njit(cache=True)
def _dc_b(q, i, j, fn, fs, nb, per_b):
    """Deferred-correction source along b (upwind only next to a b-boundary)."""
    out = 0.0
    if per_b:
        out += fn * van_leer_excess(fn, q[i, (j - 1) % nb], q[i, j], q[i, (j + 1) % nb],
                                    q[i, (j + 2) % nb], True, True)
        out -= fs * van_leer_excess(fs, q[i, (j - 2) % nb], q[i, (j - 1) % nb], q[i, j],
                                    q[i, (j + 1) % nb], True, True)
        return out
    if j + 1 <= nb - 1:
        ok_p, ok_n = j - 1 >= 0, j + 2 <= nb - 1
        qu = q[i, j - 1] if ok_p else 0.0
        qn = q[i, j + 2] if ok_n else 0.0
        out += fn * van_leer_excess(fn, qu, q[i, j], q[i, j + 1], qn, ok_p, ok_n)
    if j - 1 >= 0:
        ok_p, ok_n = j - 2 >= 0, j + 1 <= nb - 1
        qu = q[i, j - 2] if ok_p else 0.0
        qn = q[i, j + 1] if ok_n else 0.0
        out -= fs * van_leer_excess(fs, qu, q[i, j - 1], q[i, j], qn, ok_p, ok_n)
    return out


def stencil_columns(n1: int, n2: int, wrap1: int, wrap2: bool, tie_last: bool):
    """Column index and validity of the 5-point slots ``[P, W, E, S, N]`` of each row.

    Rows are ``r = i * n2 + j``. ``wrap1`` > 0 wraps direction 1 modulo ``wrap1``
    (periodic); ``tie_last`` makes row ``i = n1 - 1`` a periodic twin coupled only to row
    ``i = 0`` through its W slot. ``wrap2`` wraps direction 2.
    """
    i, j = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
    i, j = i.ravel(), j.ravel()
    cols = np.empty((i.size, 5), dtype=np.int64)
    valid = np.ones((i.size, 5), dtype=bool)
    cols[:, 0] = i * n2 + j
    if wrap1:
        iw, ie = (i - 1) % wrap1, (i + 1) % wrap1
    else:
        iw, ie = i - 1, i + 1
        valid[:, 1] = i >= 1
        valid[:, 2] = i <= n1 - 2
    if wrap2:
        js, jn = (j - 1) % n2, (j + 1) % n2
    else:
        js, jn = j - 1, j + 1
        valid[:, 3] = j >= 1
        valid[:, 4] = j <= n2 - 2
    cols[:, 1] = iw * n2 + j
    cols[:, 2] = ie * n2 + j
    cols[:, 3] = i * n2 + js
    cols[:, 4] = i * n2 + jn
    if tie_last:
        last = i == n1 - 1
        cols[last, 1] = j[last]
        valid[last, 2:] = False
        valid[last, 1] = True
    cols[~valid] = 0
    return cols, valid
