"""Figs. 7 and 8 of Zhang, Noda & Horio (2005): van der Waals collapse (Case 3, smooth GB).

The collapse distance h_c is where the van der Waals attraction (eq. 17) equals the
lubrication force, F_vw(h_c) = g(h_c) v(h_c) (Sec. 2.2). Eq. (18) writes g with the l0 >> h
limit eq. (15) times K2 = 1.5 and leaves v open; eq. (19) inserts v(h) from an energy balance.
Here eq. (19) is re-derived and compared:

- ``eq19_printed``: eq. (19) as printed,
  E St^2 = (1/4)(l0/Z0) hc^2 ln(6/hc) (St + (1/4) h0 ln(h0/16.3)), hats = /l0;
- ``lubrication_balance``: eq. (18)'s balance with the DEM's Case 3 law (1.5 x eq. 14) and
  v(h_c) = v0 - I(h0, h_c)/m_eff, I = int g dh (the paper's route without approximating the
  law): explicit, v0 = F_vw(h_c)/g(h_c) + I(h0, h_c)/m_eff;
- ``ode``: the same balance on the exact approach trajectory including the van der Waals work
  (``pair_theory.approach_with_vdw``).

Derivation of eq. (19) (reduced mass m/2, St = m v0/(6 pi mu R^2)): eq. (18) gives
St(h_c) = 4 Y (Z0/l0) / (hc^2 ln(6/hc)) with Y = E St^2 = A m / (216 pi^2 Z0 mu^2 R^3), and
integrating 1.5 x eq. (15) from h_c to h0 gives St(h_c) = St - (1/4)[h ln(6e/h)]_{hc}^{h0}
(6e = 16.3). Eq. (19) is this with the h_c term dropped; but eq. (15) is negative for
h > 6 l0, so the h0 term (+87 for h0/l0 = 350) *adds* momentum: eq. (19) is not usable with
h0 = R. The printed Y-coordinate A/(216 pi^2 Z0 mu^2 R^3) also lacks the factor m.
"""

from __future__ import annotations

import math

import contourpy
import matplotlib.pyplot as plt
import numpy as np
from paper_common import AIR, GB, model, save, u_t
from scipy.optimize import brentq

from cfddem.pair.integrator import pair_path
from cfddem.physics import near_contact as nc
from cfddem.physics import pair_theory as pt
from cfddem.physics.constants import Z0

LEVELS = (0.006, 0.01, 0.02, 0.05, 0.1, 0.2)
"""Contour levels of h_c / l0 (h_c >= Z0 means h_c / l0 >= 0.0056)."""


def _y_coordinate(mdl, hamaker):
    """E St^2 = A m / (216 pi^2 Z0 mu^2 R^3) (eq. 20 groups; m = one particle's mass)."""
    R = mdl.geometry.r1
    return hamaker * mdl.geometry.m1 / (216 * math.pi ** 2 * Z0 * mdl.mu ** 2 * R ** 3)


def _hamaker_for(mdl, y):
    R = mdl.geometry.r1
    return y * 216 * math.pi ** 2 * Z0 * mdl.mu ** 2 * R ** 3 / mdl.geometry.m1


def eq19_offset(h0_hat: float) -> float:
    """The St offset (1/4) h0 ln(h0/16.3) of eq. (19)."""
    return 0.25 * h0_hat * math.log(h0_hat / 16.3)


def eq19_y(st, hc_hat, h0_hat, l0):
    """Eq. (19) as printed: the Y-coordinate E St^2 for given St and h_c/l0."""
    return 0.25 * (l0 / Z0) * hc_hat ** 2 * math.log(6.0 / hc_hat) * (st + eq19_offset(h0_hat))


def eq19_hc(st, y, h0_hat, l0):
    """h_c / l0 solving eq. (19) as printed (hc^2 ln(6/hc) increases for hc < 3.6)."""
    rhs = y / (0.25 * (l0 / Z0) * (st + eq19_offset(h0_hat)))
    return brentq(lambda x: x * x * math.log(6.0 / x) - rhs, 1e-12, 6.0 * math.exp(-0.5),
                  xtol=1e-15)


def lubrication_balance_st(mdl, h_c, y):
    """St at which h_c is the collapse distance, from F_vw(h_c) = g(h_c) v(h_c) and the
    lubrication-only energy balance v(h_c) = v0 - I(h0, h_c)/m_eff (h0 = R); the Hamaker
    constant is the one giving E St^2 = y."""
    a = _hamaker_for(mdl, y)
    v_hc = nc.vdw_force(h_c, mdl.r_eff, a, mdl.z0) / float(mdl.resistance(h_c))
    v0 = v_hc + mdl.impulse(mdl.geometry.r1, h_c) / mdl.m_eff
    return mdl.stokes_number(v0)


def lubrication_balance_hc(mdl, st, y):
    """h_c [m] of the lubrication-only balance at Stokes number st: the root of
    St(h_c) = st (St decreases with h_c); Z0 if lubrication wins down to Z0."""
    R = mdl.geometry.r1

    def f(q):
        return math.log(lubrication_balance_st(mdl, math.exp(q), y) / st)

    lo, hi = math.log(Z0), math.log(R)
    if f(lo) <= 0.0:
        return Z0
    if f(hi) >= 0.0:
        return R
    return math.exp(brentq(f, lo, hi, xtol=1e-13, rtol=1e-13))


def collapse_on_trajectory(mdl, v0: float, h0: float) -> tuple[float, float]:
    """(h_c, v at h_c) on the exact approach with van der Waals: the largest gap where
    F_vw(h) >= g(h) v(h); (nan, nan) if lubrication dominates down to Z0."""
    _, sol = pt.approach_with_vdw(mdl, v0, h0, Z0, dense=True)

    def speed(h):
        return math.sqrt(max(float(sol.sol(h)[0]), 0.0))

    def net(h):
        return float(mdl.vdw(h)) - float(mdl.resistance(h)) * speed(h)

    hs = sol.t  # decreasing from h0
    vals = np.array([net(h) for h in hs])
    pos = np.nonzero(vals >= 0.0)[0]
    if pos.size == 0:
        return math.nan, math.nan
    i = pos[0]
    if i == 0:
        return h0, v0
    h_c = brentq(net, hs[i], hs[i - 1], xtol=1e-20, rtol=1e-12)
    return h_c, speed(h_c)


def fig07(d: float = 50e-6) -> dict:
    """Fig. 7: lubrication, van der Waals and net force against gap on approach (GB,
    d = 50 um, v0 = u_t/5, h0 = R; Case 3 law 1.5 x eq. 14, A = 1e-19 J)."""
    R = 0.5 * d
    v0 = u_t(GB, d) / 5
    mdl = model(GB, d, "slip_k15", vdw=True)
    _, stages = pair_path(mdl, v0, R, Z0, n=400)
    h = np.array(stages[0]["h"])
    f_lub = np.array(stages[0]["f_lub"])
    f_lub0 = mdl.resistance(h) * v0
    f_vw = np.array(stages[0]["f_vdw"])
    net = f_lub - f_vw
    h_c, v_c = collapse_on_trajectory(mdl, v0, R)
    h18 = pt.collapse_distance_eq18(mdl.r_eff, mdl.mu, mdl.l0, v0, mdl.hamaker)
    fig, ax = plt.subplots(figsize=(6.2, 4.6))
    ax.loglog(h, f_lub, "C0-", label="F_L = g(h) v(h), exact approach")
    ax.loglog(h, f_lub0, "C0:", label="F_L at v = v0")
    ax.loglog(h, f_vw, "C3-", label="F_vw, eq. (17)")
    ax.loglog(h[net > 0], net[net > 0], "k.", ms=2, label="F_net = F_L - F_vw > 0")
    ax.loglog(h[net < 0], -net[net < 0], ".", color="0.6", ms=2, label="-F_net (attraction)")
    ax.axvline(h_c, color="k", lw=0.8, ls="--")
    ax.axvline(h18, color="C2", lw=0.8, ls="-.")
    tr = ax.get_xaxis_transform()
    ax.text(h_c * 1.15, 0.08, f"h_c on the exact path = {h_c:.2e} m", fontsize=7, transform=tr)
    ax.text(h18 * 1.15, 0.14, f"eq. (18) at v0: {h18:.2e} m", fontsize=7, color="C2",
            transform=tr)
    ax.set_ylim(1e-12, None)
    ax.set_xlabel("surface distance h [m]")
    ax.set_ylabel("force [N]")
    ax.set_title(f"Fig. 7: GB, d = 50 um, v0 = u_t/5 = {v0:.4f} m/s, h0 = R", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    save(fig, "fig07_gb_vdw_forces.png")
    y = _y_coordinate(mdl, mdl.hamaker)
    h_lub = lubrication_balance_hc(mdl, mdl.stokes_number(v0), y)
    return {"v0": v0, "h_collapse_eq18_at_v0": h18,
            "h_collapse_law_at_v0": pt.collapse_distance(mdl, v0, Z0, R),
            "h_collapse_exact_trajectory": h_c, "v_at_h_collapse": v_c,
            "h_collapse_lubrication_balance": h_lub}


def fig08(d: float = 50e-6, n_st: int = 16, n_y: int = 12) -> dict:
    """Fig. 8: contours of h_c/l0 in the (St, E St^2) plane (GB, R = 25 um, St = 1-500).
    The caption gives no range for E St^2: 0.1-1000 is shown (GB with A = 1e-19 J is 3.5)."""
    R = 0.5 * d
    mdl = model(GB, d, "slip_k15", vdw=True)
    l0 = AIR.l0
    h0_hat = R / l0
    st_lim, y_lim = (1.0, 500.0), (0.1, 1000.0)
    st_line = np.geomspace(*st_lim, 100)
    y_line = np.geomspace(*y_lim, 60)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(LEVELS)))
    ax = axes[0]
    for lev, c in zip(LEVELS, colors):
        ax.loglog(st_line, [eq19_y(s, lev, h0_hat, l0) for s in st_line], color=c,
                  label=f"h_c/l0 = {lev:g}")
    ax.set_title(f"Fig. 8, eq. (19) as printed (offset +{eq19_offset(h0_hat):.0f} in St)",
                 fontsize=10)
    ax = axes[1]
    for lev, c in zip(LEVELS, colors):
        st = [lubrication_balance_st(mdl, lev * l0, y) for y in y_line]
        ax.loglog(st, y_line, "--", color=c, lw=1)
    st_grid = np.geomspace(*st_lim, n_st)
    y_grid = np.geomspace(*y_lim, n_y)
    hc = np.full((n_y, n_st), np.nan)
    for j, y in enumerate(y_grid):
        case = pt.PairModel(mdl.geometry, mdl.mu, mdl.l0, mdl.law,
                            hamaker=_hamaker_for(mdl, y))
        for i, s in enumerate(st_grid):
            v0 = s * case.stokes_scale / case.m_eff
            hc[j, i] = collapse_on_trajectory(case, v0, R)[0] / l0
    # contour in (log St, log Y, log h_c) so that the lines are not kinked by the log axes
    gen = contourpy.contour_generator(np.log10(st_grid), np.log10(y_grid),
                                       np.ma.masked_invalid(np.log10(hc)))
    for lev, c in zip(LEVELS, colors):
        lines = gen.lines(math.log10(lev))
        for line in lines:
            ax.loglog(10 ** line[:, 0], 10 ** line[:, 1], "-", color=c)
        if lines:
            longest = max(lines, key=len)
            k = len(longest) // 2
            ax.text(10 ** longest[k, 0], 10 ** longest[k, 1], f"{lev:g}", fontsize=7, color=c)
    y_gb = _y_coordinate(mdl, GB.hamaker)
    st_gb = mdl.stokes_number(u_t(GB, d) / 5)
    for a in axes:
        a.plot(st_gb, y_gb, "k*", ms=8, label="GB, d = 50 um, v0 = u_t/5")
        a.set_xlabel("St = m v0 / (6 pi mu R^2)")
        a.set_xlim(*st_lim)
        a.set_ylim(*y_lim)
    axes[0].set_ylabel("E St^2 = A m / (216 pi^2 Z0 mu^2 R^3)")
    axes[0].legend(fontsize=7)
    ax.set_title("re-derived: solid = exact approach ODE with vdW,\n"
                 "dashed = lubrication-only energy balance (1.5 x eq. 14)", fontsize=9)
    save(fig, "fig08_collapse_contours.png")
    return {"R": R, "h0_over_l0": h0_hat, "eq19_St_offset": eq19_offset(h0_hat),
            "gb_point": {"St": st_gb, "E_St2": y_gb,
                         "hc_eq19_printed": eq19_hc(st_gb, y_gb, h0_hat, l0) * l0},
            "grid_St": st_grid.tolist(), "grid_E_St2": y_grid.tolist(),
            "hc_over_l0_ode": hc.tolist()}
