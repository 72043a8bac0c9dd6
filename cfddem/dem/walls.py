"""Planar walls: unit normal pointing into the domain and offset, signed distance x.n - d."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Walls:
    """A set of fixed planar walls.

    Attributes
    ----------
    normal : (W, 3) float64
        Unit normals pointing into the particle domain.
    offset : (W,) float64
        Plane offsets [m]: a point p lies on wall k when ``p . normal[k] = offset[k]``.
    """

    normal: np.ndarray
    offset: np.ndarray

    @classmethod
    def none(cls) -> Walls:
        return cls(np.zeros((0, 3)), np.zeros(0))

    @classmethod
    def box(cls, lo, hi, axes=(0, 1, 2)) -> Walls:
        """Two walls per listed axis, enclosing [lo, hi] (lo, hi: length-3 sequences, m)."""
        normals, offsets = [], []
        for a in axes:
            n = np.zeros(3)
            n[a] = 1.0
            normals += [n, -n]
            offsets += [float(lo[a]), -float(hi[a])]
        return cls(np.array(normals).reshape(-1, 3), np.array(offsets))

    @property
    def count(self) -> int:
        return self.offset.shape[0]

    def signed_distance(self, x: np.ndarray) -> np.ndarray:
        """(N, W) distance of each point from each wall, positive inside the domain [m]."""
        return x @ self.normal.T - self.offset
