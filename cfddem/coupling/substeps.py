"""DEM sub-steps per CFD step, from the two time-step limits."""

from __future__ import annotations

import math


def dem_substeps(dt_cfd: float, dt_dem_max: float,
                 override: int | None = None) -> tuple[int, float]:
    """Return ``(n, dt_dem)``: the DEM takes ``n`` steps of ``dt_dem = dt_cfd / n`` per CFD step.

    ``n = ceil(dt_cfd / dt_dem_max)`` unless ``override`` is given (``coupling.dem_substeps``);
    an override that makes ``dt_dem`` exceed the DEM limit raises ValueError naming the limit.

    Parameters
    ----------
    dt_cfd : float
        CFD time step [s].
    dt_dem_max : float
        Largest stable DEM step [s] (the DEM's contact-time / Rayleigh limit times its safety).
    """
    if dt_cfd <= 0 or dt_dem_max <= 0:
        raise ValueError("dem_substeps: time steps must be > 0")
    if override is None:
        n = max(1, math.ceil(dt_cfd / dt_dem_max * (1.0 - 1e-12)))
    else:
        n = int(override)
        if n < 1:
            raise ValueError(f"coupling.dem_substeps = {override}: must be >= 1")
        if dt_cfd / n > dt_dem_max * (1.0 + 1e-12):
            raise ValueError(f"coupling.dem_substeps = {n}: DEM step {dt_cfd / n:.3g} s exceeds "
                             f"the DEM limit {dt_dem_max:.3g} s; use at least "
                             f"{math.ceil(dt_cfd / dt_dem_max)} or leave it unset")
    return n, dt_cfd / n

