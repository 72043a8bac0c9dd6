"""``cfddem check CASE``: validate a case and print the active physics and why."""

from __future__ import annotations

import inspect

from ..scenes import load_case


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key before checking (repeatable)")


def main(args) -> int:
    case_dir, name, scene, config = load_case(args.case, args.overrides)
    # the bed scene checks the files a case names (bed.positions_file) in its directory
    takes_dir = "case_dir" in inspect.signature(scene.describe).parameters
    lines = scene.describe(config, case_dir) if takes_dir else scene.describe(config)
    print(f"{args.case}: valid ({name} scene)")
    for line in lines:
        print("  " + line)
    return 0
