"""Particle state as struct-of-arrays (contiguous float64 arrays, one row per particle)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

MODES = ("3d", "slab", "2d")


@dataclass
class ParticleState:
    """Positions, velocities and properties of N spheres, SI units, C-contiguous arrays.

    Rows are in *storage order*, which the DEM may permute at a neighbour-list rebuild
    (cell sorting for memory locality); ``pid`` carries each particle's permanent id.

    Attributes
    ----------
    x, v, w : (N, 3) float64
        Position [m], velocity [m/s], angular velocity [rad/s].
    f, t : (N, 3) float64
        Total force [N] and torque [N m] of the last force evaluation (incl. gravity, f_ext).
    radius, mass, inertia : (N,) float64
        Radius [m], mass [kg], moment of inertia [kg m^2] (solid sphere 2/5 m R^2).
    mat : (N,) int64
        Material index into the contact model's material table.
    pid : (N,) int64
        Permanent particle id (0..N-1 at creation).
    """

    x: np.ndarray
    v: np.ndarray
    w: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    mat: np.ndarray
    pid: np.ndarray
    f: np.ndarray = field(default=None)
    t: np.ndarray = field(default=None)

    # checkpointed (cfddem.statedict): every array, since a re-sort permutes them all
    STATE = ("x", "v", "w", "f", "t", "radius", "mass", "inertia", "mat", "pid")

    @classmethod
    def spheres(cls, x, radius, density, v=None, w=None, mat=None) -> ParticleState:
        """Solid spheres at positions ``x`` (N, 3) with radius and density (scalars or (N,))."""
        x = np.ascontiguousarray(x, dtype=np.float64).reshape(-1, 3).copy()
        n = x.shape[0]
        radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), (n,)).copy()
        density = np.broadcast_to(np.asarray(density, dtype=np.float64), (n,))
        if np.any(radius <= 0.0) or np.any(density <= 0.0):
            raise ValueError("particle radius and density must be > 0")
        mass = 4.0 / 3.0 * math.pi * radius ** 3 * density
        inertia = 0.4 * mass * radius ** 2

        def vec(a):
            if a is None:
                return np.zeros((n, 3))
            return np.broadcast_to(np.asarray(a, dtype=np.float64), (n, 3)).copy()

        mat = np.zeros(n, dtype=np.int64) if mat is None else \
            np.broadcast_to(np.asarray(mat, dtype=np.int64), (n,)).copy()
        return cls(x=x, v=vec(v), w=vec(w), radius=radius, mass=mass, inertia=inertia,
                   mat=mat, pid=np.arange(n, dtype=np.int64), f=np.zeros((n, 3)),
                   t=np.zeros((n, 3)))

    @property
    def n(self) -> int:
        return self.x.shape[0]

    def permute(self, perm: np.ndarray) -> None:
        """Reorder all per-particle rows: new row k holds old row ``perm[k]``."""
        for name in ("x", "v", "w", "f", "t", "radius", "mass", "inertia", "mat", "pid"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[perm]))

    def kinetic_energy(self) -> float:
        """Translational kinetic energy [J]."""
        return 0.5 * float(np.sum(self.mass * np.einsum("ij,ij->i", self.v, self.v)))

    def rotational_energy(self) -> float:
        """Rotational kinetic energy [J]."""
        return 0.5 * float(np.sum(self.inertia * np.einsum("ij,ij->i", self.w, self.w)))

    def momentum(self) -> np.ndarray:
        """Total linear momentum [kg m/s]."""
        return (self.mass[:, None] * self.v).sum(axis=0)

    def in_id_order(self, name: str) -> np.ndarray:
        """A per-particle array reordered by permanent id (row k = particle id k)."""
        out = np.empty_like(getattr(self, name))
        out[self.pid] = getattr(self, name)
        return out
