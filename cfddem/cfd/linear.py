"""Sparse systems on a fixed 5-point pattern, and the linear solvers.

:class:`StencilMatrix` turns the ``(n, 5)`` rows written by the assembly into a CSR matrix
whose pattern is built once (only ``data`` is refilled); its ``cols`` / ``pos`` tables let the
numba kernels below work on the rows directly or write the CSR values in place.
:class:`PressureSolver` solves the pressure correction by scipy's sparse LU or pyamg
smoothed-aggregation AMG, keeping the factorisation / hierarchy of a matrix for as long as
the caller keeps that matrix (:meth:`PressureSolver.solve` with ``same_matrix=True``).
Momentum systems: :func:`sgs_solve` (symmetric Gauss-Seidel sweeps on the stencil rows, for
the diagonally dominant upwind matrix) or :func:`solve_momentum` (LU or Jacobi-preconditioned
BiCGStab on the CSR matrix).
"""

from __future__ import annotations

import numpy as np
import pyamg
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit

from ..errors import DivergenceError
from ..statedict import declared_state, load_declared_state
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
        # column of each slot (-1: not in the pattern) and its index in ``matrix.data``
        self.cols = np.where(valid, cols, -1).astype(np.int64)
        pos = np.full(n * 5, -1, dtype=np.int64)
        pos[self.take] = np.arange(self.take.size)
        self.pos = pos.reshape(n, 5)
        # plain 5-point pattern (no wrap, no twin row): neighbours at r -+ n2, r -+ 1
        self.n2 = n2
        self.structured = not (wrap1 or wrap2 or tie_last)

    def fill(self, vals: np.ndarray) -> sp.csr_matrix:
        """Matrix with the rows ``vals`` (``(n, 5)``: ``[P, W, E, S, N]``)."""
        self.matrix.data = vals.ravel()[self.take]
        return self.matrix


@njit(cache=True)
def stencil_residual(vals, cols, x, rhs, res):
    """``res = rhs - A x`` for the 5-point rows ``vals`` / ``cols`` (``cols < 0``: no entry);
    returns ``sum |res|``."""
    total = 0.0
    for r in range(x.size):
        s = rhs[r] - vals[r, 0] * x[r]
        for m in range(1, 5):
            c = cols[r, m]
            if c >= 0:
                s -= vals[r, m] * x[c]
        res[r] = s
        total += abs(s)
    return total


@njit(cache=True)
def sgs_solve(vals, cols, x, rhs, r0, rtol, max_sweeps):
    """Symmetric Gauss-Seidel sweeps on ``A x = rhs`` in place; returns the sweeps done.

    ``r0`` is ``sum |rhs - A x|`` at entry. Each symmetric sweep is a forward then a backward
    pass; the forward pass sums the row residuals it meets (the residual of the current
    iterate, as OpenFOAM's smoothSolver checks every sweep) and the sweeps stop once that sum
    is below ``rtol * r0``. Converges for the diagonally dominant rows of the upwind momentum
    matrix (Varga, Matrix Iterative Analysis, thm 3.10); the caller checks the result.
    """
    n = x.size
    target = rtol * r0
    for k in range(max_sweeps):
        acc = 0.0
        for r in range(n):
            s = rhs[r]
            for m in range(1, 5):
                c = cols[r, m]
                if c >= 0:
                    s -= vals[r, m] * x[c]
            acc += abs(s - vals[r, 0] * x[r])
            x[r] = s / vals[r, 0]
        if acc <= target:
            return k + 1
        for r in range(n - 1, -1, -1):
            s = rhs[r]
            for m in range(1, 5):
                c = cols[r, m]
                if c >= 0:
                    s -= vals[r, m] * x[c]
            x[r] = s / vals[r, 0]
    return max_sweeps


@njit(cache=True)
def sgs_solve_grid(vals, n2, x, rhs, r0, rtol, max_sweeps):
    """:func:`sgs_solve` for the plain pattern (row ``r = i * n2 + j``, neighbours
    ``r -+ n2``, ``r -+ 1`` inside the grid): index arithmetic instead of a column table."""
    n = x.size
    n1 = n // n2
    inv = np.empty(n)
    for r in range(n):
        inv[r] = 1.0 / vals[r, 0]
    target = rtol * r0
    for k in range(max_sweeps):
        acc = 0.0
        for i in range(n1):
            for j in range(n2):
                r = i * n2 + j
                s = rhs[r]
                if i > 0:
                    s -= vals[r, 1] * x[r - n2]
                if i < n1 - 1:
                    s -= vals[r, 2] * x[r + n2]
                if j > 0:
                    s -= vals[r, 3] * x[r - 1]
                if j < n2 - 1:
                    s -= vals[r, 4] * x[r + 1]
                acc += abs(s - vals[r, 0] * x[r])
                x[r] = s * inv[r]
        if acc <= target:
            return k + 1
        for i in range(n1 - 1, -1, -1):
            for j in range(n2 - 1, -1, -1):
                r = i * n2 + j
                s = rhs[r]
                if i > 0:
                    s -= vals[r, 1] * x[r - n2]
                if i < n1 - 1:
                    s -= vals[r, 2] * x[r + n2]
                if j > 0:
                    s -= vals[r, 3] * x[r - 1]
                if j < n2 - 1:
                    s -= vals[r, 4] * x[r + 1]
                x[r] = s * inv[r]
    return max_sweeps


def momentum_sweeps(mat: "StencilMatrix", vals, x, rhs, r0, rtol, max_sweeps) -> int:
    """Symmetric Gauss-Seidel on the rows ``vals`` of ``mat``'s pattern (see :func:`sgs_solve`)."""
    if mat.structured:
        return sgs_solve_grid(vals, mat.n2, x, rhs, r0, rtol, max_sweeps)
    return sgs_solve(vals, mat.cols, x, rhs, r0, rtol, max_sweeps)


@njit(cache=True)
def field_extent(x):
    """``(k, |x_k|)`` of the largest magnitude, or ``(k, nan)`` at the first non-finite entry."""
    k_max = 0
    v_max = 0.0
    for k in range(x.size):
        a = abs(x[k])
        if not np.isfinite(a):
            return k, np.nan
        if a > v_max:
            v_max = a
            k_max = k
    return k_max, v_max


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
        ``"direct"`` (scipy splu) or ``"amg"`` (pyamg smoothed aggregation).
    rtol : float
        Default relative residual tolerance of the AMG solve, -.
    rebuild_every, rebuild_tol : int, float
        For a matrix passed without ``same_matrix``: the AMG hierarchy of an earlier matrix is
        reused as preconditioner for at most ``rebuild_every`` solves and while no diagonal
        entry differs by more than ``rebuild_tol`` (relative) from that matrix.

    With ``same_matrix=True`` the caller promises the matrix has not changed since the last
    solve: the LU factors are reused (one pair of triangular solves) and the AMG hierarchy is
    exact for it (V-cycles to the tolerance, no Krylov wrapper needed).
    """

    # checkpointed (cfddem.statedict; the AMG matrix besides, the LU factors never)
    STATE = ("_diag", "_exact", "_uses", "n_builds", "last_iterations")
    REBUILT = ("method", "rtol", "rebuild_every", "rebuild_tol")

    def __init__(self, method: str, rtol: float, rebuild_every: int, rebuild_tol: float):
        self.method = method
        self.rtol = rtol
        self.rebuild_every = rebuild_every
        self.rebuild_tol = rebuild_tol
        self._ml = None
        self._lu = None
        self._diag = None
        self._exact = False
        self._uses = 0
        self.n_builds = 0
        self.last_iterations = 0

    def forget(self) -> None:
        """Drop the factorisation / hierarchy: the next solve builds one for its matrix."""
        self._ml = None
        self._lu = None

    def _build(self, a: sp.csr_matrix):
        self._ml = pyamg.smoothed_aggregation_solver(a.copy(), symmetry="symmetric",
                                                     max_coarse=500)
        self._diag = a.diagonal()
        self._uses = 0
        self.n_builds += 1

    def _hierarchy(self, a: sp.csr_matrix, same_matrix: bool):
        if same_matrix and self._ml is not None:
            return self._ml
        diag = a.diagonal()
        stale = (self._ml is None or self._uses >= self.rebuild_every
                 or np.max(np.abs(diag - self._diag) / self._diag) > self.rebuild_tol)
        if stale:
            self._build(a)
            self._exact = True
        else:
            self._exact = bool(np.array_equal(diag, self._diag)) and same_matrix
        self._uses += 1
        return self._ml

    def solve(self, a: sp.csr_matrix, b: np.ndarray, atol: float = 0.0,
              rtol: float | None = None, same_matrix: bool = False) -> np.ndarray:
        """Solve ``a x = b`` to ``max(rtol |b|, atol)`` (AMG) or exactly (direct).

        ``rtol`` defaults to the constructor's; ``same_matrix`` see the class docstring.
        """
        if self.method == "direct":
            self.last_iterations = 1
            if not (same_matrix and self._lu is not None):
                self._lu = spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A")
                self.n_builds += 1
            return self._lu.solve(b)
        rtol = self.rtol if rtol is None else rtol
        ml = self._hierarchy(a, same_matrix)
        bnorm = float(np.linalg.norm(b))
        if bnorm == 0.0:
            self.last_iterations = 0
            return np.zeros_like(b)
        tol = max(rtol, atol / bnorm)
        if same_matrix and self._exact and tol >= 1e-3:
            # the hierarchy belongs to this very matrix (ml.solve iterates on its own copy):
            # plain V-cycles reach a loose tolerance in 1-3 cycles, cheaper than CG around them
            res = []
            x = ml.solve(b, tol=tol, maxiter=50, cycle="V", accel=None, residuals=res)
            self.last_iterations = len(res) - 1
            if res[-1] <= tol * bnorm:
                return x
        x, info, its = self._cg(a, b, tol, ml)
        self.last_iterations = its
        if info != 0:
            # the reused hierarchy may no longer fit: rebuild once and retry
            self._build(a)
            self._exact = True
            x, info, its = self._cg(a, b, tol, self._ml, x0=x)
            self.last_iterations += its
            if info != 0:
                raise DivergenceError(f"AMG-CG pressure solve did not converge (info={info})")
        return x

    @staticmethod
    def _cg(a, b, tol, ml, x0=None):
        count = [0]

        def cb(_):
            count[0] += 1

        x, info = spla.cg(a, b, x0=x0, rtol=tol, atol=0.0, M=ml.aspreconditioner(cycle="V"),
                          maxiter=500, callback=cb)
        return x, info, count[0]

    def state_dict(self) -> dict:
        """The reuse state (numbers, the diagonal, the matrix the AMG hierarchy was built
        from), for an exact restart: :meth:`load_state_dict` rebuilds the same hierarchy from
        the same matrix (smoothed aggregation is deterministic). The LU factors are not kept:
        a solve promised ``same_matrix`` refactors the same matrix when they are missing."""
        d = declared_state(self)
        if self._ml is not None:
            a = self._ml.levels[0].A.tocsr()
            d["amg_matrix"] = [a.data.copy(), a.indices.copy(), a.indptr.copy(),
                               np.array(a.shape)]
        return d

    def load_state_dict(self, d: dict) -> None:
        d = dict(d)
        amg = d.pop("amg_matrix", None)
        load_declared_state(self, d)
        self._lu = None
        self._ml = None
        if amg is not None:
            a = sp.csr_matrix((amg[0], amg[1], amg[2]), shape=tuple(int(x) for x in amg[3]))
            self._ml = pyamg.smoothed_aggregation_solver(a, symmetry="symmetric",
                                                         max_coarse=500)
