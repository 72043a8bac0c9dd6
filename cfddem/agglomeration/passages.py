"""The DEM's passage events (:mod:`cfddem.dem.layout`, ``E_*``) as a pandas table.

Derived columns use exactly the definitions of the isolated-pair theory
(:mod:`cfddem.physics.pair_theory`): r_eff = R_i R_j / (R_i + R_j), m_eff = m_i m_j / (m_i +
m_j) (a wall: R_i, m_i), St = m_eff |v_in| / (12 pi mu r_eff^2) (eq. 20 of Zhang, Noda & Horio
2005 for identical spheres), e = -v_out / v_in for a passage that left the range after an
approach (0 for a captured one; NaN for a release after a capture, whose entry velocity
belongs to the captured passage), and the impact cosine |v_n| / |v_rel| at entry (1: head-on).

The impulse split of m_eff (v_out - v_in) (:mod:`cfddem.dem.near`): ``j_pair`` (the pair's
own forces), ``j_ext`` (every other force on the two members), ``j_geo`` (the turning of the
line of centres) [N s], the same split of m_eff (v_out^2 - v_in^2) / 2 in ``w_pair``,
``w_ext``, ``w_geo`` [J], and chi = |j_ext| / (m_eff |v_in|), how far from binary the passage
was (0: nothing but the pair's own forces changed its normal velocity).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..dem.layout import (
    E_H_LOW,
    E_I,
    E_J,
    E_J_EXT,
    E_J_GEO,
    E_J_PAIR,
    E_OUTCOME,
    E_PHI,
    E_T_IN,
    E_T_OUT,
    E_THIRD,
    E_TOUCHED,
    E_V_IN,
    E_V_OUT,
    E_VT_IN,
    E_W_EXT,
    E_W_GEO,
    E_W_PAIR,
    N_EVENT,
    OUTCOME_CAPTURED,
    OUTCOME_ESCAPED,
    OUTCOME_NAMES,
)

UNITS = {"id_i": "", "id_j": "", "wall": "", "t_in": "s", "t_out": "s", "v_in": "m/s",
         "v_t_in": "m/s", "v_out": "m/s", "h_low": "m", "touched": "", "outcome": "",
         "phi": "-", "third": "-", "r_eff": "m", "m_eff": "kg", "st": "-", "e": "-",
         "impact_cos": "-", "j_pair": "N s", "j_ext": "N s", "j_geo": "N s", "w_pair": "J",
         "w_ext": "J", "w_geo": "J", "chi": "-"}
"""Passage columns and their units: particle ids (``id_j`` -1 and ``wall`` the wall index for
a sphere-wall passage), times in and out, normal velocity at entry (negative: approaching),
tangential velocity at entry, normal velocity at exit, smallest gap, touched (reached h_min),
outcome, local solids fraction, third bodies in range, r_eff, m_eff, St (eq. 20), e at the
event shell, impact cosine |v_n| / |v_rel|, the impulse split J_pair, J_ext, J_geo, the
energy split W_pair, W_ext, W_geo and chi ("": ids, flags and names)."""
COLUMNS = list(UNITS)


def events_frame(events: np.ndarray, radius_by_id: np.ndarray, mass_by_id: np.ndarray,
                 mu: float) -> pd.DataFrame:
    """Table of passage events, one row each: ``id_i, id_j, wall, t_in, t_out, v_in, v_t_in,
    v_out, h_low, touched, outcome, phi, third, r_eff, m_eff, st, e, impact_cos``.

    Parameters
    ----------
    events : (n, N_EVENT) float64
        Rows from ``DEMSystem.pop_events()`` or ``open_passages()`` (permanent ids).
    radius_by_id, mass_by_id : (N,) float64
        Radius [m] and mass [kg] indexed by permanent particle id.
    mu : float
        Gas viscosity [Pa s] of the near-contact law.

    ``id_j`` is -1 and ``wall`` the wall index for a sphere-wall passage (``wall`` -1
    otherwise).
    """
    ev = np.asarray(events, dtype=np.float64).reshape(-1, N_EVENT)
    i = ev[:, E_I].astype(np.int64)
    j = ev[:, E_J].astype(np.int64)
    is_wall = j < 0
    jj = np.where(is_wall, 0, j)
    ri, mi = radius_by_id[i], mass_by_id[i]
    rj = np.where(is_wall, np.inf, radius_by_id[jj])
    mj = np.where(is_wall, np.inf, mass_by_id[jj])
    with np.errstate(invalid="ignore", divide="ignore"):
        r_eff = np.where(is_wall, ri, ri * rj / (ri + rj))
        m_eff = np.where(is_wall, mi, mi * mj / (mi + mj))
        v_in, v_out, vt = ev[:, E_V_IN], ev[:, E_V_OUT], ev[:, E_VT_IN]
        st = m_eff * np.abs(v_in) / (12.0 * math.pi * mu * r_eff ** 2)
        outcome = ev[:, E_OUTCOME].astype(np.int64)
        left = (outcome == OUTCOME_ESCAPED) & (v_in < 0.0)
        e = np.where(left, -v_out / v_in, np.where(outcome == OUTCOME_CAPTURED, 0.0, np.nan))
        impact = np.abs(v_in) / np.hypot(v_in, vt)
        chi = np.abs(ev[:, E_J_EXT]) / (m_eff * np.abs(v_in))
    names = np.array([OUTCOME_NAMES.get(k, "unknown") for k in range(max(OUTCOME_NAMES) + 1)])
    return pd.DataFrame({
        "id_i": i, "id_j": np.where(is_wall, -1, j), "wall": np.where(is_wall, -2 - j, -1),
        "t_in": ev[:, E_T_IN], "t_out": ev[:, E_T_OUT], "v_in": v_in, "v_t_in": vt,
        "v_out": v_out, "h_low": ev[:, E_H_LOW], "touched": ev[:, E_TOUCHED] != 0.0,
        "outcome": pd.Categorical(names[outcome], categories=list(OUTCOME_NAMES.values())),
        "phi": ev[:, E_PHI], "third": ev[:, E_THIRD].astype(np.int64), "r_eff": r_eff,
        "m_eff": m_eff, "st": st, "e": e, "impact_cos": impact,
        "j_pair": ev[:, E_J_PAIR], "j_ext": ev[:, E_J_EXT], "j_geo": ev[:, E_J_GEO],
        "w_pair": ev[:, E_W_PAIR], "w_ext": ev[:, E_W_EXT], "w_geo": ev[:, E_W_GEO],
        "chi": chi})


def clean(frame: pd.DataFrame, min_impact_cos: float = 0.98, walls: bool = False) -> pd.DataFrame:
    """Events the isolated-pair theory describes: approached (v_in < 0), no third body in range
    during the passage, near head-on (impact cosine >= ``min_impact_cos``), closed (escaped or
    captured), particle pairs only unless ``walls``.

    The default cosine 0.98 follows from the dilute granular gas (validation/agglomeration):
    the law damps only normal motion, so an oblique pair turns tangential into normal motion
    and escapes with a higher e than the head-on theory; at St 1.8-3.2 the median excess was
    +0.120 for cosines 0.90-0.95, +0.045 for 0.95-0.98 and +0.007 for 0.98-1."""
    keep = (frame["v_in"] < 0.0) & (frame["third"] == 0) \
        & (frame["impact_cos"] >= min_impact_cos) \
        & frame["outcome"].isin(["escaped", "captured"])
    keep &= (frame["wall"] >= 0) if walls else (frame["wall"] < 0)
    return frame[keep]
