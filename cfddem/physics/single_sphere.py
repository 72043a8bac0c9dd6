"""Single-sphere drag, terminal velocity u_t and minimum fluidization velocity u_mf (SI).

``drag_coefficient_single(re, law)`` is a numba point function; the Schiller-Naumann and
Dallavalle curves are those of :mod:`cfddem.physics.drag` (one definition in the package).
Terminal and minimum fluidization velocities are Python set-up functions (scipy brentq).

The paper's u_t = 0.098 m/s for FCC, d = 50 um (Fig. 3 caption, Re = 0.293) is the Stokes
value (rho_p - rho_f) g d^2 / (18 mu): ``terminal_velocity(..., law="stokes")``. The default
``schiller_naumann`` is valid beyond the Stokes range (Re < 1000, Newton's 0.44 above).
"""

from __future__ import annotations

import math

from numba import njit
from scipy.optimize import brentq

from .constants import G
from .drag import cd_re_24_dallavalle, cd_re_24_schiller_naumann

CD_STOKES = 0
CD_SCHILLER_NAUMANN = 1
CD_DALLAVALLE = 2
CD_LAWS = {"stokes": CD_STOKES, "schiller_naumann": CD_SCHILLER_NAUMANN,
           "dallavalle": CD_DALLAVALLE}


@njit(cache=True)
def drag_coefficient_single(re, law):
    """Drag coefficient C_D of an isolated sphere at particle Reynolds number re > 0.

    law: ``CD_STOKES`` (24/Re, Stokes 1851), ``CD_SCHILLER_NAUMANN`` (24/Re (1 + 0.15 Re^0.687),
    Re < 1000; 0.44 above; Schiller & Naumann 1933), ``CD_DALLAVALLE`` ((0.63 + 4.8/sqrt(Re))^2,
    Dallavalle 1948).
    """
    if law == CD_SCHILLER_NAUMANN:
        return 24.0 / re * cd_re_24_schiller_naumann(re)
    if law == CD_DALLAVALLE:
        return 24.0 / re * cd_re_24_dallavalle(re)
    return 24.0 / re


def _cd_law(law: str) -> int:
    if law not in CD_LAWS:
        raise ValueError(f"drag law {law!r}: allowed: {', '.join(CD_LAWS)}")
    return CD_LAWS[law]


def archimedes_number(d: float, rho_p: float, rho_f: float, mu: float, g: float = G) -> float:
    """Ar = rho_f (rho_p - rho_f) g d^3 / mu^2 [-]."""
    return rho_f * (rho_p - rho_f) * g * d ** 3 / mu ** 2


def terminal_velocity(d: float, rho_p: float, rho_f: float, mu: float,
                      law: str = "schiller_naumann", g: float = G) -> float:
    """Terminal settling velocity u_t [m/s] of a sphere: the root of the force balance
    (pi/6) d^3 (rho_p - rho_f) g = C_D(Re) (pi/8) d^2 rho_f u^2, Re = rho_f u d / mu
    (closed form for Stokes, brentq otherwise)."""
    lid = _cd_law(law)
    u_stokes = (rho_p - rho_f) * g * d * d / (18.0 * mu)
    if lid == CD_STOKES:
        return u_stokes

    def residual(u):
        re = rho_f * u * d / mu
        return drag_coefficient_single(re, lid) * 0.75 * rho_f * u * u \
            - (rho_p - rho_f) * g * d

    hi = u_stokes
    while residual(hi) < 0.0:  # Dallavalle drags less than Stokes at small Re: widen
        hi *= 2.0
    return brentq(residual, 1e-12 * u_stokes, hi, xtol=1e-15, rtol=1e-13)


def min_fluidization_wen_yu(d: float, rho_p: float, rho_f: float, mu: float,
                            g: float = G) -> float:
    """u_mf [m/s] of Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7."""
    ar = archimedes_number(d, rho_p, rho_f, mu, g)
    re = math.sqrt(33.7 ** 2 + 0.0408 * ar) - 33.7
    return re * mu / (rho_f * d)


def min_fluidization_ergun(d: float, rho_p: float, rho_f: float, mu: float, eps_mf: float,
                           sphericity: float = 1.0, g: float = G) -> float:
    """u_mf [m/s] from Ergun (1952) at voidage eps_mf (Kunii & Levenspiel 1991, eq. 3.19):
    1.75/(eps^3 phi) Re^2 + 150 (1 - eps)/(eps^3 phi^2) Re = Ar, solved by brentq."""
    ar = archimedes_number(d, rho_p, rho_f, mu, g)
    a = 1.75 / (eps_mf ** 3 * sphericity)
    b = 150.0 * (1.0 - eps_mf) / (eps_mf ** 3 * sphericity ** 2)
    re = brentq(lambda x: a * x * x + b * x - ar, 0.0, ar / b + 1.0, xtol=1e-15, rtol=1e-13)
    return re * mu / (rho_f * d)
