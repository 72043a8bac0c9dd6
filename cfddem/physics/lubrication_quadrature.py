"""Lubrication force by direct quadrature of the Reynolds equations (4) and (12) with the exact
gap (eq. 8, general pair), for tables, tests and the K1/K2 comparison (Python, scipy).

Pressure gradient (Zhang, Noda & Horio 2005): dp/dr = -6 mu r v / (H^2 (H + 6 l0)), l0 = 0 for
eq. (4). Two pressure boundary conditions:

- ``"zero_at_cut"`` (the default; the lubrication area ends at r_cut where the gas is at the
  ambient pressure): p(r_cut) = 0, and by parts
  g = F/v = 6 pi mu int_0^r_cut r^3 / (H^2 (H + 6 l0)) dr.
- ``"paper_centre"``: the central pressure p(0) is taken from the paraboloid solution with
  p -> 0 at infinity (eq. 5, or its slip analogue p(0) = 6 mu v r_eff [1/(a h) -
  ln(1 + a/h)/a^2], a = 6 l0) and eq. (4)/(12) is integrated outwards with the exact gap,
  leaving p(r_cut) != 0: F = pi r_cut^2 p(r_cut) + 6 pi mu v int_0^r_cut r^3/(H^2(H+a)) dr.
  This reproduces the paper's K1 and K2 fits (eqs. 10, 13) to about 1.5 %; ``zero_at_cut``
  does not (ratios below 1). See ``cfddem.physics.near_contact`` for the laws used by the DEM.
"""

from __future__ import annotations

import math

from scipy.integrate import quad

from .lubrication_dimensionless import ghat_slip
from .pair_geometry import cut_gap, cut_radius, exact_gap, reduced_radius

BOUNDARY_CONDITIONS = ("zero_at_cut", "paper_centre")


def _central_pressure_over_mu_v(h, r_eff, l0):
    """p(0)/(mu v) of the paraboloid gap with p -> 0 at infinity (eq. 5 and its slip form)."""
    a = 6.0 * l0
    if a == 0.0:
        return 3.0 * r_eff / (h * h)
    return 6.0 * r_eff * (1.0 / (a * h) - math.log1p(a / h) / (a * a))


def numerical_resistance(h: float, r1: float, r2: float, mu: float, l0: float = 0.0,
                         r_cut: float | None = None, bc: str = "zero_at_cut",
                         rtol: float = 1e-11) -> float:
    """g(h) = F_L / v [N s/m] from eq. (4) (l0 = 0) or eq. (12) (l0 > 0) with the exact gap.

    Parameters
    ----------
    h : float
        Gap on the axis [m].
    r1, r2 : float
        Radii [m]; r2 = inf for a plane wall.
    mu, l0 : float
        Viscosity [Pa s] and mean free path [m].
    r_cut : float, optional
        Outer radius of the lubrication area [m], default min(r1, r2).
    bc : {"zero_at_cut", "paper_centre"}
        Pressure boundary condition (module docstring).
    """
    if bc not in BOUNDARY_CONDITIONS:
        raise ValueError(f"bc = {bc!r}: allowed: {', '.join(BOUNDARY_CONDITIONS)}")
    rc = cut_radius(r1, r2) if r_cut is None else r_cut
    r_eff = reduced_radius(r1, r2)
    a = 6.0 * l0
    q_hi = math.log(rc)
    r_in = min(math.sqrt(2.0 * r_eff * h), rc)
    q_lo = math.log(1e-6 * r_in)
    pts = [q for q in (math.log(r_in), math.log(min(math.sqrt(2.0 * r_eff * a), rc))
                       if a > 0 else None) if q is not None and q_lo < q < q_hi]

    def dpdr_over(q, power):  # r^power / (H^2 (H + a)) dr, in q = ln r
        r = math.exp(q)
        gap = exact_gap(h, r, r1, r2)
        return r ** (power + 1) / (gap * gap * (gap + a))

    opts = {"points": pts or None, "limit": 400, "epsabs": 0.0, "epsrel": rtol}
    g = 6.0 * math.pi * mu * quad(dpdr_over, q_lo, q_hi, args=(3,), **opts)[0]
    if bc == "paper_centre":
        p_cut = _central_pressure_over_mu_v(h, r_eff, l0) \
            - 6.0 * quad(dpdr_over, q_lo, q_hi, args=(1,), **opts)[0]
        g += math.pi * rc * rc * mu * p_cut
    return g


def numerical_ratio(h: float, r1: float, r2: float, l0: float = 0.0,
                    bc: str = "zero_at_cut") -> float:
    """F_num / F_ana: the quadrature over the paraboloid law it corrects, eq. (11) for l0 = 0
    (the K1 of eq. 10) and eq. (14) for l0 > 0 (the K2 of eq. 13)."""
    r_eff = reduced_radius(r1, r2)
    a_cut = cut_gap(r_eff, cut_radius(r1, r2))
    ana = 6.0 * math.pi * r_eff ** 2 / a_cut * ghat_slip(h / a_cut, 6.0 * l0 / a_cut)
    return numerical_resistance(h, r1, r2, 1.0, l0, bc=bc) / ana
