"""``cfddem pair``: one isolated-pair collision through the lubrication area.

Example: ``cfddem pair --material fcc --diameter 50e-6 --v0 0.0098 --h-min-over-r 0.1 --json``.
Every option maps to a key of the pair scene's schema (:mod:`cfddem.pair.scene`), so the
command and ``cases/*/case.toml`` share one validator; errors name the option.
"""

from __future__ import annotations

import argparse
import json

from ..config.keys import ConfigError, resolve
from ..pair import scene
from ..physics.submodels import SCHEME_IDS

# option -> (section, key, type); the value None (option absent) keeps the schema default
OPTIONS = {
    "--material": ("particles", "material", str),
    "--diameter": ("particles", "diameter", float),
    "--diameter2": ("particles", "diameter2", float),
    "--rho-p": ("particles", "rho_p", float),
    "--roughness-over-r": ("particles", "roughness_over_r", float),
    "--fluid": ("gas", "fluid", str),
    "--mu": ("gas", "mu", float),
    "--rho": ("gas", "rho", float),
    "--l0": ("gas", "l0", float),
    "--v0": ("collision", "v0", float),
    "--v0-over-ut": ("collision", "v0_over_ut", float),
    "--ut-law": ("collision", "ut_law", str),
    "--e-c": ("collision", "e_c", float),
    "--law": ("near_contact", "law", str),
    "--van-der-waals": ("near_contact", "van_der_waals", str),
    "--hamaker": ("near_contact", "hamaker", float),
    "--h0": ("near_contact", "h0", float),
    "--h0-over-r": ("near_contact", "h0_over_r", float),
    "--h-min": ("near_contact", "h_min", float),
    "--h-min-over-r": ("near_contact", "h_min_over_r", float),
}
RENAMED_OPTIONS = {"--rho-f": "--rho", "--vdw": "--van-der-waals", "--hmin": "--h-min",
                   "--hmin-over-r": "--h-min-over-r"}
"""Old option -> new option (the keys they set were renamed; cfddem.config.renamed)."""


class _Renamed(argparse.Action):
    """An old option: refused, naming the new one."""

    def __call__(self, parser, namespace, values, option_string=None):
        parser.error(f"{option_string}: renamed; write {RENAMED_OPTIONS[option_string]}")


def add_arguments(p):
    for opt, (section, key, typ) in OPTIONS.items():
        spec = scene.SCHEMA[section][key]
        unit = f" [{spec.unit}]" if spec.unit not in ("", "-") else ""
        allowed = f"; {spec.allowed()}" if spec.choices else ""
        p.add_argument(opt, type=typ, default=None,
                       help=f"{spec.doc}{unit} (default: {spec.default}){allowed}")
    for old in RENAMED_OPTIONS:
        p.add_argument(old, action=_Renamed, help=argparse.SUPPRESS)
    p.add_argument("--wall", action="store_true", help="particle 2 is a plane wall")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--dem", action="store_true",
                   help="also simulate the same scene with the DEM and report e_DEM beside the "
                        "exact e (with the time step and near-contact scheme used)")
    p.add_argument("--dem-scheme", default=scene.SCHEMA["near_contact"]["scheme"].default,
                   choices=SCHEME_IDS.choices(),
                   help="near-contact time integration of the --dem run (default: path)")
    p.add_argument("--dem-dt", type=float, default=None,
                   help="DEM time step [s] (default: automatic)")


def config_from_args(args) -> dict:
    """The validated scene configuration; ConfigError messages name the option."""
    table = {"case": {"scene": "pair"}, "particles": {"wall": bool(args.wall)}}
    for opt, (section, key, _) in OPTIONS.items():
        value = getattr(args, opt[2:].replace("-", "_"))
        if value is not None:
            table.setdefault(section, {})[key] = value
    try:
        return resolve(table, scene.SCHEMA)
    except ConfigError as exc:
        raise ConfigError(_option_names(str(exc))) from None


def _option_names(text: str) -> str:
    for opt, (section, key, _) in sorted(OPTIONS.items(), key=lambda kv: -len(kv[1][1])):
        text = text.replace(f"{section}.{key}", opt)
    return text.replace("particles.wall", "--wall")


def _fmt(x) -> str:
    if x is None:
        return "none"
    return f"{x:.6g}" if isinstance(x, float) else str(x)


def main(args) -> int:
    config = config_from_args(args)
    try:
        summary = scene.evaluate(config)
    except ConfigError as exc:
        raise ConfigError(_option_names(str(exc))) from None
    if args.dem:
        summary["dem"] = scene.dem_result(scene.build(config), args.dem_scheme,
                                          summary["exact"]["e"], args.dem_dt)
    if args.json:
        print(json.dumps(summary, indent=1, allow_nan=False))
        return 0
    ex, reg, inp = summary["exact"], summary["regime"], summary["inputs"]
    print(f"pair: {inp['material']} in {inp['fluid']}, r1 = {_fmt(inp['r1'])} m, r2 = "
          f"{_fmt(inp['r2'])}, h0 = {_fmt(inp['h0'])} m, h_min = {_fmt(inp['h_min'])} m, "
          f"v0 = {_fmt(inp['v0'])} m/s, e_c = {_fmt(inp['e_c'])}")
    print(f"u_t = {_fmt(summary['u_t'])} m/s, u_mf (Wen & Yu) = {_fmt(summary['u_mf_wen_yu'])}"
          f" m/s, St = {_fmt(summary['st'])}")
    print(f"regime: Case {reg['case']}")
    for line in reg["reasons"]:
        print(f"  {line}")
    print(f"law: {summary['law']} ({summary['law_equation']}), van der Waals "
          + ("on" if summary["vdw"] else "off"))
    print(f"exact:  St_c* = {_fmt(ex['st_c'])}, St_e* = {_fmt(ex['st_e'])}, v_c* = "
          f"{_fmt(ex['v_c'])} m/s, v_e* = {_fmt(ex['v_e'])} m/s")
    print(f"        contact = {ex['contact']}, escape = {ex['escape']} ({ex['stage']}), "
          f"v_contact = {_fmt(ex['v_contact'])} m/s, e = {_fmt(ex['e'])}")
    paper = summary["paper_closed_form"]
    if paper is None:
        print("paper closed form: none for this law")
    else:
        e_diff = paper["e"] - ex["e"]
        print(f"paper closed form (eqs. 22-28): St_c* = {_fmt(paper['st_c'])}, St_e* = "
              f"{_fmt(paper['st_e'])}, e = {_fmt(paper['e'])} (paper - exact = {e_diff:+.3g})")
    if summary["fig9_force_ratio"] is not None:
        print(f"F_L(h_min) / F_L(h0) on approach = {_fmt(summary['fig9_force_ratio'])}")
    if "dem" in summary:
        d = summary["dem"]
        print(f"DEM:    e_DEM = {_fmt(d['e_dem'])} (exact {_fmt(ex['e'])}, error "
              f"{d['e_error']:+.3g}), {d['outcome']}, scheme {d['scheme']}, dt = "
              f"{_fmt(d['dt'])} s (auto {_fmt(d['dt_auto'])} s, limited by {d['dt_reason']}), "
              f"{d['steps']} steps")
    return 0
