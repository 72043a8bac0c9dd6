"""The gas solver: SIMPLE / SIMPLEC outer iterations per implicit-Euler time step."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import DivergenceError
from ..statedict import declared_state, load_declared_state
from .blocks import Frame, MomentumBC, MomentumRows, MomentumTables, SchemeChoice, StepTerms
from .boundary import INLET, OUTLET, Boundaries
from .grid import Grid
from .linear import (
    PressureSolver,
    StencilMatrix,
    field_extent,
    momentum_sweeps,
    solve_momentum,
    stencil_residual,
)
from .momentum import CONVECTION_IDS, N_STATIC, momentum_rows, momentum_static
from .options import DIRECT_PRESSURE_MAX_CELLS, Fluid, SolverOptions
from .pressure import (
    correct_velocities_kernel,
    correction_matrix_kernel,
    face_coefficients_kernel,
    face_eps,
    imbalance_kernel,
    max_relative_change,
)


@dataclass
class StepInfo:
    """What one call of :meth:`GasSolver.step` did.

    Attributes
    ----------
    iterations : int
        SIMPLE outer iterations used.
    converged : bool
        All residuals fell below ``SolverOptions.tol`` within ``max_iter``.
    residual_u, residual_v : float
        Normalised momentum residuals at the last iteration (before its solve), -.
    residual_mass : float
        Mass imbalance of the last momentum solution before its correction, relative to
        ``ref_flux``, -.
    continuity : float
        Continuity residual of the fields left by the step: sum over cells of
        |net outflow + V d(eps)/dt|, relative to ``ref_flux``, -.
    ref_flux : float
        Reference volumetric flux: inflow through the inlets, or for a domain without
        inflow the velocity scale (largest boundary or old-field speed, the free-fall
        speed sqrt(a L) of the body forces, or the displacement speed
        max(|d(eps)/dt| / eps) max(dx, dy) of the particles) times ``L * depth``,
        ``L = max(lx, ly)``, m^3/s.
    pressure_iterations : int
        Total CG iterations of the pressure-correction solves (1 per direct solve).
    """

    iterations: int
    converged: bool
    residual_u: float
    residual_v: float
    residual_mass: float
    continuity: float
    ref_flux: float
    pressure_iterations: int


class GasSolver:
    """Volume-averaged incompressible gas flow (model A) on a staggered grid.

    Parameters
    ----------
    grid : Grid
    fluid : Fluid
    bcs : Boundaries
    options : SolverOptions
    eps : array, optional
        Initial void fraction per cell ``(nx, ny)``; default 1.

    Attributes
    ----------
    u : ndarray ``(nx+1, ny)``
        Gas (interstitial) x velocity on the x faces, m/s.
    v : ndarray ``(nx, ny+1)``
        Gas y velocity on the y faces, m/s.
    p : ndarray ``(nx, ny)``
        Pressure at cell centres, Pa (gauge relative to the outlet; in a closed domain
        relative to its initial value in cell (0, 0)).
    eps : ndarray ``(nx, ny)``
        Void fraction of the last step (the default ``eps_old`` of the next step).
    t : float
        Time reached, s.
    """

    # checkpointed (cfddem.statedict), with the previous time level, the kept matrices and
    # the pressure solver's reuse state (GasSolver.state_dict)
    STATE = ("u", "v", "p", "eps", "t", "n_steps", "_exchange", "_du", "_dv", "_coef", "_div",
             "_p_uses", "n_pressure_refresh", "_work_u", "_work_v", "_tables_u", "_tables_v")
    REBUILT = ("_per", "_bc_u", "_bc_v", "momentum_solver", "_zu", "_zv")

    def __init__(self, grid: Grid, fluid: Fluid | None = None, bcs: Boundaries | None = None,
                 options: SolverOptions | None = None, eps: np.ndarray | None = None):
        self.grid = grid
        self.fluid = fluid or Fluid()
        if bcs is None:
            raise ValueError("GasSolver needs Boundaries (bcs)")
        self.bcs = bcs
        self.options = options or SolverOptions()
        nx, ny = grid.nx, grid.ny
        self.u = np.zeros((nx + 1, ny))
        self.v = np.zeros((nx, ny + 1))
        self.p = np.zeros((nx, ny))
        self.eps = np.ones((nx, ny)) if eps is None else self._field(eps, "eps")
        self.t = 0.0
        self.n_steps = 0
        self._older = None   # (u, v, eps, dt) of the previous time level, for BDF2
        per = bcs.periodic_x
        self._per = per
        self._mat_u = StencilMatrix(nx + 1, ny, wrap1=nx if per else 0, tie_last=per)
        self._mat_v = StencilMatrix(ny + 1, nx, wrap2=per)
        self._mat_p = StencilMatrix(nx, ny, wrap1=nx if per else 0)
        codes = bcs.codes
        self._bc_u = codes.copy()
        self._bc_v = codes[[2, 3, 0, 1]].copy()
        o = self.options
        psolver = o.pressure_solver
        if psolver == "auto":
            psolver = "direct" if grid.n_cells <= DIRECT_PRESSURE_MAX_CELLS else "amg"
        self.pressure_solver = PressureSolver(psolver, o.pressure_rtol,
                                              o.pressure_refresh_every, o.pressure_refresh_tol)
        self.momentum_solver = o.momentum_solver
        self._zu = np.zeros((nx + 1, ny))
        self._zv = np.zeros((nx, ny + 1))
        self._work_u = self._work(nx + 1, ny)
        self._work_v = self._work(ny + 1, nx)
        self._tables_u = self._tables(nx + 1, ny)
        self._tables_v = self._tables(ny + 1, nx)
        # d of the latest momentum assembly and the face coefficients eps_f A_f d_f (current,
        # and those of the kept pressure matrix); see _pressure_matrix
        self._du, self._dv = np.zeros((nx + 1, ny)), np.zeros((nx, ny + 1))
        self._coef = (np.zeros((nx + 1, ny)), np.zeros((nx, ny + 1)),
                      np.zeros((nx + 1, ny)), np.zeros((nx, ny + 1)))
        self._div = np.zeros((nx, ny))
        self._p_uses = o.pressure_refresh_every   # no matrix yet: the first solve builds one
        self.n_pressure_refresh = 0
        self._exchange = (self._zu, self._zu, self._zv, self._zv)  # last step's beta, src

    @staticmethod
    def _work(n1, n2):
        n = n1 * n2
        return (np.empty((n, 5)), np.empty(n), np.empty(n), np.empty(n), np.empty(n))

    @staticmethod
    def _tables(n1, n2):
        """kind, flags, stat, ga, gb of :func:`~cfddem.cfd.momentum.momentum_static` and the
        face-correction scratch ea, eb of :func:`~cfddem.cfd.momentum.momentum_rows`."""
        n = n1 * n2
        return (np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64),
                np.zeros((n, N_STATIC)), np.zeros((n1, n2)), np.zeros((n1 - 1, n2 + 1)),
                np.zeros((n1, n2)), np.zeros((n1, n2 + 1)))

    def _field(self, a, name, shape=None):
        shape = shape or (self.grid.nx, self.grid.ny)
        a = np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=np.float64), shape))
        if not np.all(np.isfinite(a)):
            raise ValueError(f"GasSolver: {name} has non-finite values")
        return a

    # ------------------------------------------------------------------ public helpers
    def cell_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Gas velocity at cell centres (mean of the two faces), two arrays ``(nx, ny)``, m/s."""
        return 0.5 * (self.u[:-1] + self.u[1:]), 0.5 * (self.v[:, :-1] + self.v[:, 1:])

    def pressure_gradient(self) -> tuple[np.ndarray, np.ndarray]:
        """Pressure gradient on the faces: ``dp/dx`` ``(nx+1, ny)``, ``dp/dy`` ``(nx, ny+1)``, Pa/m.

        Interior faces: central difference of the two cells. Outlet faces: difference to the
        boundary pressure over half a cell. Periodic faces wrap. Faces with a prescribed
        velocity (walls, inlets): the normal momentum balance of the face's half control
        volume with the interphase force of the last step, ``dp/dn = rho g_n + (src - beta q)
        / eps`` (pressure, gravity and interphase force; the gas there does not accelerate, and
        convection and viscous stress across the half cell are neglected); this is the pressure
        with which the boundary carries the particle force exchanged in that half volume.
        """
        g = self.grid
        p = self.p
        pout = self.bcs.outlet_pressures(g)
        rho = self.fluid.rho
        gxa, gya = self.fluid.gravity
        beta_u, src_u, beta_v, src_v = self._exchange
        gx = np.empty((g.nx + 1, g.ny))
        gx[1:-1] = (p[1:] - p[:-1]) / g.dx
        gy = np.empty((g.nx, g.ny + 1))
        gy[:, 1:-1] = (p[:, 1:] - p[:, :-1]) / g.dy

        def fixed(rows, beta, src, q, eps, ga):
            return rho * ga + (src[rows] - beta[rows] * q[rows]) / eps

        if self._per:
            gx[0] = gx[-1] = (p[0] - p[-1]) / g.dx
        else:
            gx[0] = ((p[0] - pout[0]) / (0.5 * g.dx) if self.bcs.west.code == OUTLET
                     else fixed(0, beta_u, src_u, self.u, self.eps[0], gxa))
            gx[-1] = ((pout[1] - p[-1]) / (0.5 * g.dx) if self.bcs.east.code == OUTLET
                      else fixed(-1, beta_u, src_u, self.u, self.eps[-1], gxa))
        bv, sv, vt = beta_v.T, src_v.T, self.v.T
        gy[:, 0] = ((p[:, 0] - pout[2]) / (0.5 * g.dy) if self.bcs.south.code == OUTLET
                    else fixed(0, bv, sv, vt, self.eps[:, 0], gya))
        gy[:, -1] = ((pout[3] - p[:, -1]) / (0.5 * g.dy) if self.bcs.north.code == OUTLET
                     else fixed(-1, bv, sv, vt, self.eps[:, -1], gya))
        return gx, gy

    def boundary_pressure(self, side: str) -> np.ndarray:
        """Pressure on the boundary faces of ``side`` (``"west"``, ``"east"``, ``"south"``,
        ``"north"``), Pa: the adjacent cell's pressure extrapolated over half a cell with the
        face gradient of :meth:`pressure_gradient` (the outlet pressure on an outlet)."""
        g = self.grid
        gx, gy = self.pressure_gradient()
        p = self.p
        if side == "west":
            return p[0] - 0.5 * g.dx * gx[0]
        if side == "east":
            return p[-1] + 0.5 * g.dx * gx[-1]
        if side == "south":
            return p[:, 0] - 0.5 * g.dy * gy[:, 0]
        if side == "north":
            return p[:, -1] + 0.5 * g.dy * gy[:, -1]
        raise ValueError(f"boundary_pressure: side {side!r}; allowed: west, east, south, north")

    def reference_flux(self, eps: np.ndarray | None = None, t: float | None = None,
                       speed: float | None = None) -> float:
        """Reference volumetric flux for the continuity residual, m^3/s (see :class:`StepInfo`).

        Without inlets: ``speed * max(lx, ly) * depth``; ``speed`` defaults to the largest
        boundary or field speed.
        """
        g = self.grid
        eps = self.eps if eps is None else eps
        t = self.t if t is None else t
        normal = self.bcs.normal_values(g, t)
        edge = {"west": (eps[0], g.dy), "east": (eps[-1], g.dy),
                "south": (eps[:, 0], g.dx), "north": (eps[:, -1], g.dx)}
        flux = 0.0
        for side, (e, h) in edge.items():
            if getattr(self.bcs, side).code == INLET:
                flux += float(np.sum(e * np.abs(normal[side]))) * h * g.depth
        if flux > 0.0:
            return flux
        if speed is None:
            speed = max(self.bcs.velocity_scale(g, t), float(np.max(np.abs(self.u))),
                        float(np.max(np.abs(self.v))))
        return max(speed, 1e-30) * max(g.lx, g.ly) * g.depth

    # ------------------------------------------------------------------ time step
    def step(self, dt: float, eps_new: np.ndarray | None = None,
             eps_old: np.ndarray | None = None, beta_u: np.ndarray | None = None,
             beta_v: np.ndarray | None = None, src_u: np.ndarray | None = None,
             src_v: np.ndarray | None = None) -> StepInfo:
        """Advance the gas by ``dt`` (implicit Euler or BDF2; ``dt = inf``: steady solve).

        Parameters
        ----------
        dt : float
            Time step, s; ``math.inf`` drops the time derivatives (steady SIMPLE).
        eps_new, eps_old : array ``(nx, ny)``, optional
            Void fraction at the new and old time; defaults: ``self.eps`` for both.
        beta_u, beta_v : array on the x faces ``(nx+1, ny)`` / y faces ``(nx, ny+1)``
            Implicit drag coefficient beta, kg/(m^3 s): adds ``-beta u`` to the momentum
            equation (semi-implicit interphase drag). Default 0.
        src_u, src_v : array on the x / y faces, optional
            Explicit momentum source per unit volume, N/m^3 (e.g. ``beta u_p``). Default 0.

        Returns
        -------
        StepInfo
        """
        g, o = self.grid, self.options
        steady, eps_new, eps_old, beta_u, beta_v, src_u, src_v = self._step_inputs(
            dt, eps_new, eps_old, beta_u, beta_v, src_u, src_v)
        t_new = self.t if steady else self.t + dt
        normal = self.bcs.normal_values(g, t_new)
        self._impose_normal(normal)
        u_old, v_old = self.u.copy(), self.v.copy()
        # transient terms enter the kernel as a_tr = rho e_tr V / dt, b = a_tr q_tr
        e_tr, u_tr, v_tr, deps_dt = self._time_terms(dt, steady, eps_new, eps_old, u_old, v_old)
        eu, ev = face_eps(eps_new, self._per)
        uscale = self._velocity_scale(t_new, u_old, v_old, src_u, src_v, deps_dt, eps_new)
        ref = self.reference_flux(eps_new, t_new, uscale)
        blocks_u, blocks_v = self._static_terms(0.0 if steady else 1.0 / dt, normal, eps_new,
                                                e_tr, u_tr, v_tr, beta_u, beta_v, src_u, src_v)
        areas = (g.dx * g.depth, g.dy * g.depth, g.cell_volume)
        p_iters = 0
        converged = False
        for it in range(1, o.max_iter + 1):
            res_u, res_v = self._momentum(blocks_u, blocks_v, uscale, it, dt)
            res_m, a_p, n_p = self._pressure_correction(eu, ev, deps_dt, areas, ref, it, dt)
            p_iters += n_p
            if res_u < o.tol and res_v < o.tol and res_m < o.tol:
                converged = True
                break
        cont, n_p = self._final_projection(a_p, eu, ev, deps_dt, areas, ref)
        p_iters += n_p
        self._older = None if steady else (u_old, v_old, eps_old.copy(), dt)
        self._exchange = (beta_u, src_u, beta_v, src_v)
        self.t = t_new
        self.eps = eps_new.copy()
        self.n_steps += 1
        return StepInfo(it, converged, res_u, res_v, res_m, cont, ref, p_iters)

    # ------------------------------------------------------------------ step parts
    def _step_inputs(self, dt, eps_new, eps_old, beta_u, beta_v, src_u, src_v):
        """The checked inputs of :meth:`step`, defaults filled in: (steady, eps_new, eps_old,
        beta_u, beta_v, src_u, src_v)."""
        o = self.options
        nx, ny = self.grid.nx, self.grid.ny
        if not (dt > 0.0):
            raise ValueError(f"GasSolver.step: dt must be > 0 (got {dt})")
        steady = math.isinf(dt)
        if o.algorithm == "simplec" and steady and o.alpha_u >= 1.0:
            raise ValueError("SIMPLEC with a steady solve needs SolverOptions.alpha_u < 1")
        eps_new = self.eps if eps_new is None else self._field(eps_new, "eps_new")
        eps_old = self.eps if eps_old is None else self._field(eps_old, "eps_old")
        if np.any(eps_new <= 0.0) or np.any(eps_new > 1.0):
            raise ValueError("GasSolver.step: eps_new must lie in (0, 1]")
        shp_u, shp_v = (nx + 1, ny), (nx, ny + 1)
        beta_u = self._zu if beta_u is None else self._field(beta_u, "beta_u", shp_u)
        beta_v = self._zv if beta_v is None else self._field(beta_v, "beta_v", shp_v)
        src_u = self._zu if src_u is None else self._field(src_u, "src_u", shp_u)
        src_v = self._zv if src_v is None else self._field(src_v, "src_v", shp_v)
        return steady, eps_new, eps_old, beta_u, beta_v, src_u, src_v

    def _static_terms(self, inv_dt, normal, eps_new, e_tr, u_tr, v_tr, beta_u, beta_v, src_u,
                      src_v):
        """The momentum coefficients fixed over the step's iterations (``momentum_static``):
        the u system in frame a = x, the v system in frame a = y (every array transposed).
        Returns the kernel blocks (:mod:`cfddem.cfd.blocks`) of each component's iterations,
        (MomentumBC, SchemeChoice, MomentumTables, MomentumRows), built here once per step
        (the arrays behind them are the solver's, kept as plain tuples for the checkpoint)."""
        g, o, f = self.grid, self.options, self.fluid
        tang = self.bcs.tangential_values(g)
        pout = self.bcs.outlet_pressures(g)
        choice = SchemeChoice(o.alpha_u, CONVECTION_IDS[o.convection], o.algorithm == "simplec")
        bc_u = MomentumBC(self._bc_u, normal["west"], normal["east"], tang["south"],
                          tang["north"], pout[0], pout[1])
        bc_v = MomentumBC(self._bc_v, normal["south"], normal["north"], tang["west"],
                          tang["east"], pout[2], pout[3])
        tables_u, tables_v = MomentumTables(*self._tables_u), MomentumTables(*self._tables_v)
        momentum_static(StepTerms(eps_new, e_tr, u_tr, inv_dt, f.gravity[0], beta_u, src_u),
                        Frame(g.dx, g.dy, g.depth, f.rho, f.mu), bc_u, tables_u)
        tr = np.ascontiguousarray
        momentum_static(StepTerms(tr(eps_new.T), tr(e_tr.T), tr(v_tr.T), inv_dt, f.gravity[1],
                                  tr(beta_v.T), tr(src_v.T)),
                        Frame(g.dy, g.dx, g.depth, f.rho, f.mu), bc_v, tables_v)
        return ((bc_u, choice, tables_u, MomentumRows(*self._work_u[:4])),
                (bc_v, choice, tables_v, MomentumRows(*self._work_v[:4])))

    def _impose_normal(self, normal):
        """Prescribed normal velocities on the non-outlet, non-periodic boundary faces."""
        codes = self.bcs.codes
        if not self._per:
            if codes[0] != OUTLET:
                self.u[0] = normal["west"]
            if codes[1] != OUTLET:
                self.u[-1] = normal["east"]
        if codes[2] != OUTLET:
            self.v[:, 0] = normal["south"]
        if codes[3] != OUTLET:
            self.v[:, -1] = normal["north"]

    def _velocity_scale(self, t_new, u_old, v_old, src_u, src_v, deps_dt, eps_new):
        """Velocity scale of the residuals and of the divergence check, m/s.

        Boundary speeds, the old field, the free-fall speed sqrt(a L) of the body forces
        (gravity, sources) and the displacement speed max(|d(eps)/dt| / eps) max(dx, dy) of
        the particles' motion (the gas speed through one face that carries a cell's change of
        gas volume; without it a gas at rest, eps changing and no other driver was measured
        against the 1e-30 floor and "diverged" at 1e30).
        """
        g, f = self.grid, self.fluid
        length = max(g.lx, g.ly)
        accel = math.hypot(*f.gravity) + max(np.max(np.abs(src_u)),
                                             np.max(np.abs(src_v))) / f.rho
        dilation = float(np.max(np.abs(deps_dt) / eps_new)) * max(g.dx, g.dy)
        return max(self.bcs.velocity_scale(g, t_new), float(np.max(np.abs(u_old))),
                   float(np.max(np.abs(v_old))), math.sqrt(accel * length), dilation, 1e-30)

    def _momentum(self, blocks_u, blocks_v, uscale, it, dt):
        """Assemble both momentum systems from the current fields, then solve both
        (``blocks_*``: the kernel blocks of :meth:`_static_terms`).

        Returns the normalised residuals (before the solves) of u and v. Leaves the
        pressure-correction coefficients d in ``self._du`` / ``self._dv`` (grid layout).
        """
        o = self.options
        nx, ny = self.grid.nx, self.grid.ny
        vals_u, rhs_u, du, apu, res_uv = self._work_u
        vals_v, rhs_v, dv, apv, res_vv = self._work_v
        u_flat = self.u.reshape(-1)
        momentum_rows(self.u, self.v, self.p, *blocks_u)
        l1_u = stencil_residual(vals_u, self._mat_u.cols, u_flat, rhs_u, res_uv)
        res_u = l1_u / (float(np.sum(apu)) * uscale)
        vt = np.ascontiguousarray(self.v.T)
        vt_flat = vt.reshape(-1)
        momentum_rows(vt, np.ascontiguousarray(self.u.T), np.ascontiguousarray(self.p.T),
                      *blocks_v)
        l1_v = stencil_residual(vals_v, self._mat_v.cols, vt_flat, rhs_v, res_vv)
        res_v = l1_v / (float(np.sum(apv)) * uscale)
        self._du[...] = du.reshape(nx + 1, ny)
        if self._per:
            self._du[-1] = self._du[0]
        self._dv[...] = dv.reshape(ny + 1, nx).T
        self._check("u-momentum", res_u, res_uv, (nx + 1, ny), "u-face", it, dt)
        self._check("v-momentum", res_v, res_vv, (ny + 1, nx), "v-face", it, dt,
                    transposed=True)
        if self.momentum_solver == "gauss_seidel":
            momentum_sweeps(self._mat_u, vals_u, u_flat, rhs_u, l1_u, o.momentum_rtol,
                            o.momentum_max_sweeps)
            momentum_sweeps(self._mat_v, vals_v, vt_flat, rhs_v, l1_v, o.momentum_rtol,
                            o.momentum_max_sweeps)
        else:
            u_flat[:] = solve_momentum(self._mat_u.fill(vals_u), res_uv, u_flat,
                                       self.momentum_solver, o.momentum_rtol)
            vt_flat[:] = solve_momentum(self._mat_v.fill(vals_v), res_vv, vt_flat,
                                        self.momentum_solver, o.momentum_rtol)
        self.v[...] = vt.T
        for eq, field, kind in (("u-momentum", self.u, "u-face"),
                                ("v-momentum", self.v, "v-face")):
            k, vmax = field_extent(field.reshape(-1))
            if not math.isfinite(vmax):
                i, j = np.unravel_index(k, field.shape)
                self._diverged(eq, "solution", math.nan, f"{kind} (i, j) = ({i}, {j})", it,
                               dt)
            if vmax > o.divergence_limit * uscale:
                i, j = np.unravel_index(k, field.shape)
                self._diverged(eq, "velocity / velocity scale", vmax / uscale,
                               f"{kind} (i, j) = ({i}, {j})", it, dt)
        return res_u, res_v

    def _pressure_matrix(self):
        """The pressure-correction matrix, refreshed from the latest d when it drifted.

        The velocity correction takes its d from the kept face coefficients (d = c / (eps_f
        A_f) with the current eps_f), so the corrected velocities satisfy the discrete
        continuity of the matrix exactly; the converged SIMPLE solution does not depend on d
        (d only scales the corrections, Patankar 1980 sec. 6.7). A new matrix (new LU factors or
        AMG hierarchy) is built when a face coefficient eps_f A_f d_f moved by more than
        ``pressure_refresh_tol`` from the kept one, or after ``pressure_refresh_every``
        solves. Returns ``(matrix, same_matrix)``.
        """
        o = self.options
        cx, cy, cx0, cy0 = self._coef
        pin = not self.bcs.has_outlet
        fresh = (self._p_uses >= o.pressure_refresh_every
                 or max_relative_change(cx, cx0) > o.pressure_refresh_tol
                 or max_relative_change(cy, cy0) > o.pressure_refresh_tol)
        if fresh:
            cx0[...] = cx
            cy0[...] = cy
            correction_matrix_kernel(cx0, cy0, pin, self._mat_p.pos, self._mat_p.matrix.data)
            self.pressure_solver.forget()
            self._p_uses = 0
            self.n_pressure_refresh += 1
        self._p_uses += 1
        return self._mat_p.matrix, not fresh

    def _pressure_correction(self, eu, ev, deps_dt, areas, ref, it, dt):
        """Continuity residual of the momentum solution, then one pressure correction.

        Returns ``(res_m, matrix, pressure iterations)``.
        """
        g, o = self.grid, self.options
        ax, ay, vol = areas
        div = self._div
        res_m = imbalance_kernel(self.u, self.v, eu, ev, deps_dt, ax, ay, vol, div) / ref
        self._check("continuity", res_m, div.ravel(), (g.nx, g.ny), "cell", it, dt)
        cx, cy = self._coef[0], self._coef[1]
        face_coefficients_kernel(self._du, self._dv, eu, ev, ax, ay, cx, cy)
        a_p, same = self._pressure_matrix()
        pc = self.pressure_solver.solve(a_p, -div.reshape(-1), same_matrix=same)
        correct_velocities_kernel(self.u, self.v, self._coef[2], self._coef[3], eu, ev, ax, ay,
                                  pc.reshape(g.nx, g.ny), self._per)
        self.p += o.alpha_p * pc.reshape(g.nx, g.ny)
        return res_m, a_p, self.pressure_solver.last_iterations

    def _final_projection(self, a_p, eu, ev, deps_dt, areas, ref):
        """Continuity residual of the step's fields; one more, tight projection if above
        ``mass_tol`` (L1 <= sqrt(n) L2 sets the tolerance). Returns ``(residual, iterations)``.
        """
        g, o = self.grid, self.options
        ax, ay, vol = areas
        div = self._div
        cont = imbalance_kernel(self.u, self.v, eu, ev, deps_dt, ax, ay, vol, div) / ref
        if cont <= o.mass_tol:
            return cont, 0
        atol = 0.1 * o.mass_tol * ref / math.sqrt(g.n_cells)
        pc = self.pressure_solver.solve(a_p, -div.reshape(-1), atol=atol, rtol=0.0,
                                        same_matrix=True).reshape(g.nx, g.ny)
        correct_velocities_kernel(self.u, self.v, self._coef[2], self._coef[3], eu, ev, ax, ay,
                                  pc, self._per)
        self.p += o.alpha_p * pc
        cont = imbalance_kernel(self.u, self.v, eu, ev, deps_dt, ax, ay, vol, div) / ref
        if cont > o.mass_tol:
            raise DivergenceError(
                f"continuity residual {cont:.3e} above SolverOptions.mass_tol = "
                f"{o.mass_tol:g} after the final projection (step {self.n_steps + 1}); "
                "use pressure_solver='direct' or lower pressure_rtol")
        return cont, self.pressure_solver.last_iterations

    def _time_terms(self, dt, steady, eps_new, eps_old, u_old, v_old):
        """Transient coefficients ``(e_tr, u_tr, v_tr, d(eps)/dt)`` of Euler or BDF2.

        Non-conservative form of d(eps q)/dt (q times discrete continuity subtracted):
        Euler: e_tr = eps^n, q_tr = q^n, d(eps)/dt = (eps^{n+1} - eps^n) / dt.
        BDF2: e_tr = (4 eps^n - eps^{n-1}) / 2, q_tr = (2 eps^n q^n - eps^{n-1} q^{n-1} / 2)
        / e_tr (face values), d(eps)/dt = (3 eps^{n+1} - 4 eps^n + eps^{n-1}) / (2 dt).
        """
        if steady:
            return eps_old, u_old, v_old, np.zeros_like(eps_new)
        old = self._older
        if self.options.time_scheme != "bdf2" or old is None or abs(old[3] - dt) > 1e-12 * dt:
            return eps_old, u_old, v_old, (eps_new - eps_old) / dt
        um, vm, em, _ = old
        e_tr = 0.5 * (4.0 * eps_old - em)
        if np.any(e_tr <= 0.0):
            raise ValueError("BDF2: 4 eps^n - eps^(n-1) <= 0 (void fraction changed too fast); "
                             "use time_scheme='euler' or a smaller dt")
        eu0, ev0 = face_eps(eps_old, self._per)
        eum, evm = face_eps(em, self._per)
        eut, evt = face_eps(e_tr, self._per)
        u_tr = (2.0 * eu0 * u_old - 0.5 * eum * um) / eut
        v_tr = (2.0 * ev0 * v_old - 0.5 * evm * vm) / evt
        return e_tr, u_tr, v_tr, (3.0 * eps_new - 4.0 * eps_old + em) / (2.0 * dt)

    # ------------------------------------------------------------------ checkpoint
    def state_dict(self) -> dict:
        """Everything that evolves, for an exact restart (copies): the attributes ``STATE``
        names (fields, time, step count, the last step's exchange fields, the
        pressure-refresh counters and coefficients), plus the previous time level (BDF2), the
        values of the sparse matrices kept between steps and the pressure solver's state."""
        d = declared_state(self)
        d["older"] = None if self._older is None else [np.asarray(x) for x in self._older]
        d["matrices"] = {k: m.matrix.data.copy() for k, m in vars(self).items()
                         if isinstance(m, StencilMatrix)}
        d["pressure_solver"] = self.pressure_solver.state_dict()
        return d

    def load_state_dict(self, d: dict) -> None:
        """Restore :meth:`state_dict` into a solver built from the same configuration."""
        d = dict(d)
        old, mats, ps = d.pop("older"), d.pop("matrices"), d.pop("pressure_solver")
        load_declared_state(self, d)
        self._older = None if old is None else (np.array(old[0]), np.array(old[1]),
                                                np.array(old[2]), float(old[3]))
        for k, data in mats.items():
            getattr(self, k).matrix.data[:] = data
        self.pressure_solver.load_state_dict(ps)

    # ------------------------------------------------------------------ divergence
    def _check(self, eq, res, vec, shape, kind, it, dt, transposed=False):
        lim = self.options.divergence_limit
        if math.isfinite(res) and res <= lim:
            return
        bad = ~np.isfinite(vec)
        k = int(np.argmax(bad)) if bad.any() else int(np.argmax(np.abs(vec)))
        idx = np.unravel_index(k, shape)
        if transposed:
            idx = idx[::-1]
        where = f"{kind} (i, j) = ({int(idx[0])}, {int(idx[1])})"
        self._diverged(eq, "normalised residual", res, where, it, dt)

    def _diverged(self, eq, what, value, where, it, dt):
        o = self.options
        raise DivergenceError(
            f"{eq} diverged at SIMPLE iteration {it} of step {self.n_steps + 1} "
            f"(t = {self.t:.6g} s): {what} {value:.3e} (limit "
            f"{o.divergence_limit:g}); worst at {where}. Reduce the time step dt (now "
            f"{dt:g} s) or the under-relaxation factors SolverOptions.alpha_u (now "
            f"{o.alpha_u:g}) / alpha_p (now {o.alpha_p:g}).", key="run.dt_cfd",
            where=f"step {self.n_steps + 1}, {where}")
