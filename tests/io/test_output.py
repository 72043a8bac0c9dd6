"""VTK series + .pvd read back as one time series with pyvista; monitors, JSON, schedules,
off-screen snapshot."""

import csv
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from cfddem.config import ConfigError
from cfddem.io.atomic import write_json
from cfddem.io.records import MonitorLog, read_monitors
from cfddem.io.schedule import Schedule
from cfddem.io.snapshot import bed_snapshot
from cfddem.io.vtk import VtkSeries, grid_mesh, particle_mesh


def frames(n=5):
    rng = np.random.default_rng(0)
    for k in range(n):
        pos = rng.uniform(0, 0.01, (7, 3))
        yield 1e-3 * k, pos, rng.normal(size=(7, 3)), rng.normal(size=(7, 3))


def test_particle_and_grid_series_read_back_as_time_series(tmp_path):
    pv = pytest.importorskip("pyvista")
    parts = VtkSeries(tmp_path, "particles")
    gas = VtkSeries(tmp_path, "gas")
    xf, yf = np.linspace(0, 0.01, 4), np.linspace(0, 0.02, 6)
    for t, pos, vel, f in frames():
        parts.write(t, particle_mesh(pos, np.arange(7), np.full(7, 1e-4), vel, f))
        eps = np.full((3, 5), 0.5 + t)
        vel_c = np.zeros((3, 5, 3))
        vel_c[..., 1] = t
        gas.write(t, grid_mesh(xf, yf, 2e-3, {"eps": eps, "pressure": eps * 2,
                                              "velocity": vel_c}))
    root = ET.parse(parts.pvd).getroot()
    assert root.get("type") == "Collection"
    assert [float(d.get("timestep")) for d in root.iter("DataSet")] == pytest.approx(
        [0, 1e-3, 2e-3, 3e-3, 4e-3])

    reader = pv.get_reader(str(parts.pvd))
    assert reader.time_values == pytest.approx([0, 1e-3, 2e-3, 3e-3, 4e-3])
    reader.set_active_time_value(3e-3)
    mesh = reader.read()[0]
    assert mesh.n_points == 7
    for name in ("id", "radius", "velocity", "force"):
        assert name in mesh.point_data
    _, pos3, vel3, f3 = list(frames())[3]  # the frame written at t = 3e-3, read back
    assert np.allclose(mesh.points, pos3, rtol=1e-6) and np.array_equal(
        mesh.point_data["id"], np.arange(7))
    assert np.allclose(mesh.point_data["velocity"], vel3, rtol=1e-6)
    assert np.allclose(mesh.point_data["force"], f3, rtol=1e-6)

    greader = pv.get_reader(str(gas.pvd))
    greader.set_active_time_value(4e-3)
    g = greader.read()[0]
    assert g.n_cells == 15
    assert np.allclose(g.cell_data["eps"], 0.504)
    assert np.allclose(g.cell_data["velocity"][:, 1], 4e-3)
    assert g.bounds[5] == pytest.approx(2e-3)


def test_grid_mesh_cell_order_matches_ij():
    xf, yf = np.linspace(0, 3, 4), np.linspace(0, 2, 3)
    a = np.arange(6, dtype=float).reshape(3, 2)
    m = grid_mesh(xf, yf, 1.0, {"a": a})
    hexa = m.cells[0].data
    centres = m.points[hexa].mean(axis=1)
    for (i, j), val in np.ndenumerate(a):
        k = int(np.argmin(np.abs(centres[:, 0] - (i + 0.5)) + np.abs(centres[:, 1] - (j + 0.5))))
        assert m.cell_data["a"][0][k] == val


def test_monitors_and_json(tmp_path):
    log = MonitorLog(tmp_path / "monitors.csv", ["time", "dp"])
    log.write({"time": 0.0, "dp": 1.5})
    log.write({"time": 1e-3, "dp": np.float64(2.5)})
    with pytest.raises(KeyError):
        log.write({"time": 2e-3})
    with open(tmp_path / "monitors.csv") as f:
        rows = list(csv.DictReader(f))
    assert [float(r["dp"]) for r in rows] == [1.5, 2.5]
    cols = read_monitors(tmp_path / "monitors.csv")
    assert list(cols) == ["time", "dp"] and cols["dp"].tolist() == [1.5, 2.5]
    write_json(tmp_path / "s.json", {"a": np.float64(1.0), "b": np.arange(3), "c": {"d": (1, 2)}})
    assert json.loads((tmp_path / "s.json").read_text()) == {"a": 1.0, "b": [0, 1, 2],
                                                           "c": {"d": [1, 2]}}


def test_schedules():
    s = Schedule.from_table("output.every", {"steps": 3})
    assert [k for k in range(10) if s.due(k, k * 0.1)] == [0, 3, 6, 9]
    s = Schedule.from_table("output.every", {"time": 1e-3})
    dt = 3e-4
    fired = [k for k in range(20) if s.due(k, k * dt, dt)]
    assert fired == [0, 4, 7, 10, 14, 17]  # first step at or past each multiple of 1 ms
    s = Schedule(time=1e-3)
    assert [k for k in range(12) if s.due(k, k * 1e-4, 1e-4)] == [0, 10]  # exact multiples
    for bad in ({"time": -1.0}, {"steps": 0}, {"time": 1e-3, "steps": 2}, {"every": 3}):
        with pytest.raises(ConfigError, match="output.every"):
            Schedule.from_table("output.every", bad)


def test_offscreen_snapshot(tmp_path):
    pytest.importorskip("pyvista")
    xf, yf = np.linspace(0, 0.01, 6), np.linspace(0, 0.02, 11)
    g = grid_mesh(xf, yf, 1e-3, {"eps": np.linspace(0.4, 1, 50).reshape(5, 10)})
    rng = np.random.default_rng(1)
    pos = np.column_stack([rng.uniform(0, 0.01, 50), rng.uniform(0, 0.01, 50),
                           np.full(50, 5e-4)])
    path = bed_snapshot(tmp_path / "bed.png", pos, np.full(50, 4e-4), grid_mesh=g,
                        color_by=pos[:, 1], window_size=(200, 300))
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000
