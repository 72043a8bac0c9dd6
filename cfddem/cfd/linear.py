"""Sparse systems on a fixed 5-point pattern, and the linear solvers.

:class:`StencilMatrix` turns the ``(n, 5)`` rows written by the assembly into a CSR matrix
whose pattern is built once (only ``data`` is refilled). :class:`PressureSolver` solves the
pressure correction by scipy's sparse LU (small grids) or pyamg smoothed-aggregation
preconditioned CG, reusing the AMG hierarchy while the matrix changes little.
:func:`solve_momentum` solves a momentum system by LU or Jacobi-preconditioned BiCGStab.
"""

from __future__ import annotations

import numpy as np
import pyamg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .momentum import stencil_columns


class StencilMatrix:
    """CSR matrix with the fixed pattern of :func:`~cfddem.cfd.momentum.stencil_columns`."""

    def __init__(self, n1: int, n2: int, wrap1: int = 0, wrap2: bool = False,
                 tie_last: bool = False):
        cols, valid = stencil_columns(n1, n2, wrap1, wrap2, tie_last)
        n = n1 * n2
        rows = np.repeat(np.arange(n), 5).reshape(n, 5)
        self.slot = np.flatnonzero(valid.ravel())
        order = np.arange(1, self.slot.size + 1, dtype=np.float64)
        a = sp.coo_matrix((order, (rows.ravel()[self.slot], cols.ravel()[self.slot])),
                          shape=(n, n)).tocsr()
        if a.nnz != self.slot.size:
            raise ValueError("stencil has repeated columns (grid too small for periodicity)")
        self.take = self.slot[a.data.astype(np.int64) - 1]
        self.matrix = a
        self.n = n

    def fill(self, vals: np.ndarray) -> sp.csr_matrix:
        """Matrix with the rows ``vals`` (``(n, 5)``: ``[P, W, E, S, N]``)."""
        self.matrix.data = vals.ravel()[self.take]
        return self.matrix


def solve_momentum(a: sp.csr_matrix, residual: np.ndarray, x0: np.ndarray, method: str,
                   rtol: float) -> np.ndarray:
    """Solve a momentum system ``a x = b`` given ``residual = b - a x0``.

    ``"direct"``: splu. ``"bicgstab"``: Jacobi-preconditioned BiCGStab on the correction
    ``a dx = residual`` to ``rtol`` relative to the current residual (an inexact inner solve
    that still lets the outer SIMPLE residual fall to any level); if BiCGStab breaks down or
    stalls, the correction is computed by splu instead.
    """
    if not np.any(residual):
        return x0.copy()
    if method == "bicgstab":
        inv_diag = 1.0 / a.diagonal()
        m = spla.LinearOperator(a.shape, matvec=lambda x: inv_diag * x, dtype=np.float64)
        dx, info = spla.bicgstab(a, residual, rtol=rtol, atol=0.0, M=m, maxiter=1000)
        if info == 0:
            return x0 + dx
    return x0 + spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(residual)


class PressureSolver:
    """Pressure-correction solver (symmetric positive definite matrix).

    Parameters
    ----------
    method : str
        ``"direct"`` or ``"amg"``.
    rtol : float
        Relative residual tolerance of AMG-CG.
    rebuild_every, rebuild_tol : int, float
        Hierarchy reuse policy, see :class:`~cfddem.cfd.options.SolverOptions`.
    """

    def __init__(self, method: str, rtol: float, rebuild_every: int, rebuild_tol: float):
        self.method = method
        self.rtol = rtol
        self.rebuild_every = rebuild_every
        self.rebuild_tol = rebuild_tol
        self._ml = None
        self._diag = None
        self._uses = 0
        self.n_builds = 0
        self.last_iterations = 0

    def _hierarchy(self, a: sp.csr_matrix):
        diag = a.diagonal()
        stale = (self._ml is None or self._uses >= self.rebuild_every
                 or np.max(np.abs(diag - self._diag) / self._diag) > self.rebuild_tol)
        if stale:
            self._ml = _sa_hierarchy(a.copy())
            self._diag = diag.copy()
            self._uses = 0
            self.n_builds += 1
        self._uses += 1
        return self._ml

    def solve(self, a: sp.csr_matrix, b: np.ndarray, atol: float = 0.0) -> np.ndarray:
        """Solve ``a x = b`` to ``max(rtol |b|, atol)`` (AMG) or exactly (direct)."""
        if self.method == "direct":
            self.last_iterations = 1
            return spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b)
        ml = self._hierarchy(a)
        count = [0]

        def cb(_):
            count[0] += 1

        x, info = spla.cg(a, b, rtol=self.rtol, atol=atol, M=ml.aspreconditioner(cycle="V"),
                          maxiter=500, callback=cb)
        self.last_iterations = count[0]
        if info != 0:
            # the reused hierarchy may no longer fit: rebuild once and retry
            self._ml = None
            ml = self._hierarchy(a)
            x, info = spla.cg(a, b, x0=x, rtol=self.rtol, atol=atol,
                              M=ml.aspreconditioner(cycle="V"), maxiter=500)
            if info != 0:
                from .solver import DivergenceError

                raise DivergenceError(f"AMG-CG pressure solve did not converge (info={info})")
        return x

    def state_dict(self) -> dict:
        """The reuse state of the AMG hierarchy (the matrix it was built from, its diagonal,
        the uses since), for an exact restart: :meth:`load_state_dict` rebuilds the same
        hierarchy from the same matrix (smoothed aggregation is deterministic)."""
        if self._ml is None:
            return {"n_builds": self.n_builds}
        a = self._ml.levels[0].A.tocsr()
        return {"n_builds": self.n_builds, "uses": self._uses, "diag": self._diag.copy(),
                "a_data": a.data.copy(), "a_indices": a.indices.copy(),
                "a_indptr": a.indptr.copy(), "a_shape": np.array(a.shape)}

    def load_state_dict(self, d: dict) -> None:
        self.n_builds = int(d["n_builds"])
        if "a_data" not in d:
            self._ml, self._diag, self._uses = None, None, 0
            return
        a = sp.csr_matrix((d["a_data"], d["a_indices"], d["a_indptr"]),
                          shape=tuple(int(x) for x in d["a_shape"]))
        self._ml = _sa_hierarchy(a)
        self._diag = np.array(d["diag"])
        self._uses = int(d["uses"])


def _sa_hierarchy(a: sp.csr_matrix):
    """The smoothed-aggregation hierarchy of the pressure matrix ``a`` (a copy it may keep)."""
    return pyamg.smoothed_aggregation_solver(a, symmetry="symmetric", max_coarse=500)
