"""Figs. 3, 5, 6 and 13 of Zhang, Noda & Horio (2005): the lubrication force laws themselves.

Every force comes from ``cfddem.physics`` (``near_contact`` laws, ``lubrication_quadrature``);
nothing here re-implements a law. Two pressure boundary conditions of the exact-gap quadrature
are shown wherever the paper's "numerical solution" enters (see lubrication_quadrature):
``zero_at_cut`` (p(R) = 0, the project's ``numerical`` law) and ``paper_centre`` (central
pressure of eq. 5, p(R) != 0), which is the one that reproduces the paper's K1 and K2.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from paper_common import AIR, COLORS, FCC, GB, model, save, u_t

from cfddem.physics import near_contact as nc
from cfddem.physics.lubrication_quadrature import numerical_ratio, numerical_resistance

BCS = {"zero_at_cut": "exact gap, p(R) = 0 (cfddem 'numerical')",
       "paper_centre": "exact gap, p(0) of eq. (5), p(R) != 0"}
K1_RANGE = (0.01, 1.0)
K2_RANGE = (1e-5, 1e-2)


def fig03(R: float = 25e-6) -> dict:
    """Fig. 3: F_L,R / F_L,inf against h0/R (FCC, R = 25 um; the ratio does not depend on v)."""
    x = np.geomspace(0.01, 1.0, 60)
    h = x * R
    inf = model(FCC, 2 * R, "classical").resistance(h)
    ana = model(FCC, 2 * R, "paraboloid_r").resistance(h) / inf
    num = {bc: np.array([numerical_resistance(hh, R, R, AIR.mu, 0.0, bc=bc) for hh in h]) / inf
           for bc in BCS}
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.semilogx(x, ana, "k-", label="paraboloid, eq. (11) / eq. (6)")
    for (bc, label), c in zip(BCS.items(), COLORS):
        ax.semilogx(x, num[bc], "--", color=c, label=label + " / eq. (6)")
    ax.axhline(0.5, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("h0 / R")
    ax.set_ylabel("F_L,R / F_L,inf")
    ax.set_ylim(0, 1.6)
    ax.set_title("Fig. 3: upper limit R instead of infinity\n(FCC, R = 25 um, air)", fontsize=10)
    ax.legend(fontsize=8)
    save(fig, "fig03_upper_limit_ratio.png")
    return {"ratio_paraboloid_at_h0_R": float(ana[-1]),
            "ratio_paraboloid_at_h0_0.01R": float(ana[0]),
            "ratio_exact_gap_zero_at_cut_at_h0_R": float(num["zero_at_cut"][-1]),
            "ratio_exact_gap_paper_centre_at_h0_R": float(num["paper_centre"][-1])}


def _cumulative_forces(h: float, R: float, radii: np.ndarray) -> dict:
    """F(r)/v = int_0^r 2 pi s p(s) ds / v for the eq. (5) pressure (paraboloid) and for the
    exact-gap pressure with both boundary conditions.

    ``numerical_resistance(..., r_cut=r, bc='paper_centre')`` is by construction the
    cumulative integral of one fixed pressure profile (p(0) from eq. 5, integrated outwards);
    the p(R) = 0 profile differs from it by the constant p_c(R), so its cumulative force is
    F_c(r) - (r/R)^2 (F_c(R) - F_zero(R)).
    """
    r_eff = 0.5 * R
    ana = np.array([nc.lub_resistance(nc.LAW_PARABOLOID_R, h, r_eff, r, AIR.mu, 0.0,
                                      nc.EMPTY_TABLE) for r in radii])  # eq. (9)
    centre = np.array([numerical_resistance(h, R, R, AIR.mu, 0.0, r_cut=r, bc="paper_centre")
                       for r in radii])
    zero_full = numerical_resistance(h, R, R, AIR.mu, 0.0, bc="zero_at_cut")
    zero = centre - (radii / R) ** 2 * (centre[-1] - zero_full)
    return {"ana": ana, "paper_centre": centre, "zero_at_cut": zero}


def fig05(R: float = 25e-6) -> dict:
    """Fig. 5: F_L,r,ana / F_L,r,num against the upper limit r/R for several gaps h/R.
    The caption does not state the gaps: h/R = 0.01, 0.1, 1 are shown."""
    xr = np.geomspace(1e-3, 1.0, 80)
    radii = xr * R
    out = {}
    fig, ax = plt.subplots(figsize=(6, 4.3))
    for hx, c in zip((0.01, 0.1, 1.0), COLORS):
        f = _cumulative_forces(hx * R, R, radii)
        res = {}
        for bc, ls in (("paper_centre", "-"), ("zero_at_cut", "--")):
            ratio = f["ana"] / f[bc]
            ax.semilogx(xr, ratio, ls, color=c,
                        label=f"h/R = {hx:g}, {'p(0) of eq. 5' if ls == '-' else 'p(R) = 0'}")
            below = np.nonzero(np.abs(ratio - 1.0) > 0.1)[0]
            r_star = float(xr[below[0]]) if below.size else 1.0
            res[bc] = {"ratio_at_R": float(ratio[-1]), "r_star_over_R": r_star}
        out[f"h_over_R_{hx:g}"] = res
    ax.axhline(0.9, color="0.6", lw=0.8, ls=":")
    ax.axhline(1.1, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("integration upper limit r / R")
    ax.set_ylabel("F_L,r,ana / F_L,r,num")
    ax.set_ylim(0, 3)
    ax.set_title("Fig. 5: paraboloid (eq. 9) over exact-gap force integrated to r\n"
                 "(R = 25 um; solid: paper's p(0), dashed: p(R) = 0)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    save(fig, "fig05_radial_force_ratio.png")
    out["r_star_definition"] = "smallest r/R where |F_ana/F_num - 1| > 0.1 (1.0: never)"
    return out


def _fit_errors(x, fit, quad_ratio, lo, hi):
    sel = (x >= lo * (1 - 1e-9)) & (x <= hi * (1 + 1e-9))
    err = fit[sel] / quad_ratio[sel] - 1.0
    return float(np.max(np.abs(err)))


def fig06(R: float = 25e-6) -> dict:
    """Fig. 6: K1 (eq. 10) against the exact-gap quadrature over 0.01 < h/R < 1; second panel:
    K2 (eq. 13) against the slip quadrature (l0 = 7.15e-8 m, R = 25 um), fitted for h/R < 0.01
    and applied by the paper (and cfddem's slip_k2) up to h/R = 1."""
    x1 = np.geomspace(*K1_RANGE, 41)
    k1_fit = np.array([nc.k1_factor(x) for x in x1])
    k1_q = {bc: np.array([numerical_ratio(x * R, R, R, 0.0, bc=bc) for x in x1]) for bc in BCS}
    x2 = np.geomspace(1e-6, 1.0, 49)
    k2_fit = np.array([nc.k2_factor(x) for x in x2])
    k2_q = {bc: np.array([numerical_ratio(x * R, R, R, AIR.l0, bc=bc) for x in x2])
            for bc in BCS}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ax = axes[0]
    ax.semilogx(x1, k1_fit, "k:", lw=2, label="K1 fit, eq. (10)")
    for (bc, label), c in zip(BCS.items(), COLORS):
        ax.semilogx(x1, k1_q[bc], "o", ms=3, color=c, label=label)
    ax.set_xlabel("h / R")
    ax.set_ylabel("F_L,num / F_L,ana (eq. 11)")
    ax.set_title("Fig. 6: K1, continuum (R = 25 um)", fontsize=10)
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.semilogx(x2, k2_fit, "k:", lw=2, label="K2 fit, eq. (13)")
    for (bc, label), c in zip(BCS.items(), COLORS):
        ax.semilogx(x2, k2_q[bc], "o", ms=3, color=c, label=label)
    ax.axvspan(1e-2, 1.0, color="0.9", zorder=0)
    ax.text(0.012, 0.1, "outside the\nstated K2\nrange", fontsize=7)
    ax.set_xlabel("h / R")
    ax.set_ylabel("F_L,num,slip / F_L,ana,slip (eq. 14)")
    ax.set_title("K2, Maxwell slip (R = 25 um, l0 = 71.5 nm)", fontsize=10)
    ax.set_ylim(0, 1.7)
    ax.legend(fontsize=7)
    save(fig, "fig06_k1_k2_fits.png")
    out = {"k1": {}, "k2": {}}
    for bc in BCS:
        out["k1"][bc] = {"max_rel_err_fit_0.01_1": _fit_errors(x1, k1_fit, k1_q[bc], *K1_RANGE),
                         "quad_at_0.01": float(k1_q[bc][0]), "quad_at_1": float(k1_q[bc][-1])}
        out["k2"][bc] = {"max_rel_err_fit_1e-5_1e-2": _fit_errors(x2, k2_fit, k2_q[bc],
                                                                  *K2_RANGE),
                         "max_rel_err_fit_1e-2_1": _fit_errors(x2, k2_fit, k2_q[bc], 1e-2, 1.0)}
    out["k2_other_radii_paper_centre"] = {
        f"R_{rr * 1e6:g}um": _fit_errors(x2, k2_fit, np.array(
            [numerical_ratio(x * rr, rr, rr, AIR.l0, bc="paper_centre") for x in x2]),
            *K2_RANGE) for rr in (12.5e-6, 50e-6)}
    out["k2_fit_range_used"] = list(K2_RANGE)
    return out


def fig13(d: float = 50e-6) -> dict:
    """Fig. 13: lubrication force against gap, continuum and non-continuum laws (GB, d = 50 um,
    h0 = R, h_min = 0.001 R). The caption gives no velocity: the force is shown at the
    constant relative velocity v = u_t/5 (u_t = Stokes value), F = g(h) v."""
    R = 0.5 * d
    v = u_t(GB, d) / 5
    x = np.geomspace(1e-3, 1.0, 120)
    h = x * R
    laws = (("classical", "eq. (6) classical", "k:"),
            ("k1", "K1 x eq. (11), continuum (paper Case 1)", "C0-"),
            ("numerical", "exact-gap quadrature, continuum, p(R) = 0", "C0--"),
            ("slip", "eq. (14), slip, K2 = 1", "C1:"),
            ("slip_k2", "K2 x eq. (14), slip (paper Case 2)", "C1-"),
            ("numerical_slip", "exact-gap quadrature, slip, p(R) = 0", "C1--"))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    forces = {}
    for law, label, fmt in laws:
        forces[law] = model(GB, d, law).resistance(h) * v
        ax.loglog(x, forces[law], fmt, label=label)
    limit = np.array([1.5 * nc.slip_limit_resistance(hh, 0.5 * R, AIR.mu, AIR.l0) for hh in h])
    ok = h < AIR.l0
    ax.loglog(x[ok], limit[ok] * v, "C2-.", label="1.5 x eq. (15), l0 >> h (eq. 18 LHS)")
    ax.axvline(AIR.l0 / R, color="0.6", lw=0.8, ls=":")
    ax.text(AIR.l0 / R * 1.1, forces["classical"][0] * 0.8, "h = l0", fontsize=7)
    ax.set_xlabel("h / R")
    ax.set_ylabel("F_L [N]")
    ax.set_title(f"Fig. 13: continuum vs non-continuum (GB, d = 50 um, v = u_t/5 = {v:.4f} m/s)",
                 fontsize=9)
    ax.legend(fontsize=7)
    save(fig, "fig13_gb_force_slip.png")
    i = 0  # h = 0.001 R
    return {"v": v, "h_over_R": float(x[i]),
            "F_k1_over_F_slip_k2_at_hmin": float(forces["k1"][i] / forces["slip_k2"][i]),
            "F_classical_over_F_slip_k2_at_hmin": float(forces["classical"][i]
                                                         / forces["slip_k2"][i]),
            "F_slip_k2_over_F_numerical_slip_at_hmin": float(forces["slip_k2"][i]
                                                              / forces["numerical_slip"][i])}
