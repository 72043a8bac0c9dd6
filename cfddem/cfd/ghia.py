"""Lid-driven cavity reference data and centre-line sampling.

Reference: U. Ghia, K. N. Ghia, C. T. Shin, "High-Re solutions for incompressible flow using
the Navier-Stokes equations and a multigrid method", J. Comput. Phys. 48 (1982) 387-411,
Table I (u/U_lid along the vertical centre line x = 0.5) and Table II (v/U_lid along the
horizontal centre line y = 0.5), typed in verbatim for Re = 100 and 400. The printed
Re = 400 value v(x = 0.9063) = -0.23827 breaks the monotone trend of its neighbours and is
widely regarded as a misprint; it is kept here and reported separately by the validation.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

GHIA_Y = np.array([1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                   0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000])
GHIA_X = np.array([1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
                   0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000])
GHIA_U = {
    100: np.array([1.00000, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641,
                   -0.20581, -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192,
                   -0.03717, 0.00000]),
    400: np.array([1.00000, 0.75837, 0.68439, 0.61756, 0.55892, 0.29093, 0.16256, 0.02135,
                   -0.11477, -0.17119, -0.32726, -0.24299, -0.14612, -0.10338, -0.09266,
                   -0.08186, 0.00000]),
}
GHIA_V = {
    100: np.array([0.00000, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445,
                   -0.24533, 0.05454, 0.17527, 0.17507, 0.16077, 0.12317, 0.10890, 0.10091,
                   0.09233, 0.00000]),
    400: np.array([0.00000, -0.12146, -0.15663, -0.19254, -0.22847, -0.23827, -0.44993,
                   -0.38598, 0.05186, 0.30174, 0.30203, 0.28124, 0.22965, 0.20920, 0.19713,
                   0.18360, 0.00000]),
}
SUSPECT_POINTS = {400: {"v": [5]}}   # index into GHIA_X of the suspected misprint


def centreline_profiles(u: np.ndarray, v: np.ndarray, lid: float = 1.0,
                        y: np.ndarray = GHIA_Y, x: np.ndarray = GHIA_X
                        ) -> tuple[np.ndarray, np.ndarray]:
    """u/U on x = 0.5 at ``y`` and v/U on y = 0.5 at ``x`` (unit square, even n; default:
    Ghia's points).

    The staggered nodes on the centre lines (u faces at x = 0.5, v faces at y = 0.5) plus
    the wall values are interpolated with a cubic spline.
    """
    nx1, ny = u.shape
    nx = nx1 - 1
    if nx % 2 or ny % 2:
        raise ValueError("centreline_profiles needs an even number of cells")
    yc = (np.arange(ny) + 0.5) / ny
    xc = (np.arange(nx) + 0.5) / nx
    uline = np.concatenate([[0.0], u[nx // 2, :], [lid]]) / lid
    vline = np.concatenate([[0.0], v[:, ny // 2], [0.0]]) / lid
    ys = np.concatenate([[0.0], yc, [1.0]])
    xs = np.concatenate([[0.0], xc, [1.0]])
    return CubicSpline(ys, uline)(y), CubicSpline(xs, vline)(x)
