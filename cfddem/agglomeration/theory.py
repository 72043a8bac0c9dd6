"""The isolated-pair predictions for the law and parameters a bed runs with.

Everything is computed by :mod:`cfddem.physics.pair_theory` (exact integration of the same
law the DEM applies), for identical spheres of the bed's mean radius and for a sphere and a
wall: St_c* and St_e* (eqs. 23-25 with e_c, eq. 22), and e(St) on a grid of Stokes numbers
(St = m_eff v0 / (12 pi mu r_eff^2), eq. 20).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics.pair_geometry import PairGeometry
from ..physics.pair_theory import PairModel, collide, critical_escape_velocity, critical_numbers


@dataclass(frozen=True)
class PairSetting:
    """The near-contact parameters of a bed, SI units (``h0`` is the cut-off gap, R for
    identical spheres with the paper's h0 = R)."""

    radius: float
    rho_p: float
    mu: float
    l0: float
    law: str
    hamaker: float
    z0: float
    h_min: float
    h0_over_r: float
    e_c: float
    wall: bool = False

    @property
    def model(self) -> PairModel:
        r2 = math.inf if self.wall else self.radius
        return PairModel(PairGeometry(self.radius, r2, self.rho_p, self.rho_p), self.mu,
                         self.l0, self.law, self.hamaker, self.z0)

    @property
    def h0(self) -> float:
        return self.h0_over_r * self.radius  # r_cut = min(R1, R2) = R for both pair kinds


def critical_stokes(p: PairSetting) -> dict:
    """{'st_c': St_c*, 'st_e': St_e*} of the setting. Without van der Waals by quadrature
    (eqs. 22-25); with it, St_c* = 0 (an attracted pair always reaches h_min) and St_e* from
    the critical escape velocity of the energy ODE."""
    m = p.model
    if p.hamaker <= 0.0:
        c = critical_numbers(m, p.h0, p.h_min, p.e_c)
        return {"st_c": c["st_c"], "st_e": c["st_e"]}
    v_e = critical_escape_velocity(m, p.h0, p.h_min, p.e_c)
    return {"st_c": 0.0, "st_e": m.stokes_number(v_e)}


def restitution_curve(p: PairSetting, st: np.ndarray) -> np.ndarray:
    """e(St) of the isolated pair (0 where it is captured or stops before contact)."""
    m = p.model
    return np.array([collide(m, s * m.stokes_scale / m.m_eff, p.h0, p.h_min, p.e_c).e
                     for s in np.asarray(st, dtype=float)])
