"""A figure of one summary column of a sweep against one or two varied keys."""

from __future__ import annotations

from pathlib import Path

from ..config import ConfigError
from ..io.atomic import save_figure


def plot_sweep(table, y: str, x: str | None = None, hue: str | None = None, path=None,
               logx: bool | None = None):
    """Plot column ``y`` of a sweep table against varied key ``x``, one line per value of
    ``hue`` (default: the first and second varied keys); failed points are left out.

    ``table`` is a DataFrame from :func:`cfddem.sweep` or a sweep directory. Writes ``path``
    (default ``DIR/<y>.png`` for a directory) when given or derivable; returns the figure.
    """
    import numpy as np
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

    from .table import read_table

    out_dir = None
    if not hasattr(table, "columns"):
        out_dir = Path(table)
        table = read_table(out_dir)
    keys = list(table.attrs.get("vary", []))
    x = x or (keys[0] if keys else None)
    if hue is None and len(keys) > 1:
        hue = next(k for k in keys if k != x)
    for name, col in (("y", y), ("x", x), ("hue", hue)):
        if col is not None and col not in table.columns:
            raise ConfigError(f"plot {name} = {col!r}: not a column of the sweep table; allowed: "
                              + ", ".join(map(str, table.columns)))
    if x is None:
        raise ConfigError("plot: no varied key to put on the x axis; give x=")
    ok = table[table["status"] == "done"] if "status" in table.columns else table
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    groups = [(None, ok)] if hue is None else list(ok.groupby(hue, sort=True))
    for value, g in groups:
        g = g.sort_values(x)
        ax.plot(g[x], g[y], "o-", label=None if hue is None else f"{hue} = {value}")
    xs = np.asarray(ok[x], dtype=float) if len(ok) and ok[x].dtype.kind in "if" else None
    if logx or (logx is None and xs is not None and np.all(xs > 0) and xs.max() > 20 * xs.min()):
        ax.set_xscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if hue is not None:
        ax.legend(fontsize=7)
    fig.tight_layout()
    if path is None and out_dir is not None:
        path = out_dir / f"{y}.png"
    if path is not None:
        save_figure(fig, path, dpi=120)
    return fig
