"""Output: VTK time series (meshio) indexed by .pvd files, monitors CSV, summary JSON, resolved
configuration, off-screen PNG snapshots (pyvista), and the schedules they run on."""
