"""Dilute granular gas with the near-contact law: its passages against the isolated-pair
theory and its capture fraction against the impact-velocity distribution.

usage: python validation/agglomeration/granular_gas.py [--n 2000] [--t-end 10] [--out DIR]

The gas (granular_common.py): FCC d = 50 um in air, phi = 1 %, no gravity, no drag, Case 1 of
Zhang, Noda & Horio (2005): k1 lubrication, h_min = 0.1 R, h0 = R, elastic contact e_c = 1
(Hertz, soft), no van der Waals; near contact off at the (elastic, frictionless) walls.
Maxwellian start with sigma0^2 = T0/m chosen so that v_e*^2 / (4 sigma0^2) = ``S_E``: the
flux-weighted impact velocities straddle v_e* (St_e* = 2.014).

Checks (each pass/fail in granular_gas.json):

(a) clean passages (``passages.clean``: near-head-on, impact cosine >= 0.9, no third body,
    closed) against the isolated-pair theory. Per log-St bin (4 per decade, bins with at
    least ``MIN_BIN`` events) the median of the residual e - e_theory must be within the
    tolerance: the half-width of its distribution-free confidence interval (order
    statistics of the binomial(n, 1/2) ranks) at level 1 - 0.05 / n_bins (Bonferroni over
    the bins), i.e. the measured scatter, plus the DEM's accuracy for one isolated pair
    (``DEM_PAIR_TOL`` = 0.005). e_theory is the same law integrated exactly for the pair's
    own impact geometry (``oblique_pair_e``: normal Stokes number and impact cosine at
    entry): a pair entering at cosine 0.9 rebounds with e well above the head-on e(St)
    (0.387 against 0.194 at St 2.5), because the tangential motion, which the law does not
    damp, turns into normal separation. The head-on curve e(St) (``restitution_curve``) is
    reported beside it with the same statistic, per bin and by impact cosine.
(b) capture (pass: the predicted fraction inside the Wilson 95 % interval). Captured in
    the record means still inside h0 ``capture_time`` after entry; an escaping passage just
    above St_e* takes longer than that (its exit speed -> 0), so the record's threshold is
    St_rec > St_e*, the St whose isolated-pair passage lasts exactly capture_time
    (``passage_time``). (b1) Measured capture fraction of the clean passages against the
    fraction the pair theory predicts for their measured (St, cos) (the measured impact
    distribution; judged), and against the head-on rule St < St_rec and St < St_e*
    (reported). (b2) The closed form for a Maxwellian gas: the fraction of passage entries
    with v_n < v with the flux-weighted distribution at the measured T(t) (granular_common
    docstring) against the entries of the early window (T > ``EARLY_T`` T0), all entries and
    the near-head-on ones (cos >= 0.9), Wilson 95 %; the closed form itself against a Monte
    Carlo sample of Maxwellian collisions. (b3, reported, no criterion) the capture fraction
    of the early near-head-on entries whatever their third bodies against the closed-form
    P(St < St_rec | cos >= 0.9).
Writes granular_gas.json and granular_gas.png into ``--out`` (default: this folder, the committed
reference results) and the raw run out/granular_gas_run.npz (events, T(t); used by
haff_cooling.py; not committed).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.stats import binom

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))
sys.path.insert(0, str(HERE))

from granular_common import (  # noqa: E402
    MU_AIR,
    RADIUS,
    RHO_P,
    GasTheory,
    build_gas,
    flux_cdf,
    flux_sample,
    mass,
    temperature,
)

from cfddem.agglomeration.compare import log_bins, wilson_interval  # noqa: E402
from cfddem.agglomeration.passages import clean, events_frame  # noqa: E402
from cfddem.agglomeration.theory import (  # noqa: E402
    PairSetting,
    critical_stokes,
    restitution_curve,
)
from cfddem.dem import NearContact  # noqa: E402
from cfddem.dem.layout import E_I, E_J, E_T_IN, N_EVENT  # noqa: E402
from cfddem.physics.pair_theory import velocity_along  # noqa: E402

S_E = 0.6            # v_e*^2 / (4 sigma0^2) at the start
COS_MIN = 0.9        # passages.clean default
MIN_BIN = 20         # events for a bin to be judged
EARLY_T = 0.85       # early window: T(t) > EARLY_T T0
LEVEL = 0.95
CHI_BINARY = 0.05     # |J_ext| / (m_eff |v_in|) below which a passage counts as binary
MAX_BOUNCES = 200    # reflections at h_min after which an oblique pair counts as held
DEM_PAIR_TOL = 0.005  # the DEM's accuracy for one isolated pair (tests/pair/test_pair_dem.py)


def case1_setting(radius: float = RADIUS) -> PairSetting:
    """Case 1 of the paper: FCC in air, k1 law, h_min = 0.1 R, h0 = R, e_c = 1, no vdW."""
    return PairSetting(radius=radius, rho_p=RHO_P, mu=MU_AIR, l0=0.0, law="k1", hamaker=0.0,
                       z0=4e-10, h_min=0.1 * radius, h0_over_r=1.0, e_c=1.0)


def passage_time(setting: PairSetting, st: float, nodes: int = 600) -> float:
    """Time [s] an isolated pair entering h0 at Stokes number ``st`` spends inside h0 (inf
    if captured): int dh / v(h) over the approach h0 -> h_min and, after the rebound at e_c
    v_contact, over the separation h_min -> h0, v(h) by the exact impulse
    (pair_theory.velocity_along); the 1/v singularities at the ends are integrable and the
    log-spaced trapezoid is refined until the time changes by < 1e-3."""
    m = setting.model
    v0 = st * m.stokes_scale / m.m_eff
    if st <= critical_stokes(setting)["st_e"]:
        return math.inf
    out = None
    for k in (nodes, 2 * nodes, 4 * nodes):
        hs = np.geomspace(setting.h0, setting.h_min, k)
        va = velocity_along(m, hs, v0)
        vs = velocity_along(m, hs[::-1], setting.e_c * va[-1])
        t = float(np.trapezoid(1.0 / va, -hs) + np.trapezoid(1.0 / vs, hs[::-1]))
        if out is not None and abs(t - out) < 1e-3 * t:
            return t
        out = t
    return out


def record_threshold(setting: PairSetting, capture_time: float) -> float:
    """St_rec: the St whose passage lasts ``capture_time`` (recorded captured below it)."""
    st_e = critical_stokes(setting)["st_e"]
    return brentq(lambda s: passage_time(setting, s) - capture_time, st_e * (1 + 1e-6),
                  st_e * 50.0, xtol=1e-6 * st_e)


def oblique_pass(setting: PairSetting, st: float, cos: float, t_max: float,
                 rtol: float = 1e-9) -> tuple[bool, float, float, float]:
    """One passage of an isolated *oblique* pair through h0 (impact cosine ``cos`` at entry,
    normal Stokes number ``st``), by exact integration of the same law in the plane of the
    relative motion: m_eff dv/dt = -g(h) (v . n) n for h_min <= h < h0 (the law acts on the
    normal velocity only, as in the DEM; no tangential lubrication, frictionless contact;
    with a Hamaker constant the attraction F_vdW(h) along -n as well), the contact at h_min
    an instantaneous reflection v_n -> -e_c v_n (``MAX_BOUNCES`` reflections: held, as the
    record's captured). scipy solve_ivp
    (LSODA) with terminal events at h = h_min and at the exit |r| = D = 2R + h0, up to
    ``t_max``. Returns (left h0, v_n at the end, |v_rel|^2 at entry, |v_rel|^2 at the end)."""
    from scipy.integrate import solve_ivp

    m = setting.model
    m_eff = m.m_eff
    big = 2.0 * setting.radius
    dist = big + setting.h0
    vn = st * m.stokes_scale / m_eff
    g = vn / cos
    y = np.array([dist * math.sqrt(max(1.0 - cos * cos, 0.0)), dist * cos, 0.0, -g])

    def rhs(_t, y):
        r = math.hypot(y[0], y[1])
        h = r - big
        if not setting.h_min <= h < setting.h0:
            return [y[2], y[3], 0.0, 0.0]
        nx, nz = y[0] / r, y[1] / r
        a = -m.resistance_at(h) * (y[2] * nx + y[3] * nz) / m_eff
        if m.hamaker > 0.0:
            a -= m.vdw_at(h) / m_eff
        return [y[2], y[3], a * nx, a * nz]

    def touch(_t, y):
        return math.hypot(y[0], y[1]) - big - setting.h_min
    touch.terminal, touch.direction = True, -1.0

    def leave(_t, y):
        return math.hypot(y[0], y[1]) - dist * (1.0 + 1e-9)
    leave.terminal, leave.direction = True, 1.0

    t = 0.0
    for _ in range(MAX_BOUNCES):
        try:
            sol = solve_ivp(rhs, (t, t_max), y, method="LSODA", events=(touch, leave),
                            rtol=rtol, atol=1e-12 * dist, max_step=setting.h0 / (10.0 * g))
        except ValueError:  # an attracted pair pulled back onto h_min at once: held there
            return False, 0.0, g * g, y[2] ** 2 + y[3] ** 2
        y, t = sol.y[:, -1].copy(), float(sol.t[-1])
        r = math.hypot(y[0], y[1])
        nx, nz = y[0] / r, y[1] / r
        v_n = y[2] * nx + y[3] * nz
        if sol.status != 1 or sol.t_events[1].size:
            return bool(sol.status == 1), v_n, g * g, y[2] ** 2 + y[3] ** 2
        y[2] -= (1.0 + setting.e_c) * v_n * nx  # reflection at h_min
        y[3] -= (1.0 + setting.e_c) * v_n * nz
        y[0:2] *= (big + setting.h_min * (1.0 + 1e-9)) / r
    return False, v_n, g * g, y[2] ** 2 + y[3] ** 2


def oblique_pair_e(setting: PairSetting, st: float, cos: float, capture_time: float) -> float:
    """e = -v_n,out / v_n,in of the oblique isolated pair (:func:`oblique_pass`); 0 if it is
    still inside h0 after ``capture_time`` (what the record calls captured)."""
    left, v_n, _, _ = oblique_pass(setting, st, cos, capture_time)
    return v_n / (st * setting.model.stokes_scale / setting.model.m_eff) if left else 0.0


def oblique_pair_state(setting: PairSetting, st: float, cos: float,
                       t_max: float) -> tuple[float, float]:
    """(|v_rel|^2 at entry, |v_rel|^2 on leaving h0 or at ``t_max``) of the oblique pair."""
    _, _, g_in2, g_out2 = oblique_pass(setting, st, cos, t_max)
    return g_in2, g_out2


def run_gas(n: int = 1000, phi: float = 0.01, seed: int = 1, t_end_free: float = 12.0,
            capture_time: float = 0.03, samples: int = 120, s_e: float = S_E,
            log=print) -> dict:
    """Run the near-contact gas to ``t_end_free`` initial mean free times; returns events
    (closed and open at the end, permanent ids), T(t) samples and the set-up."""
    setting = case1_setting()
    crit = critical_stokes(setting)
    m_pair = setting.model
    v_e = crit["st_e"] * m_pair.stokes_scale / m_pair.m_eff
    sigma0 = v_e / (2.0 * math.sqrt(s_e))
    nc = NearContact(law="k1", mu=MU_AIR, h_min=setting.h_min, h0_over_r=1.0, record=True,
                     capture_time=capture_time, walls=False)
    gas = build_gas(n, phi, sigma0, seed, near=nc, restitution=1.0,
                    excl_gap=setting.h0 + 0.2 * RADIUS)
    dem = gas.dem
    theory = GasTheory(n, gas.side, RADIUS, 2.0 * RADIUS)
    t_free0 = 1.0 / theory.omega(sigma0)
    t_end = t_end_free * t_free0
    steps = int(math.ceil(t_end / dem.dt))
    chunk = max(1, steps // samples)
    times, temps = [0.0], [temperature(dem.state.v)]
    t0 = time.perf_counter()
    while dem.step < steps:
        dem.advance(min(chunk, steps - dem.step))
        times.append(dem.time)
        temps.append(temperature(dem.state.v))
    wall = time.perf_counter() - t0
    log(f"NC gas: N {n}, L {gas.side:.4g} m, sigma0 {sigma0:.4g} m/s, dt {dem.dt:.3g} s "
        f"({dem.dt_reason}), {steps} steps, {dem.time:.4g} s = {t_end_free:g} t_free0, "
        f"{wall:.0f} s wall ({wall / steps / n * 1e9:.0f} ns per particle-step, loaded "
        "machine)")
    return {"events": dem.event_table(), "open": dem.open_passages(),
            "times": np.array(times), "temps": np.array(temps), "n": n, "phi": phi,
            "side": gas.side, "sigma0": sigma0, "dt": dem.dt, "steps": steps,
            "t_free0": t_free0, "capture_time": capture_time, "seed": seed,
            "wall_s": wall, "t_end": dem.time, "young": dem.model.materials[0].young}


def save_run(run: dict, path: Path) -> None:
    np.savez_compressed(path, **{k: np.asarray(v) for k, v in run.items()})


def load_run(path: Path) -> dict:
    z = np.load(path)
    return {k: (z[k].item() if z[k].ndim == 0 else z[k]) for k in z.files}


def median_ci(x: np.ndarray, level: float) -> tuple[float, float]:
    """Distribution-free confidence interval of the median: order statistics x_(l), x_(u)
    with binomial(n, 1/2) ranks covering ``level``."""
    x = np.sort(np.asarray(x))
    n = x.size
    a = (1.0 - level) / 2.0
    lo = int(binom.ppf(a, n, 0.5))
    hi = int(binom.isf(a, n, 0.5))
    return float(x[max(lo - 1, 0)]), float(x[min(hi, n - 1)])


def check_restitution(cl, e_theory: np.ndarray) -> dict:
    """(a): per log-St bin the median of e - e_theory against its distribution-free
    interval at level 1 - 0.05 / (judged bins)."""
    st = cl["st"].to_numpy()
    res = cl["e"].to_numpy() - e_theory
    edges = log_bins(st, 4)
    idx = np.digitize(st, edges) - 1
    judged = [k for k in range(edges.size - 1) if np.sum(idx == k) >= MIN_BIN]
    level = 1.0 - (1.0 - LEVEL) / max(len(judged), 1)
    rows = []
    for k in range(edges.size - 1):
        sel = idx == k
        if not sel.any():
            continue
        r = res[sel]
        row = {"st_lo": float(edges[k]), "st_hi": float(edges[k + 1]), "n": int(sel.sum()),
               "st_median": float(np.median(st[sel])),
               "e_median": float(np.median(cl["e"].to_numpy()[sel])),
               "e_theory_median": float(np.median(e_theory[sel])),
               "residual_median": float(np.median(r)),
               "residual_iqr": float(np.subtract(*np.quantile(r, [0.75, 0.25])))}
        if k in judged:
            lo, hi = median_ci(r, level)
            half = float(max(hi - np.median(r), np.median(r) - lo))
            row.update({"ci_lo": lo, "ci_hi": hi, "ci_half_width": half,
                        "tolerance": half + DEM_PAIR_TOL,
                        "pass": bool(abs(np.median(r)) <= half + DEM_PAIR_TOL)})
        rows.append(row)
    ok = all(r["pass"] for r in rows if "pass" in r) and bool(judged)
    return {"bins": rows, "level": level, "min_bin": MIN_BIN, "pass": ok,
            "n": int(st.size)}


def binary_passages(frame):
    """Approaching, closed particle-pair passages with chi = |J_ext| / (m_eff |v_in|) below
    ``CHI_BINARY``: the other forces changed their normal velocity by less than 5 %, whatever
    their third bodies and impact cosine."""
    return frame[(frame["wall"] < 0) & (frame["v_in"] < 0) & (frame["chi"] < CHI_BINARY)
                 & frame["outcome"].isin(["escaped", "captured"])]


def check_binary(frame, setting: PairSetting, capture_time: float) -> dict:
    """The binary passages against the oblique isolated pair at each one's (St, cos): e as
    in (a), and the capture fraction (Wilson 95 %) against the pair's."""
    b = binary_passages(frame)
    e_obl = np.array([oblique_pair_e(setting, s_, c_, capture_time)
                      for s_, c_ in zip(b["st"], b["impact_cos"], strict=True)])
    res = check_restitution(b, e_obl)
    cap = (b["outcome"] == "captured").to_numpy()
    lo, hi = wilson_interval(int(cap.sum()), cap.size)
    pred = float(np.mean(e_obl == 0.0))
    return {"n": int(len(b)), "of_approaching_pairs": float(len(b) / max(len(
        frame[(frame["wall"] < 0) & (frame["v_in"] < 0)
              & frame["outcome"].isin(["escaped", "captured"])]), 1)),
            "with_third_bodies": int((b["third"] > 0).sum()),
            "restitution": res, "capture": float(cap.mean()), "capture_ci": [float(lo),
                                                                              float(hi)],
            "capture_pair": pred, "pass": bool(res["pass"] and lo <= pred <= hi)}


def analyse(run: dict, log=print) -> dict:
    setting = case1_setting()
    crit = critical_stokes(setting)
    m_pair = setting.model
    m = mass()
    v_per_st = m_pair.stokes_scale / m_pair.m_eff
    st_rec = record_threshold(setting, run["capture_time"])
    radius_by_id = np.full(run["n"], RADIUS)
    mass_by_id = np.full(run["n"], m)
    ev = run["events"].reshape(-1, N_EVENT)
    frame = events_frame(ev, radius_by_id, mass_by_id, MU_AIR)
    cl = clean(frame, COS_MIN)
    out = {"setting": {k: getattr(setting, k) for k in ("radius", "rho_p", "mu", "law",
                                                          "h_min", "h0", "e_c")},
           "st_c": crit["st_c"], "st_e": crit["st_e"], "v_e": crit["st_e"] * v_per_st,
           "st_rec": st_rec, "capture_time": run["capture_time"],
           "counts": {k: int(v) for k, v in frame["outcome"].value_counts().items()}}
    out["counts"]["particle_pairs"] = int((frame["wall"] < 0).sum())
    out["counts"]["clean"] = int(len(cl))
    out["counts"]["open_at_end"] = int(run["open"].reshape(-1, N_EVENT).shape[0])

    # (a) restitution: against the oblique isolated pair at each event's (St, cos) and,
    # reported beside it, the head-on curve e(St)
    st = cl["st"].to_numpy()
    cosi = cl["impact_cos"].to_numpy()
    e_obl = np.array([oblique_pair_e(setting, s_, c_, run["capture_time"])
                      for s_, c_ in zip(st, cosi)])
    grid = np.geomspace(st.min() / 1.01, st.max() * 1.01, 200)
    curve = restitution_curve(setting, grid)
    e_head = np.interp(np.log(st), np.log(grid), curve)
    a = check_restitution(cl, e_obl)
    a_head = check_restitution(cl, e_head)
    out["restitution"] = a
    out["restitution_head_on_curve"] = a_head
    by_cos = []
    for c_lo, c_hi in ((COS_MIN, 0.95), (0.95, 0.98), (0.98, 1.0 + 1e-12)):
        sel = (cosi >= c_lo) & (cosi < c_hi) & (cl["outcome"] == "escaped").to_numpy()
        if sel.any():
            by_cos.append({"cos_lo": c_lo, "cos_hi": min(c_hi, 1.0), "n": int(sel.sum()),
                           "median_e_minus_head_on": float(np.median((cl["e"].to_numpy()
                                                                      - e_head)[sel])),
                           "median_e_minus_oblique": float(np.median((cl["e"].to_numpy()
                                                                      - e_obl)[sel]))})
    out["residual_by_cos"] = by_cos
    out["binary"] = check_binary(frame, setting, run["capture_time"])

    # (b1) capture of the clean passages against the pair theory at their (St, cos) and, for
    # the head-on theory, against their St (the measured impact distribution)
    cap = (cl["outcome"] == "captured").to_numpy()
    pred = e_obl == 0.0
    k, nn = int(cap.sum()), int(cap.size)
    lo, hi = wilson_interval(k, nn)
    out["capture_clean"] = {
        "n": nn, "captured": k, "fraction": k / nn, "ci_lo": float(lo), "ci_hi": float(hi),
        "predicted_oblique_pair": float(np.mean(pred)),
        "predicted_st_rec": float(np.mean(st < st_rec)),
        "predicted_st_e": float(np.mean(st < crit["st_e"])),
        "captured_but_predicted_escape": int(np.sum(cap & ~pred)),
        "escaped_but_predicted_capture": int(np.sum(~cap & pred)),
        "pass": bool(lo <= float(np.mean(pred)) <= hi)}
    for c_min in (0.98,):
        sel = cosi >= c_min
        kk = int(cap[sel].sum())
        l_, h_ = wilson_interval(kk, int(sel.sum()))
        out["capture_clean"][f"cos_ge_{c_min}"] = {
            "n": int(sel.sum()), "captured": kk, "ci_lo": float(l_), "ci_hi": float(h_),
            "predicted_st_rec": float(np.mean(st[sel] < st_rec)),
            "predicted_oblique_pair": float(np.mean(pred[sel]))}

    # (b2) closed form on the early entries (closed or open; released rows repeat a capture)
    op = run["open"].reshape(-1, N_EVENT)
    op_frame = events_frame(op, radius_by_id, mass_by_id, MU_AIR) if op.size else None
    entries = frame[frame["outcome"].isin(["escaped", "captured"])]
    if op_frame is not None:
        # open rows of passages already recorded captured are repeats: keep the first row
        seen = set(zip(entries["id_i"], entries["id_j"], entries["t_in"]))
        keep = [(a_, b_, c_) not in seen for a_, b_, c_ in
                zip(op_frame["id_i"], op_frame["id_j"], op_frame["t_in"])]
        entries = pd.concat([entries, op_frame[keep]])
    entries = entries[(entries["wall"] < 0) & (entries["v_in"] < 0.0)]
    times, temps = run["times"], run["temps"]
    t_early = float(times[np.argmax(temps < EARLY_T * temps[0])]) \
        if np.any(temps < EARLY_T * temps[0]) else float(times[-1])
    early = entries[entries["t_in"] < t_early]
    sig = np.sqrt(np.interp(early["t_in"].to_numpy(), times, temps))
    vn = np.abs(early["v_in"].to_numpy())
    closed = {}
    for name, cmin, sel in (("all", 0.0, np.ones(len(early), bool)),
                            ("head_on", COS_MIN, (early["impact_cos"] >= COS_MIN).to_numpy())):
        for label, st_thr in (("st_e", crit["st_e"]), ("st_rec", st_rec)):
            v_thr = st_thr * v_per_st
            kk, n2 = int(np.sum(vn[sel] < v_thr)), int(sel.sum())
            l2, h2 = wilson_interval(kk, n2)
            p = float(np.mean(flux_cdf(v_thr, sig[sel], cmin)))
            closed[f"{name}_{label}"] = {"n": n2, "below": kk, "fraction": kk / n2,
                                         "ci_lo": float(l2), "ci_hi": float(h2),
                                         "closed_form": p, "pass": bool(l2 <= p <= h2)}
    # the closed form against a Monte Carlo of Maxwellian collisions at sigma0
    rng = np.random.default_rng(7)
    mc_vn, mc_cos = flux_sample(run["sigma0"], 4_000_000, rng)
    mc = {}
    for name, cmin, sel in (("all", 0.0, np.ones(mc_vn.size, bool)),
                            ("head_on", COS_MIN, mc_cos >= COS_MIN)):
        v_thr = crit["st_e"] * v_per_st
        p_mc = float(np.mean(mc_vn[sel] < v_thr))
        se = math.sqrt(p_mc * (1 - p_mc) / sel.sum())
        p_cf = float(flux_cdf(v_thr, run["sigma0"], cmin))
        mc[name] = {"monte_carlo": p_mc, "se": se, "closed_form": p_cf, "samples": int(sel.sum()),
                    "pass": bool(abs(p_mc - p_cf) <= 4.0 * se)}
    out["closed_form"] = {"t_early": t_early, "t_early_over_t_free0": t_early / run["t_free0"],
                          "entries_early": int(len(early)), "checks": closed,
                          "monte_carlo": mc}
    # (b3) capture of early near-head-on entries, third bodies allowed
    hd = early[(early["impact_cos"] >= COS_MIN) & early["outcome"].isin(["escaped",
                                                                         "captured"])]
    k3 = int((hd["outcome"] == "captured").sum())
    l3, h3 = wilson_interval(k3, len(hd))
    sig3 = np.sqrt(np.interp(hd["t_in"].to_numpy(), times, temps))
    out["capture_early_head_on_any_third"] = {
        "n": int(len(hd)), "captured": k3, "fraction": k3 / max(len(hd), 1),
        "ci_lo": float(l3), "ci_hi": float(h3),
        "closed_form_st_rec": float(np.mean(flux_cdf(st_rec * v_per_st, sig3, COS_MIN))),
        "with_third_body": int((hd["third"] > 0).sum())}

    # captured pairs still together at the end, and the clusters they make
    if op.size:
        t_end = float(run["t_end"])
        held = op[t_end - op[:, E_T_IN] >= run["capture_time"]]
        held = held[held[:, E_J] >= 0]
        i, j = held[:, E_I].astype(int), held[:, E_J].astype(int)
        g = coo_matrix((np.ones(i.size), (i, j)), shape=(run["n"], run["n"]))
        nc_, lab = connected_components(g, directed=False)
        sizes = np.bincount(lab)
        out["captured_at_end"] = {"pairs": int(i.size),
                                  "particles_in_clusters": int(np.sum(sizes[sizes > 1])),
                                  "largest_cluster": int(sizes.max()),
                                  "clusters": int(np.sum(sizes > 1))}
    out["pass"] = bool(out["restitution"]["pass"] and out["capture_clean"]["pass"]
                       and out["binary"]["pass"]
                       and all(c["pass"] for c in closed.values())
                       and all(c["pass"] for c in mc.values()))
    out["_plot"] = {"clean": cl, "grid": grid, "curve": curve, "e_obl": e_obl,
                    "early": early, "sig": sig}
    return out


def figure(out: dict, run: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    p = out["_plot"]
    cl = p["clean"]
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    cap = (cl["outcome"] == "captured").to_numpy()
    sc = ax[0].scatter(cl["st"][~cap], cl["e"][~cap], s=6, c=cl["impact_cos"][~cap],
                       cmap="viridis", vmin=COS_MIN, vmax=1.0, label="clean passages (escaped)")
    fig.colorbar(sc, ax=ax[0], label="impact cosine at entry")
    ax[0].plot(cl["st"][cap], cl["e"][cap], "x", ms=3, alpha=0.5, color="C3",
               label="captured (e = 0)")
    ax[0].set_xscale("log")
    ax[0].plot(p["grid"], p["curve"], "k-", label="isolated pair, head-on, exact")
    setting = case1_setting()
    st_o = np.geomspace(out["st_e"] * 1.01, max(p["grid"].max(), 8.0), 25)
    for c_, ls in ((0.95, "--"), (0.9, ":")):
        ax[0].plot(st_o, [oblique_pair_e(setting, x, c_, run["capture_time"]) for x in st_o],
                   "k", ls=ls, lw=1, label=f"isolated pair, impact cosine {c_}")
    for name, key, col in (("median vs oblique pair", "restitution", "C1"),
                           ("median vs head-on", "restitution_head_on_curve", "C0")):
        b = [r for r in out[key]["bins"] if "pass" in r]
        ax[0].errorbar([r["st_median"] for r in b],
                       [r["e_theory_median"] + r["residual_median"] for r in b],
                       yerr=[[r["residual_median"] - r["ci_lo"] for r in b],
                             [r["ci_hi"] - r["residual_median"] for r in b]],
                       fmt="o", color=col, ms=4, capsize=3,
                       label=f"bin: theory median + residual median ({name}), CI")
    ax[0].axvline(out["st_e"], ls=":", color="k", lw=0.8)
    ax[0].set_xlabel("St at entry (h0)")
    ax[0].set_ylabel("e")
    ax[0].set_title("(a) clean passages vs pair theory")
    ax[0].set_xlim(0.3, None)
    ax[0].legend(fontsize=6, loc="upper left")
    early, sig = p["early"], p["sig"]
    v_per_st = out["v_e"] / out["st_e"]
    for name, cmin, sel, col in (("all entries", 0.0, np.ones(len(early), bool), "C0"),
                                 ("cos >= 0.9", COS_MIN,
                                  (early["impact_cos"] >= COS_MIN).to_numpy(), "C1")):
        st = np.sort(early["st"].to_numpy()[sel])
        ax[1].semilogx(st, np.arange(1, st.size + 1) / st.size, color=col, lw=1.5,
                       label=f"DEM early entries, {name} ({st.size})")
        grid = np.geomspace(st.min(), st.max(), 200)
        cf = [np.mean(flux_cdf(s * v_per_st, sig[sel], cmin)) for s in grid]
        ax[1].semilogx(grid, cf, "--", color="k" if cmin == 0 else "0.4",
                       label=f"flux-weighted Maxwellian, {name}")
    ax[1].axvline(out["st_e"], ls=":", color="k", lw=0.8)
    ax[1].set_xlabel("St at entry")
    ax[1].set_ylabel("cumulative fraction")
    ax[1].set_title(f"(b) impact distribution, t < {out['closed_form']['t_early']:.3g} s")
    ax[1].legend(fontsize=7)
    from matplotlib.ticker import NullFormatter
    for a_ in ax[:2]:
        a_.xaxis.set_minor_formatter(NullFormatter())
    ax[2].plot(run["times"] / run["t_free0"], run["temps"] / run["temps"][0], "C0-")
    ax[2].axhline(EARLY_T, ls=":", color="k", lw=0.8)
    ax[2].set_xlabel("t / t_free0")
    ax[2].set_ylabel("T / T0")
    ax[2].set_title("granular temperature (see haff_cooling.py)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _json(obj):
    if isinstance(obj, dict):
        return {k: _json(v) for k, v in obj.items() if not k.startswith("_")}
    if isinstance(obj, list | tuple):
        return [_json(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    return obj


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--phi", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--t-end", type=float, default=10.0, help="in initial mean free times")
    ap.add_argument("--capture-time", type=float, default=0.03, help="s")
    ap.add_argument("--out", default=str(HERE))
    ap.add_argument("--runs", default=str(HERE / "out"), help="folder of the raw run")
    ap.add_argument("--reuse", action="store_true",
                    help="analyse the saved granular_gas_run.npz instead of running")
    args = ap.parse_args(argv)
    out_dir = Path(args.out)
    runs_dir = Path(args.runs)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs_dir.mkdir(parents=True, exist_ok=True)
    if args.reuse:
        run = load_run(runs_dir / "granular_gas_run.npz")
    else:
        run = run_gas(args.n, args.phi, args.seed, args.t_end, args.capture_time)
        save_run(run, runs_dir / "granular_gas_run.npz")
    out = analyse(run)
    figure(out, run, out_dir / "granular_gas.png")
    res = {"run": {k: run[k] for k in ("n", "phi", "side", "sigma0", "dt", "steps",
                                       "t_free0", "t_end", "seed", "wall_s", "young")},
           **out}
    (out_dir / "granular_gas.json").write_text(json.dumps(_json(res), indent=1))
    c = out["capture_clean"]
    for key in ("restitution", "restitution_head_on_curve"):
        a = out[key]
        print(f"(a) {key}: {a['n']} clean passages, bins judged at level {a['level']:.4f}: "
              + ("PASS" if a["pass"] else "FAIL"))
        for r in a["bins"]:
            print(f"   St {r['st_lo']:.3g}-{r['st_hi']:.3g}: n {r['n']}, median e "
                  f"{r['e_median']:.3f}, theory median {r['e_theory_median']:.3f}, median "
                  f"residual {r['residual_median']:+.4f}"
                  + (f" CI [{r['ci_lo']:+.4f}, {r['ci_hi']:+.4f}] "
                     f"{'ok' if r['pass'] else 'FAIL'}" if "pass" in r else " (not judged)"))
    print("residual by impact cosine:", out["residual_by_cos"])
    print(f"(b1) clean capture {c['captured']}/{c['n']} = {c['fraction']:.3f} "
          f"[{c['ci_lo']:.3f}, {c['ci_hi']:.3f}], predicted: oblique pair "
          f"{c['predicted_oblique_pair']:.3f}, St < St_rec = {out['st_rec']:.4g}: "
          f"{c['predicted_st_rec']:.3f}, St < St_e*: {c['predicted_st_e']:.3f}: "
          + ("PASS" if c["pass"] else "FAIL"), c["cos_ge_0.98"])
    for name, r in out["closed_form"]["checks"].items():
        print(f"(b2) early {name}: {r['below']}/{r['n']} = {r['fraction']:.3f} "
              f"[{r['ci_lo']:.3f}, {r['ci_hi']:.3f}], closed form {r['closed_form']:.3f}: "
              + ("PASS" if r["pass"] else "FAIL"))
    for name, r in out["closed_form"]["monte_carlo"].items():
        print(f"(b2) closed form vs Monte Carlo, {name}: {r['closed_form']:.4f} vs "
              f"{r['monte_carlo']:.4f} +- {r['se']:.4f}")
    print("(b3)", out["capture_early_head_on_any_third"])
    print("counts", out["counts"], "captured at end", out.get("captured_at_end"))
    b = out["binary"]
    print(f"binary passages (chi < {CHI_BINARY}): {b['n']} ({b['with_third_bodies']} with third "
          f"bodies), capture {b['capture']:.3f} {b['capture_ci']} vs pair "
          f"{b['capture_pair']:.3f}; e against the oblique pair: "
          + ("PASS" if b["restitution"]["pass"] else "FAIL"))
    print("granular_gas:", "PASS" if out["pass"] else "FAIL")
    return 0 if out["pass"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
