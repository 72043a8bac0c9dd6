"""Dry contact sub-models as numba point functions (one contact, scalars in, scalars out).

The normal and tangential laws follow LIGGGHTS 3.8 ``pair_style gran model hertz tangential
history`` (doc page ``gran_model_hertz``, source ``normal_model_hertz.h`` and
``tangential_model_history.h``) so that cfddem and LIGGGHTS can be compared like for like:

    1/Y* = (1 - nu1^2)/Y1 + (1 - nu2^2)/Y2
    1/G* = 2 (2 - nu1)(1 + nu1)/Y1 + 2 (2 - nu2)(1 + nu2)/Y2
    S_n = 2 Y* sqrt(R* delta),  S_t = 8 G* sqrt(R* delta)
    k_n = 4/3 Y* sqrt(R* delta),  k_t = S_t
    gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),  gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*)
    beta = ln(e) / sqrt(ln(e)^2 + pi^2)

with R*, m* the reduced radius and mass (a wall: R* = R, m* = m). The normal force is
``k_n delta - gamma_n v_n`` (``v_n`` = relative normal velocity, negative when approaching);
as in LIGGGHTS (``limitForce off``) it is not clipped at zero.

The linear spring-dashpot uses constant k_n and the damping that gives restitution e for a
linear oscillator (e.g. Schwager & Poeschel 2007, Granular Matter 9, 465):
gamma_n = 2 sqrt(m* k_n) (-ln e) / sqrt(pi^2 + ln(e)^2), k_t = ratio x k_n.

Coulomb limit: the tangential force (spring + dashpot) is capped at ``friction |F_n|``
(``friction``: the Coulomb coefficient, ``particles.friction``) and the spring elongation is
reset to the capped force (LAMMPS ``pair granular`` ``mindlin`` convention). LIGGGHTS caps the
spring part only and adds the dashpot when not sliding, which can exceed ``friction |F_n|`` by
the dashpot force; cfddem enforces ``|f_t| <= friction |f_n|`` exactly.

Rolling resistance: constant directional torque (LIGGGHTS ``rolling_friction cdt``,
Ai et al. 2011, Powder Technol. 206, 269):
``M_r = -rolling_friction k_n delta R* w_rel/|w_rel|``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .submodels import (  # noqa: F401  (the registries are re-exported here)
    NORMAL_HERTZ,
    NORMAL_IDS,
    NORMAL_LINEAR,
    ROLLING_CDT,
    ROLLING_IDS,
    ROLLING_NONE,
    TANGENTIAL_HISTORY,
    TANGENTIAL_IDS,
    TANGENTIAL_NONE,
)

SQRT_5_6 = math.sqrt(5.0 / 6.0)

# Columns of the per-material-pair parameter row (float64), derived once in Python.
P_YEFF = 0      # Y* [Pa]
P_GEFF = 1      # G* [Pa]
P_BETA = 2      # -beta (>= 0) for Hertz damping [-]
P_FRICTION = 3  # Coulomb friction coefficient [-]
P_ROLLING_FRICTION = 4  # rolling friction coefficient [-]
P_KN_LIN = 5    # linear normal stiffness [N/m]
P_KT_RATIO = 6  # linear tangential / normal stiffness [-]
P_DAMP_LIN = 7  # linear damping factor (-ln e)/sqrt(pi^2 + ln^2 e) [-]
P_E = 8         # prescribed normal restitution [-]
P_DAMP_T = 9    # Hertz gamma_t / gamma_n = sqrt(S_t / S_n) = 2 sqrt(G*/Y*) [-]
N_PARAMS = 10


def beta_from_restitution(e: float) -> float:
    """LIGGGHTS ``beta = ln(e) / sqrt(ln(e)^2 + pi^2)`` (gran_model_hertz doc); e in (0, 1]."""
    if e >= 1.0:
        return 0.0
    le = math.log(e)
    return le / math.sqrt(le * le + math.pi * math.pi)


def effective_moduli(y1: float, nu1: float, y2: float, nu2: float) -> tuple[float, float]:
    """Return (Y*, G*) by the LIGGGHTS definitions (gran_model_hertz doc page) [Pa]."""
    y_eff = 1.0 / ((1.0 - nu1 * nu1) / y1 + (1.0 - nu2 * nu2) / y2)
    g_eff = 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / y1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / y2)
    return y_eff, g_eff


def pair_params(y1, nu1, y2, nu2, e, friction, rolling_friction=0.0, kn_linear=0.0,
                kt_ratio=2.0 / 7.0):
    """Parameter row (length N_PARAMS) for one material pair; see the P_* column names."""
    if not 0.0 < e <= 1.0:
        raise ValueError(f"restitution e = {e!r}: allowed 0 < e <= 1")
    y_eff, g_eff = effective_moduli(y1, nu1, y2, nu2)
    row = np.zeros(N_PARAMS)
    row[P_YEFF] = y_eff
    row[P_GEFF] = g_eff
    row[P_BETA] = -beta_from_restitution(e)
    row[P_FRICTION] = friction
    row[P_ROLLING_FRICTION] = rolling_friction
    row[P_KN_LIN] = kn_linear
    row[P_KT_RATIO] = kt_ratio
    row[P_DAMP_LIN] = -beta_from_restitution(e)
    row[P_E] = e
    row[P_DAMP_T] = 2.0 * math.sqrt(g_eff / y_eff)
    return row


@njit(cache=True)
def normal_coeffs(normal, y_eff, g_eff, beta, kn_lin, kt_ratio, damp_lin, damp_t, delta, r_eff,
                  m_eff):
    """Return (k_n, gamma_n, k_t, gamma_t) of the normal law ``normal`` at overlap ``delta``.

    ``y_eff, g_eff, beta`` (= -beta >= 0), ``kn_lin, kt_ratio, damp_lin, damp_t`` are the P_*
    columns. Hertz: LIGGGHTS ``normal_model_hertz.h`` formulas (module docstring); k_n here is
    the secant stiffness, F_n,elastic = k_n delta = 4/3 Y* sqrt(R*) delta^(3/2);
    gamma_t = gamma_n sqrt(S_t/S_n) = gamma_n ``damp_t`` (the same formula, one square root
    fewer).
    Linear: constant k_n, gamma_n = 2 sqrt(m* k_n) (-ln e)/sqrt(pi^2 + ln^2 e), k_t = ratio k_n,
    gamma_t = 0.
    Units: N/m and N s/m. An id not in ``NORMAL_IDS`` gives zeros (ids are checked in Python,
    :class:`cfddem.dem.model.ContactModel`).
    """
    if normal == NORMAL_HERTZ:
        sq = math.sqrt(r_eff * delta)
        s_n = 2.0 * y_eff * sq
        s_t = 8.0 * g_eff * sq
        k_n = 4.0 / 3.0 * y_eff * sq
        g_n = 2.0 * SQRT_5_6 * beta * math.sqrt(s_n * m_eff)
        return k_n, g_n, s_t, g_n * damp_t
    if normal == NORMAL_LINEAR:
        g_n = 2.0 * math.sqrt(m_eff * kn_lin) * damp_lin
        return kn_lin, g_n, kt_ratio * kn_lin, 0.0
    return 0.0, 0.0, 0.0, 0.0


@njit(cache=True, error_model="numpy")
def coulomb_tangential(tangential, friction, k_t, g_t, f_n, sx, sy, sz, vtx, vty, vtz):
    """Tangential force with spring history and the Coulomb limit |f_t| <= friction |f_n|.

    ``(sx, sy, sz)`` is the tangential spring elongation already updated for this step and
    projected on the tangent plane, ``(vtx, vty, vtz)`` the tangential relative velocity at the
    contact point (i relative to j). Returns (ftx, fty, ftz, sx, sy, sz): the force on i [N] and
    the (possibly reset) elongation [m]. ``TANGENTIAL_NONE`` returns zeros.
    """
    if tangential != TANGENTIAL_HISTORY:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    ftx = -k_t * sx - g_t * vtx
    fty = -k_t * sy - g_t * vty
    ftz = -k_t * sz - g_t * vtz
    ft2 = ftx * ftx + fty * fty + ftz * ftz
    f_max = friction * abs(f_n)
    if ft2 > f_max * f_max:
        ratio = f_max / math.sqrt(ft2)
        ftx *= ratio
        fty *= ratio
        ftz *= ratio
        if k_t > 0.0:
            # elongation consistent with the capped force (the dashpot part removed)
            c = -1.0 / k_t
            sx = (ftx + g_t * vtx) * c
            sy = (fty + g_t * vty) * c
            sz = (ftz + g_t * vtz) * c
    return ftx, fty, ftz, sx, sy, sz


@njit(cache=True, error_model="numpy")
def rolling_torque(rolling, rolling_friction, f_n_elastic, r_eff, wx, wy, wz):
    """Rolling-resistance torque on i (CDT model, Ai et al. 2011) for relative spin w_i - w_j.

    Returns (mx, my, mz) [N m]; j receives the opposite torque. ``ROLLING_NONE`` -> zeros.
    """
    if rolling != ROLLING_CDT:
        return 0.0, 0.0, 0.0
    wm = math.sqrt(wx * wx + wy * wy + wz * wz)
    if wm == 0.0:
        return 0.0, 0.0, 0.0
    s = -rolling_friction * abs(f_n_elastic) * r_eff / wm
    return s * wx, s * wy, s * wz


def hertz_contact_time(y_eff: float, r_eff: float, m_eff: float, v0: float) -> float:
    """Elastic Hertz contact duration t_c = 2.868 (m*^2 / (R* Y*^2 v0))^(1/5) [s]
    (Johnson 1985, Contact Mechanics, eq. 11.24 with F = 4/3 Y* sqrt(R*) delta^1.5)."""
    return 2.8682 * (m_eff ** 2 / (r_eff * y_eff ** 2 * v0)) ** 0.2


def hertz_damping_time(y_eff: float, beta: float, r_eff: float, m_eff: float,
                       v_char: float) -> float:
    """m*/gamma_n [s] of the LIGGGHTS Hertz dashpot at the largest overlap of an impact at
    ``v_char`` (:mod:`cfddem.dem.timestep`); ``beta`` = -beta >= 0 (the P_BETA column); inf
    if 0. delta_max = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5) (Johnson 1985, Sec. 11.4)."""
    if beta <= 0.0:
        return math.inf
    delta = (15.0 * m_eff * v_char ** 2 / (16.0 * y_eff * math.sqrt(r_eff))) ** 0.4
    s_n = 2.0 * y_eff * math.sqrt(r_eff * delta)
    return 1.0 / (2.0 * SQRT_5_6 * beta * math.sqrt(s_n / m_eff))


def linear_damping_time(kn: float, damp: float, m_eff: float) -> float:
    """m*/gamma_n = 1/(2 zeta omega_0) [s] of the linear dashpot (``damp`` = zeta, the
    P_DAMP_LIN column); inf if 0."""
    if damp <= 0.0:
        return math.inf
    return 1.0 / (2.0 * damp * math.sqrt(kn / m_eff))


def hertz_time_scales(row, r_eff: float, m_eff: float, v_char: float) -> tuple[float, float]:
    """(contact time, damping time m*/gamma_n) [s] of ``hertz`` for the parameter row ``row``
    at impact speed ``v_char``."""
    return (hertz_contact_time(row[P_YEFF], r_eff, m_eff, v_char),
            hertz_damping_time(row[P_YEFF], row[P_BETA], r_eff, m_eff, v_char))


def linear_time_scales(row, r_eff: float, m_eff: float, v_char: float) -> tuple[float, float]:
    """(contact time pi sqrt(m*/k_n), damping time m*/gamma_n) [s] of ``linear``."""
    return (math.pi * math.sqrt(m_eff / row[P_KN_LIN]),
            linear_damping_time(row[P_KN_LIN], row[P_DAMP_LIN], m_eff))


TIME_SCALES = {"hertz": hertz_time_scales, "linear": linear_time_scales}
"""Per normal law: (row, r_eff, m_eff, v_char) -> (contact time, damping time) [s], from
which :mod:`cfddem.dem.timestep` derives the law's time-step limits."""
if set(TIME_SCALES) != set(NORMAL_IDS):
    raise ImportError("cfddem.physics.contact.TIME_SCALES must have one entry per normal law "
                      f"of the registry: {sorted(NORMAL_IDS)}, has {sorted(TIME_SCALES)}")


def rayleigh_time(radius: float, density: float, young: float, poisson: float) -> float:
    """Rayleigh wave time t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) [s]
    (Li, Xu & Thornton 2005, Powder Technol. 160, 219)."""
    shear = young / (2.0 * (1.0 + poisson))
    return math.pi * radius * math.sqrt(density / shear) / (0.1631 * poisson + 0.8766)
