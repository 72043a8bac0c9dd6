"""Isolated-pair reference integrator: v(h) and F(h) along h0 -> h_min -> h0 (Fig. 9).

``pair_path`` is the exact reference: the outcome of :func:`cfddem.physics.pair_theory.collide`
(quadrature of m_eff dv = g dh, or the energy ODE in h with van der Waals) plus the velocity and
forces at gaps along the path. ``collide_time_domain`` is an independent check of the same
law: solve_ivp in time of dh/dt = -v, m_eff dv/dt = -g(h) v + F_vw(h), with the contact
(v -> -e_c v), escape (h = h0) and rest events.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import NumericalFailure
from ..physics.pair_theory import (
    CollisionResult,
    PairModel,
    approach_with_vdw,
    collide,
    separation_with_vdw,
    velocity_along,
)

REST_FRACTION = 1e-9  # time domain: 'at rest' when |v| falls below this fraction of its start


def _stage_path(model, h_start, h_end, v_start, n, approach, vdw_sol):
    """Velocities along one stage at n gaps from h_start to h_end (geometric spacing)."""
    hs = np.geomspace(h_start, h_end, n)
    if vdw_sol is not None:
        v = np.sqrt(np.clip(vdw_sol.sol(hs)[0], 0.0, None))
    else:
        v = velocity_along(model, hs, v_start)
    f_lub = model.resistance(hs) * v
    return {"h": hs.tolist(), "v": v.tolist(), "f_lub": f_lub.tolist(),
            "f_vdw": model.vdw(hs).tolist(), "approach": approach}


def pair_path(model: PairModel, v0: float, h0: float, h_min: float, e_c: float = 1.0,
              n: int = 200) -> tuple[CollisionResult, list[dict]]:
    """Exact outcome and the path [(approach stage), (separation stage if contact)].

    Each stage is a dict of lists: gap ``h`` [m], relative speed ``v`` [m/s] (>= 0, approach
    speed on the approach stage, separation speed after), lubrication force magnitude
    ``f_lub`` = g(h) v [N] and van der Waals attraction ``f_vdw`` [N].
    """
    result = collide(model, v0, h0, h_min, e_c)
    vdw = model.hamaker > 0.0
    sol_a = approach_with_vdw(model, v0, h0, h_min, dense=True)[1] if vdw else None
    h_end = h_min if result.contact else result.h_stop
    stages = [_stage_path(model, h0, h_end, v0, n, True, sol_a)]
    if result.contact:
        w0 = e_c * result.v_contact
        sol_s = separation_with_vdw(model, w0, h_min, h0, dense=True)[2] if vdw else None
        h_end = h0 if result.escape else result.h_stop
        if w0 > 0.0 and h_end > h_min:
            stages.append(_stage_path(model, h_min, h_end, w0, n, False, sol_s))
    return result, stages


def collide_time_domain(model: PairModel, v0: float, h0: float, h_min: float,
                        e_c: float = 1.0, rtol: float = 1e-11) -> CollisionResult:
    """Independent time integration (solve_ivp, Radau) of the same collision.

    State (h, v), v = -dh/dt; m_eff dv/dt = -g(h) v + F_vw(h). The approach ends at h = h_min
    (contact, v -> -e_c v) or when v < 1e-9 v0 (rest); the separation ends at h = h0 (escape),
    or when the separation speed falls below 1e-9 of its start or reverses (capture).
    """
    m = model.m_eff
    t_max = 1e7 * h0 / v0

    def rhs(t, y):
        h, v = y
        return [-v, (-model.resistance_at(h) * v + model.vdw_at(h)) / m]

    atol = [1e-7 * h_min, 1e-13 * v0]

    def contact(t, y):
        return y[0] - h_min

    contact.terminal, contact.direction = True, -1

    def rest(t, y):
        return y[1] - REST_FRACTION * v0

    rest.terminal, rest.direction = True, -1
    sol = solve_ivp(rhs, (0.0, t_max), [h0, v0], method="DOP853", rtol=rtol, atol=atol,
                    events=(contact, rest))
    if sol.status != 1:
        raise NumericalFailure(f"time-domain approach did not end in an event: {sol.message}")
    if sol.t_events[0].size == 0:
        return CollisionResult(v0, False, False, 0.0, 0.0, 0.0, float(sol.y[0, -1]),
                               "no_contact")
    v_c = float(sol.y_events[0][0][1])
    w0 = e_c * v_c
    if w0 <= 0.0:
        return CollisionResult(v0, True, False, v_c, 0.0, 0.0, h_min, "captured")

    def escape(t, y):
        return y[0] - h0

    escape.terminal, escape.direction = True, 1

    def rest2(t, y):
        return y[1] + REST_FRACTION * w0

    rest2.terminal, rest2.direction = True, 1
    sol = solve_ivp(rhs, (0.0, t_max), [h_min, -w0], method="DOP853", rtol=rtol,
                    atol=[1e-7 * h_min, 1e-13 * w0], events=(escape, rest2))
    if sol.status != 1:
        raise NumericalFailure(f"time-domain separation did not end in an event: "
                               f"{sol.message}")
    if sol.t_events[0].size:
        v_e = -float(sol.y_events[0][0][1])
        return CollisionResult(v0, True, True, v_c, v_e, v_e / v0, math.nan, "escaped")
    return CollisionResult(v0, True, False, v_c, 0.0, 0.0, float(sol.y[0, -1]), "captured")
