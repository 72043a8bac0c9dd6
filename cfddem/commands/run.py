"""``cfddem run CASE [--out DIR] [--set key=value ...]``."""

from __future__ import annotations

from pathlib import Path

from ..scenes import load_case


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--out", default=None, help="output folder (default: CASE/output)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key, e.g. --set run.end_time=0.05 (repeatable)")


def main(args) -> int:
    case_dir, _, scene, config = load_case(args.case, args.overrides)
    out_dir = Path(args.out) if args.out else case_dir / "output"
    scene.run(case_dir, config, out_dir)
    return 0
