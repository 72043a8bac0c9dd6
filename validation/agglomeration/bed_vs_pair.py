"""A fine-powder bed's passages and agglomerates against the isolated-pair theory.

    python validation/agglomeration/bed_vs_pair.py cases/cohesive_bed [--out DIR] [--control DIR]

Runs the case (and its control: near-contact forces off, same contact geometry and record,
``near_contact.law = 'none'``, ``van_der_waals = false``, ``passages.record = true``) unless
their output folders already hold a completed run (default validation/agglomeration/out/<case>/
run and control, not committed), then writes into ``--out`` (default
validation/agglomeration/<case>/, the committed reference results):

- ``e_vs_st.png``: e measured at h0 against St for clean events (no third body in range, impact
  cosine >= 0.9), binned median and interquartile range, over the theory's e(St) (exact
  integration of the same law, mean radius, e_c = particles.restitution);
- ``capture_vs_st.png``: probability of capture (and of no contact) per log-St bin with 95 %
  Wilson intervals against the theory's steps at St_e* (and St_c*); a fitted St_e* with a
  bootstrap interval;
- ``agglomerates.png``: agglomerated fraction and mass-weighted mean cluster size over time,
  bed against control;
- ``results.json``: every number, the tables of predicted against measured capture fraction
  and mean e by solids-fraction bin and by third-body count, and the checks with their
  tolerances.

Checks (tolerances from the data's own spread): in each St bin holding at least
``MIN_BIN`` clean events the theory's e lies inside the bin's interquartile range; the theory's
St_e* lies inside the fitted bootstrap interval. Failures are reported, not hidden.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from cfddem.agglomeration.compare import (
    binned_probability,
    binned_restitution,
    fit_escape_stokes,
    log_bins,
    prediction_table,
    with_theory,
)
from cfddem.agglomeration.passages import clean
from cfddem.agglomeration.theory import critical_stokes, restitution_curve
from cfddem.bed import build
from cfddem.bed.schema import SCHEMA
from cfddem.config import resolve
from cfddem.config.typed import typed
from cfddem.io.tables import read_parts

HERE = Path(__file__).resolve().parent
MIN_BIN = 10
PHI_BINS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7]
CONTROL = ["near_contact.law=none", "near_contact.van_der_waals=false", "passages.record=true"]


def ensure_run(case: Path, out: Path, overrides: list[str]) -> None:
    """Run ``cfddem run`` into ``out`` unless it holds a completed run."""
    summary = out / "summary.json"
    if summary.is_file() and json.loads(summary.read_text()).get("status") == "completed":
        print(f"using the completed run in {out}", file=sys.stderr)
        return
    cmd = [sys.executable, "-m", "cfddem.cli", "run", str(case), "--out", str(out)]
    for o in overrides:
        cmd += ["--set", o]
    print("running: " + " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True)


def load(out: Path):
    cfg = json.loads((out / "config.resolved.json").read_text())
    ph = build.physics(typed(resolve(cfg, SCHEMA), SCHEMA))  # keys added since get defaults
    return cfg, ph, read_parts(out / "passages"), pd.read_csv(out / "agglomerates.csv")


def e_figure(path, ev, pairs, setting, rows, rows_all):
    """e against St: clean passages and all approaching pair passages (third bodies in
    range), each binned, over the theory."""
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    ax.scatter(pairs["st"], pairs["e"], s=3, alpha=0.1, color="0.6",
               label="all approaching pair passages")
    ax.scatter(ev["st"], ev["e"], s=5, alpha=0.4, color="C1", label="clean passages")
    for r, label, colour in ((rows_all, "all: median, IQR", "C2"),
                             (rows, "clean: median, IQR", "C0")):
        r = r[r["n"] > 0]
        ax.errorbar(r["st_mid"], r["e_median"], yerr=[r["e_median"] - r["e_q25"],
                                                      r["e_q75"] - r["e_median"]], fmt="o",
                    capsize=3, color=colour, label=label)
    st = pairs["st"][pairs["st"] > 0]
    grid = np.geomspace(max(st.min(), 1e-2), st.max(), 80)
    ax.plot(grid, restitution_curve(setting, grid), color="C3", label="isolated pair (exact)")
    ax.set_xscale("log")
    ax.set_xlabel("St = m_eff |v_in| / (12 pi mu r_eff^2)")
    ax.set_ylabel("e at h0")
    ax.set_ylim(-0.05, 3.0)  # a few pushed-apart pairs reach e ~ 50
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def capture_figure(path, cap, touch, cap_all, crit, fit, fit_all):
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for tab, label, colour in ((cap, "captured, clean", "C0"), (touch, "no contact, clean", "C2"),
                               (cap_all, "captured, all pairs", "C1")):
        t = tab[tab["n"] > 0]
        ax.errorbar(t["st_mid"], t["p"], yerr=[np.maximum(t["p"] - t["ci_lo"], 0),
                                               np.maximum(t["ci_hi"] - t["p"], 0)],
                    fmt="o", capsize=3, color=colour, label=f"bed: P({label})")
    ax.axvline(crit["st_e"], color="C0", ls="--", label=f"theory St_e* = {crit['st_e']:.3g}")
    if crit["st_c"] > 0:
        ax.axvline(crit["st_c"], color="C2", ls="--", label=f"theory St_c* = {crit['st_c']:.3g}")
    for f, colour, label in ((fit, "C0", "clean"), (fit_all, "C1", "all pairs")):
        if np.isfinite(f["st_e"]):
            ax.axvspan(f["ci_lo"], f["ci_hi"], color=colour, alpha=0.15,
                       label=f"fitted St_e* ({label}) = {f['st_e']:.3g}")
    ax.set_xscale("log")
    ax.set_xlabel("St")
    ax.set_ylabel("probability")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def agglomerate_figure(path, bed, control):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for tab, label in ((bed, "near contact on"), (control, "control: near contact off")):
        a.plot(tab["time"], tab["fraction_agglomerated"], label=label)
        b.plot(tab["time"], tab["mean_size_mass"], label=label)
    a.set_ylabel("fraction of particles in agglomerates")
    b.set_ylabel("mass-weighted mean cluster size [particles]")
    for ax in (a, b):
        ax.set_xlabel("t [s]")
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", type=Path)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--run-dir", type=Path, default=None, help="the case's run folder")
    ap.add_argument("--control", type=Path, default=None, help="the control's run folder")
    ap.add_argument("--no-control", action="store_true",
                    help="skip the control run (and the agglomerate comparison)")
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    args = ap.parse_args(argv)
    out = args.out or HERE / args.case.name
    runs = HERE / "out" / args.case.name
    out.mkdir(parents=True, exist_ok=True)
    runs.mkdir(parents=True, exist_ok=True)
    run_dir = args.run_dir or runs / "run"
    control_dir = args.control or runs / "control"
    ensure_run(args.case, run_dir, args.overrides)
    if not args.no_control:
        ensure_run(args.case, control_dir, args.overrides + CONTROL
                   + [f"bed.settled_file={(out / 'control_bed.npz').resolve()}"])
    cfg, ph, frame, aggl = load(run_dir)
    aggl_control = None if args.no_control else load(control_dir)[3]
    setting = build.pair_setting(typed(resolve(cfg, SCHEMA), SCHEMA), ph)
    crit = critical_stokes(setting)
    pairs = frame[(frame["wall"] < 0) & (frame["v_in"] < 0)
                  & frame["outcome"].isin(["escaped", "captured"])]
    ev = clean(frame)
    edges = log_bins(ev["st"]) if len(ev) else np.array([1.0, 10.0])
    rows = binned_restitution(ev, edges)
    cap = binned_probability(ev.assign(cap=ev["outcome"] == "captured"), edges, "cap")
    touch = binned_probability(ev.assign(nc=~ev["touched"]), edges, "nc")
    fit = fit_escape_stokes(ev)
    fit_all = fit_escape_stokes(pairs)  # the bed's own St_e*, third bodies and all
    cap_all = binned_probability(pairs.assign(cap=pairs["outcome"] == "captured"),
                                 log_bins(pairs["st"]) if len(pairs) else edges, "cap")
    edges_all = log_bins(pairs["st"]) if len(pairs) else edges
    rows_all = binned_restitution(pairs, edges_all)
    e_figure(out / "e_vs_st.png", ev, pairs, setting, rows, rows_all)
    capture_figure(out / "capture_vs_st.png", cap, touch, cap_all, crit, fit, fit_all)
    if aggl_control is not None:
        agglomerate_figure(out / "agglomerates.png", aggl, aggl_control)
    theory = with_theory(pairs, setting)
    by_phi = prediction_table(theory, "phi", PHI_BINS)
    third = theory.assign(third_bodies=np.minimum(theory["third"], 3))
    by_third = prediction_table(third, "third_bodies")
    e_at_mid = restitution_curve(setting, rows["st_mid"].to_numpy())
    full = rows["n"] >= MIN_BIN
    inside = (e_at_mid >= rows["e_q25"] - 1e-12) & (e_at_mid <= rows["e_q75"] + 1e-12)
    checks = {
        "e_theory_inside_iqr": {"bins": int(full.sum()),
                                "inside": int((inside & full).sum()),
                                "pass": bool(full.any() and (inside | ~full).all())},
        "st_e_inside_fit_interval": {"theory": crit["st_e"], "fitted": fit,
                                     "pass": bool(np.isfinite(fit["st_e"]) and fit["ci_lo"]
                                                  <= crit["st_e"] <= fit["ci_hi"])},
    }
    results = {
        "case": str(args.case), "theory": crit, "passages": int(len(frame)),
        "approaching_pair_passages": int(len(pairs)), "clean": int(len(ev)),
        "restitution_bins": rows.assign(e_theory=e_at_mid).to_dict(orient="records"),
        "restitution_bins_all_pairs": rows_all.assign(
            e_theory=restitution_curve(setting, rows_all["st_mid"].to_numpy())
        ).to_dict(orient="records"),
        "third_bodies_of_approaching_pairs": pairs["third"].describe().to_dict(),
        "capture_bins": cap.to_dict(orient="records"),
        "capture_bins_all_pairs": cap_all.to_dict(orient="records"),
        "st_e_fitted_all_pairs": fit_all,
        "no_contact_bins": touch.to_dict(orient="records"),
        "by_solids_fraction": by_phi.astype({"phi_bin": str}).to_dict(orient="records"),
        "by_third_bodies": by_third.to_dict(orient="records"),
        "agglomerated_fraction_final": {
            "bed": float(aggl["fraction_agglomerated"].iloc[-1]),
            "control": None if aggl_control is None else
            float(aggl_control["fraction_agglomerated"].iloc[-1])},
        "checks": checks}
    (out / "results.json").write_text(json.dumps(results, indent=2, default=float) + "\n")
    print(json.dumps({"theory": crit, "clean": len(ev), "approaching_pairs": len(pairs),
                      "st_e_fitted_all_pairs": fit_all, "checks": checks}, indent=2,
                     default=float))
    return 0 if all(c["pass"] for c in checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
