"""The ``cfddem`` command line: argument parsing and dispatch only.

Each sub-command lives in ``cfddem.commands.<name>`` and provides ``add_arguments(parser)``
and ``main(args) -> int``. Bad input raises :class:`cfddem.config.ConfigError`, reported here
as one line naming the option, with exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .config import ConfigError

COMMANDS = {
    "run": "run a case directory (case.toml): writes its output folder",
    "check": "validate a case and print the active physics and why each part is on or off",
    "pair": "isolated-pair collision through the lubrication area (theory, exact integration)",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cfddem", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, help_text in COMMANDS.items():
        module = importlib.import_module(f"cfddem.commands.{name}")
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._module.main(args) or 0)
    except ConfigError as exc:
        print(f"cfddem {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
