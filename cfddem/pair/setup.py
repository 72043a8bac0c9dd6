"""The isolated pair's set-up: one frozen object built from the validated configuration
(:func:`cfddem.pair.scene.build`), read by the theory, ``describe`` and the DEM run."""

from __future__ import annotations

from dataclasses import dataclass

from ..physics.materials import FluidPreset, Material
from ..physics.pair_geometry import PairGeometry
from ..physics.pair_theory import PairModel
from ..physics.regime import Regime


@dataclass(frozen=True)
class PairSetup:
    """The physical set-up of a validated pair configuration (SI), what the scene's parts take
    (the theory, the DEM run :mod:`cfddem.pair.dem_run`) instead of the configuration dict;
    built by :func:`cfddem.pair.scene.build`.

    Attributes
    ----------
    material : cfddem.physics.materials.Material
    fluid : cfddem.physics.materials.FluidPreset
    geometry : cfddem.physics.pair_geometry.PairGeometry
    v0 : float
        Approach velocity [m/s].
    u_t, u_mf : float
        Terminal and (Wen & Yu) minimum fluidization velocity of particle 1 [m/s].
    h0, h_min : float
        Lubrication cut-off and roughness-set minimum gap [m].
    e_c : float
        Restitution of the solid contact [-].
    regime : cfddem.physics.regime.Regime
    model : cfddem.physics.pair_theory.PairModel
    """

    material: Material
    fluid: FluidPreset
    geometry: PairGeometry
    v0: float
    u_t: float
    u_mf: float
    h0: float
    h_min: float
    e_c: float
    regime: Regime
    model: PairModel
