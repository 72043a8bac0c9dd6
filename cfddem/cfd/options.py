"""Plain dataclasses holding the gas properties and the solver settings (SI units)."""

from __future__ import annotations

from dataclasses import dataclass

ALGORITHMS = ("simple", "simplec")
TIME_SCHEMES = ("euler", "bdf2")
CONVECTION_SCHEMES = ("upwind", "vanleer")
PRESSURE_SOLVERS = ("auto", "direct", "amg")
MOMENTUM_SOLVERS = ("gauss_seidel", "bicgstab", "direct")

# The SIMPLE loop keeps the pressure-correction matrix (and so its splu factors) over many
# solves, so what counts is the cost of one solve with given factors against one AMG solve to
# pressure_rtol: splu's triangular solves stay cheaper up to 1e5 cells (validation/cfd/README.md:
# 101,250 cells 52 ms against 79-134 ms for pyamg to 0.05, loaded machine;
# validation/cfd/step_cost.json for the whole step). Above this AMG: splu's fill grows like N^1.2
# and its factorisation at each matrix refresh costs about 2x an AMG setup.
DIRECT_PRESSURE_MAX_CELLS = 120_000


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
        fewest outer iterations of the transient settings tried, and needs 231 steady
        iterations against 322 for the classic SIMPLE 0.7 / 0.3.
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
        ``"direct"`` (scipy splu), ``"amg"`` (pyamg smoothed aggregation: V-cycles, CG
        around them for tight tolerances) or ``"auto"`` (direct up to
        ``DIRECT_PRESSURE_MAX_CELLS`` cells, else amg).
    pressure_rtol : float
        Relative tolerance of the AMG pressure-correction solve inside the SIMPLE
        iterations, - (the outer iterations converge the pressure; the step's last
        projection is solved to ``mass_tol`` whatever this is). 0.05 is OpenFOAM's usual
        ``relTol`` for GAMG.
    pressure_refresh_tol : float
        The pressure-correction matrix (with the d of its velocity correction, its LU
        factors or AMG hierarchy) is kept over SIMPLE iterations and time steps until a face
        coefficient eps_f A_f d_f has moved by more than this fraction from it, -; 0 rebuilds
        it whenever d changes (the textbook loop).
    pressure_refresh_every : int
        ... and at the latest after this many pressure solves.
    momentum_solver : str
        ``"gauss_seidel"`` (symmetric Gauss-Seidel sweeps on the stencil rows: the upwind
        momentum matrix with deferred correction is diagonally dominant), ``"bicgstab"``
        (Jacobi-preconditioned BiCGStab on the correction) or ``"direct"`` (splu).
    momentum_rtol : float
        Tolerance of the iterative momentum solve relative to the current residual of the
        momentum equation (not to its right-hand side), -; 0.1 as OpenFOAM's usual
        ``relTol`` of U.
    momentum_max_sweeps : int
        At most this many symmetric Gauss-Seidel sweeps per momentum solve.
    divergence_limit : float
        A normalised residual above this, a velocity above this many times the velocity
        scale, or any non-finite value stops the run with
        :class:`~cfddem.errors.DivergenceError`, -.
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
    pressure_rtol: float = 0.05
    pressure_refresh_tol: float = 0.2
    pressure_refresh_every: int = 200
    momentum_solver: str = "gauss_seidel"
    momentum_rtol: float = 0.1
    momentum_max_sweeps: int = 3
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
        for name in ("max_iter", "pressure_refresh_every", "momentum_max_sweeps"):
            if getattr(self, name) < 1:
                raise ValueError(f"SolverOptions.{name} must be >= 1")
        for name in ("pressure_rtol", "pressure_refresh_tol", "momentum_rtol"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"SolverOptions.{name} must be >= 0")
