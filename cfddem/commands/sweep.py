"""``cfddem sweep CASE --vary KEY=V1,V2,... [--vary ...] [--zip] [--out DIR]``: one run of the
case per point, on dask.distributed (cfddem.sweeps)."""

from __future__ import annotations

import sys
from pathlib import Path


def add_arguments(p):
    p.add_argument("case", help="case directory holding case.toml")
    p.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="values of one case key, e.g. --vary collision.e_c=0.5,0.9 (repeatable;"
                        " the points are the product of all --vary lists)")
    p.add_argument("--zip", action="store_true",
                   help="pair the --vary lists side by side instead of their product")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key for every point (repeatable)")
    p.add_argument("--out", default=None, help="sweep folder (default: CASE/sweep)")
    p.add_argument("--workers", type=int, default=None,
                   help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--threads", type=int, default=None,
                   help="numba threads per point (default: cores // workers)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on an existing dask cluster, e.g. tcp://10.0.0.1:8786")
    p.add_argument("--retries", type=int, default=1,
                   help="extra attempts of a failing point before it is recorded (default 1)")
    p.add_argument("--plot", default=None, metavar="COLUMN",
                   help="also draw COLUMN of the table against the varied keys (DIR/COLUMN.png)")
    p.add_argument("--x", default=None, help="varied key on the plot's x axis (default: first)")
    p.add_argument("--hue", default=None, help="varied key for the plot's lines (default: second)")
    p.add_argument("--no-progress", dest="progress", action="store_false",
                   help="no progress bar")
    p.add_argument("--dry-run", action="store_true",
                   help="list the points (folder, done or to run, values) and stop")


def main(args) -> int:
    from ..config import ConfigError
    from ..sweeps import plot_sweep, sweep
    from ..sweeps.points import parse_vary

    vary = {}
    for text in args.vary:
        key, values = parse_vary(text)
        if key in vary:
            raise ConfigError(f"--vary {key}: given twice; allowed: one --vary per key")
        vary[key] = values
    if not vary:
        raise ConfigError("--vary: at least one KEY=V1,V2,... is needed")
    if args.dry_run:
        return _dry_run(args, vary)
    try:
        df = sweep(args.case, vary, zip=args.zip, out=args.out, overrides=args.overrides,
                   scheduler=args.scheduler, workers=args.workers, threads=args.threads,
                   retries=args.retries, progress=args.progress)
    except KeyboardInterrupt:
        print("cfddem sweep: interrupted; finished points are kept, re-run the same command "
              "to resume", file=sys.stderr)
        return 130
    failed = df[df["status"] == "failed"] if len(df) else df
    out = Path(df.attrs["out"])
    print(f"cfddem sweep: {len(df) - len(failed)} of {len(df)} points done, {len(failed)} "
          f"failed; table {out / 'sweep.csv'}")
    for _, r in failed.iterrows():
        print(f"  failed {r['point']}: {r['error']}")
    if args.plot:
        plot_sweep(df, args.plot, x=args.x, hue=args.hue, path=out / f"{args.plot}.png")
        print(f"cfddem sweep: figure {out / (args.plot + '.png')}")
    return 1 if len(failed) else 0


def _dry_run(args, vary) -> int:
    """Print each point's folder, whether a run would skip it, and its values."""
    from ..sweeps.points import combine, resolve_points
    from ..sweeps.table import read_result

    case_dir, points = resolve_points(args.case, combine(vary, args.zip), args.overrides)
    out = Path(args.out) if args.out else case_dir / "sweep"
    n_done = 0
    for p in points:
        old = read_result(out / p.name)
        same = bool(old) and old.get("hash") == p.hash
        state = old["status"] if same and old.get("status") in ("done", "failed") else "to run"
        n_done += state == "done"
        print(f"{p.name}  {state:7s}  " + ", ".join(f"{k}={v!r}" for k, v in p.values.items()))
    print(f"cfddem sweep: {len(points)} points in {out}, {n_done} done, "
          f"{len(points) - n_done} to run")
    return 0
