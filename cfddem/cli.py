"""The ``cfddem`` command line: argument parsing and dispatch only.

Each sub-command lives in ``cfddem.commands.<name>`` and provides ``add_arguments(parser)``
and ``main(args) -> int``. Bad input raises :class:`cfddem.config.ConfigError`, reported here
as one line naming the option, with exit code 2. Other exit codes: 1 unstable run, 3 a run
paused by run.max_steps / run.max_wall_time (``cfddem.commands.run``), 130 / 143 SIGINT /
SIGTERM.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import sys
import warnings

from .config import ConfigError
from .errors import Interrupted, NumericalFailure, OutputError, RunWarning, SimulationStopped
from .runtime import configure_for_run
from .version import __version__

COMMANDS = {
    "run": "run a case directory (case.toml): writes its output folder",
    "check": "validate a case and print the active physics and why each part is on or off",
    "pair": "isolated-pair collision through the lubrication area (theory, exact integration)",
    "sweep": "run a case over a set of parameter values on dask.distributed (resumable)",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cfddem", description="cfddem: two-way coupled CFD-DEM for gas-solid fluidized beds")
    parser.add_argument("--version", action="version", version=f"cfddem {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, help_text in COMMANDS.items():
        module = importlib.import_module(f"cfddem.commands.{name}")
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def _one_line_warnings(command: str):
    """``warnings.showwarning`` that prints a :class:`RunWarning` as one line naming the
    command (no source line); other warnings as Python prints them."""
    default = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, RunWarning):
            print(f"cfddem {command}: warning: {message}", file=file or sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)

    return show


@contextlib.contextmanager
def _reporting():
    """What the program reports through :mod:`logging` (the ``cfddem`` loggers, INFO and
    above: a run's set-up, its end, the pair's result) as plain lines on stderr, for the
    command's duration; the logger's level and handlers are put back after it."""
    logger = logging.getLogger("cfddem")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(message)s"))
    level = logger.level
    logger.addHandler(handler)
    if logger.getEffectiveLevel() > logging.INFO:
        logger.setLevel(logging.INFO)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    configure_for_run()  # threading layer, one BLAS thread (cfddem.runtime)
    with warnings.catch_warnings(), _reporting():
        warnings.showwarning = _one_line_warnings(args.command)
        return _dispatch(args)


def _dispatch(args) -> int:
    try:
        return int(args._module.main(args) or 0)
    except ConfigError as exc:
        print(f"cfddem {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except SimulationStopped as exc:
        print(f"cfddem {args.command}: stopped: {exc}", file=sys.stderr)
        return 1
    except NumericalFailure as exc:  # a solver outside the run loop (the pair theory's ODEs)
        print(f"cfddem {args.command}: failed: {exc}", file=sys.stderr)
        return 1
    except OutputError as exc:  # the message names the file
        print(f"cfddem {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except Interrupted as exc:  # SIGINT / SIGTERM: 130 / 143
        print(f"cfddem {args.command}: {exc}", file=sys.stderr)
        return exc.exit_code
    except OSError as exc:  # a full disk, a folder that cannot be written, ...
        where = f": {exc.filename}" if exc.filename else ""
        print(f"cfddem {args.command}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
