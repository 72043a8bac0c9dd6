"""A case from Python: load, change, check and run a case directory as ``cfddem`` does.

``cfddem check`` and ``cfddem run`` are thin layers over this module: :meth:`Case.check`
returns what ``check`` prints, and :func:`run_case` is the one function both ``cfddem run``
and :meth:`Case.run` call (the output-folder lock, the clearing of an earlier run, the
SIGINT / SIGTERM handling of :mod:`cfddem.signals` and the status written to
``summary.json``).

Example
-------
>>> import cfddem
>>> case = cfddem.Case.load("cases/fcc_bed")
>>> case.set(**{"inlet.velocity": 0.004, "run.end_time": 0.002})  # doctest: +SKIP
>>> run = case.run(out="runs/fcc")                                  # doctest: +SKIP
>>> run.passages(columns=["st", "e"])                               # doctest: +SKIP
"""

from __future__ import annotations

import inspect
import json
import sys
import threading
from dataclasses import dataclass
from pathlib import Path

from . import signals
from .config import ConfigError
from .config.keys import apply_overrides, resolve, set_keys
from .config.loader import read_case_toml
from .errors import Interrupted, OutputError
from .io.atomic import write_json
from .io.checkpoint import RESTART_FREE_KEYS
from .io.outdir import OutputLock, clear_previous
from .results import RunOutput
from .scenes import scene_module

RESTART_KEYS = tuple(f"{s}.{k}" for s, k in RESTART_FREE_KEYS)
"""The dotted keys a restart may change (:data:`cfddem.io.checkpoint.RESTART_FREE_KEYS`)."""


@dataclass(frozen=True)
class CheckReport:
    """What ``cfddem check`` prints, as data.

    Attributes
    ----------
    case : str
        The case as it was given (a directory or a case.toml path).
    scene : str
        The scene kind (``case.scene``: ``"bed"`` or ``"pair"``).
    lines : tuple of str
        The active physics, each line saying why a part is on or off, then the set-up checks
        (DEM step, resources, inlet, grid, time).
    """

    case: str
    scene: str
    lines: tuple[str, ...]

    def __str__(self) -> str:
        return "\n".join([f"{self.case}: valid ({self.scene} scene)"]
                         + ["  " + line for line in self.lines])


class Case:
    """A case directory with its ``case.toml`` table and the changes made to it.

    Every change is validated at once against the scene's schema (:mod:`cfddem.config`), so a
    misspelt key or a value out of range raises :class:`cfddem.config.ConfigError` naming the
    dotted key and the allowed values, before any work starts.

    Parameters
    ----------
    case_dir : str or Path
        The directory of the case (where ``initial_bed.npz`` or ``bed.positions_file`` are
        looked up).
    table : dict
        The raw case table (as read from ``case.toml``).
    name : str, optional
        How the case is named in messages (default: ``case_dir``).
    """

    def __init__(self, case_dir, table: dict, name: str | None = None):
        self.dir = Path(case_dir)
        self.name = name or str(case_dir)
        self._table = apply_overrides(table, [])  # a copy
        self._module = scene_module(self._table)
        self._config = resolve(self._table, self._module.SCHEMA)

    @classmethod
    def load(cls, path, overrides=()) -> Case:
        """Read a case directory (or its case.toml). ``overrides``: ``KEY=VALUE`` strings read
        as ``cfddem run --set`` reads them (values are TOML)."""
        case_dir, table = read_case_toml(path)
        return cls(case_dir, apply_overrides(table, list(overrides)), name=str(path))

    def set(self, **values) -> Case:
        """Set dotted keys to Python values, e.g. ``case.set(**{"inlet.velocity": 0.004})``;
        returns the case. Raises ConfigError naming the key (the case is then unchanged)."""
        table = set_keys(self._table, values)
        module = scene_module(table)
        self._config = resolve(table, module.SCHEMA)
        self._table, self._module = table, module
        return self

    @property
    def scene(self) -> str:
        """The scene kind, ``case.scene``."""
        return self._config["case"]["scene"]

    @property
    def config(self) -> dict:
        """The resolved configuration: every key of the schema, defaults filled in (a copy)."""
        return json.loads(json.dumps(self._config))

    def check(self) -> CheckReport:
        """Every set-up check of a run (cross-key rules, DEM step, packing, resources), and
        the active physics with the reason for each part; what ``cfddem check`` prints.
        Raises ConfigError for a case that cannot run."""
        describe = self._module.describe
        # the bed scene checks the files a case names (bed.positions_file) in its directory
        takes_dir = "case_dir" in inspect.signature(describe).parameters
        lines = describe(self._config, self.dir) if takes_dir else describe(self._config)
        return CheckReport(self.name, self.scene, tuple(lines))

    def run(self, out=None, restart=None, progress: bool | None = None):
        """Run the case; returns its :class:`Run`.

        Parameters
        ----------
        out : str or Path, optional
            Output folder (default: ``<case>/output``). An earlier run's outputs in it are
            cleared, unless ``restart``.
        restart : True, str or Path, optional
            Continue from the newest checkpoint in ``out`` (``True``) or from a checkpoint
            file; only :data:`RESTART_KEYS` may differ from the checkpointed run.
        progress : bool, optional
            Show the progress bar (``run.progress``; tqdm's notebook bar in Jupyter).

        Notes
        -----
        A run stopped by ``run.max_steps`` / ``run.max_wall_time`` returns with status
        ``paused`` (continue with :meth:`Run.restart`). An unstable run raises
        :class:`cfddem.errors.SimulationStopped`; SIGINT (the notebook's interrupt) or SIGTERM
        stop the run at the next CFD step and raise :class:`cfddem.errors.Interrupted`,
        leaving ``summary.json`` status ``interrupted`` and every file whole
        (``cfddem.Run.open(out)`` reads them).
        """
        if progress is not None:
            self.set(**{"run.progress": bool(progress)})
        out_dir = Path(out) if out is not None else self.dir / "output"
        run_case(self, out_dir, restart="latest" if restart is True else restart)
        return Run(out_dir)

    def __repr__(self) -> str:
        return f"Case({self.name!r}, scene={self.scene!r})"


def _read_summary(out: Path) -> dict:
    try:
        return json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        return {}


def _close_summary(out: Path, case_dir: Path, status: str, message: str = "",
                   summary: dict | None = None) -> None:
    """Mark the summary of a run whose scene wrote none (``summary``: what the scene
    returned) or that ended before its scene did, and name the case directory in it."""
    old = _read_summary(out)
    if old.get("status") in (None, "running"):
        new = {**(summary or {}), "status": status}
        if message:
            new["message"] = message
    else:
        new = dict(old)
    new.setdefault("case", str(case_dir.resolve()))
    if new != old:
        try:
            write_json(out / "summary.json", new)
        except OSError:
            pass  # the disk may be what failed; the raised error still says why


def run_case(case: Case, out_dir, restart: str | None = None) -> dict:
    """Run ``case`` into ``out_dir`` and return the scene's summary (the path ``cfddem run``
    and :meth:`Case.run` share).

    The folder is locked for the run and cleared of an earlier run's outputs (said on
    stderr); ``restart`` (``"latest"`` or a checkpoint file) continues the run in it instead.
    SIGINT / SIGTERM are handled by :mod:`cfddem.signals` (in the main thread). Whatever ends
    the run, ``summary.json`` says how: ``completed``, ``paused``, ``unstable``,
    ``interrupted`` or ``failed``, and names the case directory (``case``).
    """
    module, config = case._module, case._config
    if restart is not None and "restart" not in inspect.signature(module.run).parameters:
        raise ConfigError(f"--restart: the {case.scene!r} scene writes no checkpoints "
                          "(allowed only for scene = 'bed')")
    out = Path(out_dir)
    main = threading.current_thread() is threading.main_thread()
    previous = signals.install() if main else None  # signal handlers live in the main thread
    try:
        with OutputLock(out):
            if restart is None:
                n = clear_previous(out)
                if n:
                    print(f"output: {out} held an earlier run: cleared its {n} output "
                          "file(s)", file=sys.stderr)
            else:
                for tmp in out.glob(".*.tmp"):  # writes cut off by a kill
                    tmp.unlink(missing_ok=True)
            write_json(out / "summary.json", {"status": "running",
                                              "case": str(case.dir.resolve())})
            write_json(out / "config.resolved.json", config)
            try:
                if restart is not None:
                    summary = module.run(case.dir, config, out, restart=restart)
                else:
                    summary = module.run(case.dir, config, out)
            except Interrupted as exc:
                if not exc.where:
                    done = _read_summary(out).get("status") in ("completed", "unstable")
                    exc.where = (f"after the run ended (its outputs in {out} are complete)"
                                 if done else "during set-up, before the first CFD step")
                _close_summary(out, case.dir, "interrupted", str(exc))
                raise
            except BaseException as exc:  # ConfigError, OSError, ...: the caller reports it
                _close_summary(out, case.dir, "failed", f"{type(exc).__name__}: {exc}")
                raise
            _close_summary(out, case.dir, "completed", summary=summary)
    finally:
        if previous is not None:
            signals.restore(previous)
    return summary


class Run(RunOutput):
    """The output folder of a run (:class:`cfddem.results.RunOutput`: summary, tables, frames,
    pair theory), and its continuation from the newest checkpoint."""

    def restart(self, progress: bool | None = None, **run_keys) -> Run:
        """Continue the run from its newest checkpoint into the same folder; returns it.

        ``run_keys``: new run limits, by their names in the ``[run]`` section: ``end_time``
        [s], ``max_steps`` (CFD steps of this invocation), ``max_wall_time`` [s] (None:
        unset). The outputs continue those of the run, bit for bit as if it had not
        stopped. Raises ConfigError for any other key."""
        values = {f"run.{k}": v for k, v in run_keys.items()}
        if progress is not None:
            values["run.progress"] = bool(progress)
        bad = sorted(set(values) - set(RESTART_KEYS))
        if bad:
            raise ConfigError(f"{bad[0]}: cannot change on a restart; allowed: "
                              + ", ".join(RESTART_KEYS), key=bad[0])
        if self.case_dir is None:
            raise OutputError(f"{self.path}: summary.json names no case directory",
                              where=str(self.path))
        case = Case(self.case_dir, self.config).set(**values)
        run_case(case, self.path, restart="latest")
        return self
