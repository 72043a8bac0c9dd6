"""Plain dataclasses holding the gas properties and the solver settings (SI units)."""

from __future__ import annotations

from dataclasses import dataclass

ALGORITHMS = ("simple", "simplec")
TIME_SCHEMES = ("euler", "bdf2")
CONVECTION_SCHEMES = ("upwind", "vanleer")
PRESSURE_SOLVERS = ("auto", "direct", "amg")
MOMENTUM_SOLVERS = ("direct", "bicgstab")

# Measured crossover (validation/cfd/pressure_scaling.py, see validation/cfd/README.md): splu
# (factorised for every new matrix) against AMG-CG with the hierarchy built once per 50 solves
# break even at about 2.1e3 unknowns; above it AMG wins (4x at 1.6e4, 8x at 2.6e5).
DIRECT_PRESSURE_MAX_CELLS = 2048


@dataclass
class Fluid:
    """Gas properties.

    Attributes
    ----------
    rho : float
        Density, kg/m^3 (constant: incompressible gas).
    mu : float
        Dynamic viscosity, Pa s.
    gravity : tuple of float
        Gravitational acceleration ``(g_x, g_y)``, m/s^2 (e.g. ``(0, -9.81)``).
    """

    rho: float = 1.2
    mu: float = 1.8e-5
    gravity: tuple[float, float] = (0.0, 0.0)


@dataclass
class SolverOptions:
    """Settings of the SIMPLE loop and its linear solvers.

    Attributes
    ----------
    algorithm : str
        ``"simple"`` (d = eps A / a_P) or ``"simplec"`` (d = eps A / (a_P - sum a_nb)).
        Default SIMPLEC with alpha_u = 0.8, alpha_p = 1: in our stability map
        (validation/cfd/stability.json) it converged at every lid CFL up to 16 with the
        fewest outer iterations of the transient settings tried, and needs 216 steady
        iterations against 316 for the classic SIMPLE 0.7 / 0.3.
    time_scheme : str
        ``"euler"`` (implicit Euler, first order) or ``"bdf2"`` (second-order backward
        differences for momentum and the d(eps)/dt of continuity; the first step and any
        step whose dt differs from the previous one fall back to implicit Euler).
    convection : str
        ``"upwind"`` (first order) or ``"vanleer"`` (bounded second-order TVD, van Leer
        limiter, by deferred correction on the upwind matrix).
    alpha_u : float
        Momentum under-relaxation factor, - (0, 1].
    alpha_p : float
        Pressure under-relaxation factor, - (0, 1]; 1 is usual with SIMPLEC.
    max_iter : int
        Maximum SIMPLE outer iterations per call of ``step``.
    tol : float
        Outer iterations stop when the normalised u, v residuals and the mass imbalance
        before correction (relative to the reference flux) are all below ``tol``, -.
    mass_tol : float
        After every step the continuity residual (sum over cells of |imbalance|, relative
        to the reference flux) must be below this, -; the last pressure-correction solve
        is tightened to reach it.
    pressure_solver : str
        ``"direct"`` (scipy splu), ``"amg"`` (pyamg smoothed-aggregation preconditioned CG)
        or ``"auto"`` (direct up to ``DIRECT_PRESSURE_MAX_CELLS`` cells, else amg).
    pressure_rtol : float
        Relative tolerance of the AMG-CG pressure-correction solve, -.
    amg_rebuild_every : int
        Rebuild the AMG hierarchy after this many solves ...
    amg_rebuild_tol : float
        ... or as soon as a diagonal coefficient of the pressure-correction matrix differs
        by more than this fraction from the matrix the hierarchy was built on (eps or a_P
        changed); otherwise the old hierarchy preconditions the new matrix.
    momentum_solver : str
        ``"bicgstab"`` (Jacobi-preconditioned BiCGStab on the correction; faster than
        ``"direct"`` (splu) already at 64 x 64 in our measurements) or ``"direct"``.
    momentum_rtol : float
        Tolerance of the iterative momentum solve relative to the current residual of the
        momentum equation (not to its right-hand side), -.
    divergence_limit : float
        A normalised residual above this, a velocity above this many times the velocity
        scale, or any non-finite value stops the run with
        :class:`~cfddem.cfd.solver.DivergenceError`, -.
    """

    algorithm: str = "simplec"
    time_scheme: str = "euler"
    convection: str = "vanleer"
    alpha_u: float = 0.8
    alpha_p: float = 1.0
    max_iter: int = 50
    tol: float = 1e-6
    mass_tol: float = 1e-8
    pressure_solver: str = "auto"
    pressure_rtol: float = 1e-8
    amg_rebuild_every: int = 50
    amg_rebuild_tol: float = 0.2
    momentum_solver: str = "bicgstab"
    momentum_rtol: float = 1e-3
    divergence_limit: float = 1e4

    def __post_init__(self):
        for name, allowed in (("algorithm", ALGORITHMS), ("time_scheme", TIME_SCHEMES),
                              ("convection", CONVECTION_SCHEMES),
                              ("pressure_solver", PRESSURE_SOLVERS),
                              ("momentum_solver", MOMENTUM_SOLVERS)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"SolverOptions.{name} = {getattr(self, name)!r}; "
                                 f"allowed: {', '.join(allowed)}")
        for name in ("alpha_u", "alpha_p"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(f"SolverOptions.{name} must be in (0, 1]")
        if self.max_iter < 1:
            raise ValueError("SolverOptions.max_iter must be >= 1")
