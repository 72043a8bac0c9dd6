"""Run-time stops shared by the solvers and the CLI (kept free of heavy imports)."""


class SimulationStopped(RuntimeError):
    """The run stopped early (instability); the message says when, where and what to change."""
