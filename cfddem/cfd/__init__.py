"""Gas solver: volume-averaged incompressible Navier-Stokes ("model A") on a staggered grid.

Equations (eps = gas void fraction per cell, beta = implicit drag coefficient per face)::

    d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div(eps mu grad u) + eps rho g
                                         - beta u + src
    d(eps)/dt + div(eps u) = 0

With eps = 1, beta = 0 and src = 0 this is exactly the single-phase solver (same code path).

Usage::

    from cfddem.cfd import (Grid, Fluid, SolverOptions, Boundaries, NoSlipWall,
                            FreeSlipWall, VelocityInlet, PressureOutlet, Periodic, GasSolver)
    grid = Grid(nx, ny, lx, ly, depth)           # uniform; cell volume dx dy depth
    bcs = Boundaries(west=NoSlipWall(), east=NoSlipWall(),
                     south=VelocityInlet(0.5, ramp_time=0.1), north=PressureOutlet(0.0))
    gas = GasSolver(grid, Fluid(rho=1.2, mu=1.8e-5, gravity=(0, -9.81)), bcs,
                    SolverOptions(), eps=eps0)
    info = gas.step(dt, eps_new, eps_old=None, beta_u=None, beta_v=None,
                    src_u=None, src_v=None)   # -> StepInfo

Arrays (numpy float64, indexed ``[i, j]``, i along x):

- ``gas.u`` ``(nx+1, ny)`` x velocity on x faces (face i at x = i dx, y = (j+1/2) dy);
  ``gas.v`` ``(nx, ny+1)`` on y faces; ``gas.p`` ``(nx, ny)`` and ``gas.eps`` at cell centres.
  Velocities are the interstitial gas velocity; superficial = eps_face * u. In a periodic
  grid ``u[nx] == u[0]``.
- ``eps_new``/``eps_old`` ``(nx, ny)``; default ``gas.eps`` (the last step's eps_new).
- ``beta_u`` ``(nx+1, ny)``, ``beta_v`` ``(nx, ny+1)``: kg/(m^3 s), enter the diagonal
  (semi-implicit drag ``-beta u``); ``src_u``, ``src_v`` same shapes, N/m^3, explicit
  (e.g. ``beta u_p``). Face control volume = cell volume (half on a boundary face). On a
  face with prescribed velocity (wall, inlet) they do not act on the gas; they enter the
  half-cell normal-momentum balance that gives the pressure gradient there.
- ``gas.cell_velocity() -> (uc, vc)`` each ``(nx, ny)``;
  ``gas.pressure_gradient() -> (dpdx (nx+1, ny), dpdy (nx, ny+1))`` in Pa/m on the faces;
  ``gas.boundary_pressure(side) -> array`` the pressure on a side's boundary faces, Pa.
- ``StepInfo``: iterations, converged, residual_u, residual_v, residual_mass, continuity
  (sum |cell imbalance| / ref_flux after the step, < ``mass_tol`` = 1e-8 guaranteed),
  ref_flux (m^3/s), pressure_iterations.
- ``dt = math.inf`` gives a steady SIMPLE solve.
- Divergence raises :class:`DivergenceError` (equation, face/cell index, dt, alpha_u,
  alpha_p); bad input raises ``ValueError``.

Settings live in :class:`Fluid` and :class:`SolverOptions` (dataclasses, SI units, documented
defaults: SIMPLEC, alpha_u 0.8, alpha_p 1, van Leer, implicit Euler (``time_scheme="bdf2"``
for second order), pressure by splu up to 120,000 cells and pyamg above, the
pressure-correction matrix with its factors kept while its coefficients move < 20 %,
momentum by symmetric Gauss-Seidel sweeps, tol 1e-6, mass_tol 1e-8). Validation and
measured numbers: ``validation/cfd/README.md``. Modules: ``grid`` (mesh), ``boundary``
(conditions), ``momentum`` (numba assembly kernels: per step and per iteration, upwind + van
Leer deferred correction), ``pressure`` (continuity and the pressure-correction equation,
numpy reference forms and numba kernels), ``linear`` (fixed-pattern CSR, Gauss-Seidel
sweeps, pyamg / splu / BiCGStab), ``solver`` (SIMPLE/SIMPLEC loop), ``ghia`` (cavity
reference data).
"""

from ..errors import DivergenceError
from .boundary import (
    Boundaries,
    FreeSlipWall,
    NoSlipWall,
    Periodic,
    PressureOutlet,
    VelocityInlet,
)
from .grid import Grid
from .options import Fluid, SolverOptions
from .solver import GasSolver, StepInfo

__all__ = [
    "Boundaries",
    "DivergenceError",
    "Fluid",
    "FreeSlipWall",
    "GasSolver",
    "Grid",
    "NoSlipWall",
    "Periodic",
    "PressureOutlet",
    "SolverOptions",
    "StepInfo",
    "VelocityInlet",
]
