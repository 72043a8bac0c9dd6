"""The bed's passages against the isolated-pair theory: binned restitution, capture and
contact probabilities, a fitted critical escape Stokes number, and predicted-against-measured
tables by solids fraction and third-body count.

All inputs are tables of :func:`cfddem.agglomeration.passages.events_frame`; the theory is a
:class:`cfddem.agglomeration.theory.PairSetting`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.optimize import minimize
from scipy.stats import norm

from .theory import PairSetting, critical_stokes, restitution_curve

CI_LEVEL = 0.95
STEP_WIDTH_MAX = 1.0  # ln St: a fitted capture step wider than a factor e is no step


def log_bins(st: np.ndarray, per_decade: int = 4) -> np.ndarray:
    """Bin edges evenly spaced in log10 St covering the positive values of ``st``."""
    s = np.asarray(st)[np.asarray(st) > 0]
    if s.size == 0:
        return np.array([1.0, 10.0])
    lo = math.floor(np.log10(s.min()) * per_decade) / per_decade
    hi = math.ceil(np.log10(s.max()) * per_decade + 1e-9) / per_decade
    return 10.0 ** np.arange(lo, hi + 0.5 / per_decade, 1.0 / per_decade)


def wilson_interval(k: np.ndarray, n: np.ndarray, level: float = CI_LEVEL):
    """Wilson score interval of a binomial proportion k/n (Wilson 1927, JASA 22, 209)."""
    k, n = np.asarray(k, float), np.asarray(n, float)
    z = norm.ppf(0.5 + 0.5 * level)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        centre = (p + z * z / (2 * n)) / (1 + z * z / n)
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def _binned(frame: pd.DataFrame, edges: np.ndarray) -> pd.core.groupby.DataFrameGroupBy:
    b = pd.cut(frame["st"], edges)
    return frame.groupby(b, observed=False)


def binned_restitution(frame: pd.DataFrame, edges: np.ndarray) -> pd.DataFrame:
    """Per log-St bin: count, median e and interquartile range (captured passages count as
    e = 0, as in the theory)."""
    g = _binned(frame, edges)["e"]
    out = pd.DataFrame({"n": g.size(), "e_median": g.median(), "e_q25": g.quantile(0.25),
                        "e_q75": g.quantile(0.75)})
    return _with_edges(out, edges)


def binned_probability(frame: pd.DataFrame, edges: np.ndarray, column: str) -> pd.DataFrame:
    """Per log-St bin: count, successes of the boolean ``column``, their fraction and its
    Wilson interval."""
    g = _binned(frame, edges)[column]
    n, k = g.size().to_numpy(), g.sum().to_numpy()
    lo, hi = wilson_interval(k, n)
    out = pd.DataFrame({"n": n, "k": k, "p": np.where(n > 0, k / np.maximum(n, 1), np.nan),
                        "ci_lo": lo, "ci_hi": hi})
    return _with_edges(out, edges)


def _with_edges(out: pd.DataFrame, edges: np.ndarray) -> pd.DataFrame:
    out = out.reset_index(drop=True)
    out.insert(0, "st_lo", edges[:-1])
    out.insert(1, "st_hi", edges[1:])
    out.insert(2, "st_mid", np.sqrt(edges[:-1] * edges[1:]))
    return out


def fit_escape_stokes(frame: pd.DataFrame, n_boot: int = 200, seed: int = 0) -> dict:
    """Critical escape Stokes number of the bed by maximum likelihood of a logistic step in
    ln St: P(capture | St) = 1 / (1 + exp((ln St - ln St_e) / w)); the uncertainty is the
    spread of ``n_boot`` bootstrap refits (percentile interval at ``CI_LEVEL``).

    Returns {'st_e', 'width', 'ci_lo', 'ci_hi', 'n', 'step'}: ``step`` is False (and the
    fitted St_e* meaningless) when the fitted width exceeds ``STEP_WIDTH_MAX`` in ln St, i.e.
    when capture does not switch within a factor e of St; NaN where the data hold no step."""
    x = np.log(frame["st"].to_numpy())
    y = (frame["outcome"] == "captured").to_numpy().astype(float)
    nan = {"st_e": math.nan, "width": math.nan, "ci_lo": math.nan, "ci_hi": math.nan,
           "n": int(x.size), "step": False}
    if x.size < 10 or y.min() == y.max():
        return nan

    def fit(xx, yy):
        def nll(p):
            z = np.clip((xx - p[0]) / math.exp(p[1]), -50, 50)
            q = 1.0 / (1.0 + np.exp(z))
            q = np.clip(q, 1e-12, 1 - 1e-12)
            return -np.sum(yy * np.log(q) + (1 - yy) * np.log(1 - q))
        x0 = [np.median(xx), math.log(max(np.std(xx), 1e-3) / 4)]
        return minimize(nll, x0, method="Nelder-Mead", options={"xatol": 1e-6, "fatol": 1e-9}).x

    p = fit(x, y)
    rng = np.random.default_rng(seed)
    boots = []
    for _ in range(n_boot):
        k = rng.integers(0, x.size, x.size)
        if y[k].min() != y[k].max():
            boots.append(fit(x[k], y[k])[0])
    a = (1 - CI_LEVEL) / 2
    lo, hi = np.quantile(boots, [a, 1 - a]) if boots else (math.nan, math.nan)
    width = float(math.exp(p[1]))
    return {"st_e": float(math.exp(p[0])), "width": width, "ci_lo": float(math.exp(lo)),
            "ci_hi": float(math.exp(hi)), "n": int(x.size), "step": width <= STEP_WIDTH_MAX}


def with_theory(frame: pd.DataFrame, setting: PairSetting, n_grid: int = 60) -> pd.DataFrame:
    """``frame`` with the theory's prediction for each event: ``e_theory`` (e(St) of the
    isolated pair, interpolated in ln St on a grid) and ``captured_theory`` (St < St_e*)."""
    out = frame.copy()
    if out.empty:
        out["e_theory"] = []
        out["captured_theory"] = []
        return out
    st = out["st"].to_numpy()
    grid = np.geomspace(max(st.min(), 1e-3) / 1.01, st.max() * 1.01, n_grid)
    curve = restitution_curve(setting, grid)
    out["e_theory"] = np.interp(np.log(st), np.log(grid), curve)
    out["captured_theory"] = st < critical_stokes(setting)["st_e"]
    return out


def prediction_table(frame: pd.DataFrame, by: str, edges=None) -> pd.DataFrame:
    """Predicted (isolated-pair theory) against measured capture fraction and mean e per
    group of ``by`` (binned by ``edges`` if given), from a :func:`with_theory` frame."""
    key = pd.cut(frame[by], edges) if edges is not None else frame[by]
    g = frame.assign(captured=frame["outcome"] == "captured").groupby(key, observed=True)
    n = g.size()
    k = g["captured"].sum()
    lo, hi = wilson_interval(k.to_numpy(), n.to_numpy())
    return pd.DataFrame({
        "n": n, "capture_measured": k / n, "capture_ci_lo": lo, "capture_ci_hi": hi,
        "capture_predicted": g["captured_theory"].mean(),
        "e_measured": g["e"].mean(), "e_predicted": g["e_theory"].mean(),
        "e_measured_sem": g["e"].sem()}).reset_index().rename(columns={by: f"{by}_bin"
                                                                        if edges is not None
                                                                        else by})
