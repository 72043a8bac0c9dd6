"""Uniform staggered grid on a rectangle (2D, or pseudo-3D with one cell through the depth)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Grid:
    """Uniform staggered grid of ``nx x ny`` pressure cells on ``[0, lx] x [0, ly]``.

    Pressure and void fraction live at cell centres, shape ``(nx, ny)``; the x velocity
    ``u`` on the x faces, shape ``(nx + 1, ny)`` (face ``i`` is the west face of cell ``i``,
    at ``x = i dx``); the y velocity ``v`` on the y faces, shape ``(nx, ny + 1)``.
    Arrays are indexed ``[i, j]`` with ``i`` along x and ``j`` along y.

    Parameters
    ----------
    nx, ny : int
        Number of cells along x and y.
    lx, ly : float
        Domain size, m.
    depth : float
        Extent in z, m (one cell through the depth); cell volume ``dx dy depth``.
    """

    nx: int
    ny: int
    lx: float
    ly: float
    depth: float = 1.0

    def __post_init__(self):
        if self.nx < 3 or self.ny < 3:
            raise ValueError(f"Grid needs nx, ny >= 3 (got nx={self.nx}, ny={self.ny})")
        if not (self.lx > 0 and self.ly > 0 and self.depth > 0):
            raise ValueError("Grid lx, ly and depth must be positive (m)")

    @property
    def dx(self) -> float:
        """Cell width, m."""
        return self.lx / self.nx

    @property
    def dy(self) -> float:
        """Cell height, m."""
        return self.ly / self.ny

    @property
    def cell_volume(self) -> float:
        """``dx dy depth``, m^3."""
        return self.dx * self.dy * self.depth

    @property
    def n_cells(self) -> int:
        return self.nx * self.ny

    @property
    def xc(self) -> np.ndarray:
        """Cell-centre x coordinates, shape ``(nx,)``, m."""
        return (np.arange(self.nx) + 0.5) * self.dx

    @property
    def yc(self) -> np.ndarray:
        """Cell-centre y coordinates, shape ``(ny,)``, m."""
        return (np.arange(self.ny) + 0.5) * self.dy

    @property
    def xf(self) -> np.ndarray:
        """x-face coordinates, shape ``(nx + 1,)``, m."""
        return np.arange(self.nx + 1) * self.dx

    @property
    def yf(self) -> np.ndarray:
        """y-face coordinates, shape ``(ny + 1,)``, m."""
        return np.arange(self.ny + 1) * self.dy
