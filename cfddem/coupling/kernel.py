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

Work per particle: :func:`locate` lists each particle's distinct cells once, with the number of
its sub-points in each, and every spread or gather runs over those (1-4 cells for a particle
smaller than a cell, whatever ``M``), several quantities in one pass. A face quantity goes
through the cells: spreading puts the amounts into the cells and :func:`cells_to_faces` gives
each face half of each of its two cells; gathering averages each cell's two faces
(:func:`faces_to_cells`) and gathers that. Both are the half-sub-point rule above, rearranged.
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
def locate(pos, ax, ay, r_k, offsets, dx, dy, nx, ny, periodic_x, cell, hits, count):
    """The cells of every particle's sub-points, each listed once: particle p's first
    ``count[p]`` entries of ``cell`` (N, M) are flat cell indices ``i * ny + j`` and ``hits``
    (N, M) how many of its M sub-points fall in each. ``pos`` is (N, 3); ``ax, ay`` are the DEM
    axes that map onto the grid's x and y."""
    lx = nx * dx
    ly = ny * dy
    n = pos.shape[0]
    m = offsets.shape[0]
    for p in range(n):
        cnt = 0
        for k in range(m):
            x = _fold(pos[p, ax] + r_k[p] * offsets[k, 0], lx, periodic_x)
            y = _fold(pos[p, ay] + r_k[p] * offsets[k, 1], ly, False)
            c = _cell(x, dx, nx) * ny + _cell(y, dy, ny)
            s = 0
            while s < cnt and cell[p, s] != c:
                s += 1
            if s == cnt:
                cell[p, cnt] = c
                hits[p, cnt] = 0
                cnt += 1
            hits[p, s] += 1
        count[p] = cnt


@njit(cache=True)
def spread(cell, hits, count, m, amounts, out):
    """``out[q, c] += amounts[p, q] * hits / m`` over the listed cells c of every particle p:
    each sub-point carries ``1/m`` of the particle's amounts (``out`` is (Q, cells))."""
    n, nq = amounts.shape
    w = 1.0 / m
    for p in range(n):
        for s in range(count[p]):
            c = cell[p, s]
            a = hits[p, s] * w
            for q in range(nq):
                out[q, c] += amounts[p, q] * a


@njit(cache=True)
def gather(cell, hits, count, m, fields, out):
    """``out[q, p]`` = mean of ``fields[q]`` (Q, cells) over particle p's sub-points (the
    transpose of ``spread``)."""
    nq, n = out.shape
    w = 1.0 / m
    for p in range(n):
        for q in range(nq):
            out[q, p] = 0.0
        for s in range(count[p]):
            c = cell[p, s]
            a = hits[p, s] * w
            for q in range(nq):
                out[q, p] += fields[q, c] * a

def faces_to_cells(loc: int, field: np.ndarray, periodic_x: bool) -> np.ndarray:
    """The mean of each cell's two faces of a face field (XFACE (nx+1, ny) or YFACE
    (nx, ny+1)); a CELL field is returned as it is."""
    if loc == CELL:
        return field
    if loc == XFACE:
        east = field[1:].copy()
        if periodic_x:
            east[-1] = field[0]
        return 0.5 * (field[:-1] + east)
    return 0.5 * (field[:, :-1] + field[:, 1:])


def cells_to_faces(loc: int, amount: np.ndarray, periodic_x: bool) -> np.ndarray:
    """A per-cell amount (nx, ny) given half to each of the cell's two faces of location
    ``loc`` (the transpose of :func:`faces_to_cells`); CELL returns the amount itself."""
    if loc == CELL:
        return amount
    half = 0.5 * amount
    nx, ny = amount.shape
    if loc == XFACE:
        out = np.zeros((nx + 1, ny))
        out[:-1] += half
        if periodic_x:
            out[1:-1] += half[:-1]
            out[0] += half[-1]
        else:
            out[1:] += half
        return out
    out = np.zeros((nx, ny + 1))
    out[:, :-1] += half
    out[:, 1:] += half
    return out
