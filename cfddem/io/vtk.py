"""VTK time series written with meshio, each indexed by a ParaView ``.pvd`` collection.

A :class:`VtkSeries` writes ``<name>_<NNNNNN>.vtu`` files and rewrites ``<name>.pvd`` after
every file; both are written aside and renamed (:mod:`cfddem.io.atomic`), so after a stop at
any moment, even SIGKILL, the collection parses and lists only complete files: ParaView opens
the ``.pvd`` as one animated dataset whose time values are the simulated times.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

from ..errors import OutputError
from .atomic import atomic_path


def write_pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    """Write a ParaView collection file listing ``(time, relative file name)`` entries."""
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for t, name in entries:
        ET.SubElement(coll, "DataSet", timestep=repr(float(t)), group="", part="0", file=name)
    ET.indent(root)
    with atomic_path(path) as tmp:
        ET.ElementTree(root).write(tmp, encoding="utf-8", xml_declaration=True)


class VtkSeries:
    """One time series of meshio meshes in ``out_dir``, indexed by ``out_dir/<name>.pvd``."""

    def __init__(self, out_dir: str | Path, name: str):
        self.dir = Path(out_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.name = name
        self.entries: list[tuple[float, str]] = []

    def resume(self, n_entries: int) -> None:
        """Restart: keep the first ``n_entries`` files listed in the existing ``.pvd`` (those
        written up to the checkpoint), so the next file continues the numbering."""
        root = ET.parse(self.pvd).getroot()
        sets = root.find("Collection").findall("DataSet")
        if len(sets) < n_entries:
            raise OutputError(f"{self.pvd}: lists {len(sets)} files, fewer than the "
                              f"{n_entries} the checkpoint expects", where=str(self.pvd))
        self.entries = [(float(d.get("timestep")), d.get("file")) for d in sets[:n_entries]]
        write_pvd(self.pvd, self.entries)

    @property
    def pvd(self) -> Path:
        return self.dir / f"{self.name}.pvd"

    def write(self, t: float, mesh: meshio.Mesh) -> Path:
        """Write ``mesh`` as the series' next file at simulated time ``t`` [s]."""
        fname = f"{self.name}_{len(self.entries):06d}.vtu"
        with atomic_path(self.dir / fname) as tmp:
            mesh.write(tmp, file_format="vtu", binary=True)
        self.entries.append((t, fname))
        write_pvd(self.pvd, self.entries)
        return self.dir / fname


def particle_mesh(pos, pid, radius, velocity, force) -> meshio.Mesh:
    """Particles as VTK vertices with point data id, radius [m], velocity [m/s], force [N]."""
    n = pos.shape[0]
    return meshio.Mesh(
        np.ascontiguousarray(pos, dtype=np.float64),
        [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
        point_data={"id": np.asarray(pid, dtype=np.int64), "radius": np.asarray(radius),
                    "velocity": np.ascontiguousarray(velocity),
                    "force": np.ascontiguousarray(force)})


def grid_mesh(xf, yf, depth, cell_data) -> meshio.Mesh:
    """Gas cells as hexahedra spanning the depth [0, depth] (one through the depth).

    ``cell_data`` maps names to arrays of shape (nx, ny) (scalars) or (nx, ny, k) (vectors),
    indexed [i, j] like the gas solver's cell arrays."""
    nx, ny = len(xf) - 1, len(yf) - 1
    zs = np.array([0.0, depth])
    X, Y, Z = np.meshgrid(xf, yf, zs, indexing="ij")
    points = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])

    def node(i, j, k):
        return (i * (ny + 1) + j) * 2 + k

    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    i, j = i.ravel(), j.ravel()
    hexa = np.column_stack([node(i, j, 0), node(i + 1, j, 0), node(i + 1, j + 1, 0),
                            node(i, j + 1, 0), node(i, j, 1), node(i + 1, j, 1),
                            node(i + 1, j + 1, 1), node(i, j + 1, 1)])
    data = {}
    for name, a in cell_data.items():
        a = np.asarray(a, dtype=np.float64)
        data[name] = [a.reshape(nx * ny, *a.shape[2:])]
    return meshio.Mesh(points, [("hexahedron", hexa)], cell_data=data)
