"""Isolated-pair theory: head-on approach h0 -> h_min, contact, rebound h_min -> h0 (Python).

Equations (Zhang, Noda & Horio 2005, eqs. 1, 2, 16 with the reduced mass m_eff):
dh/dt = -v, m_eff dv/dt = -g(h) v + F_vw(h), v > 0 approaching. Eliminating t,

- without van der Waals: m_eff dv = g(h) dh, so the velocity lost between h_a > h_b is
  I(h_a, h_b) / m_eff with I = int_{h_b}^{h_a} g dh (scipy quadrature of the law as the DEM
  applies it, kernels of :mod:`.near_contact`). Contact iff v0 > v_c* = I(h0, h_min)/m_eff;
  rebound at e_c v_c, escape iff e_c (v0 - v_c*) > v_c*; e = v_e/v0 = e_c - (1 + e_c) v_c*/v0
  (eq. 22). In Stokes numbers St = m_eff v0 / (12 pi mu r_eff^2) (eq. 20 for identical spheres,
  m_eff = m/2, r_eff = R/2): St_c* = I / (12 pi mu r_eff^2), St_e* = (1 + 1/e_c) St_c*
  (= 2 St_c* for e_c = 1, eqs. 23-25), v_e* = (1 + 1/e_c) v_c*.
- with van der Waals (energy form, u = v^2): m_eff du/dh = 2 g sqrt(u) - 2 F_vw on approach
  (h decreasing; u cannot reach 0 because du/dh = -2 F_vw / m_eff < 0 there: an attracted pair
  always reaches h_min, by creeping at v = F_vw/g if its inertia is spent) and
  m_eff du/dh = -2 g sqrt(u) - 2 F_vw on separation (h increasing; u = 0 before h0 means
  capture). Integrated with scipy solve_ivp (LSODA, analytic Jacobian, rtol 1e-10) in h.

The paper's closed forms (eqs. 25-28) are in :func:`paper_closed_form`: f1 (eq. 26) for the
K1 law; f2 (eq. 27), which is exactly the integral of eq. (14) with K2 = 1 (not of K2 x eq. 14),
for the slip laws; f3 = f2 with h_min -> h_collapse (eq. 18) in Case 3.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from ..errors import NumericalFailure
from . import near_contact as nc
from .constants import Z0
from .pair_geometry import PairGeometry

ODE_RTOL = 1e-10


@dataclass(frozen=True)
class PairModel:
    """An isolated pair in a quiescent gas with one lubrication law (and optional vdW).

    Attributes
    ----------
    geometry : PairGeometry
    mu, l0 : float
        Gas viscosity [Pa s] and mean free path [m].
    law : str
        Lubrication law name (``near_contact.LAW_IDS``).
    hamaker : float
        Hamaker constant [J]; 0 switches van der Waals off.
    z0 : float
        Minimum molecular distance [m] (vdW floor).
    """

    geometry: PairGeometry
    mu: float
    l0: float
    law: str
    hamaker: float = 0.0
    z0: float = Z0

    @cached_property
    def law_id(self) -> int:
        return nc.law_id(self.law)

    @cached_property
    def table(self) -> np.ndarray:
        g = self.geometry
        return nc.law_table(self.law_id, g.r1, g.r2, self.l0)

    @property
    def r_eff(self) -> float:
        return self.geometry.r_eff

    @property
    def m_eff(self) -> float:
        return self.geometry.m_eff

    @property
    def stokes_scale(self) -> float:
        """12 pi mu r_eff^2 [N s/m]: St = m_eff v / stokes_scale."""
        return 12.0 * math.pi * self.mu * self.r_eff ** 2

    def stokes_number(self, v: float) -> float:
        """St = m_eff v / (12 pi mu r_eff^2) (eq. 20 for identical spheres)."""
        return self.m_eff * v / self.stokes_scale

    def resistance_at(self, h: float) -> float:
        """g(h) [N s/m] of the law at one gap (the DEM kernel)."""
        g = self.geometry
        return nc.lub_resistance(self.law_id, h, g.r_eff, g.r_cut, self.mu, self.l0,
                                 self.table)

    def vdw_at(self, h: float) -> float:
        """Attractive van der Waals force [N] at one gap, 0 if hamaker = 0."""
        return nc.vdw_force(h, self.r_eff, self.hamaker, self.z0)

    def resistance(self, h):
        """g(h) [N s/m] of the law (vectorised over h)."""
        return np.vectorize(self.resistance_at, otypes=[float])(h)

    def vdw(self, h):
        """Attractive van der Waals force [N] (vectorised), 0 if hamaker = 0."""
        return np.vectorize(self.vdw_at, otypes=[float])(h)

    def _breakpoints(self, h_lo: float, h_hi: float) -> list[float]:
        """ln h of the kinks of g: K1 clamp ends, slip length, and for the tabulated
        ``numerical`` law every table node (its g is piecewise quadratic in ln h)."""
        a_cut = self.geometry.a_cut
        q = [math.log(p) for p in (0.01 * a_cut, a_cut, 6.0 * self.l0) if h_lo < p < h_hi]
        if self.law_id == nc.LAW_NUMERICAL:
            t = self.table
            nodes = t[nc.T_U0] + t[nc.T_DU] * np.arange(int(t[nc.T_N])) + math.log(a_cut)
            q = nodes[(nodes > math.log(h_lo)) & (nodes < math.log(h_hi))].tolist()
        return sorted(q)

    def impulse(self, h_a: float, h_b: float) -> float:
        """I = int_{h_b}^{h_a} g dh [N s] by adaptive quadrature (scipy quad in ln h)."""
        if h_a == h_b:
            return 0.0
        lo, hi = min(h_a, h_b), max(h_a, h_b)
        g = self.geometry
        lid, tab, mu, l0 = self.law_id, self.table, self.mu, self.l0

        def integrand(q):
            h = math.exp(q)
            return h * nc.lub_resistance(lid, h, g.r_eff, g.r_cut, mu, l0, tab)

        pts = self._breakpoints(lo, hi)
        val = quad(integrand, math.log(lo), math.log(hi), epsabs=0.0, epsrel=1e-12,
                   limit=max(400, 4 * len(pts)), points=pts or None)[0]
        return val if h_a > h_b else -val


@dataclass
class CollisionResult:
    """Outcome of one isolated-pair collision.

    Attributes
    ----------
    v0 : float
        Initial approach velocity at h0 [m/s].
    contact : bool
        The pair reached h_min.
    escape : bool
        The pair returned to h0 after contact.
    v_contact : float
        Approach velocity at h_min [m/s] (0 if no contact).
    v_escape : float
        Separation velocity at h0 [m/s] (0 if captured).
    e : float
        v_escape / v0.
    h_stop : float
        Gap where the pair came to rest [m] (nan if it escaped).
    stage : str
        'no_contact' (rest before h_min), 'captured' (contact, then rest before h0) or
        'escaped'.
    """

    v0: float
    contact: bool
    escape: bool
    v_contact: float
    v_escape: float
    e: float
    h_stop: float
    stage: str
    extra: dict = field(default_factory=dict)


def velocity_along(model: PairModel, hs, v_start: float, clip: bool = True) -> np.ndarray:
    """Speed at the gaps ``hs`` (monotonic, from the start of a stage) without van der Waals:
    v = v_start - |I(hs[0], h)| / m_eff, accumulated interval by interval (clipped at 0)."""
    hs = np.asarray(hs, dtype=float)
    steps = [abs(model.impulse(a, b)) for a, b in itertools.pairwise(hs)]
    v = v_start - np.concatenate(([0.0], np.cumsum(steps))) / model.m_eff
    return np.clip(v, 0.0, None) if clip else v


def critical_numbers(model: PairModel, h0: float, h_min: float, e_c: float = 1.0) -> dict:
    """St_c*, St_e*, v_c*, v_e* by exact integration of the law, no van der Waals (eqs. 22-25).

    Returns a dict with keys ``st_c``, ``st_e``, ``v_c``, ``v_e``, ``impulse``; St_e* and v_e*
    are inf for e_c = 0 (no rebound).
    """
    imp = model.impulse(h0, h_min)
    v_c = imp / model.m_eff
    factor = math.inf if e_c == 0.0 else 1.0 + 1.0 / e_c
    return {"st_c": imp / model.stokes_scale, "st_e": factor * imp / model.stokes_scale,
            "v_c": v_c, "v_e": factor * v_c, "impulse": imp}


def _collide_lubrication(model, v0, h0, h_min, e_c):
    """Exact outcome without van der Waals: m_eff dv = g dh (quadrature)."""
    m = model.m_eff
    v_c_star = model.impulse(h0, h_min) / m
    if v0 <= v_c_star:
        h_stop = _rest_gap(model, h0, h_min, m * v0, approach=True)
        return CollisionResult(v0, False, False, 0.0, 0.0, 0.0, h_stop, "no_contact")
    v_c = v0 - v_c_star
    w = e_c * v_c
    if w <= v_c_star:
        h_stop = _rest_gap(model, h0, h_min, m * w, approach=False)
        return CollisionResult(v0, True, False, v_c, 0.0, 0.0, h_stop, "captured")
    v_e = w - v_c_star
    return CollisionResult(v0, True, True, v_c, v_e, v_e / v0, math.nan, "escaped")


def _rest_gap(model, h0, h_min, momentum, approach):
    """Gap where the lubrication has removed ``momentum`` (rest), by brentq on the impulse."""
    if momentum <= 0.0:
        return h0 if approach else h_min
    if approach:
        return brentq(lambda h: model.impulse(h0, h) - momentum, h_min, h0, rtol=1e-14,
                      xtol=1e-16 * h0)
    return brentq(lambda h: model.impulse(h, h_min) - momentum, h_min, h0, rtol=1e-14,
                  xtol=1e-16 * h0)


def _energy_rhs(model, sign):
    """Right-hand side and Jacobian of m_eff du/dh = sign 2 g sqrt(u) - 2 F_vw (u = v^2)."""
    m = model.m_eff

    def rhs(h, y):
        u = max(y[0], 0.0)
        return [(sign * 2.0 * model.resistance_at(h) * math.sqrt(u) - 2.0 * model.vdw_at(h)) / m]

    def jac(h, y):
        return [[sign * model.resistance_at(h) / (m * math.sqrt(max(y[0], 1e-300)))]]

    return rhs, jac


def approach_with_vdw(model: PairModel, v0: float, h0: float, h_min: float,
                      dense: bool = False):
    """Approach stage with van der Waals: integrate m du/dh = 2 g sqrt(u) - 2 F_vw from h0 down
    to h_min (u = v^2). Returns (v at h_min, solve_ivp solution)."""
    rhs, jac = _energy_rhs(model, +1.0)
    sol = solve_ivp(rhs, (h0, h_min), [v0 * v0], method="LSODA", jac=jac, rtol=ODE_RTOL,
                    atol=1e-14 * v0 * v0, dense_output=dense)
    if sol.status != 0:
        raise NumericalFailure(f"approach ODE failed: {sol.message}")
    return math.sqrt(max(sol.y[0, -1], 0.0)), sol


def separation_with_vdw(model: PairModel, w0: float, h_min: float, h0: float,
                        dense: bool = False):
    """Separation stage with van der Waals: m du/dh = -2 g sqrt(u) - 2 F_vw from h_min up to
    h0, stopping where u = 0 (capture). Returns (v at h0 or 0, h_stop or nan, solution)."""
    if w0 <= 0.0:
        return 0.0, h_min, None

    def at_rest(h, y):
        return y[0]

    at_rest.terminal = True
    at_rest.direction = -1
    rhs, jac = _energy_rhs(model, -1.0)
    sol = solve_ivp(rhs, (h_min, h0), [w0 * w0], method="LSODA", jac=jac, rtol=ODE_RTOL,
                    atol=1e-14 * w0 * w0, events=at_rest, dense_output=dense)
    if sol.status == -1:
        raise NumericalFailure(f"separation ODE failed: {sol.message}")
    if sol.status == 1:
        return 0.0, float(sol.t_events[0][0]), sol
    return math.sqrt(max(sol.y[0, -1], 0.0)), math.nan, sol


def collide(model: PairModel, v0: float, h0: float, h_min: float, e_c: float = 1.0) -> \
        CollisionResult:
    """Exact outcome of one head-on collision (quadrature without vdW, energy ODE with it)."""
    if model.hamaker <= 0.0:
        return _collide_lubrication(model, v0, h0, h_min, e_c)
    v_c, _ = approach_with_vdw(model, v0, h0, h_min)
    v_e, h_stop, _ = separation_with_vdw(model, e_c * v_c, h_min, h0)
    escape = v_e > 0.0
    return CollisionResult(v0, True, escape, v_c, v_e, v_e / v0, h_stop,
                           "escaped" if escape else "captured")


def critical_escape_velocity(model: PairModel, h0: float, h_min: float,
                             e_c: float = 1.0) -> float:
    """v_e* [m/s]: the smallest v0 that escapes. Closed by eq. 22 without vdW; with vdW the
    root (brentq) of v_escape(v0) = 0 of the energy ODE. inf if e_c = 0."""
    if e_c == 0.0:
        return math.inf
    crit = critical_numbers(model, h0, h_min, e_c)
    if model.hamaker <= 0.0:
        return crit["v_e"]

    def margin(v0):  # separation speed squared left at h0, negative if captured
        v_c, _ = approach_with_vdw(model, v0, h0, h_min)
        _, h_stop, sol = separation_with_vdw(model, e_c * v_c, h_min, h0)
        if math.isnan(h_stop):
            return sol.y[0, -1]
        return -(h0 - h_stop) / h0 * (e_c * v_c) ** 2

    lo, hi = 0.5 * crit["v_e"], 2.0 * crit["v_e"] + 1e-12
    while margin(hi) <= 0.0:
        hi *= 2.0
    while margin(lo) > 0.0:
        lo *= 0.5
    return brentq(margin, lo, hi, rtol=1e-10)


def characteristic_f1(h: float, a_cut: float) -> float:
    """Eq. (26): f1 = 0.962 L - 0.079 L^2 - 0.004 L^3, L = ln(h/(h + a_cut)) (a_cut = R)."""
    ell = math.log(h / (h + a_cut))
    return 0.962 * ell - 0.079 * ell ** 2 - 0.004 * ell ** 3


def characteristic_f2(h: float, a_cut: float, l0: float) -> float:
    """Eq. (27) (a_cut = R for identical spheres), as printed:
    (1/36)(6 + h/l0)^2 ln(1 + 6 l0/h) - (1/36)(6 + (h+R)/l0)^2 ln(1 + 6 l0/(h+R))
    - ln(1 + R/h) - R/(6 l0)."""
    return ((6.0 + h / l0) ** 2 * math.log1p(6.0 * l0 / h)
            - (6.0 + (h + a_cut) / l0) ** 2 * math.log1p(6.0 * l0 / (h + a_cut))) / 36.0 \
        - math.log1p(a_cut / h) - a_cut / (6.0 * l0)


def collapse_distance_eq18(r_eff: float, mu: float, l0: float, v: float, hamaker: float) -> float:
    """h_collapse [m] solving eq. (18) for a general pair (brentq):
    (3/4) pi mu R^2 v / l0 ln(6 l0 / h) = A R / (12 h^2)   [identical spheres], i.e.
    1.5 x eq. (15) x v = eq. (17). The smallest root above Z0 is taken (eq. 15's logarithm
    vanishes at h = 6 l0, which gives a second, spurious root); Z0 if the lubrication side
    exceeds the attraction already at Z0, 6 l0 if the attraction wins everywhere below it."""
    def net(h):
        return 1.5 * 12.0 * math.pi * mu * r_eff ** 2 / (6.0 * l0) * math.log(6.0 * l0 / h) * v \
            - hamaker * r_eff / (6.0 * h * h)

    if hamaker <= 0.0:
        return Z0
    hs = np.geomspace(Z0, 6.0 * l0, 400)
    vals = np.array([net(h) for h in hs])
    pos = np.nonzero(vals > 0.0)[0]
    if pos.size == 0:
        return 6.0 * l0
    i = pos[0]
    if i == 0:
        return Z0
    return brentq(net, hs[i - 1], hs[i], xtol=1e-18, rtol=1e-12)


def collapse_distance_eq19(st: float, e_hat: float, l0: float, z0: float, h0: float) -> float:
    """h_collapse [m] from the paper's dimensionless eq. (19), as printed (brentq):

        E St^2 = (1/4) (l0/Z0) h^2 ln(6/h) (St + (1/4) h0 ln(h0/16.3)),  h = h_collapse/l0,

    with St = m v0 / (6 pi mu R^2) and E = A R / (6 Z0 m v0^2) (eq. 20, one particle's mass m).
    Derivation (checked): eq. (18) gives the velocity at collapse; the energy balance with the
    eq. (18) law, m_eff dv = g dh with m_eff = m/2, integrated from h0 (int ln(6 l0/h) dh =
    h ln(6 e l0 / h), 6 e = 16.3) gives St(h_c) = St + (1/4) h0 ln(h0/16.3) - (1/4) h_c
    ln(h_c/16.3); eq. (19) drops the last, small term. (The Fig. 8 axis printed as
    A/(216 pi^2 Z0 mu^2 R^3) equals E St^2 only with a factor m: E St^2 = A m / (216 pi^2 Z0
    mu^2 R^3).) The root is taken on the rising branch h < 6 e^{-1/2}; nan if there is none
    (the pair is stopped by lubrication first, or attraction dominates everywhere).
    """
    h0_hat = h0 / l0
    bracket = st + 0.25 * h0_hat * math.log(h0_hat / 16.3)
    if bracket <= 0.0:
        return math.nan

    def f(x):
        return 0.25 * (l0 / z0) * x * x * math.log(6.0 / x) * bracket - e_hat * st * st

    hi = 6.0 * math.exp(-0.5)
    lo = 1e-12
    if f(hi) < 0.0:
        return math.nan
    return l0 * brentq(f, lo, hi, xtol=1e-16, rtol=1e-12)


def collapse_distance_on_path(model: PairModel, v0: float, h0: float, h_lo: float) -> float:
    """Self-consistent collapse distance [m]: the largest gap where F_vw(h) = g(h) v(h), with
    v(h) the exact approach velocity of the lubrication law alone (v0 - I(h0, h)/m_eff).
    h_lo if lubrication dominates down to h_lo; nan if the pair stops before any collapse."""
    m = model.m_eff
    hs = np.geomspace(h0, h_lo, 300)
    v = velocity_along(model, hs, v0, clip=False)
    net = model.vdw(hs) - model.resistance(hs) * np.clip(v, 0.0, None)
    hit = np.nonzero((net >= 0.0) & (v > 0.0))[0]
    if hit.size == 0:
        return h_lo if v[-1] > 0.0 else math.nan
    i = hit[0]
    if i == 0:
        return h0

    def f(h):
        vh = v0 - model.impulse(h0, h) / m
        return model.vdw_at(h) - model.resistance_at(h) * vh

    return brentq(f, hs[i], hs[i - 1], xtol=1e-18, rtol=1e-12)


def collapse_distance(model: PairModel, v: float, h_lo: float, h_hi: float) -> float:
    """Largest gap in [h_lo, h_hi] where the vdW attraction equals the lubrication force of the
    model's law at velocity v, F_vw(h) = g(h) v (Sec. 2.2, Case 3). h_lo if lubrication
    dominates throughout, h_hi if vdW dominates throughout."""
    if model.hamaker <= 0.0:
        return h_lo
    hs = np.geomspace(h_lo, h_hi, 400)
    net = model.vdw(hs) - model.resistance(hs) * v
    if net[-1] >= 0.0:
        return h_hi
    pos = np.nonzero(net >= 0.0)[0]
    if pos.size == 0:
        return h_lo
    i = pos[-1]
    return brentq(lambda h: float(model.vdw(h) - model.resistance(h) * v), hs[i], hs[i + 1],
                  xtol=1e-18, rtol=1e-12)


def paper_closed_form(model: PairModel, v0: float, h0: float, h_min: float,
                      e_c: float = 1.0) -> dict | None:
    """The paper's closed-form prediction for the model's law (eqs. 22-28), or None.

    ``k1``: St_e* = f1(h0) - f1(h_min) (eq. 26); ``slip``, ``slip_k2``: f2 (eq. 27);
    ``slip_k15`` with vdW (Case 3): f3 = f2 with h_min replaced by h_collapse of eq. (18) at v0
    (eq. 28); ``paraboloid_r`` and ``classical``: the exact integrals of eqs. (11) and (6),
    ln(h/(h+R)) and ln h. Then St_c* = St_e*/2 (eq. 25) and e = e_c - (1 + e_c) St_c*/St
    (eq. 22), set to 0 when St < (1 + 1/e_c) St_c* (no escape).
    """
    a_cut, l0 = model.geometry.a_cut, model.l0
    h_lo = h_min
    if model.law == "k1":
        def f(h):
            return characteristic_f1(h, a_cut)
    elif model.law in ("slip", "slip_k2", "slip_k15"):
        if l0 <= 0.0:
            return None
        if model.law == "slip_k15" and model.hamaker > 0.0:
            h_lo = max(h_min, collapse_distance_eq18(model.r_eff, model.mu, l0, v0,
                                                     model.hamaker))

        def f(h):
            return characteristic_f2(h, a_cut, l0)
    elif model.law == "paraboloid_r":
        def f(h):
            return math.log(h / (h + a_cut))
    elif model.law == "classical":
        f = math.log
    else:
        return None
    st_e2 = f(h0) - f(h_lo)  # = St_e* for e_c = 1 = 2 St_c*
    st_c = 0.5 * st_e2
    st = model.stokes_number(v0)
    st_e = math.inf if e_c == 0.0 else (1.0 + 1.0 / e_c) * st_c
    e = e_c - (1.0 + e_c) * st_c / st if st > st_e else 0.0
    return {"st_c": st_c, "st_e": st_e, "e": e, "h_lo": h_lo}
