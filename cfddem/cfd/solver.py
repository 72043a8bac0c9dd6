"""The gas solver: SIMPLE / SIMPLEC outer iterations per implicit-Euler time step."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import NumericalFailure
from .boundary import INLET, OUTLET, Boundaries
from .grid import Grid
from .linear import PressureSolver, StencilMatrix, solve_momentum
from .momentum import SCHEME_IDS, assemble_momentum
from .options import DIRECT_PRESSURE_MAX_CELLS, Fluid, SolverOptions
from .pressure import correct_velocities, correction_rows, face_eps, imbalance


class DivergenceError(NumericalFailure):
    """The SIMPLE iterations diverged; the message names the equation, where and what to change."""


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
        self.pressure_solver = PressureSolver(psolver, o.pressure_rtol, o.amg_rebuild_every,
                                              o.amg_rebuild_tol)
        self.momentum_solver = o.momentum_solver
        self._zu = np.zeros((nx + 1, ny))
        self._zv = np.zeros((nx, ny + 1))
        self._work_u = self._work(nx + 1, ny)
        self._work_v = self._work(ny + 1, nx)
        self._exchange = (self._zu, self._zu, self._zv, self._zv)  # last step's beta, src

    @staticmethod
    def _work(n1, n2):
        n = n1 * n2
        return (np.empty((n, 5)), np.empty(n), np.empty(n), np.empty(n))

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
        g, o, f = self.grid, self.options, self.fluid
        nx, ny = g.nx, g.ny
        if not (dt > 0.0):
            raise ValueError(f"GasSolver.step: dt must be > 0 (got {dt})")
        steady = math.isinf(dt)
        if o.algorithm == "simplec" and steady and o.alpha_u >= 1.0:
            raise ValueError("SIMPLEC with a steady solve needs SolverOptions.alpha_u < 1")
        inv_dt = 0.0 if steady else 1.0 / dt
        eps_new = self.eps if eps_new is None else self._field(eps_new, "eps_new")
        eps_old = self.eps if eps_old is None else self._field(eps_old, "eps_old")
        if np.any(eps_new <= 0.0) or np.any(eps_new > 1.0):
            raise ValueError("GasSolver.step: eps_new must lie in (0, 1]")
        shp_u, shp_v = (nx + 1, ny), (nx, ny + 1)
        beta_u = self._zu if beta_u is None else self._field(beta_u, "beta_u", shp_u)
        beta_v = self._zv if beta_v is None else self._field(beta_v, "beta_v", shp_v)
        src_u = self._zu if src_u is None else self._field(src_u, "src_u", shp_u)
        src_v = self._zv if src_v is None else self._field(src_v, "src_v", shp_v)
        t_new = self.t if steady else self.t + dt
        rho = f.rho
        normal = self.bcs.normal_values(g, t_new)
        tang = self.bcs.tangential_values(g)
        pout = self.bcs.outlet_pressures(g)
        codes = self.bcs.codes
        for side, sl in (("west", 0), ("east", -1)):
            if codes[0 if sl == 0 else 1] != OUTLET and not self._per:
                self.u[sl] = normal[side]
        for side, sl in (("south", 0), ("north", -1)):
            if codes[2 if sl == 0 else 3] != OUTLET:
                self.v[:, sl] = normal[side]
        u_old, v_old = self.u.copy(), self.v.copy()
        # transient terms enter the kernel as a_tr = rho e_tr V / dt, b = a_tr q_tr
        e_tr, u_tr, v_tr, deps_dt = self._time_terms(dt, steady, eps_new, eps_old, u_old, v_old)
        eps_old_t = np.ascontiguousarray(e_tr.T)
        eps_new_t = np.ascontiguousarray(eps_new.T)
        beta_vt = np.ascontiguousarray(beta_v.T)
        src_vt = np.ascontiguousarray(src_v.T)
        v_old_t = np.ascontiguousarray(v_tr.T)
        eu, ev = face_eps(eps_new, self._per)
        # velocity scale of residuals and of the divergence check: boundary speeds, the old
        # field, the free-fall speed sqrt(a L) of the body forces (gravity, sources) and the
        # displacement speed max(|d(eps)/dt| / eps) max(dx, dy) of the particles' motion (the
        # gas speed through one face that carries a cell's change of gas volume; without it a
        # gas at rest, eps changing and no other driver was measured against the 1e-30 floor
        # and "diverged" at 1e30)
        length = max(g.lx, g.ly)
        accel = math.hypot(*f.gravity) + max(np.max(np.abs(src_u)), np.max(np.abs(src_v))) / rho
        dilation = float(np.max(np.abs(deps_dt) / eps_new)) * max(g.dx, g.dy)
        uscale = max(self.bcs.velocity_scale(g, t_new), float(np.max(np.abs(u_old))),
                     float(np.max(np.abs(v_old))), math.sqrt(accel * length), dilation, 1e-30)
        ref = self.reference_flux(eps_new, t_new, uscale)
        scheme = SCHEME_IDS[o.convection]
        simplec = o.algorithm == "simplec"
        pin = not self.bcs.has_outlet
        mu = f.mu
        gx, gy = f.gravity
        p_iters = 0
        converged = False
        for it in range(1, o.max_iter + 1):
            # --- u momentum (frame a = x)
            vals, rhs, du, apu = self._work_u
            assemble_momentum(self.u, self.v, u_tr, eps_new, e_tr, self.p, self._bc_u,
                              normal["west"], normal["east"], tang["south"], tang["north"],
                              pout[0], pout[1], g.dx, g.dy, g.depth, rho, mu, inv_dt,
                              o.alpha_u, gx, beta_u, src_u, scheme, simplec, vals, rhs, du, apu)
            a_u = self._mat_u.fill(vals)
            res_u_vec = rhs - a_u @ self.u.ravel()
            res_u = float(np.sum(np.abs(res_u_vec)) / (np.sum(apu) * uscale))
            du_f = du.reshape(nx + 1, ny).copy()
            if self._per:
                du_f[-1] = du_f[0]
            # --- v momentum (frame a = y: everything transposed)
            vals_v, rhs_v, dv, apv = self._work_v
            p_t = np.ascontiguousarray(self.p.T)
            vt = np.ascontiguousarray(self.v.T)
            ut = np.ascontiguousarray(self.u.T)
            assemble_momentum(vt, ut, v_old_t, eps_new_t, eps_old_t, p_t, self._bc_v,
                              normal["south"], normal["north"], tang["west"], tang["east"],
                              pout[2], pout[3], g.dy, g.dx, g.depth, rho, mu, inv_dt,
                              o.alpha_u, gy, beta_vt, src_vt, scheme, simplec, vals_v, rhs_v,
                              dv, apv)
            a_v = self._mat_v.fill(vals_v)
            res_v_vec = rhs_v - a_v @ vt.ravel()
            res_v = float(np.sum(np.abs(res_v_vec)) / (np.sum(apv) * uscale))
            dv_f = dv.reshape(ny + 1, nx).T.copy()
            self._check("u-momentum", res_u, res_u_vec, (nx + 1, ny), "u-face", it, dt)
            self._check("v-momentum", res_v, res_v_vec, (ny + 1, nx), "v-face", it, dt,
                        transposed=True)
            u_new = solve_momentum(a_u, res_u_vec, self.u.ravel(), self.momentum_solver,
                                   o.momentum_rtol).reshape(nx + 1, ny)
            v_new = solve_momentum(a_v, res_v_vec, vt.ravel(), self.momentum_solver,
                                   o.momentum_rtol).reshape(ny + 1, nx).T
            self._check_field("u-momentum", u_new, "u-face", it, dt)
            self._check_field("v-momentum", v_new, "v-face", it, dt)
            self.u[...] = u_new
            self.v[...] = v_new
            for eq, field, kind in (("u-momentum", self.u, "u-face"),
                                    ("v-momentum", self.v, "v-face")):
                k = int(np.argmax(np.abs(field)))
                vmax = float(np.abs(field).flat[k])
                if vmax > o.divergence_limit * uscale:
                    i, j = np.unravel_index(k, field.shape)
                    self._diverged(eq, "velocity / velocity scale", vmax / uscale,
                                   f"{kind} (i, j) = ({i}, {j})", it, dt)
            # --- pressure correction
            div = imbalance(g, self.u, self.v, eu, ev, deps_dt)
            res_m = float(np.sum(np.abs(div)) / ref)
            self._check("continuity", res_m, div.ravel(), (nx, ny), "cell", it, dt)
            a_p = self._mat_p.fill(correction_rows(g, du_f, dv_f, eu, ev, pin))
            pc = self.pressure_solver.solve(a_p, -div.ravel()).reshape(nx, ny)
            p_iters += self.pressure_solver.last_iterations
            correct_velocities(self.u, self.v, du_f, dv_f, pc, self._per)
            self.p += o.alpha_p * pc
            if res_u < o.tol and res_v < o.tol and res_m < o.tol:
                converged = True
                break
        div = imbalance(g, self.u, self.v, eu, ev, deps_dt)
        cont = float(np.sum(np.abs(div)) / ref)
        if cont > o.mass_tol:
            # final projection with a tolerance that guarantees mass_tol (L1 <= sqrt(n) L2)
            atol = 0.1 * o.mass_tol * ref / math.sqrt(g.n_cells)
            pc = self.pressure_solver.solve(a_p, -div.ravel(), atol=atol).reshape(nx, ny)
            p_iters += self.pressure_solver.last_iterations
            correct_velocities(self.u, self.v, du_f, dv_f, pc, self._per)
            self.p += o.alpha_p * pc
            div = imbalance(g, self.u, self.v, eu, ev, deps_dt)
            cont = float(np.sum(np.abs(div)) / ref)
            if cont > o.mass_tol:
                raise DivergenceError(
                    f"continuity residual {cont:.3e} above SolverOptions.mass_tol = "
                    f"{o.mass_tol:g} after the final projection (step {self.n_steps + 1}); "
                    "use pressure_solver='direct' or lower pressure_rtol")
        self._older = None if steady else (u_old, v_old, eps_old.copy(), dt)
        self._exchange = (beta_u, src_u, beta_v, src_v)
        self.t = t_new
        self.eps = eps_new.copy()
        self.n_steps += 1
        return StepInfo(it, converged, res_u, res_v, res_m, cont, ref, p_iters)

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
        """Everything that evolves, for an exact restart (copies): the fields, the time, the
        previous time level (BDF2), the last step's exchange fields (used by
        :meth:`pressure_gradient`) and the AMG reuse state."""
        return {"u": self.u.copy(), "v": self.v.copy(), "p": self.p.copy(),
                "eps": self.eps.copy(), "t": self.t, "n_steps": self.n_steps,
                "older": None if self._older is None else
                [np.array(x) for x in self._older],
                "exchange": [np.array(x) for x in self._exchange],
                "pressure_solver": self.pressure_solver.state_dict()}

    def load_state_dict(self, d: dict) -> None:
        """Restore :meth:`state_dict` into a solver built from the same configuration."""
        self.u[...], self.v[...], self.p[...] = d["u"], d["v"], d["p"]
        self.eps = np.array(d["eps"])
        self.t, self.n_steps = float(d["t"]), int(d["n_steps"])
        old = d["older"]
        self._older = None if old is None else (np.array(old[0]), np.array(old[1]),
                                                np.array(old[2]), float(old[3]))
        self._exchange = tuple(np.array(x) for x in d["exchange"])
        self.pressure_solver.load_state_dict(d["pressure_solver"])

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

    def _check_field(self, eq, a, kind, it, dt):
        if np.all(np.isfinite(a)):
            return
        idx = np.unravel_index(int(np.argmax(~np.isfinite(a))), a.shape)
        self._diverged(eq, "solution", math.nan, f"{kind} (i, j) = ({idx[0]}, {idx[1]})", it,
                       dt)

    def _diverged(self, eq, what, value, where, it, dt):
        o = self.options
        raise DivergenceError(
            f"{eq} diverged at SIMPLE iteration {it} of step {self.n_steps + 1} "
            f"(t = {self.t:.6g} s): {what} {value:.3e} (limit "
            f"{o.divergence_limit:g}); worst at {where}. Reduce the time step dt (now "
            f"{dt:g} s) or the under-relaxation factors SolverOptions.alpha_u (now "
            f"{o.alpha_u:g}) / alpha_p (now {o.alpha_p:g}).")
