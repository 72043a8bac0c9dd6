"""Geometry of a near-contact pair: two spheres (radii r1, r2) or a sphere and a plane wall.

A plane wall is ``r2 = math.inf`` (mass ``m2 = math.inf``). Definitions (identical spheres of
radius R in brackets, which is the paper's case):

- reduced radius  r_eff = r1 r2 / (r1 + r2)            [R/2]   (wall: r1)
- reduced mass    m_eff = m1 m2 / (m1 + m2)            [m/2]   (wall: m1)
- paraboloid gap  H(r) = h + r^2 / (2 r_eff)           [eq. 3: h + r^2/R]
- exact gap       H(r) = h + r1 - sqrt(r1^2 - r^2) + r2 - sqrt(r2^2 - r^2)   [eq. 8]
- lubrication-area radius r_cut = min(r1, r2)          [R]  ('integrate to R', eq. 7)
- a_cut = r_cut^2 / (2 r_eff), the paraboloid gap rise at r_cut   [R]

The paper's formulas written with R become, for a general pair, 6 pi mu r_eff^2 for
(3/2) pi mu R^2 and a_cut for the 'R' added to h (e.g. eq. 11: 1/h - 1/(h + a_cut)); the
correction factors K1, K2 are evaluated at h / a_cut, which is exact for the sphere-wall limit
of the exact gap (sphere-wall at h equals identical spheres at 2h, scaled).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit


@njit(cache=True)
def reduced_radius(r1, r2):
    """r_eff = r1 r2 / (r1 + r2) [m]; r2 = inf (plane wall) gives r1."""
    if math.isinf(r2):
        return r1
    return r1 * r2 / (r1 + r2)


@njit(cache=True)
def reduced_mass(m1, m2):
    """m_eff = m1 m2 / (m1 + m2) [kg]; m2 = inf (fixed wall) gives m1."""
    if math.isinf(m2):
        return m1
    return m1 * m2 / (m1 + m2)


@njit(cache=True)
def cut_radius(r1, r2):
    """Radius of the lubrication area r_cut = min(r1, r2) [m] (the paper integrates to R)."""
    return min(r1, r2)


@njit(cache=True)
def cut_gap(r_eff, r_cut):
    """a_cut = r_cut^2 / (2 r_eff) [m]: paraboloid gap rise at r = r_cut (R for identical)."""
    return r_cut * r_cut / (2.0 * r_eff)


@njit(cache=True)
def exact_gap(h, r, r1, r2):
    """Exact gap between two spheres at radial distance r from the axis [m] (eq. 8 for r1 = r2),
    written as r^2 / (R + sqrt(R^2 - r^2)) per sphere to stay accurate for r << R."""
    s = h + r * r / (r1 + math.sqrt(max(r1 * r1 - r * r, 0.0)))
    if not math.isinf(r2):
        s += r * r / (r2 + math.sqrt(max(r2 * r2 - r * r, 0.0)))
    return s


def sphere_mass(radius: float, rho_p: float) -> float:
    """Mass of a sphere [kg]."""
    return 4.0 / 3.0 * math.pi * radius ** 3 * rho_p


@dataclass(frozen=True)
class PairGeometry:
    """A pair of spheres (or a sphere against a wall, ``r2 = inf``) and its reduced quantities.

    Attributes
    ----------
    r1, r2 : float
        Radii [m]; r2 = inf for a plane wall.
    rho1, rho2 : float
        Particle densities [kg/m^3] (rho2 is ignored for a wall).
    """

    r1: float
    r2: float
    rho1: float
    rho2: float

    @property
    def wall(self) -> bool:
        return math.isinf(self.r2)

    @property
    def m1(self) -> float:
        return sphere_mass(self.r1, self.rho1)

    @property
    def m2(self) -> float:
        return math.inf if self.wall else sphere_mass(self.r2, self.rho2)

    @property
    def r_eff(self) -> float:
        return float(reduced_radius(self.r1, self.r2))

    @property
    def m_eff(self) -> float:
        return float(reduced_mass(self.m1, self.m2))

    @property
    def r_cut(self) -> float:
        return float(cut_radius(self.r1, self.r2))

    @property
    def a_cut(self) -> float:
        return float(cut_gap(self.r_eff, self.r_cut))
