"""Near-contact force laws of Zhang, Noda & Horio (2005) as numba point functions (the DEM API).

Contract (names are stable)
---------------------------
All arguments and results are SI scalars, plus one float64 ``table`` array (empty,
``EMPTY_TABLE``, for closed-form laws). Geometry follows :mod:`cfddem.physics.pair_geometry`:
``r_eff`` reduced radius, ``r_cut`` lubrication-area radius (min(r1, r2)),
``a_cut = r_cut^2/(2 r_eff)`` (= R for identical spheres of radius R), ``mu`` gas viscosity,
``l0`` mean free path (0 = continuum).

Sign convention. ``lub_resistance`` returns g(h) >= 0 [N s/m]; the lubrication force on the
relative normal motion is ``F_L = -g(h) v_n`` with ``v_n`` = d h / d t, i.e. it opposes the
relative normal velocity both on approach (pushes apart) and on separation (pulls together).
Along a head-on path ``m_eff dv = g(h) dh`` exactly, so ``lub_impulse(law, h_a, h_b, ...)``
= int_{h_b}^{h_a} g dh [N s] is the momentum the lubrication removes between gaps h_b and h_a
(positive for h_a > h_b), whatever the time step. ``vdw_force`` returns the attractive
magnitude [N] (>= 0), pulling the surfaces together.

Range. No cut-off in h is applied here: the caller applies the laws in the lubrication area
h_min <= h < h_on (the paper uses h_on = h0 = R). Gaps are floored at ``Z0`` = 4e-10 m
(minimum molecular distance): g is held at g(Z0) below Z0 and the impulse gains nothing there;
the caller should keep h >= h_min >= Z0 and flag smaller gaps.

Laws (the registry ``LAW_IDS`` of :mod:`cfddem.physics.submodels`; the paper's model per
regime is ``PAPER_LAW``)
-----------------------------------------------------------------
- ``none``: g = 0.
- ``classical``: eq. (6), paraboloid gap, pressure integrated to infinity:
  g = 6 pi mu r_eff^2 / h  [(3/2) pi mu R^2 / h].
- ``paraboloid_r``: eq. (11) (eq. 9 at r = R), paraboloid gap, eq. (5) pressure integrated to
  r_cut: g = 6 pi mu r_eff^2 (1/h - 1/(h + a_cut)).
- ``k1``: eq. (10) x eq. (11), K1 = 1.041 - 0.281 lg x - 0.035 lg^2 x, x = h/a_cut. The fit is
  stated for 0.01 < x < 1; outside it x is clamped to [0.01, 1] (K1 held at 1.463 below and
  1.041 above: the quadratic is not extrapolated, it would turn over near x = 1e-4 and go
  negative near x = 1.6e-11). Case 1 model of the paper.
- ``slip``: eq. (14), Maxwell slip (eq. 12) with the paraboloid gap, K2 = 1:
  g = 12 pi mu r_eff^2 / (6 l0)^2 [(h + 6l0) ln(1 + 6l0/h) - (h + a_cut + 6l0) ln(1 +
  6l0/(h + a_cut))]; tends to ``paraboloid_r`` as l0 -> 0 (used exactly for 6 l0 < 1e-7 a_cut).
- ``slip_k2``: eq. (13) x eq. (14), K2 = 1.309 - 0.082 lg x - 0.009 lg^2 x. The fit is stated
  for x < 0.01; the paper applies it over the whole lubrication area in Case 2, so it is used
  as printed for x <= 1 (x clamped to 1 above; it stays in [1.31, 1.50] for 1e-8 < x < 1).
  Case 2 model of the paper.
- ``slip_k15``: eq. (14) with K2 = 1.5 (Sec. 2.2, Case 3: 'Eq. (13) with the approximation of
  K2 to be 1.5'); Case 3 model of the paper, together with ``vdw_force``.
- ``numerical``: quadrature of eq. (4) (l0 = 0) or eq. (12) (l0 > 0) with the exact gap
  (eq. 8, general pair) and the pressure vanishing at r = r_cut:
  g = 6 pi mu int_0^r_cut r^3 / (H^2 (H + 6 l0)) dr  (by parts of int 2 pi r p dr).
  Tabulated by :func:`law_table`.

Tables. ``law_table(law, r1, r2, l0)`` returns the float64 array a law needs (``EMPTY_TABLE``
for closed-form laws). A table holds the dimensionless antiderivative G(u) = int g dh /
(6 pi mu r_eff^2) and its derivative x ghat(x), u = ln x, x = h/a_cut, on a uniform grid in u
for 1e-9 <= x <= 100 (x clamped to this range), interpolated by cubic Hermite splines (the
resistance is the derivative of the same spline, so impulse and resistance are consistent).
Validity: ``k1`` tables are universal (any geometry, any l0); ``slip_k2`` tables are valid for
one value of 6 l0 / a_cut; ``numerical`` tables for one shape (r1/a_cut, r2/a_cut) and one
6 l0 / a_cut; ``mu`` may vary freely. ``table_matches`` checks a table against a geometry.
The kernels take ``l0`` from their arguments for closed-form laws and ignore it for tabulated
laws (the table's own 6 l0/a_cut is used).

Regimes (Sec. 2.2): Case 1 (continuum, h_min >= 10 l0): ``k1``; Case 2 (slip, h_min < 10 l0):
``slip_k2``; Case 3 (A > 0 and the collapse distance >= h_min): ``slip_k15`` + van der Waals
(eq. 17). ``PAPER_LAW[case]`` is the law's name; :func:`cfddem.physics.regime.select_regime`
picks the case and says why.

Other point functions: ``lub_ghat``/``lub_big_g`` (dimensionless g and its antiderivative in
x = h/a_cut), ``k1_factor``, ``k2_factor``, ``vdw_energy``, ``slip_limit_resistance`` (eq. 15).
Typical use in a pair kernel: the force ``-lub_resistance(law, max(h, h_min), r_eff, r_cut, mu,
l0, table) * v_n`` along the normal for h < h_on; or, to take a stiff step exactly, reduce the
magnitude of the relative normal speed by ``abs(lub_impulse(law, h_old, h_new, ...)) / m_eff``
when the gap moves from h_old to h_new (if that exceeds the speed, the pair stops in between).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .constants import Z0
from .lubrication_dimensionless import (  # noqa: F401  (re-exported: the DEM API)
    SLIP_CONTINUUM_LAM,
    T_DU,
    T_HEADER,
    T_LAM,
    T_LAW,
    T_N,
    T_R1,
    T_R2,
    T_U0,
    TABLE_X_MAX,
    TABLE_X_MIN,
    big_g_paraboloid,
    big_g_slip,
    ghat_paraboloid,
    ghat_slip,
    k1_factor,
    k2_factor,
)
from .submodels import (  # noqa: F401  (the law registry and its ids, re-exported)
    LAW_CLASSICAL,
    LAW_IDS,
    LAW_K1,
    LAW_NONE,
    LAW_NUMERICAL,
    LAW_PARABOLOID_R,
    LAW_SLIP,
    LAW_SLIP_K2,
    LAW_SLIP_K15,
    TABULATED,
)

LAW_EQUATIONS = {e.name: e.doc for e in LAW_IDS.entries()}
"""Law name -> the equation it implements (the registry's doc)."""

PAPER_LAW = {1: "k1", 2: "slip_k2", 3: "slip_k15"}
"""The paper's lubrication law for Case 1, 2 and 3 (Sec. 2.2)."""

EMPTY_TABLE = np.zeros(0)


@njit(cache=True)
def _table_eval(table, x):
    """Cubic Hermite value G and derivative dG/du of a law table at x (clamped to the grid)."""
    n = int(table[T_N])
    u0 = table[T_U0]
    du = table[T_DU]
    u = math.log(x)
    s = (u - u0) / du
    s = max(s, 0.0)
    s = min(s, n - 1.0)
    i = int(s)
    i = min(i, n - 2)
    t = s - i
    g0 = table[T_HEADER + i]
    g1 = table[T_HEADER + i + 1]
    d0 = table[T_HEADER + n + i] * du
    d1 = table[T_HEADER + n + i + 1] * du
    t2 = t * t
    t3 = t2 * t
    val = (2 * t3 - 3 * t2 + 1) * g0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * g1 \
        + (t3 - t2) * d1
    der = ((6 * t2 - 6 * t) * g0 + (3 * t2 - 4 * t + 1) * d0 + (-6 * t2 + 6 * t) * g1
           + (3 * t2 - 2 * t) * d1) / du
    return val, der


@njit(cache=True)
def lub_ghat(law, x, lam, table):
    """Dimensionless resistance ghat(x) = g(h) a_cut / (6 pi mu r_eff^2), x = h/a_cut,
    lam = 6 l0/a_cut. See the module docstring for the laws."""
    if law == LAW_CLASSICAL:
        return 1.0 / x
    if law == LAW_PARABOLOID_R:
        return ghat_paraboloid(x)
    if law == LAW_K1:
        return k1_factor(x) * ghat_paraboloid(x)
    if law == LAW_SLIP:
        return ghat_slip(x, lam)
    if law == LAW_SLIP_K2:
        return k2_factor(x) * ghat_slip(x, lam)
    if law == LAW_SLIP_K15:
        return 1.5 * ghat_slip(x, lam)
    if law == LAW_NUMERICAL:
        xc = min(max(x, TABLE_X_MIN), TABLE_X_MAX)
        return _table_eval(table, xc)[1] / xc
    return 0.0


@njit(cache=True)
def lub_big_g(law, x, lam, table):
    """Dimensionless antiderivative G(x) = int ghat dx of ``lub_ghat`` (arbitrary constant)."""
    if law == LAW_CLASSICAL:
        return math.log(x)
    if law == LAW_PARABOLOID_R:
        return big_g_paraboloid(x)
    if law == LAW_SLIP:
        return big_g_slip(x, lam)
    if law == LAW_SLIP_K15:
        return 1.5 * big_g_slip(x, lam)
    if law == LAW_K1 or law == LAW_SLIP_K2 or law == LAW_NUMERICAL:
        return _table_eval(table, min(max(x, TABLE_X_MIN), TABLE_X_MAX))[0]
    return 0.0


@njit(cache=True)
def lub_resistance(law, h, r_eff, r_cut, mu, l0, table):
    """Lubrication resistance g(h) [N s/m], F_L = -g v_n (opposes the relative normal velocity).

    An unknown law id gives 0: validate names and ids in Python (``law_id``).

    Parameters
    ----------
    law : int
        Law id from ``LAW_IDS``.
    h : float
        Surface gap on the axis [m], floored at Z0.
    r_eff, r_cut : float
        Reduced radius and lubrication-area radius [m] (identical spheres: R/2 and R).
    mu : float
        Gas viscosity [Pa s].
    l0 : float
        Mean free path [m] (slip laws; 0 = continuum).
    table : float64 array
        ``law_table(...)`` for ``numerical`` (``EMPTY_TABLE`` otherwise is fine).
    """
    a_cut = r_cut * r_cut / (2.0 * r_eff)
    x = max(h, Z0) / a_cut
    return 6.0 * math.pi * mu * r_eff * r_eff / a_cut * lub_ghat(law, x, 6.0 * l0 / a_cut, table)


@njit(cache=True)
def lub_impulse(law, h_a, h_b, r_eff, r_cut, mu, l0, table):
    """int_{h_b}^{h_a} g(h) dh [N s] of ``lub_resistance`` (antiderivative difference).

    Closed form for ``classical``, ``paraboloid_r``, ``slip``, ``slip_k15``; from the law's
    table for ``k1``, ``slip_k2`` and ``numerical``. Gaps are floored at Z0. Along a head-on
    path the change of relative velocity between gaps h_b < h_a is this value / m_eff.
    """
    a_cut = r_cut * r_cut / (2.0 * r_eff)
    lam = 6.0 * l0 / a_cut
    xa = max(h_a, Z0) / a_cut
    xb = max(h_b, Z0) / a_cut
    return 6.0 * math.pi * mu * r_eff * r_eff * (lub_big_g(law, xa, lam, table)
                                                 - lub_big_g(law, xb, lam, table))


@njit(cache=True)
def vdw_force(h, r_eff, hamaker, z0):
    """Attractive van der Waals force magnitude [N], eq. (17) for a general pair:
    F_vw = A r_eff / (6 max(h, z0)^2)  [A R/(12 h^2) for identical spheres, A R/(6 h^2) for a
    sphere and a wall]; constant at its h = z0 value below z0 (contact)."""
    hh = max(h, z0)
    return hamaker * r_eff / (6.0 * hh * hh)


@njit(cache=True)
def vdw_energy(h, r_eff, hamaker, z0):
    """Work of the van der Waals attraction from gap h to infinity [J], A r_eff / (6 max(h, z0))
    (eq. 21 for h = Z0 and identical spheres: E = A R / (12 Z0))."""
    return hamaker * r_eff / (6.0 * max(h, z0))


@njit(cache=True)
def slip_limit_resistance(h, r_eff, mu, l0):
    """Eq. (15), the l0 >> h limit of eq. (14), general pair [N s/m]:
    g = 12 pi mu r_eff^2 / (6 l0) ln(6 l0 / h)  [pi mu R^2 / (2 l0) ln(6 l0/h)].
    Only meaningful for h << 6 l0 (it is negative above); not offered as a DEM law."""
    return 12.0 * math.pi * mu * r_eff * r_eff / (6.0 * l0) * math.log(6.0 * l0 / max(h, Z0))


def law_id(name: str) -> int:
    """Integer id of a law name; raises ValueError listing the allowed names."""
    if name not in LAW_IDS:
        raise ValueError(f"unknown lubrication law {name!r}; allowed: " + ", ".join(LAW_IDS))
    return LAW_IDS[name]


def law_table(law, r1: float, r2: float, l0: float, r_cut: float | None = None) -> np.ndarray:
    """Build the float64 table a law needs (``EMPTY_TABLE`` for closed-form laws).

    Parameters
    ----------
    law : str or int
        Law name or id.
    r1, r2 : float
        Radii [m] (r2 = inf for a wall); ``numerical`` uses them in the exact gap (eq. 8).
    l0 : float
        Mean free path [m] (``slip_k2``, ``numerical``).
    r_cut : float, optional
        Lubrication-area radius [m], default min(r1, r2).

    See the module docstring for the layout and which geometries a table is valid for.
    Tables are cached; each call returns a fresh (writable) copy.
    """
    from .law_tables import build_table  # scipy, loaded when a table is first built

    lid = law_id(law) if isinstance(law, str) else int(law)
    if lid not in TABULATED:
        return EMPTY_TABLE
    return build_table(lid, float(r1), float(r2), float(l0),
                       None if r_cut is None else float(r_cut)).copy()


def table_matches(table: np.ndarray, law, r1: float, r2: float, l0: float,
                  r_cut: float | None = None, rtol: float = 1e-9) -> bool:
    """True if ``table`` is valid for this law and pair (see the module docstring)."""
    lid = law_id(law) if isinstance(law, str) else int(law)
    if lid not in TABULATED:
        return True
    if table.size < T_HEADER or int(table[T_LAW]) != lid:
        return False
    if lid == LAW_K1:
        return True
    from .pair_geometry import cut_gap, cut_radius, reduced_radius

    rc = cut_radius(r1, r2) if r_cut is None else r_cut
    a_cut = cut_gap(reduced_radius(r1, r2), rc)
    ok = math.isclose(table[T_LAM], 6.0 * l0 / a_cut, rel_tol=rtol, abs_tol=1e-300)
    if lid == LAW_NUMERICAL:
        ok = ok and math.isclose(table[T_R1], r1 / a_cut, rel_tol=rtol) and \
            (math.isinf(r2) and math.isinf(table[T_R2])
             or math.isclose(table[T_R2], r2 / a_cut, rel_tol=rtol))
    return ok
