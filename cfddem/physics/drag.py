"""Gas-particle drag closures as numba point functions, and the Ergun pressure gradient.

Convention (used by ``cfddem.coupling``): the drag force on one particle is

    F_d = beta_p (u - v_p)        [N],  beta_p [kg/s],

with ``u`` the interstitial gas velocity at the particle and ``v_p`` the particle velocity.
The volumetric exchange coefficient of two-fluid notation is

    beta = beta_p (1 - eps) / V_p  [kg m^-3 s^-1],  V_p = pi d^3 / 6,

so that the drag per unit mixture volume is ``beta (u - v_p)``. Drag here is the "model A"
drag (Zhou, Kuang, Chu & Yu, J. Fluid Mech. 661, 2010): the pressure-gradient force
``-V_p grad p`` is applied separately. All laws use the superficial slip Reynolds number

    Re = eps rho_f d |u - v_p| / mu.

Laws are selected by integer id (the registry ``DRAG_LAWS`` of
:mod:`cfddem.physics.submodels`); every law tends to a single-sphere law as
eps -> 1 (``3 pi mu d f(Re)``, ``f = C_D Re / 24``): Wen & Yu and Gidaspow to Schiller &
Naumann (1933), Di Felice to Dallavalle (1948), Beetstra et al. to their own isolated-sphere
fit (Stokes drag exactly as Re -> 0).
"""

from __future__ import annotations

import math

from numba import njit

from .submodels import BEETSTRA, DI_FELICE, DRAG_LAWS, GIDASPOW, WEN_YU  # noqa: F401


@njit(cache=True)
def cd_re_24_schiller_naumann(re):
    """f = C_D Re / 24 of Schiller & Naumann (1933): 1 + 0.15 Re^0.687 for Re < 1000, else
    0.44 Re / 24 (Newton regime)."""
    if re < 1000.0:
        return 1.0 + 0.15 * re ** 0.687
    return 0.44 * re / 24.0


@njit(cache=True)
def cd_re_24_dallavalle(re):
    """f = C_D Re / 24 of Dallavalle (1948): C_D = (0.63 + 4.8 / sqrt(Re))^2."""
    return (0.63 * math.sqrt(re) + 4.8) ** 2 / 24.0

GIDASPOW_SWITCH_EPS = 0.8  # Gidaspow (1994): Ergun below, Wen & Yu at and above


@njit(cache=True)
def wen_yu_beta_p(eps, slip, d, rho_f, mu):
    """Per-particle drag coefficient of Wen & Yu (1966) [kg/s].

    beta = 3/4 C_D eps (1 - eps) rho_f |u - v| / d * eps^-2.65 (Wen & Yu, Chem. Eng. Prog. Symp.
    Ser. 62, 1966; as written by Gidaspow 1994, eq. 5.79), C_D = 24/Re (1 + 0.15 Re^0.687) for
    Re < 1000 and 0.44 above (Schiller & Naumann 1933). Per particle this is
    beta_p = 3 pi mu d f(Re) eps^-2.65 with f = C_D Re / 24.
    """
    re = eps * rho_f * d * slip / mu
    return 3.0 * math.pi * mu * d * cd_re_24_schiller_naumann(re) * eps ** -2.65


@njit(cache=True)
def ergun_beta_p(eps, slip, d, rho_f, mu):
    """Per-particle drag coefficient from Ergun (1952) as used by Gidaspow (1994) [kg/s].

    beta = 150 (1 - eps)^2 mu / (eps d^2) + 1.75 (1 - eps) rho_f |u - v| / d (Gidaspow 1994,
    eq. 5.78), i.e. beta_p = V_p [150 (1 - eps) mu / (eps d^2) + 1.75 rho_f |u - v| / d].
    """
    v_p = math.pi * d ** 3 / 6.0
    return v_p * (150.0 * (1.0 - eps) * mu / (eps * d * d) + 1.75 * rho_f * slip / d)


@njit(cache=True)
def gidaspow_beta_p(eps, slip, d, rho_f, mu):
    """Gidaspow (1994) drag [kg/s]: Ergun for eps < 0.8, Wen & Yu for eps >= 0.8."""
    if eps < GIDASPOW_SWITCH_EPS:
        return ergun_beta_p(eps, slip, d, rho_f, mu)
    return wen_yu_beta_p(eps, slip, d, rho_f, mu)


@njit(cache=True)
def di_felice_beta_p(eps, slip, d, rho_f, mu):
    """Per-particle drag coefficient of Di Felice (1994) [kg/s].

    F_d = C_D rho_f pi d^2 / 8 * eps^2 |u - v| (u - v) * eps^-chi (Di Felice, Int. J. Multiphase
    Flow 20, 1994, eqs. 7, 10 and 11 with the superficial slip eps (u - v)),
    C_D = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle 1948),
    chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2); chi -> 3.7 as Re -> 0.
    Per particle: beta_p = 3 pi mu d f(Re) eps^(1 - chi), f = C_D Re / 24.
    """
    re = eps * rho_f * d * slip / mu
    if re > 0.0:
        chi = 3.7 - 0.65 * math.exp(-0.5 * (1.5 - math.log10(re)) ** 2)
    else:
        chi = 3.7
    return 3.0 * math.pi * mu * d * cd_re_24_dallavalle(re) * eps ** (1.0 - chi)


@njit(cache=True)
def beetstra_force(eps, re):
    """Dimensionless drag F = F_d / (3 pi mu d eps |u - v|) of Beetstra, van der Hoef & Kuipers
    (AIChE J. 53, 2007, eq. 11, monodisperse):

    F = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
        + 0.413 Re / (24 eps^2) * (1/eps + 3 eps phi + 8.4 Re^-0.343)
          / (1 + 10^(3 phi) Re^(-(1 + 4 phi) / 2)),   phi = 1 - eps.
    """
    phi = 1.0 - eps
    f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * math.sqrt(phi))
    if re > 0.0:
        f += (0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * eps * phi + 8.4 * re ** -0.343)
              / (1.0 + 10.0 ** (3.0 * phi) * re ** (-0.5 * (1.0 + 4.0 * phi))))
    return f


@njit(cache=True)
def beetstra_beta_p(eps, slip, d, rho_f, mu):
    """Per-particle drag coefficient of Beetstra et al. (2007) [kg/s]: 3 pi mu d eps F(eps, Re)."""
    re = eps * rho_f * d * slip / mu
    return 3.0 * math.pi * mu * d * eps * beetstra_force(eps, re)


@njit(cache=True)
def drag_beta_p(law, eps, slip, d, rho_f, mu):
    """Per-particle drag coefficient beta_p [kg/s] of drag law ``law`` (an id of ``DRAG_LAWS``).

    Parameters
    ----------
    law : int
    eps : float
        Gas volume fraction at the particle, in (0, 1].
    slip : float
        |u - v_p| [m/s], interstitial slip speed.
    d, rho_f, mu : float
        Particle diameter [m], gas density [kg/m3], gas viscosity [Pa s].

    An id not in ``DRAG_LAWS`` returns NaN (no silent fallback to another law); the coupler
    checks names when it is built and turns a non-finite beta_p into an error.
    """
    if law == WEN_YU:
        return wen_yu_beta_p(eps, slip, d, rho_f, mu)
    if law == GIDASPOW:
        return gidaspow_beta_p(eps, slip, d, rho_f, mu)
    if law == DI_FELICE:
        return di_felice_beta_p(eps, slip, d, rho_f, mu)
    if law == BEETSTRA:
        return beetstra_beta_p(eps, slip, d, rho_f, mu)
    return math.nan  # an unknown id: NaN, which the coupler reports (kernels raise nothing)


@njit(cache=True)
def volumetric_beta(beta_p, eps, d):
    """Two-fluid exchange coefficient beta = beta_p (1 - eps) / V_p [kg m^-3 s^-1]."""
    return beta_p * (1.0 - eps) * 6.0 / (math.pi * d ** 3)


@njit(cache=True)
def ergun_pressure_gradient(eps, u_s, d, rho_f, mu):
    """Ergun (1952) pressure gradient -dp/dx [Pa/m] through a packed bed at superficial velocity
    ``u_s`` [m/s] (sign follows u_s):

    -dp/dx = 150 (1 - eps)^2 mu u_s / (eps^3 d^2) + 1.75 (1 - eps) rho_f u_s |u_s| / (eps^3 d).
    """
    e3 = eps ** 3
    return (150.0 * (1.0 - eps) ** 2 * mu * u_s / (e3 * d * d)
            + 1.75 * (1.0 - eps) * rho_f * u_s * abs(u_s) / (e3 * d))
