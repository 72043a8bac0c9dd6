"""``cfddem run CASE [--out DIR] [--set key=value ...] [--restart [CHECKPOINT]]``.

The output folder is locked for the run (a second run into it is refused, naming the other
process) and cleared of an earlier run's outputs (said on screen; ``cfddem.io.outdir``).
SIGINT / SIGTERM stop the run cleanly at the next CFD step (``cfddem.signals``);
``run.max_steps`` and ``run.max_wall_time`` stop it cleanly too, with one line saying which
limit stopped it and the command that continues it. Whatever stops the run, ``summary.json``
says how: ``completed``, ``paused`` (a run limit), ``unstable``, ``interrupted`` or
``failed``.

Exit codes: 0 completed (end time reached); 3 paused by run.max_steps or run.max_wall_time
(continue with the printed command); 1 unstable; 2 bad input or an output error; 130 / 143
SIGINT / SIGTERM (``cfddem.cli``).
"""

from __future__ import annotations

import inspect
import shlex
import sys
from pathlib import Path

from .. import signals
from ..config import ConfigError
from ..errors import Interrupted
from ..io.atomic import write_json
from ..io.outdir import OutputLock, clear_previous
from ..scenes import load_case


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--out", default=None, help="output folder (default: CASE/output)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key, e.g. --set run.end_time=0.05 (repeatable)")
    p.add_argument("--restart", nargs="?", const="latest", default=None, metavar="CHECKPOINT",
                   help="continue from a checkpoint (default: the latest in the output folder)")


def _read_status(out: Path):
    import json

    try:
        return json.loads((out / "summary.json").read_text()).get("status")
    except (OSError, ValueError):
        return None


def _summary_status(out: Path, status: str, message: str) -> None:
    """Mark the summary of a run that ended without writing its own."""
    import json

    path = out / "summary.json"
    try:
        old = json.loads(path.read_text()) if path.is_file() else {}
    except (OSError, ValueError):
        old = {}
    if old.get("status") in (None, "running"):
        try:
            write_json(path, {**old, "status": status, "message": message})
        except OSError:
            pass  # the disk may be what failed; the CLI line still says why


EXIT_PAUSED = 3  # a clean stop by run.max_steps / run.max_wall_time before run.end_time


def continue_command(args) -> str:
    """The command line that continues this run from its newest checkpoint: the same case,
    output folder and overrides, with ``--restart``."""
    words = ["cfddem", "run", str(args.case)]
    if args.out:
        words += ["--out", str(args.out)]
    for o in args.overrides:
        words += ["--set", o]
    return shlex.join(words + ["--restart"])


def main(args) -> int:
    case_dir, _, scene, config = load_case(args.case, args.overrides)
    if args.restart is not None and "restart" not in inspect.signature(scene.run).parameters:
        raise ConfigError(f"--restart: the {config['case']['scene']!r} scene writes no "
                          "checkpoints (allowed only for scene = 'bed')")
    out_dir = Path(args.out) if args.out else case_dir / "output"
    previous = signals.install()
    try:
        with OutputLock(out_dir):
            if args.restart is None:
                n = clear_previous(out_dir)
                if n:
                    print(f"output: {out_dir} held an earlier run: cleared its {n} output "
                          "file(s)", file=sys.stderr)
            else:
                for tmp in out_dir.glob(".*.tmp"):  # writes cut off by a kill
                    tmp.unlink(missing_ok=True)
            write_json(out_dir / "summary.json", {"status": "running",
                                                  "case": str(case_dir)})
            try:
                if args.restart is not None:
                    summary = scene.run(case_dir, config, out_dir, restart=args.restart)
                else:
                    summary = scene.run(case_dir, config, out_dir)
            except Interrupted as exc:
                if not exc.where:
                    done = _read_status(out_dir) in ("completed", "unstable")
                    exc.where = (f"after the run ended (its outputs in {out_dir} are complete)"
                                 if done else "during set-up, before the first CFD step")
                _summary_status(out_dir, "interrupted", str(exc))
                raise
            except BaseException as exc:  # ConfigError, OSError, ...: the CLI reports it
                _summary_status(out_dir, "failed", f"{type(exc).__name__}: {exc}")
                raise
    finally:
        signals.restore(previous)
    if isinstance(summary, dict) and summary.get("status") == "paused":
        print(f"cfddem run: {summary['message']}; continue with: {continue_command(args)}",
              file=sys.stderr)
        return EXIT_PAUSED
    return 0
