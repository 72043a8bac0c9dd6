"""Homogeneous cooling of a dilute granular gas: Haff's law with constant e, and the cooling
the near-contact law gives instead.

usage: python validation/agglomeration/haff_cooling.py [--seeds 6] [--n 600] [--out DIR]

Part A (constant e, judged). The gas of granular_common.py (FCC 50 um, phi = 1 %, closed
elastic frictionless box, no gravity, no gas) with dry linear spring-dashpot contacts of
restitution e = ``E_CONST`` and no near-contact force. Kinetic theory (granular_common
docstring; Haff 1983; Brilliantov & Poeschel 2004, ch. 6):

    d sigma^2/dt = -(1/3) (1 - e^2) omega sigma^2,  omega = 4 sqrt(pi) n g0(phi) d^2 sigma f_w

so sigma^2(t) = sigma0^2 / (1 + t/tau)^2 with tau = 6 / ((1 - e^2) omega0), n = N / (L - d)^3
the centre density of the accessible cube, g0 Carnahan-Starling, f_w the wall factor. Each
seed's tau is fitted (least squares in ln T, T0 fixed at its exact initial value) over
t <= ``T_END`` tau_pred. Pass: the prediction inside the 95 % Student-t interval of the seeds'
mean tau (the measured spread) around the prediction with the DEM's own restitution,
measured from the collisions themselves (the prediction with the prescribed e is reported
beside it). For that the contacts carry a zero-force
near-contact record (law ``none``, h0 = 0.02 R): every collision is an event with its normal
velocities in and out, which gives the measured collision rate against omega(t), the
measured restitution at contact (1 - e_c^2) = sum (v_in^2 - v_out^2) / sum v_in^2 (normal
speeds carried from h0 to contact, ``collision_stats``) against the prescribed e, the
collision-weighted <v_n^2> against the Maxwellian 4 sigma^2, and the energy budget.

Part B (near-contact law, reported against two predictions, no pass criterion: the
predictions are approximations whose error is the finding). The near-contact gas of
granular_gas.py (Case 1, e_c = 1: all dissipation is lubrication; its saved run is reused).
Each passage through h0 (D = 2R + h0 = 3R between centres) removes energy (the number of
passages is checked against int N omega_D(t) / 2 dt with the measured T(t)); with the
flux-weighted Maxwellian passage distribution at the current T (granular_common):

    d sigma^2/dt = -(2 / (3 n m)) Gamma_D <dE>,  Gamma_D = 2 sqrt(pi) n^2 g(D) D^2 sigma f_w

(i) the brief's prediction: dE = (1/2) m_eff v_n^2 (1 - e(St_n)^2) with the head-on e(St)
    of the pair theory applied to every passage (grazing ones included), e = 0 below St_e*;
(ii) the same law integrated for each passage's own geometry (granular_gas.oblique_pair_e
    extended to return the relative kinetic energy lost, tabulated over (St_n, cos)), the
    (v_n, v_t) pairs a fixed Monte Carlo sample of the flux-weighted distribution;
both integrated with scipy solve_ivp, and beside them Haff's law with the constant e_eff that
has the same initial cooling rate as (i). Captured pairs are counted from the record.
Writes haff_cooling.json and haff_cooling.png.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import minimize_scalar
from scipy.stats import t as student_t

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))
sys.path.insert(0, str(HERE))

from granular_common import (  # noqa: E402
    RADIUS,
    GasTheory,
    build_gas,
    energy_loss_rate,
    haff,
    mass,
    temperature,
)
from granular_gas import (  # noqa: E402
    MU_AIR,
    _json,
    case1_setting,
    load_run,
    run_gas,
    save_run,
)

from cfddem.agglomeration.passages import events_frame  # noqa: E402
from cfddem.agglomeration.theory import restitution_curve  # noqa: E402
from cfddem.dem import NearContact  # noqa: E402
from cfddem.dem.layout import N_EVENT  # noqa: E402

E_CONST = 0.7
T_END = 2.0          # run and fit to this many predicted Haff times
SIGMA0 = 0.05        # m/s (dry gas: the results scale with R / sigma0)
H0_RECORD = 0.02     # h0 / R of the zero-force collision record


def run_haff(n: int, seed: int, e: float = E_CONST, phi: float = 0.01, t_end_tau: float = T_END,
             samples: int = 80, log=print) -> dict:
    """One constant-e gas to ``t_end_tau`` predicted Haff times: T(t) and its collisions."""
    rec = NearContact(law="none", mu=0.0, h_min=0.0, h0_over_r=H0_RECORD, record=True,
                      walls=False)
    gas = build_gas(n, phi, SIGMA0, seed, near=rec, restitution=e, normal="linear",
                    excl_gap=0.1 * RADIUS)
    dem = gas.dem
    theory = GasTheory(n, gas.side, RADIUS, 2.0 * RADIUS)
    tau = theory.haff_tau(SIGMA0, e)
    # samples evenly spaced in ln(1 + t/tau): the same number per e-fold of cooling
    t_s = tau * np.expm1(np.linspace(0.0, math.log1p(t_end_tau), samples + 1))[1:]
    stops = np.unique(np.maximum(np.round(t_s / dem.dt).astype(np.int64), 1))
    times, temps = [0.0], [temperature(dem.state.v)]
    t0 = time.perf_counter()
    for s in stops:
        dem.advance(int(s - dem.step))
        times.append(dem.time)
        temps.append(temperature(dem.state.v))
    wall = time.perf_counter() - t0
    log(f"Haff seed {seed}: N {n}, dt {dem.dt:.3g} s ({dem.dt_reason}), {dem.step} steps, "
        f"{wall:.0f} s wall ({wall / dem.step / n * 1e9:.0f} ns per particle-step, loaded)")
    return {"times": np.array(times), "temps": np.array(temps), "events": dem.event_table(),
            "tau_pred": tau, "theory": theory, "side": gas.side, "dt": dem.dt,
            "steps": dem.step, "wall_s": wall, "seed": seed}


def fit_tau(times: np.ndarray, temps: np.ndarray) -> float:
    """tau of Haff's law by least squares in ln T with T0 = temps[0]."""
    t, y = times[1:], np.log(temps[1:] / temps[0])

    def cost(ln_tau):
        return float(np.sum((y + 2.0 * np.log1p(t / math.exp(ln_tau))) ** 2))
    r = minimize_scalar(cost, bounds=(math.log(t[-1]) - 8, math.log(t[-1]) + 8),
                        method="bounded", options={"xatol": 1e-10})
    return math.exp(r.x)


def collision_stats(run: dict, e: float) -> dict:
    """Collisions of the record: measured count against int N omega(t) / 2 dt with the
    measured T(t); the DEM's restitution at contact; the collision-weighted <v_n^2> against
    the Maxwellian 4 sigma^2; and the energy budget (record losses against the drop of the
    kinetic energy).

    The record measures v_n on entering and leaving the gap h0 = ``H0_RECORD`` R, i.e. at
    D_rec = 2R + h0, not at contact D_c = 2R. Outside contact the relative motion is
    straight and frictionless, so |g| and the angular momentum D v_t are kept:
    v_n(D_c)^2 = v_n(D_rec)^2 - v_t(D_rec)^2 ((D_rec/D_c)^2 - 1), the same on the way out
    (v_t is unchanged by a frictionless contact). Without this the oblique collisions bias
    e upwards (about 2 % in 1 - e^2 at h0 = 0.02 R); the loss v_in^2 - v_out^2 is the same at
    both radii."""
    n = run["theory"].n
    fr = events_frame(run["events"], np.full(n, RADIUS), np.full(n, mass()), 1.0)
    col = fr[(fr["wall"] < 0) & fr["touched"] & (fr["v_in"] < 0) & (fr["outcome"] == "escaped")]
    th = run["theory"]
    sig = np.sqrt(run["temps"])
    rate = 0.5 * n * np.array([th.omega(s) for s in sig])
    t_last = float(col["t_out"].max()) if len(col) else float(run["times"][-1])
    expected = float(np.trapezoid(rate, run["times"]))
    vin2, vout2 = col["v_in"].to_numpy() ** 2, col["v_out"].to_numpy() ** 2
    stretch = ((2.0 + H0_RECORD) / 2.0) ** 2 - 1.0
    vt2 = col["v_t_in"].to_numpy() ** 2 * stretch
    vin2_c, vout2_c = vin2 - vt2, np.maximum(vout2 - vt2, 0.0)
    loss_c = float(np.sum(vin2_c - vout2_c) / np.sum(vin2_c))
    loss_rec = float(np.sum(vin2 - vout2) / np.sum(vin2))
    s2_in = np.interp(col["t_in"].to_numpy(), run["times"], run["temps"])
    w = vin2_c / (4.0 * s2_in)
    m = mass()
    # every closed collision ended before the last sample; open ones (a few) are missing
    ke_drop = 1.5 * n * m * (run["temps"][0] - run["temps"][-1])
    return {"collisions": int(len(col)), "expected": expected,
            "ratio": len(col) / expected, "one_minus_e2_contact": loss_c,
            "one_minus_e2_at_record_radius": loss_rec,
            "one_minus_e2_prescribed": 1.0 - e * e, "e_contact": math.sqrt(1.0 - loss_c),
            "e_median_at_record_radius": float(np.median(col["e"])),
            "vn2_over_4sigma2": float(np.mean(w)),
            "vn2_over_4sigma2_se": float(np.std(w) / math.sqrt(w.size)),
            "energy_budget": float(0.25 * m * np.sum(vin2 - vout2) / ke_drop),
            "t_last_event": t_last}


# ----------------------------------------------------------------- part B: near contact
def oblique_energy_loss(setting, st: float, cos: float, t_max: float) -> float:
    """Fraction of the relative kinetic energy an isolated pair loses in one passage (entry
    at normal Stokes number ``st`` and impact cosine ``cos``), by the same exact integration
    as granular_gas.oblique_pair_e; a pair still inside h0 at ``t_max`` is counted with the
    energy it has left then."""
    from granular_gas import oblique_pair_state
    g_in2, g_out2 = oblique_pair_state(setting, st, cos, t_max)
    return 1.0 - g_out2 / g_in2


def loss_table(setting, st_grid, cos_grid, t_max):
    tab = np.array([[oblique_energy_loss(setting, s, c, t_max) for c in cos_grid]
                    for s in st_grid])
    return RegularGridInterpolator((np.log(st_grid), cos_grid), tab, bounds_error=False,
                                   fill_value=None), tab


def nc_predictions(nc_run: dict, log=print) -> dict:
    """Cooling of the near-contact gas predicted by (i) and (ii) (module docstring)."""
    setting = case1_setting()
    m_pair = setting.model
    v_per_st = m_pair.stokes_scale / m_pair.m_eff
    m = mass()
    th = GasTheory(int(nc_run["n"]), float(nc_run["side"]), RADIUS, 2.0 * RADIUS + setting.h0)
    st_grid = np.geomspace(0.05, 3000.0, 60)
    e_grid = restitution_curve(setting, st_grid)

    def e_head(v):
        st = np.clip(v / v_per_st, st_grid[0], st_grid[-1])
        return np.interp(np.log(st), np.log(st_grid), e_grid)

    times = nc_run["times"]
    s0 = float(nc_run["temps"][0])

    def rhs_i(_t, y):
        return [energy_loss_rate(y[0], th, e_head, m)]
    sol_i = solve_ivp(rhs_i, (0.0, times[-1]), [s0], t_eval=times, rtol=1e-8, atol=1e-20)
    # (ii) the oblique pair, tabulated
    t0 = time.perf_counter()
    st_tab = np.geomspace(0.05, 300.0, 28)
    cos_tab = np.linspace(0.02, 1.0, 15)
    interp, tab = loss_table(setting, st_tab, cos_tab, 10.0 * float(nc_run["capture_time"]))
    log(f"oblique energy-loss table {tab.shape}: {time.perf_counter() - t0:.0f} s")
    rng = np.random.default_rng(3)
    s_n = rng.exponential(size=40000)      # v_n^2 / (4 sigma^2), flux weighted
    s_t = rng.exponential(size=40000)      # v_t^2 / (4 sigma^2)
    cos = np.sqrt(s_n / (s_n + s_t))
    m_eff = 0.5 * m
    n_d = th.n_density

    def rhs_ii(_t, y):
        sig = math.sqrt(max(y[0], 0.0))
        st = np.clip(2.0 * sig * np.sqrt(s_n) / v_per_st, st_tab[0], None)
        lam = np.clip(interp(np.column_stack([np.log(np.minimum(st, st_tab[-1])),
                                              np.clip(cos, cos_tab[0], 1.0)])), 0.0, 1.0)
        lam = np.where(st > st_tab[-1], lam * st_tab[-1] / st, lam)  # e -> 1 as 1/St
        de = 0.5 * m_eff * 4.0 * y[0] * (s_n + s_t) * lam
        gamma = 2.0 * math.sqrt(math.pi) * n_d * n_d * th.g * th.dist ** 2 * th.f_wall * sig
        return [-2.0 / (3.0 * n_d * m) * gamma * float(np.mean(de))]
    sol_ii = solve_ivp(rhs_ii, (0.0, times[-1]), [s0], t_eval=times, rtol=1e-6, atol=1e-20)
    # Haff with the constant e of the same initial rate as (i)
    rate0 = energy_loss_rate(s0, th, e_head, m)
    rate0_e0 = energy_loss_rate(s0, th, lambda v: np.zeros_like(v), m)  # (1 - e^2) = 1
    one_minus_e2 = rate0 / rate0_e0
    a_coef = -rate0 / s0 ** 1.5
    tau_eff = 2.0 / (a_coef * math.sqrt(s0))
    # passages expected: int N/2 omega_D(sigma(t)) dt with the measured T(t)
    rate = 0.5 * th.n * np.array([th.omega(x) for x in np.sqrt(nc_run["temps"])])
    expected = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1])
                                                 * np.diff(times))])
    return {"times": times, "pred_head_on": sol_i.y[0], "passages_expected": expected,
            "pred_oblique": sol_ii.y[0],
            "haff_eff": haff(times, s0, tau_eff), "e_eff0": math.sqrt(1.0 - one_minus_e2),
            "tau_eff": tau_eff, "passage_theory": {"D": th.dist, "g": th.g,
                                                    "f_wall": th.f_wall,
                                                    "n_density": th.n_density},
            "loss_table": {"st": st_tab, "cos": cos_tab, "loss": tab}}


def captured_history(nc_run: dict) -> dict:
    """Captured pairs over time from the record: captured events minus releases."""
    n = int(nc_run["n"])
    ev = nc_run["events"].reshape(-1, N_EVENT)
    fr = events_frame(ev, np.full(n, RADIUS), np.full(n, mass()), MU_AIR)
    fr = fr[fr["wall"] < 0]
    cap = np.sort(fr.loc[fr["outcome"] == "captured", "t_out"].to_numpy())
    rel = np.sort(fr.loc[fr["outcome"] == "released", "t_out"].to_numpy())
    t = nc_run["times"]
    held = np.searchsorted(cap, t, side="right") - np.searchsorted(rel, t, side="right")
    # one row per passage: a released row repeats the entry of its captured row
    entries = np.sort(fr.loc[fr["outcome"] != "released", "t_in"].to_numpy())
    passages = np.searchsorted(entries, t, side="right")
    return {"held": held, "captured_total": int(cap.size), "released_total": int(rel.size),
            "passages": passages}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=600)
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--e", type=float, default=E_CONST)
    ap.add_argument("--t-end", type=float, default=T_END, help="in predicted Haff times")
    ap.add_argument("--out", default=str(HERE))
    ap.add_argument("--runs", default=str(HERE / "out"), help="folder of the raw runs")
    ap.add_argument("--reuse", action="store_true", help="analyse the saved runs")
    args = ap.parse_args(argv)
    out_dir = Path(args.out)
    runs_dir = Path(args.runs)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs_dir.mkdir(parents=True, exist_ok=True)

    # part A
    cache = runs_dir / "haff_runs.npz"
    if args.reuse and cache.exists():
        z = np.load(cache, allow_pickle=True)
        runs = list(z["runs"])
    else:
        runs = [run_haff(args.n, seed, args.e, t_end_tau=args.t_end) for seed in
                range(1, args.seeds + 1)]
        np.savez_compressed(cache, runs=np.array(runs, dtype=object))
    th = runs[0]["theory"]
    tau_pred = runs[0]["tau_pred"]
    taus = np.array([fit_tau(r["times"], r["temps"]) for r in runs])
    stats = [collision_stats(r, args.e) for r in runs]
    k = len(taus)
    sem = float(np.std(taus, ddof=1) / math.sqrt(k)) if k > 1 else math.nan
    half = float(student_t.ppf(0.975, k - 1) * sem) if k > 1 else math.nan
    # the DEM's restitution: (1 - e^2) measured per collision, its mean over the seeds
    loss_meas = np.array([s["one_minus_e2_contact"] for s in stats])
    e_meas = math.sqrt(1.0 - float(loss_meas.mean()))
    tau_pred_meas = th.haff_tau(SIGMA0, e_meas)
    n_col = np.array([s["collisions"] for s in stats])
    part_a = {
        "e": args.e, "n": args.n, "seeds": k, "sigma0": SIGMA0, "side": runs[0]["side"],
        "phi_nominal": 0.01, "phi_accessible": th.phi, "g0": th.g, "f_wall": th.f_wall,
        "n_density": th.n_density, "omega0": th.omega(SIGMA0),
        "omega0_no_wall_correction": th.omega(SIGMA0, walls=False),
        "tau_pred": tau_pred, "tau_pred_no_wall_correction": th.haff_tau(SIGMA0, args.e,
                                                                         walls=False),
        "tau_pred_with_measured_e": tau_pred_meas, "e_measured": e_meas,
        "tau_fit": taus.tolist(), "tau_fit_mean": float(taus.mean()), "tau_fit_sem": sem,
        "seed_spread_relative": float(np.std(taus, ddof=1) / taus.mean()) if k > 1 else None,
        "expected_spread_relative": float(np.mean(1.0 / np.sqrt(n_col))),
        "ci95_half": half, "tolerance": half,
        "relative_error_nominal_e": float(taus.mean() / tau_pred - 1.0),
        "relative_error_measured_e": float(taus.mean() / tau_pred_meas - 1.0),
        "collisions": stats, "dt": runs[0]["dt"], "steps": runs[0]["steps"],
        "wall_s": [r["wall_s"] for r in runs],
        "pass": bool(abs(taus.mean() - tau_pred_meas) <= half),
        "pass_nominal_e": bool(abs(taus.mean() - tau_pred) <= half)}
    print(f"(A) tau fitted {taus} mean {taus.mean():.5g} s (SEM {sem:.3g}, t-95 half "
          f"{half:.3g}); predicted with the prescribed e {tau_pred:.5g} s "
          f"({part_a['relative_error_nominal_e']:+.2%}: "
          + ("pass" if part_a["pass_nominal_e"] else "outside") + "), with the measured e "
          f"{e_meas:.4f}: {tau_pred_meas:.5g} s ({part_a['relative_error_measured_e']:+.2%}): "
          + ("PASS" if part_a["pass"] else "FAIL"))
    for s in stats:
        print("    collisions", s)

    # part B
    npz = runs_dir / "granular_gas_run.npz"
    if npz.exists():
        nc_run = load_run(npz)
    else:
        nc_run = run_gas()
        save_run(nc_run, npz)
    pred = nc_predictions(nc_run)
    hist = captured_history(nc_run)
    temps = nc_run["temps"]
    t_free0 = float(nc_run["t_free0"])
    sel = [int(np.argmin(np.abs(nc_run["times"] - f * nc_run["times"][-1])))
           for f in (0.25, 0.5, 1.0)]
    part_b = {
        "n": int(nc_run["n"]), "t_free0": t_free0, "t_end": float(nc_run["times"][-1]),
        "e_eff0": pred["e_eff0"], "tau_eff": pred["tau_eff"],
        "passage_theory": pred["passage_theory"],
        "at": [{"t_over_t_free0": float(nc_run["times"][i] / t_free0),
                "T_dem": float(temps[i] / temps[0]),
                "T_pred_head_on": float(pred["pred_head_on"][i] / temps[0]),
                "T_pred_oblique": float(pred["pred_oblique"][i] / temps[0]),
                "T_haff_eff": float(pred["haff_eff"][i] / temps[0]),
                "captured_pairs_held": int(hist["held"][i]),
                "passages_so_far": int(hist["passages"][i]),
                "passages_expected": float(pred["passages_expected"][i])} for i in sel],
        "captured_total": hist["captured_total"], "released_total": hist["released_total"]}
    for row in part_b["at"]:
        print("(B)", row)
    print(f"(B) captured {hist['captured_total']}, released {hist['released_total']}, "
          f"e_eff(T0) {pred['e_eff0']:.3f}")

    figure(runs, tau_pred, nc_run, pred, hist, out_dir / "haff_cooling.png")
    res = {"constant_e": part_a, "near_contact": part_b,
           "loss_table": {k2: np.asarray(v).tolist() for k2, v in pred["loss_table"].items()},
           "pass": part_a["pass"]}
    (out_dir / "haff_cooling.json").write_text(json.dumps(_json(res), indent=1))
    print("haff_cooling:", "PASS" if res["pass"] else "FAIL")
    return 0 if res["pass"] else 1


def figure(runs, tau_pred, nc_run, pred, hist, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    for r in runs:
        ax[0].loglog(1.0 + r["times"] / tau_pred, r["temps"] / r["temps"][0], ".", ms=3,
                     label=f"DEM seed {r['seed']}")
    x = np.geomspace(1.0, 1.0 + runs[0]["times"][-1] / tau_pred, 100)
    ax[0].loglog(x, x ** -2.0, "k-", label="Haff, tau from kinetic theory")
    ax[0].set_xlabel("1 + t / tau_pred")
    ax[0].set_ylabel("T / T0")
    ax[0].set_title(f"constant e = {E_CONST}: DEM vs Haff")
    ax[0].legend(fontsize=7)
    t = nc_run["times"] / nc_run["t_free0"]
    s0 = nc_run["temps"][0]
    ax[1].semilogy(t, nc_run["temps"] / s0, "C0-", lw=2, label="DEM, near-contact law")
    ax[1].semilogy(t, pred["pred_head_on"] / s0, "C1--",
                   label="(i) head-on e(St) on every passage")
    ax[1].semilogy(t, pred["pred_oblique"] / s0, "C2-.",
                   label="(ii) exact pair loss at each (St, cos)")
    ax[1].semilogy(t, pred["haff_eff"] / s0, "k:",
                   label=f"Haff, constant e_eff = {pred['e_eff0']:.2f} (same initial rate)")
    ax[1].set_xlabel("t / t_free0")
    ax[1].set_ylabel("T / T0")
    ax[1].set_title("near-contact gas (Case 1, e_c = 1)")
    ax[1].legend(fontsize=7)
    ax[2].plot(t, hist["held"], "C3-", label="captured pairs held")
    ax[2].set_xlabel("t / t_free0")
    ax[2].set_ylabel("pairs")
    ax2 = ax[2].twinx()
    ax2.plot(t, hist["passages"], "0.5", lw=1, label="passages so far")
    ax2.plot(t, pred["passages_expected"], "k:", lw=1,
             label="kinetic theory, D = 3R, measured T(t)")
    ax2.set_ylabel("passages")
    ax[2].set_title("captured pairs (record)")
    ax[2].legend(fontsize=7, loc="upper left")
    ax2.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
