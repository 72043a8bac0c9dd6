"""Loop kernels for the fluid forces on particles (model A: drag + pressure gradient).

Sign conventions: ``F_i = beta_p,i (u(x_i) - v_i) - V_p,i grad p(x_i)``. The gas solver carries
gravity in its momentum equation, so its pressure holds the hydrostatic head and ``-V_p grad p``
includes the buoyancy (model A of Zhou et al., J. Fluid Mech. 661, 2010, set II). The depth
component of the drag (the gas has no velocity through the depth) acts on the particle only.
"""

from __future__ import annotations

import math

from numba import njit

from ..physics.drag import drag_beta_p


@njit(cache=True)
def drag_coefficients(law, eps_p, ug_p, vg_p, vel, ax, ay, az, radius, rho_f, mu, out):
    """out[p] = beta_p [kg/s] of drag law ``law`` at the particle's eps and 3D slip speed
    (gas velocity (ug_p, vg_p) in the grid plane, zero through the depth)."""
    for p in range(vel.shape[0]):
        du = ug_p[p] - vel[p, ax]
        dv = vg_p[p] - vel[p, ay]
        dw = -vel[p, az] if az >= 0 else 0.0
        slip = math.sqrt(du * du + dv * dv + dw * dw)
        out[p] = drag_beta_p(law, eps_p[p], slip, 2.0 * radius[p], rho_f, mu)


@njit(cache=True)
def fluid_forces(beta_p, ug_p, vg_p, dpdx_p, dpdy_p, vel, ax, ay, az, radius, drag, total):
    """Drag (N, 3) and total fluid force (N, 3) [N]: drag + pressure gradient (with buoyancy)."""
    for p in range(vel.shape[0]):
        v_p = 4.0 / 3.0 * math.pi * radius[p] ** 3
        drag[p, ax] = beta_p[p] * (ug_p[p] - vel[p, ax])
        drag[p, ay] = beta_p[p] * (vg_p[p] - vel[p, ay])
        if az >= 0:
            drag[p, az] = -beta_p[p] * vel[p, az]
        for c in range(3):
            total[p, c] = drag[p, c]
        total[p, ax] -= v_p * dpdx_p[p]
        total[p, ay] -= v_p * dpdy_p[p]
