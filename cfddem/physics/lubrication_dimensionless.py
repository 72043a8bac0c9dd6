"""Dimensionless lubrication resistances of Zhang, Noda & Horio (2005) and the law-table layout.

The pieces that both the DEM API (:mod:`cfddem.physics.near_contact`) and the table builder
(:mod:`cfddem.physics.law_tables`, :mod:`cfddem.physics.lubrication_quadrature`) need, in a
module that imports none of them (so the three no longer import one another in a circle):
ghat(x) = g(h) a_cut / (6 pi mu r_eff^2) and its antiderivative in x = h/a_cut, the K1 and K2
fits (eqs. 10, 13), and the layout of a law table (``T_*``). The laws are described in
:mod:`cfddem.physics.near_contact`.
"""

from __future__ import annotations

import math

from numba import njit

# table layout: header, then G[n], then D[n] (D = dG/du)
T_LAW, T_N, T_U0, T_DU, T_LAM, T_R1, T_R2 = 0, 1, 2, 3, 4, 5, 6
T_HEADER = 8
TABLE_X_MIN = 1.0e-9
TABLE_X_MAX = 1.0e2
SLIP_CONTINUUM_LAM = 1.0e-7  # below this 6 l0 / a_cut the slip law is the continuum law


@njit(cache=True)
def k1_factor(x):
    """K1 of eq. (10) at x = h/a_cut (h/R for identical spheres), x clamped to [0.01, 1]."""
    lg = math.log10(min(max(x, 0.01), 1.0))
    return 1.041 - 0.281 * lg - 0.035 * lg * lg


@njit(cache=True)
def k2_factor(x):
    """K2 of eq. (13) at x = h/a_cut, as printed for x <= 1 (x clamped to 1 above)."""
    lg = math.log10(min(x, 1.0))
    return 1.309 - 0.082 * lg - 0.009 * lg * lg


@njit(cache=True)
def ghat_paraboloid(x):
    """Dimensionless eq. (11): g a_cut / (6 pi mu r_eff^2) = 1/x - 1/(1 + x)."""
    return 1.0 / (x * (1.0 + x))


@njit(cache=True)
def ghat_slip(x, lam):
    """Dimensionless eq. (14), lam = 6 l0 / a_cut:
    (2/lam^2) [(x + lam) ln(1 + lam/x) - (x + 1 + lam) ln(1 + lam/(x + 1))]."""
    if lam < SLIP_CONTINUUM_LAM:
        return ghat_paraboloid(x)
    return 2.0 / (lam * lam) * ((x + lam) * math.log1p(lam / x)
                                - (x + 1.0 + lam) * math.log1p(lam / (x + 1.0)))


@njit(cache=True)
def _s_slip(x, lam):
    """Antiderivative of (x + lam) ln(1 + lam/x) dx (used for the impulse of eq. 14)."""
    return 0.5 * (x + lam) ** 2 * math.log1p(lam / x) + 0.5 * lam * lam * math.log(x) \
        + 0.5 * lam * x


@njit(cache=True)
def big_g_paraboloid(x):
    """Antiderivative of ghat_paraboloid: ln(x / (1 + x))."""
    return math.log(x / (1.0 + x))


@njit(cache=True)
def big_g_slip(x, lam):
    """Antiderivative of ghat_slip in x (equals the paper's f2, eq. 27, for identical spheres)."""
    if lam < SLIP_CONTINUUM_LAM:
        return big_g_paraboloid(x)
    return 2.0 / (lam * lam) * (_s_slip(x, lam) - _s_slip(x + 1.0, lam))


