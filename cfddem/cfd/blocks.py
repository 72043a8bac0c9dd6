"""Parameter blocks of the momentum-assembly kernels, in one leaf module (imports nothing of
the package).

The kernels of :mod:`cfddem.cfd.momentum` take their inputs grouped by meaning in these
named tuples instead of 20-30 positional arguments; numba passes a named tuple of arrays and
scalars as a plain struct (nopython mode), and each kernel unpacks the fields it needs once, at
its top: each read of an array field updates the array's reference count, and per-row reads
made the assembly 10x slower. Every block is in the kernel's frame ``(a, b)`` (``a`` the direction
of the assembled component ``q``; for ``v`` every array is transposed, see
:mod:`cfddem.cfd.momentum`). :class:`cfddem.cfd.solver.GasSolver` builds the per-solver blocks
(frame, tables, rows) once and the per-step ones (step terms, boundary values, scheme) once per time
step.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Frame(NamedTuple):
    """Control-volume sizes and the fluid, in the frame of one component."""

    da: float     # cell size along a [m]
    db: float     # cell size along b [m]
    depth: float  # depth of the 2D domain [m]
    rho: float    # gas density [kg/m^3]
    mu: float     # gas viscosity [Pa s]


class MomentumBC(NamedTuple):
    """Boundary codes and values of one component (codes of :mod:`cfddem.cfd.boundary`)."""

    bc: np.ndarray     # (4,) int64 codes [lo_a, hi_a, lo_b, hi_b]
    qn_lo: np.ndarray  # (nb,) fixed normal velocity on the lo-a side [m/s]
    qn_hi: np.ndarray  # (nb,) fixed normal velocity on the hi-a side [m/s]
    qt_lo: np.ndarray  # (na+1,) tangential velocity on the lo-b side [m/s]
    qt_hi: np.ndarray  # (na+1,) tangential velocity on the hi-b side [m/s]
    p_lo: float        # outlet pressure on the lo-a side [Pa]
    p_hi: float        # outlet pressure on the hi-a side [Pa]


class StepTerms(NamedTuple):
    """What stays fixed over one time step's outer iterations."""

    eps: np.ndarray      # (na, nb) void fraction at the new time [-]
    eps_old: np.ndarray  # (na, nb) void fraction of the transient term e_tr [-]
    q_old: np.ndarray    # (na+1, nb) velocity of the transient term q_tr [m/s]
    inv_dt: float        # 1 / dt (0 for a steady solve) [1/s]
    g_a: float           # gravity along a [m/s^2]
    beta: np.ndarray     # (na+1, nb) implicit drag coefficient [kg/(m^3 s)]
    src: np.ndarray      # (na+1, nb) explicit momentum source [N/m^3]


class SchemeChoice(NamedTuple):
    """Relaxation and discretisation choices of the momentum rows."""

    alpha: float   # under-relaxation of the velocity [-]
    scheme: int    # convection scheme id (cfddem.cfd.momentum.CONVECTION_IDS)
    simplec: bool  # SIMPLEC (True) or SIMPLE pressure-correction coefficient d


class MomentumTables(NamedTuple):
    """Per-step tables of :func:`cfddem.cfd.momentum.momentum_static` and the face-correction
    scratch of :func:`cfddem.cfd.momentum.momentum_rows` (rows ``r = i nb + j``)."""

    kind: np.ndarray   # (n,) int64 row kind ROW_*
    flags: np.ndarray  # (n,) int64 neighbour and boundary flags
    stat: np.ndarray   # (n, N_STATIC) fixed coefficients of each row
    ga: np.ndarray     # (na+1, nb) rho eps A on the a-faces [kg/(m s)]
    gb: np.ndarray     # (na, nb+1) half of rho eps A on the b-faces [kg/(m s)]
    ea: np.ndarray     # (na+1, nb) scratch: van Leer correction per a-face
    eb: np.ndarray     # (na+1, nb+1) scratch: van Leer correction per b-face


class MomentumRows(NamedTuple):
    """The assembled system of one component (outputs)."""

    vals: np.ndarray  # (n, 5) rows [a_P/alpha, -a_W, -a_E, -a_S, -a_N] [kg/s]
    rhs: np.ndarray   # (n,) right-hand side [N]
    d: np.ndarray     # (n,) pressure-correction coefficient [m^2 s/kg]
    ap0: np.ndarray   # (n,) unrelaxed diagonal (0 on fixed rows) [kg/s]
