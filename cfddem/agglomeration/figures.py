"""The figure that sets a bed's collisions against the isolated-pair theory."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

from ..io.atomic import save_figure
from .compare import binned_probability, binned_restitution, log_bins
from .theory import PairSetting, critical_stokes, restitution_curve


def bed_vs_pair_figure(path: str | Path, clean_events: pd.DataFrame, setting: PairSetting,
                       title: str = "") -> Path:
    """Two panels: e against St (clean events, binned median and interquartile range, over
    the theory's e(St)) and the capture probability against St (with 95 % Wilson intervals,
    against the theory's step at St_e*)."""
    path = Path(path)
    crit = critical_stokes(setting)
    fig = Figure(figsize=(10, 4), layout="constrained")
    ax_e, ax_p = fig.subplots(1, 2)
    ev = clean_events[clean_events["st"] > 0]
    if len(ev):
        edges = log_bins(ev["st"])
        grid = np.geomspace(edges[0], edges[-1], 60)
        ax_e.scatter(ev["st"], ev["e"], s=4, alpha=0.25, color="0.5", label="bed passages")
        r = binned_restitution(ev, edges)
        r = r[r["n"] > 0]
        ax_e.errorbar(r["st_mid"], r["e_median"], yerr=[r["e_median"] - r["e_q25"],
                                                        r["e_q75"] - r["e_median"]],
                      fmt="o", color="C0", capsize=3, label="bed: median, IQR")
        ax_e.plot(grid, restitution_curve(setting, grid), color="C3", label="isolated pair")
        p = binned_probability(ev.assign(cap=ev["outcome"] == "captured"), edges, "cap")
        p = p[p["n"] > 0]
        ax_p.errorbar(p["st_mid"], p["p"], yerr=[np.maximum(p["p"] - p["ci_lo"], 0),
                                                 np.maximum(p["ci_hi"] - p["p"], 0)],
                      fmt="o", color="C0", capsize=3, label="bed (95 % CI)")
        ax_p.step(grid, (grid < crit["st_e"]).astype(float), where="post", color="C3",
                  label=f"isolated pair: St_e* = {crit['st_e']:.3g}")
    for ax in (ax_e, ax_p):
        ax.set_xscale("log")
        ax.set_xlabel("St = m_eff |v_in| / (12 pi mu r_eff^2)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    ax_e.set_ylabel("restitution e at h0")
    ax_p.set_ylabel("probability of capture")
    ax_e.set_ylim(-0.05, 1.05)
    ax_p.set_ylim(-0.05, 1.05)
    if title:
        fig.suptitle(title, fontsize=10)
    save_figure(fig, path, dpi=120)
    return path
