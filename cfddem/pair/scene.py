"""The 'pair' scene: one isolated head-on collision through the lubrication area.

Two spheres (or a sphere and a plane wall) of a Table 1 material approach in quiescent air from
h0 at v0, touch at h_min (roughness) with contact restitution e_c, and rebound to h0 or are
captured (Zhang, Noda & Horio 2005, Sec. 2.3). ``evaluate(config)`` returns the summary (St,
regime and why, St_c*, St_e*, v_c*, v_e*, e by exact integration of the chosen law and e from
the paper's closed form); ``run`` also writes ``pair.json`` (summary, resolved configuration,
path) and ``pair_fig9.png`` (v(h) and F(h), as the paper's Fig. 9) into the output folder.

Gaps given ``*_over_r`` (``near_contact.h0_over_r``, ``h_min_over_r``) are relative to
r_cut = min(R1, R2) (R for identical spheres, as in the paper), as in the bed scene.
``collision.v0`` unset means ``v0_over_ut`` x u_t of particle 1 (u_t by ``collision.ut_law``;
``stokes`` is the paper's definition, u_t = 0.098 m/s for FCC 50 um); ``collision.st`` sets v0
from the Stokes number instead. ``dem.run = true`` also simulates the collision with the DEM
(``cfddem.pair.dem_run.simulate_pair``, automatic time step) and adds its result under
``dem`` in the summary (``e_dem``, ``e_error`` = e_DEM - e_exact, steps, wall time).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

from ..config.keys import ConfigError, Key
from ..io.atomic import save_figure, write_json
from ..physics import near_contact as nc
from ..physics.constants import Z0
from ..physics.materials import FLUIDS, MATERIALS, fluid, material
from ..physics.pair_geometry import PairGeometry
from ..physics.pair_theory import (
    PairModel,
    critical_escape_velocity,
    critical_numbers,
    paper_closed_form,
)
from ..physics.regime import select_regime
from ..physics.single_sphere import CD_LAWS, min_fluidization_wen_yu, terminal_velocity
from ..physics.submodels import LAW_IDS, SCHEME_IDS
from .integrator import pair_path
from .setup import PairSetup

logger = logging.getLogger(__name__)

LAW_CHOICES = ("auto",) + LAW_IDS.choices()

SCHEMA = {
    "case": {
        "scene": Key("pair", "", "scene kind", type=str, choices=("pair",)),
        "description": Key("", "", "free text", type=str),
    },
    "particles": {
        "material": Key("fcc", "", "Table 1 preset", type=str, choices=tuple(MATERIALS)),
        "diameter": Key(50e-6, "m", "diameter of particle 1", lo=1e-8, hi=0.1),
        "diameter2": Key(None, "m", "diameter of particle 2 (default: same as particle 1)",
                         lo=1e-8, hi=0.1, nullable=True),
        "wall": Key(False, "", "particle 2 is a plane wall (sphere-plane collision)", type=bool),
        "rho_p": Key(None, "kg/m^3", "particle density (default: preset)", lo=10.0,
                     hi=1e5, nullable=True),
        "roughness_over_r": Key(None, "-", "roughness h_r / r_cut (default: preset)", lo=0.0,
                                lo_open=True, hi=1.0, hi_open=True, nullable=True),
    },
    "gas": {
        "fluid": Key("air_300K", "", "Table 1 fluid preset", type=str, choices=tuple(FLUIDS)),
        "mu": Key(None, "Pa s", "viscosity (default: preset; gases to viscous liquids: 1e-6 "
                  "to 10)", lo=1e-6, hi=10.0, nullable=True),
        "rho": Key(None, "kg/m^3", "density (default: preset)", lo=0.0, lo_open=True,
                   hi=2e4,
                   nullable=True),
        "l0": Key(None, "m", "mean free path (default: preset; 0 = continuum)", lo=0.0, hi=1e-3,
                  nullable=True),
    },
    "collision": {
        "v0": Key(None, "m/s", "approach velocity at h0 (default: v0_over_ut x u_t)", lo=0.0,
                  lo_open=True, hi=1000.0, nullable=True),
        "v0_over_ut": Key(0.2, "-", "v0 / u_t when v0 is not set", lo=0.0, lo_open=True,
                            hi=1e3),
        "st": Key(None, "-", "Stokes number m_eff v0 / (12 pi mu r_eff^2) that sets v0 (eq. 20; "
                  "instead of v0 / v0_over_ut)", lo=0.0, lo_open=True, nullable=True),
        "ut_law": Key("stokes", "", "drag law for u_t (stokes = the paper's u_t)", type=str,
                      choices=tuple(CD_LAWS)),
        "e_c": Key(1.0, "-", "restitution of the elastic contact at h_min", lo=0.0, hi=1.0),
    },
    "near_contact": {
        "law": Key("auto", "", "lubrication law (auto = the paper's law for the regime)",
                   type=str, choices=LAW_CHOICES),
        "van_der_waals": Key("auto", "", "van der Waals: auto (regime decides), on, off",
                             type=str, choices=("auto", "on", "off")),
        "hamaker": Key(None, "J", "Hamaker constant (default: preset; 0 = no vdW; solids "
                       "in air are 1e-20 to 1e-18)", lo=0.0, hi=1e-17, nullable=True),
        "h0": Key(None, "m", "entry gap of the lubrication area (default: h0_over_r x r_cut)",
                  lo=0.0, lo_open=True, nullable=True),
        "h0_over_r": Key(1.0, "-", "h0 / r_cut when h0 is not set", lo=0.0, lo_open=True,
                         hi=1.0),
        "h_min": Key(None, "m", "minimum gap (default: h_min_over_r x r_cut)", lo=Z0,
                     nullable=True),
        "h_min_over_r": Key(None, "-", "h_min / r_cut (default: the material's roughness)",
                            lo=0.0, lo_open=True, hi=1.0, hi_open=True, nullable=True),
        "scheme": Key("path", "", "DEM near-contact time integration (with dem.run)",
                      type=str, choices=SCHEME_IDS.choices()),
    },
    "dem": {
        "run": Key(False, "", "also simulate the collision with the DEM (e_DEM beside e_exact; "
                   "cfddem.pair.dem_run)", type=bool),
    },
    "output": {
        "n_points": Key(200, "-", "gaps per stage in the v(h), F(h) path", type=int, lo=10,
                        hi=100000),
        "figure": Key(True, "", "write pair_fig9.png", type=bool),
    },
}


def build(config: dict) -> PairSetup:
    """Resolve presets and derived inputs of a validated configuration (SI) into a
    :class:`~cfddem.pair.setup.PairSetup`. Raises ConfigError naming the key for inconsistent
    inputs.
    """
    p, f, c = config["particles"], config["gas"], config["collision"]
    mdl = config["near_contact"]
    mat = material(p["material"], rho_p=p["rho_p"], hamaker=mdl["hamaker"],
                   roughness_over_r=p["roughness_over_r"])
    gas = fluid(f["fluid"], mu=f["mu"], rho_f=f["rho"], l0=f["l0"])
    if mat.rho_p <= gas.rho_f:
        raise ConfigError(f"particles.rho_p = {mat.rho_p:g}: must exceed gas.rho = "
                          f"{gas.rho_f:g} kg/m^3 (u_t, u_mf need a settling particle)")
    r1 = 0.5 * p["diameter"]
    if p["wall"] and p["diameter2"] is not None:
        raise ConfigError("particles.diameter2: not allowed with particles.wall (allowed: one of "
                          "the two)")
    r2 = math.inf if p["wall"] else 0.5 * (p["diameter2"] or p["diameter"])
    geo = PairGeometry(r1, r2, mat.rho_p, mat.rho_p)
    rc = geo.r_cut
    h0 = mdl["h0"] if mdl["h0"] is not None else mdl["h0_over_r"] * rc
    if mdl["h_min"] is not None:
        h_min, hmin_key = mdl["h_min"], "near_contact.h_min"
    else:
        h_min = (mdl["h_min_over_r"] or mat.roughness_over_r) * rc
        hmin_key = "near_contact.h_min_over_r"
    if h0 > rc:
        raise ConfigError(f"near_contact.h0 = {h0:.4g} m: out of range; allowed: 0 < h0 <= r_cut "
                          f"= {rc:.4g} m (the lubrication area)")
    if not h_min < h0:
        raise ConfigError(f"{hmin_key}: h_min = {h_min:.4g} m out of range; allowed: h_min < h0 "
                          f"= {h0:.4g} m")
    if h_min < Z0:
        raise ConfigError(f"{hmin_key}: h_min = {h_min:.4g} m out of range; allowed: h_min >= "
                          f"Z0 = {Z0:g} m")
    u_t = terminal_velocity(2 * r1, mat.rho_p, gas.rho_f, gas.mu, c["ut_law"])
    v0 = c["v0"] if c["v0"] is not None else c["v0_over_ut"] * u_t
    if c["st"] is not None:
        if c["v0"] is not None:
            raise ConfigError("collision.st: not allowed with collision.v0 (allowed: one of the "
                              "two)")
        v0 = c["st"] * (12.0 * math.pi * gas.mu * geo.r_eff ** 2) / geo.m_eff  # eq. 20
    regime = select_regime(geo, gas.mu, gas.l0, mat.hamaker, h_min, h0, v0, c["e_c"])
    law = regime.law if mdl["law"] == "auto" else mdl["law"]
    vdw = regime.vdw if mdl["van_der_waals"] == "auto" else mdl["van_der_waals"] == "on"
    if vdw and mat.hamaker <= 0.0:
        raise ConfigError("near_contact.van_der_waals = 'on': needs near_contact.hamaker > 0")
    model = PairModel(geo, gas.mu, gas.l0, law, mat.hamaker if vdw else 0.0)
    return PairSetup(material=mat, fluid=gas, geometry=geo, v0=v0, u_t=u_t,
                     u_mf=min_fluidization_wen_yu(2 * r1, mat.rho_p, gas.rho_f, gas.mu),
                     h0=h0, h_min=h_min, e_c=c["e_c"], regime=regime, model=model)


def evaluate(config: dict, path: bool = False) -> dict:
    """The pair summary (JSON-ready) for a validated configuration; with ``path`` also the
    v(h), F(h) stages under key ``path``."""
    b = build(config)
    model, v0, h0, h_min, e_c = b.model, b.v0, b.h0, b.h_min, b.e_c
    geo, regime = b.geometry, b.regime
    result, stages = pair_path(model, v0, h0, h_min, e_c, config["output"]["n_points"])
    crit = critical_numbers(model, h0, h_min, e_c)
    exact = {"st_c": crit["st_c"], "st_e": crit["st_e"], "v_c": crit["v_c"], "v_e": crit["v_e"]}
    if model.hamaker > 0.0:  # an attracted pair always reaches h_min; escape needs the ODE
        v_e = critical_escape_velocity(model, h0, h_min, e_c)
        exact = {"st_c": 0.0, "st_e": model.stokes_number(v_e), "v_c": 0.0, "v_e": v_e,
                 "note": "with van der Waals every approach ends in contact (St_c* = 0)"}
    paper = paper_closed_form(model, v0, h0, h_min, e_c)
    summary = {
        "inputs": {"material": b.material.name, "fluid": b.fluid.name,
                   "r1": geo.r1, "r2": geo.r2 if not geo.wall else "wall",
                   "rho_p": geo.rho1, "mu": model.mu, "l0": model.l0,
                   "hamaker": b.material.hamaker, "h0": h0, "h_min": h_min,
                   "h_min_over_r_cut": h_min / geo.r_cut, "v0": v0, "e_c": e_c},
        "u_t": b.u_t, "u_mf_wen_yu": b.u_mf, "r_eff": geo.r_eff, "m_eff": geo.m_eff,
        "st": model.stokes_number(v0),
        "regime": {"case": regime.case, "paper_law": regime.law, "slip": regime.slip,
                   "vdw": regime.vdw, "h_collapse": regime.h_collapse,
                   "reasons": regime.reasons},
        "law": model.law, "law_equation": nc.LAW_EQUATIONS[model.law],
        "vdw": model.hamaker > 0.0,
        "exact": exact | {"contact": result.contact, "escape": result.escape,
                          "stage": result.stage, "v_contact": result.v_contact,
                          "v_escape": result.v_escape, "e": result.e,
                          "h_stop": None if math.isnan(result.h_stop) else result.h_stop},
        "paper_closed_form": paper,
        "fig9_force_ratio": stages[0]["f_lub"][-1] / stages[0]["f_lub"][0]
        if result.contact and stages[0]["f_lub"][0] != 0.0 else None,  # law 'none': no force
        "notes": "None marks a value that does not exist (no collapse distance without "
                 "attraction; St_e* and v_e* for e_c = 0; h_stop of an escaped pair; the "
                 "force ratio without lubrication)",
    }
    if path:
        summary["path"] = stages
    return _finite_or_none(summary)


def _finite_or_none(obj):
    """Replace non-finite floats (nan, inf) by None so the summary is strict JSON."""
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite_or_none(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def describe(config: dict) -> list[str]:
    """The active physics and why each part is on or off."""
    b = build(config)
    m = b.model
    lines = [f"pair: {b.material.name}, d1 = {2 * b.geometry.r1:.4g} m, "
             + ("sphere-wall" if b.geometry.wall else f"d2 = {2 * b.geometry.r2:.4g} m")
             + f", h0 = {b.h0:.4g} m, h_min = {b.h_min:.4g} m, v0 = {b.v0:.4g} m/s "
             f"(u_t = {b.u_t:.4g} m/s, St = {m.stokes_number(b.v0):.4g})"]
    lines += b.regime.reasons
    ncc = config["near_contact"]
    if ncc["law"] != "auto":
        lines.append(f"law overridden by near_contact.law = {m.law!r}: "
                     f"{nc.LAW_EQUATIONS[m.law]}")
    if ncc["van_der_waals"] != "auto":
        lines.append(f"van der Waals forced {ncc['van_der_waals']} by "
                     "near_contact.van_der_waals")
    return lines


def write_figure(summary: dict, png: Path) -> None:
    """Fig. 9-like plot: relative velocity and lubrication force against h / r_cut."""
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

    rc = min(summary["inputs"]["r1"], summary["inputs"]["r2"]) \
        if summary["inputs"]["r2"] != "wall" else summary["inputs"]["r1"]
    v0 = summary["inputs"]["v0"]
    fig = Figure(figsize=(10, 4))
    ax_v, ax_f = fig.subplots(1, 2)
    lubricated = summary["path"][0]["f_lub"][0] > 0.0  # law 'none': F_L = 0, plotted in N
    f_ref = summary["path"][0]["f_lub"][0] if lubricated else 1.0
    for stage in summary["path"]:
        style = "-" if stage["approach"] else "--"
        label = "approach" if stage["approach"] else "separation"
        h = [x / rc for x in stage["h"]]
        ax_v.plot(h, [v / v0 for v in stage["v"]], style, label=label)
        ax_f.plot(h, [f / f_ref for f in stage["f_lub"]], style, label=label)
    for ax in (ax_v, ax_f):
        ax.set_xscale("log")
        ax.set_xlabel("h / R")
        ax.legend()
    ax_v.set_ylabel("v / v0")
    if lubricated:
        ax_f.set_ylabel("F_L / F_L(h0)")
        ax_f.set_yscale("log")
    else:
        ax_f.set_ylabel("F_L [N]")
    ex = summary["exact"]
    fig.suptitle(f"{summary['inputs']['material']}, law {summary['law']}, St = "
                 f"{summary['st']:.3g}, e = {ex['e']:.4f} ({ex['stage']})")
    fig.tight_layout()
    save_figure(fig, png, dpi=120)


def dem_result(setup: PairSetup, scheme: str, e_exact: float, dt: float | None = None) -> dict:
    """The DEM run of the pair (:func:`cfddem.pair.dem_run.simulate_pair`) with ``e_error`` =
    e_DEM - e_exact: the ``dem`` block of ``pair.json`` and of ``cfddem pair --dem``."""
    from .dem_run import simulate_pair

    dem = simulate_pair(setup, scheme, dt)
    return _finite_or_none(dem | {"e_error": dem["e_dem"] - e_exact})


def run(case_dir, config: dict, out_dir) -> dict:
    """Evaluate the pair and write ``pair.json`` and ``pair_fig9.png`` into ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = evaluate(config, path=True)
    if config["dem"]["run"]:
        summary["dem"] = dem_result(build(config), config["near_contact"]["scheme"],
                                    summary["exact"]["e"])
    write_json(out / "pair.json", {"config": config, "summary": summary}, allow_nan=False)
    if config["output"]["figure"]:
        write_figure(summary, out / "pair_fig9.png")
    ex = summary["exact"]

    def num(v, spec):  # None marks a value that does not exist (summary "notes")
        return "none" if v is None else format(v, spec)

    logger.info(f"pair: St = {num(summary['st'], '.4g')}, Case {summary['regime']['case']}, "
                f"law {summary['law']}: St_c* = {num(ex['st_c'], '.4g')}, St_e* = "
                f"{num(ex['st_e'], '.4g')}, e = {num(ex['e'], '.5f')} ({ex['stage']})"
                + (f", e_DEM = {summary['dem']['e_dem']}" if "dem" in summary else "")
                + f"; wrote {out / 'pair.json'}")
    return summary
