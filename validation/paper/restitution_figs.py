"""Figs. 9-12, 14 and 15 of Zhang, Noda & Horio (2005): the isolated-pair collision.

Every outcome comes from ``cfddem.physics.pair_theory``: ``collide`` (exact: quadrature of the
law without van der Waals, energy ODE with it), ``critical_numbers`` and, for the paper's
closed forms (eqs. 22-28), ``paper_closed_form``. h0 = R and e_c = 1 throughout.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from paper_common import (
    COLORS,
    DIAMETERS,
    FCC,
    GB,
    legend_sizes_styles,
    model,
    restitution,
    save,
    u_mf,
    u_t,
)

from cfddem.pair.integrator import collide_time_domain, pair_path
from cfddem.physics import pair_theory as pt
from cfddem.physics.constants import Z0


def _paper_e(mdl, v0, h0, h_min):
    return pt.paper_closed_form(mdl, v0, h0, h_min)["e"]


def fig09(d: float = 50e-6) -> dict:
    """Fig. 9: lubrication force and relative velocity against gap on approach and separation
    (FCC, d = 50 um, v0 = u_t/5, h0 = R, h_min = 0.1 R, K1 law)."""
    R = 0.5 * d
    h0, h_min, v0 = R, 0.1 * R, u_t(FCC, d) / 5
    out = {"v0": v0}
    fig, (ax_f, ax_v) = plt.subplots(1, 2, figsize=(10, 4))
    for law, c, label in (("k1", "C0", "K1 x eq. (11) (paper)"), ("classical", "C3", "eq. (6)"),
                          ("numerical", "C2", "exact gap, p(R) = 0")):
        mdl = model(FCC, d, law)
        res, stages = pair_path(mdl, v0, h0, h_min, n=150)
        for stage, ls in zip(stages, ("-", "--")):
            name = f"{label}, approach" if stage["approach"] else "separation"
            h = np.array(stage["h"])
            ax_f.loglog(h / R, stage["f_lub"], ls, color=c, label=name)
            ax_v.semilogx(h / R, stage["v"], ls, color=c, label=name)
        f_app = stages[0]["f_lub"]
        td = collide_time_domain(mdl, v0, h0, h_min)
        out[law] = {"F_contact_over_F_h0": f_app[-1] / f_app[0], "v_contact": res.v_contact,
                    "v_escape": res.v_escape, "e": res.e, "e_time_domain": td.e,
                    "e_abs_diff_time_domain": abs(td.e - res.e)}
    ax_f.set_xlabel("h / R")
    ax_f.set_ylabel("F_L [N]")
    ax_f.set_title("Fig. 9: FCC, d = 50 um, v0 = u_t/5, h_min = 0.1 R", fontsize=10)
    ax_f.legend(fontsize=7)
    ax_v.set_xlabel("h / R")
    ax_v.set_ylabel("relative velocity v [m/s]")
    ax_v.set_title("relative velocity (line styles as on the left)", fontsize=10)
    save(fig, "fig09_force_velocity.png")
    return out


def _velocity_grid(lo, hi, n, extra=()):
    return np.unique(np.concatenate((np.geomspace(lo, hi, n),
                                     [x for x in extra if lo < x < hi])))


def _outcome(mdl, v0, h0, h_min):
    res = pt.collide(mdl, v0, h0, h_min)
    return {"v0": v0, "St": mdl.stokes_number(v0), "contact": res.contact,
            "escape": res.escape, "e": res.e}


def fig10(d: float = 50e-6) -> dict:
    """Fig. 10: e against v0 from u_mf to u_t (FCC, d = 50 um, h0 = R, h_min = 0.1 R); classical
    theory (eq. 6) dotted; cfddem's exact-gap law and the paper's closed form eq. (26) beside."""
    R = 0.5 * d
    h0, h_min = R, 0.1 * R
    ut, umf = u_t(FCC, d), u_mf(FCC, d)
    laws = (("k1", "C0-", "K1 x eq. (11), exact integral (cfddem)"),
            ("classical", "k:", "classical eq. (6)"),
            ("numerical", "C2--", "exact gap, p(R) = 0 (cfddem 'numerical')"))
    marks = {"u_mf": umf, "u_t/50": ut / 50, "u_t/20": ut / 20, "u_t/5": ut / 5, "u_t": ut}
    fig, ax = plt.subplots(figsize=(6.2, 4.5))
    out = {"u_t": ut, "u_mf": umf, "e_at_u_t": {}, "v_e_star": {}}
    for law, fmt, label in laws:
        mdl = model(FCC, d, law)
        crit = pt.critical_numbers(mdl, h0, h_min)
        v = _velocity_grid(umf, ut, 140, [crit["v_e"] * (1 + s) for s in (1e-3, 1e-2, 3e-2)])
        e = np.array([restitution(mdl, vv, h0, h_min) for vv in v])
        ax.semilogx(v, e, fmt, label=label)
        out["e_at_u_t"][law] = float(e[-1])
        out["v_e_star"][law] = crit["v_e"]
        if law == "k1":
            e_paper = np.array([_paper_e(mdl, vv, h0, h_min) for vv in v])
            ax.semilogx(v, e_paper, "C1-.", lw=1, label="paper closed form, eq. (26)")
            out["e_at_u_t"]["paper_eq26"] = float(e_paper[-1])
            out["max_abs_e_diff_exact_vs_eq26"] = float(np.max(np.abs(e - e_paper)))
            out["e_monotone_k1"] = bool(np.all(np.diff(e) >= -1e-12))
        out.setdefault("cases", {})[law] = {
            name: _outcome(mdl, vv, h0, h_min) for name, vv in marks.items()}
    for i, ((name, vv), c) in enumerate(zip(marks.items(), COLORS)):
        ax.axvline(vv, color=c, lw=0.7, ls=":")
        ax.text(vv * 1.03, 0.05 + 0.12 * i, name, fontsize=7, color=c)
    ax.set_xlabel("initial approach velocity v0 [m/s]")
    ax.set_ylabel("restitution coefficient e")
    ax.set_ylim(0, 1)
    ax.set_xlim(0.9 * umf, 1.3 * ut)
    ax.set_title("Fig. 10: FCC, d = 50 um, h0 = R, h_min = 0.1 R", fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    save(fig, "fig10_e_vs_v0_fcc50.png")
    return out


def fig11(v_fixed=(0.005, 0.01, 0.02, 0.05, 0.1, 0.2)) -> dict:
    """Fig. 11: e for FCC d = 25-100 um and v0 from u_mf to u_t, K1 law, h_min = 0.1 R.
    Left: e against v0, one curve per size; right: e against d at fixed v0 (shown only where
    u_mf(d) <= v0 <= u_t(d)). The paper's axes are not in its caption: both readings are shown."""
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    out = {}
    for d, c in zip(DIAMETERS, COLORS):
        R = 0.5 * d
        mdl = model(FCC, d, "k1")
        lo, hi = u_mf(FCC, d), u_t(FCC, d)
        v = _velocity_grid(lo, hi, 80, [pt.critical_numbers(mdl, R, 0.1 * R)["v_e"] * 1.001])
        e = np.array([restitution(mdl, vv, R, 0.1 * R) for vv in v])
        ax.semilogx(v, e, "-", color=c, label=f"d = {d * 1e6:g} um")
        out[f"d_{d * 1e6:g}um"] = {"u_mf": lo, "u_t": hi, "e_at_u_t": float(e[-1])}
    sizes = np.linspace(DIAMETERS[0], DIAMETERS[-1], 31)
    for v0, c in zip(v_fixed, COLORS):
        e = np.full(sizes.size, np.nan)
        for i, d in enumerate(sizes):
            if u_mf(FCC, d) <= v0 <= u_t(FCC, d):
                e[i] = restitution(model(FCC, d, "k1"), v0, 0.5 * d, 0.05 * d)
        ax2.plot(sizes * 1e6, e, "o-", ms=3, color=c, label=f"v0 = {v0:g} m/s")
        out[f"e_vs_d_at_v0_{v0:g}"] = {"d_um": (sizes * 1e6).tolist(), "e": e.tolist()}
    ax.set_xlabel("initial approach velocity v0 [m/s] (u_mf to u_t of each size)")
    ax2.set_xlabel("particle diameter d [um]")
    for a in (ax, ax2):
        a.set_ylabel("restitution coefficient e")
        a.set_ylim(0, 1)
        a.legend(fontsize=8)
    ax.set_title("Fig. 11: FCC, h0 = R, h_min = 0.1 R, K1 law", fontsize=10)
    ax2.set_title("the same at fixed v0 (within u_mf..u_t of each size)", fontsize=10)
    save(fig, "fig11_e_vs_v0_fcc_sizes.png")
    return out


def fig12(d: float = 50e-6) -> dict:
    """Fig. 12: e against St for several roughnesses h_min/R (FCC, h0 = R, K1 law). The caption
    does not list the roughnesses: 0.1 (Table 1), 0.05, 0.02, 0.01 (the K1 range ends at 0.01).
    For the K1 law e(St) does not depend on d."""
    R = 0.5 * d
    st = np.geomspace(0.5, 1e4, 160)
    fig, ax = plt.subplots(figsize=(6.2, 4.5))
    out = {}
    for hr, c in zip((0.1, 0.05, 0.02, 0.01), COLORS):
        mdl = model(FCC, d, "k1")
        v = st * mdl.stokes_scale / mdl.m_eff
        e = np.array([restitution(mdl, vv, R, hr * R) for vv in v])
        e_paper = np.array([_paper_e(mdl, vv, R, hr * R) for vv in v])
        ax.semilogx(st, e, "-", color=c, label=f"h_min/R = {hr:g}")
        ax.semilogx(st, e_paper, ":", color=c, lw=1.5)
        crit = pt.critical_numbers(mdl, R, hr * R)
        paper = pt.paper_closed_form(mdl, v[0], R, hr * R)
        v1000 = 1000 * mdl.stokes_scale / mdl.m_eff
        out[f"h_min_over_R_{hr:g}"] = {
            "St_c_exact": crit["st_c"], "St_e_exact": crit["st_e"],
            "St_e_paper_eq26": paper["st_e"],
            "rel_diff_eq26_vs_exact": (paper["st_e"] - crit["st_e"]) / crit["st_e"],
            "one_minus_e_at_St_1000": 1.0 - restitution(mdl, v1000, R, hr * R)}
    ax.axvline(1000, color="0.5", lw=0.8, ls="--")
    ax.text(1100, 0.3, "St = 1000", fontsize=7)
    ax.set_xlabel("Stokes number St = m v0 / (6 pi mu R^2)")
    ax.set_ylabel("restitution coefficient e")
    ax.set_ylim(0, 1.02)
    ax.set_title("Fig. 12: FCC, h0 = R (solid: exact K1 law, dotted: eq. 26)", fontsize=10)
    ax.legend(fontsize=8)
    save(fig, "fig12_e_vs_st_roughness.png")
    return out


def fig14() -> dict:
    """Fig. 14: GB, h_min = 0.001 R, d = 25-100 um, v0 from u_mf to u_t: continuum (K1 law,
    K1 held at its h/R = 0.01 value below) against non-continuum (K2 x eq. 14); right panel:
    the K2 law's exact integral against the paper's eq. (27), which integrates eq. (14)
    without K2 (shown by cfddem's 'slip' law, K2 = 1)."""
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    out = {}
    for d, c in zip(DIAMETERS, COLORS):
        R = 0.5 * d
        h0, h_min = R, 1e-3 * R
        v = np.geomspace(u_mf(GB, d), u_t(GB, d), 60)
        cont, slip, k2 = (model(GB, d, law) for law in ("k1", "slip", "slip_k2"))
        e_cont = np.array([restitution(cont, vv, h0, h_min) for vv in v])
        e_k2 = np.array([restitution(k2, vv, h0, h_min) for vv in v])
        e_slip = np.array([restitution(slip, vv, h0, h_min) for vv in v])
        e_f2 = np.array([_paper_e(k2, vv, h0, h_min) for vv in v])
        ax.semilogx(v, e_cont, "-", color=c)
        ax.semilogx(v, e_k2, "--", color=c)
        ax2.semilogx(v, e_k2, "-", color=c)
        ax2.semilogx(v, e_f2, ":", color=c, lw=2)
        ax2.semilogx(v, e_slip, "--", color=c, lw=0.8)
        crit = {law: pt.critical_numbers(mdl, h0, h_min)["st_e"]
                for law, mdl in (("k1", cont), ("slip", slip), ("slip_k2", k2))}
        paper = pt.paper_closed_form(k2, v[0], h0, h_min)["st_e"]
        out[f"d_{d * 1e6:g}um"] = {
            "St_e_exact_k1": crit["k1"], "St_e_exact_slip_K2_1": crit["slip"],
            "St_e_exact_slip_k2": crit["slip_k2"], "St_e_paper_eq27": paper,
            "eq27_minus_exact_slip_K2_1": paper - crit["slip"],
            "exact_slip_k2_over_eq27": crit["slip_k2"] / paper,
            "e_at_u_t": {"k1": float(e_cont[-1]), "slip_k2": float(e_k2[-1]),
                         "paper_eq27": float(e_f2[-1])},
            "max_abs_e_diff_slip_k2_vs_eq27": float(np.max(np.abs(e_k2 - e_f2)))}
    for a in (ax, ax2):
        a.set_xlabel("initial approach velocity v0 [m/s] (u_mf to u_t of each size)")
        a.set_ylabel("restitution coefficient e")
        a.set_ylim(0, 1)
    legend_sizes_styles(ax, DIAMETERS, (("-", "continuum, K1 x eq. (11) (exact)"),
                                        ("--", "non-continuum, K2 x eq. (14) (exact)")),
                        fontsize=7, loc="upper left")
    legend_sizes_styles(ax2, DIAMETERS, (("-", "K2 x eq. (14), exact integral (cfddem)"),
                                         (":", "paper eq. (27)"),
                                         ("--", "eq. (14) with K2 = 1, exact integral")),
                        fontsize=7, loc="upper left")
    ax.set_title("Fig. 14: GB, h0 = R, h_min = 0.001 R", fontsize=10)
    ax2.set_title("non-continuum: the K2 law against the paper's eq. (27)", fontsize=10)
    save(fig, "fig14_gb_continuum_vs_slip.png")
    return out


def fig15(n_v: int = 25) -> dict:
    """Fig. 15: smooth GB (h_min = h_collapse), d = 25-100 um, v0 from u_mf to u_t.

    Curves per size: continuum K1 law integrated from R to h_collapse (eq. 18 at v0), without
    slip or van der Waals; the paper's Case 3 closed form (eq. 28: f2 from R to h_collapse);
    cfddem's exact Case 3 solution: K2 = 1.5 slip law plus van der Waals (eq. 17), energy ODE
    from R down to contact at Z0 and back (the collapse then happens inside the ODE)."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    out = {}
    for d, c in zip(DIAMETERS, COLORS):
        R = 0.5 * d
        v = np.geomspace(u_mf(GB, d), u_t(GB, d), n_v)
        cont = model(GB, d, "k1")
        case3 = model(GB, d, "slip_k15", vdw=True)
        h_c = [max(Z0, pt.collapse_distance_eq18(case3.r_eff, case3.mu, case3.l0, vv,
                                                 case3.hamaker)) for vv in v]
        e_cont = np.array([restitution(cont, vv, R, hc) for vv, hc in zip(v, h_c)])
        k15 = model(GB, d, "slip_k15")
        e_k15 = np.array([restitution(k15, vv, R, hc) for vv, hc in zip(v, h_c)])
        e_f3 = np.array([_paper_e(case3, vv, R, Z0) for vv in v])
        results = [pt.collide(case3, vv, R, Z0) for vv in v]
        e_ode = np.array([r.e for r in results])
        ax.semilogx(v, e_cont, ":", color=c, lw=1.5)
        ax.semilogx(v, e_f3, "--", color=c)
        ax.semilogx(v, e_ode, "-", color=c)
        out[f"d_{d * 1e6:g}um"] = {
            "v0": v.tolist(), "h_collapse_eq18": h_c, "e_continuum_k1": e_cont.tolist(),
            "e_paper_eq28": e_f3.tolist(), "e_exact_ode": e_ode.tolist(),
            "e_k15_lubrication_only_to_h_collapse": e_k15.tolist(),
            "max_abs_e_diff_ode_vs_eq28": float(np.max(np.abs(e_ode - e_f3))),
            "max_abs_e_diff_k15_to_hc_vs_eq28": float(np.max(np.abs(e_k15 - e_f3))),
            "max_abs_e_diff_ode_vs_k15_to_hc": float(np.max(np.abs(e_ode - e_k15)))}
    legend_sizes_styles(ax, DIAMETERS, (
        (":", "continuum K1 to h_collapse (no slip, no vdW)"),
        ("--", "paper eq. (28): f2 (K2 = 1) to h_collapse"),
        ("-", "cfddem exact: 1.5 x eq. (14) + vdW, energy ODE")), fontsize=7, loc="upper left")
    ax.set_xlabel("initial approach velocity v0 [m/s] (u_mf to u_t of each size)")
    ax.set_ylabel("restitution coefficient e")
    ax.set_ylim(0, 1)
    ax.set_title("Fig. 15: smooth GB, h0 = R, h_min = h_collapse, A = 1e-19 J", fontsize=10)
    save(fig, "fig15_gb_smooth_vdw.png")
    out["note"] = ("e_k15_lubrication_only_to_h_collapse is the paper's Case 3 law (K2 = 1.5) "
                   "integrated exactly without vdW, isolating the K2 factor missing from eq. 28; "
                   "e_exact_ode includes the van der Waals attraction on the separation stage "
                   "(adhesion well E = A R/(12 Z0)); eq. (28) does not")
    return out


def stated_outcomes(d: float = 50e-6) -> dict:
    """The u_mf, u_t/50, u_t/20 statements (Sec. 3.1) with the paper's u_t (Stokes) and with
    the package's beyond-Stokes u_t (Schiller-Naumann)."""
    R = 0.5 * d
    mdl = model(FCC, d, "k1")
    crit = pt.critical_numbers(mdl, R, 0.1 * R)
    paper = pt.paper_closed_form(mdl, 1.0, R, 0.1 * R)
    out = {"St_c_exact": crit["st_c"], "St_e_exact": crit["st_e"],
           "St_c_paper_eq26": paper["st_c"], "St_e_paper_eq26": paper["st_e"],
           "v_c_star": crit["v_c"], "v_e_star": crit["v_e"]}
    for drag in ("stokes", "schiller_naumann"):
        ut = u_t(FCC, d, drag)
        rows = {}
        for name, vv in (("u_mf", u_mf(FCC, d)), ("u_t/50", ut / 50), ("u_t/20", ut / 20),
                         ("u_t", ut)):
            res = pt.collide(mdl, vv, R, 0.1 * R)
            st = mdl.stokes_number(vv)
            rows[name] = {"v0": vv, "St": st, "contact": res.contact, "escape": res.escape,
                          "stage": res.stage, "e": res.e,
                          "St_over_St_e_exact": st / crit["st_e"],
                          "St_over_St_e_paper": st / paper["st_e"]}
        out[f"u_t_{drag}"] = {"u_t": ut, "cases": rows}
    return out
