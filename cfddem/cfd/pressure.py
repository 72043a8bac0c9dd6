"""Continuity and the pressure-correction equation (vectorised numpy on the staggered grid).

Discrete continuity of model A on cell P (volumetric, m^3/s):

    sum_faces eps_f u_f A_f (outward) + V (eps^{n+1} - eps^n) / dt = 0.

With ``u_f = u_f* + d_f (p'_- - p'_+)`` the correction equation is
``a_P p'_P - sum a_nb p'_nb = -imbalance(u*)`` with ``a_nb = eps_f A_f d_f``; an outlet face
adds its coefficient to ``a_P`` only (p' = 0 on the boundary), fixed faces have ``d = 0``.

The numpy functions are the reference forms; the SIMPLE loop calls the numba loop kernels
(``*_kernel``, same arithmetic, no temporaries), which the tests check against them.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .grid import Grid


def face_eps(eps: np.ndarray, periodic_x: bool) -> tuple[np.ndarray, np.ndarray]:
    """Void fraction on the x faces ``(nx+1, ny)`` and y faces ``(nx, ny+1)``.

    Arithmetic mean of the two cells; the adjacent cell's value on a boundary face.
    """
    nx, ny = eps.shape
    eu = np.empty((nx + 1, ny))
    eu[1:-1] = 0.5 * (eps[:-1] + eps[1:])
    if periodic_x:
        eu[0] = eu[-1] = 0.5 * (eps[-1] + eps[0])
    else:
        eu[0], eu[-1] = eps[0], eps[-1]
    ev = np.empty((nx, ny + 1))
    ev[:, 1:-1] = 0.5 * (eps[:, :-1] + eps[:, 1:])
    ev[:, 0], ev[:, -1] = eps[:, 0], eps[:, -1]
    return eu, ev


def imbalance(grid: Grid, u: np.ndarray, v: np.ndarray, eu: np.ndarray, ev: np.ndarray,
              deps_dt: np.ndarray) -> np.ndarray:
    """Net volumetric outflow of each cell plus ``V d(eps)/dt``, m^3/s, shape ``(nx, ny)``."""
    ay = grid.dy * grid.depth
    ax = grid.dx * grid.depth
    fx = eu * u * ay
    fy = ev * v * ax
    return (fx[1:] - fx[:-1]) + (fy[:, 1:] - fy[:, :-1]) + grid.cell_volume * deps_dt


def correction_rows(grid: Grid, du: np.ndarray, dv: np.ndarray, eu: np.ndarray,
                    ev: np.ndarray, pin: bool) -> np.ndarray:
    """Rows ``[P, W, E, S, N]`` (``(nx*ny, 5)``, m^4 s/kg) of the pressure-correction matrix.

    ``pin`` (closed domain, no outlet) doubles the diagonal of cell (0, 0): for a compatible
    right-hand side this leaves the solution exact and fixes p'(0, 0) = 0.
    """
    ay = grid.dy * grid.depth
    ax = grid.dx * grid.depth
    cx = eu * du * ay
    cy = ev * dv * ax
    cw, ce = cx[:-1], cx[1:]
    cs, cn = cy[:, :-1], cy[:, 1:]
    vals = np.empty((grid.n_cells, 5))
    vals[:, 0] = (cw + ce + cs + cn).ravel()
    vals[:, 1] = -cw.ravel()
    vals[:, 2] = -ce.ravel()
    vals[:, 3] = -cs.ravel()
    vals[:, 4] = -cn.ravel()
    if pin:
        vals[0, 0] *= 2.0
    return vals


def correct_velocities(u: np.ndarray, v: np.ndarray, du: np.ndarray, dv: np.ndarray,
                       pc: np.ndarray, periodic_x: bool) -> None:
    """Apply ``u_f += d_f (p'_- - p'_+)`` in place (p' = 0 beyond an outlet face)."""
    u[1:-1] += du[1:-1] * (pc[:-1] - pc[1:])
    west = pc[-1] if periodic_x else 0.0
    east = pc[0] if periodic_x else 0.0
    u[0] += du[0] * (west - pc[0])
    u[-1] += du[-1] * (pc[-1] - east)
    v[:, 1:-1] += dv[:, 1:-1] * (pc[:, :-1] - pc[:, 1:])
    v[:, 0] += dv[:, 0] * (0.0 - pc[:, 0])
    v[:, -1] += dv[:, -1] * (pc[:, -1] - 0.0)


@njit(cache=True)
def imbalance_kernel(u, v, eu, ev, deps_dt, ax, ay, vol, out):
    """:func:`imbalance` into ``out`` (``(nx, ny)``); returns ``sum |out|``, m^3/s.

    ``ay = dy * depth``, ``ax = dx * depth`` are the areas of the x and y faces.
    """
    nx, ny = out.shape
    total = 0.0
    for i in range(nx):
        for j in range(ny):
            m = (eu[i + 1, j] * u[i + 1, j] - eu[i, j] * u[i, j]) * ay
            m += (ev[i, j + 1] * v[i, j + 1] - ev[i, j] * v[i, j]) * ax
            m += vol * deps_dt[i, j]
            out[i, j] = m
            total += abs(m)
    return total


@njit(cache=True)
def face_coefficients_kernel(du, dv, eu, ev, ax, ay, cx, cy):
    """Face coefficients ``eps_f A_f d_f`` of the correction matrix (``cx = eu du ay``, ...)."""
    for i in range(du.shape[0]):
        for j in range(du.shape[1]):
            cx[i, j] = eu[i, j] * du[i, j] * ay
    for i in range(dv.shape[0]):
        for j in range(dv.shape[1]):
            cy[i, j] = ev[i, j] * dv[i, j] * ax


@njit(cache=True)
def max_relative_change(a, a0):
    """``max |a - a0| / a0`` over the entries with ``a0 > 0`` (inf where ``a0 = 0 < |a|``)."""
    af = a.ravel()
    bf = a0.ravel()
    worst = 0.0
    for k in range(af.size):
        d = abs(af[k] - bf[k])
        if bf[k] > 0.0:
            d /= bf[k]
        elif d > 0.0:
            return np.inf
        if d > worst:
            worst = d
    return worst


@njit(cache=True)
def correction_matrix_kernel(cx, cy, pin, pos, data):
    """The rows of :func:`correction_rows` written straight into the CSR values ``data``.

    ``pos[r, s]`` is the index in ``data`` of slot ``s`` (``[P, W, E, S, N]``) of row ``r``, or
    -1 where the slot is outside the pattern (its coefficient then only enters ``a_P``).
    """
    nx, ny = cy.shape[0], cx.shape[1]
    for i in range(nx):
        for j in range(ny):
            r = i * ny + j
            cw = cx[i, j]
            ce = cx[i + 1, j]
            cs = cy[i, j]
            cn = cy[i, j + 1]
            diag = cw + ce + cs + cn
            if pin and r == 0:
                diag *= 2.0
            data[pos[r, 0]] = diag
            if pos[r, 1] >= 0:
                data[pos[r, 1]] = -cw
            if pos[r, 2] >= 0:
                data[pos[r, 2]] = -ce
            if pos[r, 3] >= 0:
                data[pos[r, 3]] = -cs
            if pos[r, 4] >= 0:
                data[pos[r, 4]] = -cn


@njit(cache=True)
def correct_velocities_kernel(u, v, cx, cy, eu, ev, ax, ay, pc, periodic_x):
    """:func:`correct_velocities` in one pass with ``d = c / (eps_f A_f)`` from the matrix.

    ``cx, cy`` are the face coefficients the correction matrix was built with; taking d back
    from them makes the corrected fluxes satisfy that matrix's continuity exactly even when
    eps_f has changed since (``pc`` ``(nx, ny)``).
    """
    nx, ny = pc.shape
    for i in range(nx + 1):
        for j in range(ny):
            if cx[i, j] == 0.0:
                continue
            if i == 0:
                lo = pc[nx - 1, j] if periodic_x else 0.0
            else:
                lo = pc[i - 1, j]
            if i == nx:
                hi = pc[0, j] if periodic_x else 0.0
            else:
                hi = pc[i, j]
            u[i, j] += cx[i, j] / (eu[i, j] * ay) * (lo - hi)
    for i in range(nx):
        for j in range(ny + 1):
            if cy[i, j] == 0.0:
                continue
            lo = pc[i, j - 1] if j > 0 else 0.0
            hi = pc[i, j] if j < ny else 0.0
            v[i, j] += cy[i, j] / (ev[i, j] * ax) * (lo - hi)
