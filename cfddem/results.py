"""A run's output folder from Python: summary, tables, frames, theory.

:class:`RunOutput` (``cfddem.Run``, which adds ``restart``: :class:`cfddem.case.Run`) reads
what a run wrote (``cfddem run`` or :meth:`cfddem.case.Case.run`) and
knows the layouts, so an analysis starts from data, not from file names:

==================  =====================================  ===================================
attribute           file                                   as
==================  =====================================  ===================================
``summary``         ``summary.json``                       dict
``config``          ``config.resolved.json``               dict (every key, defaults filled)
``monitors``        ``monitors.csv``                       pandas.DataFrame
``passages()``      ``passages/part-*.parquet``            pandas.DataFrame (chosen columns,
                                                           rows filtered while reading)
``passage_dataset`` ``passages/``                          pyarrow.dataset.Dataset (lazy)
``agglomerates``    ``agglomerates.csv``                   pandas.DataFrame
``particles``       ``particles.pvd`` + ``.vtu``           :class:`Frames` of pyvista meshes
``gas``             ``gas.pvd`` + ``.vtu``                 :class:`Frames` of pyvista meshes
``checkpoints``     ``checkpoint_*.npz``                   list of paths, oldest first
==================  =====================================  ===================================

Every table carries its units in ``frame.attrs["units"]`` (column -> SI unit; ``"-"``
dimensionless, ``""`` ids, flags and names), from the writers' own definitions
(:data:`cfddem.bed.scene.MONITOR_UNITS`, :data:`cfddem.agglomeration.passages.UNITS`,
:data:`cfddem.agglomeration.graph.SAMPLE_UNITS`).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from .errors import OutputError

LIFETIME_UNITS = {"agglomerate": "", "born": "s", "died": "s", "lifetime": "s", "alive": "",
                  "largest": "-"}
SIZE_UNITS = {"time": "s", "size": "-", "count": "-"}


def _with_units(frame: pd.DataFrame, units: dict) -> pd.DataFrame:
    frame.attrs["units"] = {c: units[c] for c in frame.columns if c in units}
    return frame


class Frames(Sequence):
    """A VTK time series (a ``.pvd`` file and its ``.vtu`` frames): ``frames[i]`` is the
    i-th frame as a pyvista mesh, ``frames.times`` their times [s], ``frames.at(t)`` the
    frame nearest to time ``t``. Coordinates: x across, y up, z through the depth [m]."""

    def __init__(self, pvd: Path):
        import pyvista

        self.path = Path(pvd)
        if not self.path.is_file():
            raise OutputError(f"{self.path}: no such VTK series (output.vtk = false, or the "
                              "run wrote no frame yet)", where=str(self.path))
        self._datasets = pyvista.get_reader(str(self.path)).datasets

    @property
    def times(self) -> np.ndarray:
        """The frames' simulated times [s]."""
        return np.array([d.time for d in self._datasets], dtype=float)

    def __len__(self) -> int:
        return len(self._datasets)

    def __getitem__(self, i):
        import pyvista

        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        return pyvista.read(self.path.parent / self._datasets[i].path)  # relative to the .pvd

    def at(self, time: float):
        """The frame whose time is nearest to ``time`` [s]."""
        return self[int(np.argmin(np.abs(self.times - time)))]

    def __repr__(self) -> str:
        t = self.times
        span = f", t = {t[0]:.4g}-{t[-1]:.4g} s" if len(t) else ""
        return f"Frames({self.path.name}: {len(self)} frames{span})"


class RunOutput:
    """The output folder of a run.

    Every attribute reads the files when it is asked for, so a Run opened on a folder that
    is still being written sees its latest state.

    Parameters
    ----------
    path : str or Path
        The output folder (``cfddem run --out``; ``<case>/output`` by default).
    """

    def __init__(self, path):
        self.path = Path(path)
        if not (self.path / "summary.json").is_file():
            raise OutputError(f"{self.path}: no summary.json (not the output folder of a "
                              "cfddem run)", where=str(self.path))

    @classmethod
    def open(cls, path) -> RunOutput:
        """The run whose output folder is ``path``."""
        return cls(path)

    # --- what the run is -------------------------------------------------------------
    @property
    def summary(self) -> dict:
        """``summary.json``: status, message, run figures (wall times, DEM / CFD / coupling
        split), final bed figures and, with a passage record, its summary figures."""
        return json.loads((self.path / "summary.json").read_text())

    @property
    def status(self) -> str:
        """``running``, ``completed``, ``paused``, ``unstable``, ``interrupted`` or
        ``failed``."""
        return self.summary.get("status", "unknown")

    @property
    def config(self) -> dict:
        """The resolved configuration of the run (``config.resolved.json``)."""
        return json.loads((self.path / "config.resolved.json").read_text())

    @property
    def scene(self) -> str:
        """The scene kind (``case.scene``)."""
        return self.config["case"]["scene"]

    @property
    def case_dir(self) -> Path | None:
        """The case directory the run was started from (``summary.json`` ``case``)."""
        case = self.summary.get("case")
        return Path(case) if case else None

    # --- tables ----------------------------------------------------------------------
    def _csv(self, name: str, units: dict) -> pd.DataFrame:
        path = self.path / name
        if not path.is_file():
            raise OutputError(f"{path}: not written by this run", where=str(path))
        return _with_units(pd.read_csv(path), units)

    @property
    def monitors(self) -> pd.DataFrame:
        """``monitors.csv``, one row per monitor sample; units in ``.attrs["units"]``
        (:data:`cfddem.bed.scene.MONITOR_UNITS`)."""
        from .bed.scene import MONITOR_UNITS

        return self._csv("monitors.csv", MONITOR_UNITS)

    @property
    def agglomerates(self) -> pd.DataFrame:
        """``agglomerates.csv``, one row per sample of the bond graph
        (:data:`cfddem.agglomeration.graph.SAMPLE_UNITS`)."""
        from .agglomeration.graph import SAMPLE_UNITS

        return self._csv("agglomerates.csv", SAMPLE_UNITS)

    @property
    def agglomerate_sizes(self) -> pd.DataFrame:
        """``agglomerate_sizes.csv``: per sample time [s], the count of clusters of each size
        (in particles, singles included)."""
        return self._csv("agglomerate_sizes.csv", SIZE_UNITS)

    @property
    def agglomerate_lifetimes(self) -> pd.DataFrame:
        """``agglomerate_lifetimes.csv``: per agglomerate id, born, died (NaN: alive at the
        end), lifetime [s], alive, largest size (particles)."""
        return self._csv("agglomerate_lifetimes.csv", LIFETIME_UNITS)

    @property
    def passage_dataset(self):
        """The passage record as a :class:`pyarrow.dataset.Dataset`: nothing is read until
        it is scanned (``to_table(columns=..., filter=...)``, ``to_batches()``)."""
        import pyarrow.dataset as ds

        folder = self.path / "passages"
        parts = sorted(folder.glob("part-*.parquet"))
        if not parts:
            raise OutputError(f"{folder}: no passage record (passages.record is off, or the "
                              "run wrote none yet)", where=str(folder))
        return ds.dataset([str(p) for p in parts], format="parquet")

    def passages(self, columns: list[str] | None = None, filter=None,
                 clean: bool = False) -> pd.DataFrame:
        """The passage record as a DataFrame, reading only ``columns`` (default: all) and
        the rows that pass ``filter`` (a :mod:`pyarrow.compute` expression, e.g.
        ``pyarrow.compute.field("st") > 1``), part by part.

        ``clean``: only the passages the isolated-pair theory describes
        (:func:`cfddem.agglomeration.passages.clean`: approached, no third body, near
        head-on, closed, particle pairs). Units in ``.attrs["units"]``
        (:data:`cfddem.agglomeration.passages.UNITS`)."""
        from .agglomeration import passages as ps

        need = None
        if columns is not None:
            need = list(dict.fromkeys(list(columns) + (
                ["v_in", "third", "impact_cos", "outcome", "wall"] if clean else [])))
        frame = self.passage_dataset.to_table(columns=need, filter=filter).to_pandas()
        if clean:
            frame = ps.clean(frame)
            if columns is not None:
                frame = frame[list(columns)]
        return _with_units(frame.reset_index(drop=True), ps.UNITS)

    # --- frames ----------------------------------------------------------------------
    @property
    def particles(self) -> Frames:
        """The particle frames (``particles.pvd``): points with ``radius``, ``velocity``,
        ``force``, ``fluid_force``, ``gas_velocity`` and, with a passage record,
        ``agglomerate`` (-1: single)."""
        return Frames(self.path / "particles.pvd")

    @property
    def gas(self) -> Frames:
        """The gas frames (``gas.pvd``): cells with ``eps``, ``pressure``, ``velocity``."""
        return Frames(self.path / "gas.pvd")

    # --- the isolated-pair theory of the run ------------------------------------------
    def pair_setting(self):
        """The isolated pair of the bed's mean radius with the bed's near-contact law and
        parameters (:class:`cfddem.agglomeration.theory.PairSetting`), the setting of the
        theory curve in ``passages.png``."""
        from .bed import build
        from .bed.schema import SCHEMA
        from .config.typed import typed

        if self.scene != "bed":
            raise OutputError(f"{self.path}: a {self.scene!r} run; the pair setting is that of "
                              "a bed's passage record", where=str(self.path))
        cfg = typed(self.config, SCHEMA)
        return build.pair_setting(cfg, build.physics(cfg))

    def pair_e(self, st) -> np.ndarray:
        """The isolated pair's restitution e(St) at the Stokes numbers ``st`` (0 where it is
        captured), by exact integration of the law the bed ran
        (:func:`cfddem.agglomeration.theory.restitution_curve`)."""
        from .agglomeration.theory import restitution_curve

        return restitution_curve(self.pair_setting(), np.atleast_1d(st))

    def pair_critical_stokes(self) -> dict:
        """``{'st_c': St_c*, 'st_e': St_e*}`` of the isolated pair
        (:func:`cfddem.agglomeration.theory.critical_stokes`, eqs. 22-25)."""
        from .agglomeration.theory import critical_stokes

        return critical_stokes(self.pair_setting())

    # --- continuing -----------------------------------------------------------------
    @property
    def checkpoints(self) -> list[Path]:
        """The checkpoints in the folder, oldest first."""
        from .io.checkpoint import list_checkpoints

        return list_checkpoints(self.path)

    def __repr__(self) -> str:
        return f"Run({str(self.path)!r}, status={self.status!r})"
