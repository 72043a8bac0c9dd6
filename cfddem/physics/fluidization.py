"""Correlations a fine-powder bed is checked against (SI units): minimum bubbling, the
Baeyens & Geldart minimum fluidization they are tied to, and Richardson & Zaki expansion.

The minimum fluidization of the drag laws themselves (Wen & Yu, Ergun) is in
:mod:`cfddem.physics.single_sphere`.
"""

from __future__ import annotations

import math

from .constants import G


def min_bubbling_abrahamsen_geldart(d: float, rho_f: float, mu: float,
                                    fines: float = 0.0) -> float:
    """Minimum bubbling velocity [m/s], Abrahamsen & Geldart (1980), Powder Technol. 26, 35,
    eq. (6) in SI units: u_mb = 2.07 exp(0.716 F) d rho_g^0.06 / mu^0.347 (``fines`` F: mass
    fraction below 45 um)."""
    return 2.07 * math.exp(0.716 * fines) * d * rho_f ** 0.06 / mu ** 0.347


def min_fluidization_baeyens_geldart(d: float, rho_p: float, rho_f: float, mu: float,
                                     g: float = G) -> float:
    """Minimum fluidization velocity [m/s] of Baeyens & Geldart (1974), Chem. Eng. Sci. 29,
    255, for fine particles: u_mf = ((rho_p - rho_g) g)^0.934 d^1.8 / (1111 mu^0.87
    rho_g^0.066), the u_mf that Abrahamsen & Geldart's ratio u_mb/u_mf is tied to."""
    return ((rho_p - rho_f) * g) ** 0.934 * d ** 1.8 / (1111.0 * mu ** 0.87 * rho_f ** 0.066)


def bubbling_ratio_abrahamsen_geldart(d: float, rho_p: float, rho_f: float, mu: float,
                                      fines: float = 0.0, g: float = G) -> float:
    """u_mb / u_mf, Abrahamsen & Geldart (1980), eq. (7): 2300 rho_g^0.126 mu^0.523
    exp(0.716 F) / (d^0.8 g^0.934 (rho_p - rho_g)^0.934). Above 1 the powder has a window of
    homogeneous expansion (Geldart group A); at or below 1 it bubbles at u_mf (group B)."""
    return (2300.0 * rho_f ** 0.126 * mu ** 0.523 * math.exp(0.716 * fines)
            / (d ** 0.8 * g ** 0.934 * (rho_p - rho_f) ** 0.934))


def richardson_zaki_exponent(re_t: float) -> float:
    """Expansion exponent n in U / u_t = eps^n, Richardson & Zaki (1954), Trans. Inst. Chem.
    Eng. 32, 35, without the wall correction: 4.65 (Re_t < 0.2), 4.4 Re_t^-0.03 (0.2-1),
    4.4 Re_t^-0.1 (1-500), 2.4 (above 500); Re_t = rho_g u_t d / mu."""
    if re_t < 0.2:
        return 4.65
    if re_t < 1.0:
        return 4.4 * re_t ** -0.03
    if re_t < 500.0:
        return 4.4 * re_t ** -0.1
    return 2.4
