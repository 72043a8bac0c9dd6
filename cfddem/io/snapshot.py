"""Off-screen PNG snapshot of a bed with pyvista (no display needed: VTK's EGL/OSMesa window)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomic import atomic_path


def bed_snapshot(path: str | Path, pos, radius, grid_mesh=None, color_by=None,
                 scalar="eps", window_size=(800, 1000)) -> Path:
    """Render particles (spheres, coloured by ``color_by`` values if given) in front of the gas
    cells coloured by ``scalar``, viewed along the depth, and save a PNG."""
    import PIL.Image
    import pyvista as pv

    pv.OFF_SCREEN = True
    pl = pv.Plotter(off_screen=True, window_size=list(window_size))
    if grid_mesh is not None:
        g = pv.from_meshio(grid_mesh)
        pl.add_mesh(g, scalars=scalar, cmap="viridis", opacity=0.6,
                    scalar_bar_args={"title": scalar})
    cloud = pv.PolyData(np.ascontiguousarray(pos, dtype=np.float64))
    cloud["radius"] = np.asarray(radius, dtype=np.float64)
    if color_by is not None:
        cloud["c"] = np.asarray(color_by, dtype=np.float64)
    glyphs = cloud.glyph(scale="radius", geom=pv.Sphere(radius=1.0, theta_resolution=10,
                                                        phi_resolution=10), orient=False)
    if color_by is not None:
        pl.add_mesh(glyphs, scalars="c", cmap="coolwarm", show_scalar_bar=False)
    else:
        pl.add_mesh(glyphs, color="tan")
    pl.view_xy()
    pl.camera.zoom(1.1)
    image = pl.screenshot(return_img=True)
    pl.close()
    with atomic_path(path) as tmp:
        PIL.Image.fromarray(image).save(tmp, format="PNG")
    return Path(path)
