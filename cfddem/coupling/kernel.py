"""The particle-to-grid kernel shared by the void fraction, the interpolation and the momentum
exchange (one kernel, so that spreading and gathering are exact transposes of each other).

A particle is represented by ``M`` equal-volume sub-points (a "divided" sphere): radial shells
of equal volume times quasi-uniform (Fibonacci) directions, scaled by the kernel radius
``r_k = max(R, width / 2)``. ``width = 0`` and the particle's own radius give the divided
sphere-cell overlap; a larger ``width`` is kernel smoothing of that diameter (the particle's
volume spread uniformly over a sphere of diameter ``width``); ``M = 1`` with a zero offset is the
particle-centroid method. Each sub-point carries ``1/M`` of whatever is spread and samples the
control volume it falls in; sub-points outside the domain are mirrored back in (walls) or wrapped
(periodic x), so the weights of a particle always sum to one: spreading conserves exactly.

Staggered locations (``cfddem.cfd.grid.Grid`` layout, arrays indexed ``[i, j]``):
``CELL`` (nx, ny), ``XFACE`` (nx + 1, ny), ``YFACE`` (nx, ny + 1). A sub-point in cell (i, j)
belongs to that cell, and half of it to each of the cell's two x faces (i, i + 1; row j) and to
each of its two y faces (j, j + 1; column i). The solid volume spread to a face is then exactly
the arithmetic mean of its two cells' solid volumes, which is the face void fraction of the gas
solver (``cfddem.cfd.pressure.face_eps``): the gas term ``-eps_f grad p`` and the particles'
``-V_p grad p`` split ``-grad p`` of every face control volume without remainder (mixture momentum
is conserved by the discretisation). A boundary face (non-periodic) holds half a cell's share in
its half control volume (see ``Coupler.face_volume``). With periodic x, x-face ``nx`` is face 0
and is never used.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

CELL, XFACE, YFACE = 0, 1, 2


def sphere_subpoints(n_shells: int, n_directions: int) -> np.ndarray:
    """Offsets (M, 3) of ``M = n_shells * n_directions`` equal-volume sub-points of the unit
    sphere; ``(1, 1)`` gives the centroid (a single point at the centre)."""
    if n_shells < 1 or n_directions < 1:
        raise ValueError("sphere_subpoints: n_shells and n_directions must be >= 1")
    if n_shells == 1 and n_directions == 1:
        return np.zeros((1, 3))
    # shell k holds the volume between radii ((k)/n)^(1/3) and ((k+1)/n)^(1/3); its sub-points
    # sit at the radius that halves the shell's volume
    radii = ((np.arange(n_shells) + 0.5) / n_shells) ** (1.0 / 3.0)
    k = np.arange(n_directions) + 0.5
    z = 1.0 - 2.0 * k / n_directions
    phi = math.pi * (1.0 + math.sqrt(5.0)) * k
    rho = np.sqrt(1.0 - z * z)
    dirs = np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)
    pts = []
    for s, r in enumerate(radii):
        # rotate each shell's directions by a golden-angle turn so shells do not line up
        a = 2.399963229728653 * s
        c, sn = math.cos(a), math.sin(a)
        rot = np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]])
        pts.append(r * dirs @ rot.T)
    return np.ascontiguousarray(np.concatenate(pts))


@njit(cache=True)
def _fold(s, length, periodic):
    """Map a coordinate into [0, length]: wrap if periodic, else mirror at the walls."""
    if periodic:
        s = s - length * math.floor(s / length)
    else:
        if s < 0.0:
            s = -s
        if s > length:
            s = 2.0 * length - s
        s = max(s, 0.0)
    return s


@njit(cache=True)
def _cell(s, h, n):
    """Cell index along one axis for coordinate s (already folded into the domain)."""
    i = int(s / h)
    return min(max(i, 0), n - 1)


@njit(cache=True)
def locate(pos, ax, ay, r_k, offsets, dx, dy, nx, ny, periodic_x, ic, jc, iu, ju, iv, jv):
    """Fill the control-volume indices of every sub-point: ``ic, jc`` (N, M) of its cell,
    ``iu, ju`` (N, 2M) of its two x faces and ``iv, jv`` (N, 2M) of its two y faces (entries
    2k and 2k + 1 of sub-point k). ``pos`` is (N, 3); ``ax, ay`` are the DEM axes that map onto
    the grid's x and y."""
    lx = nx * dx
    ly = ny * dy
    n = pos.shape[0]
    m = offsets.shape[0]
    for p in range(n):
        for k in range(m):
            x = _fold(pos[p, ax] + r_k[p] * offsets[k, 0], lx, periodic_x)
            y = _fold(pos[p, ay] + r_k[p] * offsets[k, 1], ly, False)
            i = _cell(x, dx, nx)
            j = _cell(y, dy, ny)
            ic[p, k] = i
            jc[p, k] = j
            iu[p, 2 * k] = i
            iu[p, 2 * k + 1] = 0 if (periodic_x and i + 1 == nx) else i + 1
            ju[p, 2 * k] = j
            ju[p, 2 * k + 1] = j
            iv[p, 2 * k] = i
            iv[p, 2 * k + 1] = i
            jv[p, 2 * k] = j
            jv[p, 2 * k + 1] = j + 1


@njit(cache=True)
def spread(idx_i, idx_j, amount, out):
    """out[i, j] += amount[p] / m over the m index entries (i, j) of every particle p (its
    sub-points, or on faces its sub-points' halves)."""
    n, m = idx_i.shape
    w = 1.0 / m
    for p in range(n):
        a = amount[p] * w
        for k in range(m):
            out[idx_i[p, k], idx_j[p, k]] += a


@njit(cache=True)
def spread2(idx_i, idx_j, a, b, out_a, out_b):
    """``spread`` of two per-particle quantities onto the same locations in one pass."""
    n, m = idx_i.shape
    w = 1.0 / m
    for p in range(n):
        wa = a[p] * w
        wb = b[p] * w
        for k in range(m):
            out_a[idx_i[p, k], idx_j[p, k]] += wa
            out_b[idx_i[p, k], idx_j[p, k]] += wb


@njit(cache=True)
def gather(idx_i, idx_j, field, out):
    """out[p] = mean of field over particle p's index entries (the transpose of ``spread``)."""
    n, m = idx_i.shape
    w = 1.0 / m
    for p in range(n):
        s = 0.0
        for k in range(m):
            s += field[idx_i[p, k], idx_j[p, k]]
        out[p] = s * w
