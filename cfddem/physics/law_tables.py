"""Builder of the law tables used by ``cfddem.physics.near_contact`` (Python set-up, scipy).

A table stores, on a uniform grid in u = ln(h/a_cut), the dimensionless antiderivative
G(u) = int g dh / (6 pi mu r_eff^2) and D = dG/du = x ghat(x). G is accumulated interval by
interval with Simpson's rule on the grid midpoints (error ~ du^5 per interval; the grid has
the kinks of the clamped K1, x = 0.01 and x = 1, on nodes).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from . import lubrication_dimensionless as ld
from .lubrication_quadrature import numerical_resistance
from .pair_geometry import cut_gap, cut_radius, reduced_radius
from .submodels import LAW_K1, LAW_NUMERICAL, LAW_SLIP_K2

_PER_DECADE = 115  # du = ln(10)/115 = 0.0200


def _grid():
    du = math.log(10.0) / _PER_DECADE
    decades = round(math.log10(ld.TABLE_X_MAX / ld.TABLE_X_MIN))
    n = decades * _PER_DECADE + 1
    return math.log(ld.TABLE_X_MIN), du, n


@lru_cache(maxsize=64)
def build_table(lid: int, r1: float, r2: float, l0: float, r_cut: float | None) -> np.ndarray:
    """Table for law id ``lid`` (see ``near_contact.law_table``)."""
    u0, du, n = _grid()
    r_eff = reduced_radius(r1, r2)
    rc = cut_radius(r1, r2) if r_cut is None else r_cut
    a_cut = cut_gap(r_eff, rc)
    lam = 6.0 * l0 / a_cut
    if lid == LAW_K1:
        lam = -1.0  # universal: K1 x eq. (11) does not depend on l0 or the shape

        def d_of_x(x):
            return x * ld.k1_factor(x) * ld.ghat_paraboloid(x)
    elif lid == LAW_SLIP_K2:
        def d_of_x(x):
            return x * ld.k2_factor(x) * ld.ghat_slip(x, lam)
    elif lid == LAW_NUMERICAL:
        scale = 6.0 * math.pi * r_eff ** 2 / a_cut  # mu = 1

        def d_of_x(x):
            return x * numerical_resistance(x * a_cut, r1, r2, 1.0, l0, r_cut=rc,
                                            rtol=1e-10) / scale
    else:
        raise ValueError(f"law id {lid} is not tabulated")
    u_fine = u0 + 0.5 * du * np.arange(2 * n - 1)
    d_fine = np.array([d_of_x(math.exp(u)) for u in u_fine])
    d_nodes = d_fine[::2]
    simpson = du / 6.0 * (d_fine[0:-2:2] + 4.0 * d_fine[1:-1:2] + d_fine[2::2])
    g_nodes = np.concatenate(([0.0], np.cumsum(simpson)))
    header = np.zeros(ld.T_HEADER)
    header[ld.T_LAW] = lid
    header[ld.T_N] = n
    header[ld.T_U0] = u0
    header[ld.T_DU] = du
    header[ld.T_LAM] = lam
    header[ld.T_R1] = r1 / a_cut
    header[ld.T_R2] = r2 / a_cut
    table = np.concatenate((header, g_nodes, d_nodes))
    table.setflags(write=False)
    return table
