"""Continuity and the pressure-correction equation (vectorised numpy on the staggered grid).

Discrete continuity of model A on cell P (volumetric, m^3/s):

    sum_faces eps_f u_f A_f (outward) + V (eps^{n+1} - eps^n) / dt = 0.

With ``u_f = u_f* + d_f (p'_- - p'_+)`` the correction equation is
``a_P p'_P - sum a_nb p'_nb = -imbalance(u*)`` with ``a_nb = eps_f A_f d_f``; an outlet face
adds its coefficient to ``a_P`` only (p' = 0 on the boundary), fixed faces have ``d = 0``.
"""

from __future__ import annotations

import numpy as np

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
