"""The bed scene's set-up: one frozen object built once from the typed configuration, read by
``check`` (through ``describe``), the preflight and ``run``, so that no stage types the
configuration again, reads the positions file twice or rebuilds the contact model.

:func:`bed_setup` runs the checks that need one key or a few (:func:`cfddem.bed.build.check`),
builds the contact models and reads and checks ``bed.positions_file``; the checks that weigh
the whole set-up against the grid, the machine and the DEM step are
:func:`cfddem.bed.preflight.preflight`'s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError
from ..config.typed import typed
from ..dem import ContactModel
from ..io.schedule import Schedule
from . import build
from .initial import file_positions
from .schema import SCHEMA


@dataclass(frozen=True)
class BedSetup:
    """The physical set-up of a validated bed configuration (SI).

    Attributes
    ----------
    cfg : cfddem.bed.build.CaseConfig
        The typed, frozen configuration.
    physics : cfddem.bed.build.Physics
        Material constants and the active physics, each with its reason.
    depth : float
        Thickness of the gas cells [m] (:func:`cfddem.bed.build.depth`).
    near_on, recording : bool
        The near-contact forces are on; passages and agglomerates are recorded.
    schedules : dict of str to Schedule
        The output schedules (``vtk``, ``monitors``, ``checkpoint``, ``passages``,
        ``agglomerates``).
    inlet_profile, jet_profile : callable
        Superficial inlet and jet velocity [m/s] as functions of time [s].
    jet_faces : ndarray of bool, (domain.nx,)
        The inlet faces in the central jet.
    contact_model : cfddem.dem.ContactModel
        The contact chain of the run.
    settling_model : cfddem.dem.ContactModel or None
        The chain of the gas-free settling of the initial bed (``bed.method = 'settle'``;
        None otherwise).
    positions : (ndarray (N, 3), ndarray (N,)) or None
        ``(x, radius)`` [m] of ``bed.positions_file`` in the DEM frame, read and checked once
        (``bed.method = 'positions'`` with a case directory; None otherwise).
    """

    cfg: build.CaseConfig
    physics: build.Physics
    depth: float
    near_on: bool
    recording: bool
    schedules: dict[str, Schedule]
    inlet_profile: Callable[[float], float]
    jet_profile: Callable[[float], float]
    jet_faces: np.ndarray
    contact_model: ContactModel
    settling_model: ContactModel | None
    positions: tuple[np.ndarray, np.ndarray] | None


def _contact_model(cfg, ph, settling: bool = False) -> ContactModel:
    """:func:`cfddem.bed.build.contact_model`, a failure as one ConfigError naming the keys."""
    k, p = cfg.contact, cfg.particles
    if k.rolling != "none" and p.rolling_friction <= 0.0:
        raise ConfigError(f"contact.rolling = {k.rolling!r} needs particles.rolling_friction "
                          "> 0 (allowed: a number > 0, or contact.rolling = 'none')")
    try:
        return build.contact_model(cfg, ph, settling=settling)
    except ValueError as exc:
        raise ConfigError(f"contact: the contact model cannot be built: {exc}") from None


def bed_setup(config: dict, case_dir=None) -> BedSetup:
    """The :class:`BedSetup` of a resolved configuration (``case_dir``: where
    ``bed.positions_file`` lies; None leaves that file unread). Raises ConfigError naming the
    key for inputs that cannot run."""
    cfg = typed(config, SCHEMA)
    ph = build.physics(cfg)
    schedules = build.schedules(cfg)
    inlet = build.inlet_profile(cfg)
    jet = build.jet_faces(cfg)
    build.check(cfg, ph)
    model = _contact_model(cfg, ph)
    settling = _contact_model(cfg, ph, settling=True) if cfg.bed.method == "settle" else None
    depth = build.depth(cfg)
    positions = None
    if cfg.bed.method == "positions" and case_dir is not None:
        positions = file_positions(case_dir, cfg, ph.n, depth)
    return BedSetup(cfg=cfg, physics=ph, depth=depth, near_on=build.near_on(ph),
                    recording=build.recording(cfg, ph), schedules=schedules,
                    inlet_profile=inlet, jet_profile=build.jet_profile(cfg), jet_faces=jet,
                    contact_model=model, settling_model=settling, positions=positions)
