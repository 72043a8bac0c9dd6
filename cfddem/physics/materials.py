"""Material presets of Zhang, Noda & Horio (2005), Table 1, as overridable dataclasses.

``material("fcc", rho_p=1500.0)`` returns the preset with a property overridden; every field is
SI. Roughness is given as ``roughness_over_r`` = h_r / R (Table 1: 1/10 for FCC, 1/1000 for GB),
because the paper states it relative to the particle radius.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace


@dataclass(frozen=True)
class Material:
    """Particle material (Table 1, 'Particles').

    Attributes
    ----------
    name : str
    rho_p : float
        Particle density [kg/m^3].
    young : float
        Young's modulus E [Pa] (the name of ``particles.young`` and of
        :class:`cfddem.dem.SolidMaterial`).
    poisson : float
        Poisson's ratio [-].
    roughness_over_r : float
        Surface roughness h_r relative to the particle radius [-]; sets h_min = h_r.
    hamaker : float
        Hamaker constant A [J]; 0 means no van der Waals attraction (Table 1: '-' for FCC).
    """

    name: str
    rho_p: float
    young: float
    poisson: float
    roughness_over_r: float
    hamaker: float


@dataclass(frozen=True)
class FluidPreset:
    """Interstitial fluid preset (Table 1, 'Fluid'); the gas solver's own settings are
    :class:`cfddem.cfd.options.Fluid`.

    Attributes
    ----------
    name : str
    mu : float
        Dynamic viscosity [Pa s].
    rho_f : float
        Density [kg/m^3].
    l0 : float
        Mean free path of the gas molecules [m] (0 for a continuum liquid).
    """

    name: str
    mu: float
    rho_f: float
    l0: float


MATERIALS = {
    "fcc": Material("fcc", rho_p=1400.0, young=1.0e11, poisson=0.28,
                    roughness_over_r=0.1, hamaker=0.0),
    "glass_beads": Material("glass_beads", rho_p=2650.0, young=8.0e10,
                            poisson=0.3, roughness_over_r=1.0e-3, hamaker=1.0e-19),
}
MATERIALS["gb"] = MATERIALS["glass_beads"]

FLUIDS = {
    "air_300K": FluidPreset("air_300K", mu=1.94e-5, rho_f=1.16, l0=7.15e-8),
}


def _preset(table: dict, kind: str, name: str, overrides: dict):
    if name not in table:
        raise ValueError(f"{kind} {name!r}: unknown; allowed: "
                          + ", ".join(repr(k) for k in table))
    base = table[name]
    allowed = {f.name for f in fields(base)} - {"name"}
    for key in overrides:
        if key not in allowed:
            raise ValueError(f"{kind} property {key!r}: unknown; allowed: "
                              + ", ".join(sorted(allowed)))
    return replace(base, **{k: float(v) for k, v in overrides.items() if v is not None})


def material(name: str, **overrides) -> Material:
    """Return the Table 1 particle preset ``name`` ('fcc', 'glass_beads' or 'gb') with any
    property overridden (``None`` values are ignored)."""
    return _preset(MATERIALS, "material", name, overrides)


def fluid(name: str = "air_300K", **overrides) -> FluidPreset:
    """Return the Table 1 fluid preset ``name`` ('air_300K') with any property overridden."""
    return _preset(FLUIDS, "fluid", name, overrides)
