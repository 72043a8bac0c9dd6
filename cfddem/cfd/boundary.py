"""Boundary conditions of the gas solver: one condition per side of the rectangle.

The four sides are ``west`` (x = 0), ``east`` (x = lx), ``south`` (y = 0) and ``north``
(y = ly). Each holds one of :class:`NoSlipWall`, :class:`FreeSlipWall`,
:class:`VelocityInlet`, :class:`PressureOutlet` or :class:`Periodic` (west and east together
only). The kernels see an integer code per side plus arrays of boundary values, built here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .grid import Grid

WALL, SLIP, INLET, OUTLET, PERIODIC = 0, 1, 2, 3, 4
SIDES = ("west", "east", "south", "north")


@dataclass(frozen=True)
class NoSlipWall:
    """Impermeable wall, no slip.

    Parameters
    ----------
    velocity : float
        Tangential wall velocity, m/s (along +y on west/east, +x on south/north), e.g. a lid.
    """

    velocity: float = 0.0
    code = WALL


@dataclass(frozen=True)
class FreeSlipWall:
    """Impermeable wall with zero shear stress (symmetry plane)."""

    code = SLIP


@dataclass(frozen=True)
class VelocityInlet:
    """Prescribed gas velocity entering the domain.

    Parameters
    ----------
    velocity : float, array or callable
        Inflow gas (interstitial) speed normal to the side, m/s, positive INTO the domain.
        A float (uniform), an array with one value per boundary face (``ny`` on west/east,
        ``nx`` on south/north), or a callable ``f(t, s) -> array`` of time ``t`` (s) and the
        face-centre coordinate ``s`` along the side (m). The volumetric inflow through a face
        is ``eps_face * velocity * area`` (superficial velocity = ``eps_face * velocity``).
    ramp_time : float
        If > 0 the inflow is multiplied by ``min(1, t / ramp_time)``, s.
    tangential : float
        Tangential gas velocity on the inlet, m/s.
    """

    velocity: float | np.ndarray | Callable = 0.0
    ramp_time: float = 0.0
    tangential: float = 0.0
    code = INLET

    def speed(self, t: float, s: np.ndarray) -> np.ndarray:
        """Inflow speed at the face centres ``s`` at time ``t``, m/s."""
        if callable(self.velocity):
            val = np.asarray(self.velocity(t, s), dtype=np.float64)
        else:
            val = np.asarray(self.velocity, dtype=np.float64)
        val = np.broadcast_to(val, s.shape).astype(np.float64)
        if self.ramp_time > 0.0:
            val = val * min(1.0, t / self.ramp_time)
        return val


@dataclass(frozen=True)
class PressureOutlet:
    """Prescribed static pressure on the side; velocities have zero normal gradient.

    Parameters
    ----------
    pressure : float
        Pressure on the boundary, Pa.
    """

    pressure: float = 0.0
    code = OUTLET


@dataclass(frozen=True)
class Periodic:
    """Periodic pair: must be given on both west and east."""

    code = PERIODIC


@dataclass(frozen=True)
class Boundaries:
    """The four side conditions; see the module docstring."""

    west: object
    east: object
    south: object
    north: object

    def __post_init__(self):
        for name in SIDES:
            bc = getattr(self, name)
            if not hasattr(bc, "code"):
                raise TypeError(f"Boundaries.{name}: {bc!r} is not a boundary condition")
        if (self.west.code == PERIODIC) != (self.east.code == PERIODIC):
            raise ValueError("Boundaries: Periodic must be set on both west and east")
        if PERIODIC in (self.south.code, self.north.code):
            raise ValueError("Boundaries: only x (west/east) may be periodic")

    @property
    def periodic_x(self) -> bool:
        return self.west.code == PERIODIC

    @property
    def codes(self) -> np.ndarray:
        """Integer codes ``[west, east, south, north]``."""
        return np.array([getattr(self, s).code for s in SIDES], dtype=np.int64)

    @property
    def has_outlet(self) -> bool:
        return OUTLET in self.codes

    def normal_values(self, grid: Grid, t: float) -> dict[str, np.ndarray]:
        """Normal velocity component on each side's boundary faces at time ``t``, m/s.

        Signed as the component (u on west/east, v on south/north), so an inlet on the
        east or north side gives negative values. Zero for walls, unused for outlets.
        """
        out = {}
        for side in SIDES:
            bc = getattr(self, side)
            s = grid.yc if side in ("west", "east") else grid.xc
            val = np.zeros(s.shape)
            if bc.code == INLET:
                sign = 1.0 if side in ("west", "south") else -1.0
                val = sign * bc.speed(t, s)
            out[side] = np.ascontiguousarray(val)
        return out

    def tangential_values(self, grid: Grid) -> dict[str, np.ndarray]:
        """Tangential velocity at the side's tangential-velocity nodes, m/s.

        West/east: v at ``y = j dy``, shape ``(ny + 1,)``; south/north: u at ``x = i dx``,
        shape ``(nx + 1,)``.
        """
        out = {}
        for side in SIDES:
            bc = getattr(self, side)
            n = grid.ny + 1 if side in ("west", "east") else grid.nx + 1
            val = 0.0
            if bc.code == WALL:
                val = bc.velocity
            elif bc.code == INLET:
                val = bc.tangential
            out[side] = np.full(n, float(val))
        return out

    def outlet_pressures(self, grid: Grid) -> np.ndarray:
        """Outlet pressure per side ``[west, east, south, north]``, Pa (0 where no outlet)."""
        return np.array([getattr(self, s).pressure if getattr(self, s).code == OUTLET else 0.0
                         for s in SIDES])

    def velocity_scale(self, grid: Grid, t: float) -> float:
        """Largest boundary speed, m/s (used to normalise residuals)."""
        vals = list(self.normal_values(grid, t).values()) + list(
            self.tangential_values(grid).values())
        return float(max(np.max(np.abs(a)) for a in vals))
