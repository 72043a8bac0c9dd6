"""Run-time stops shared by the solvers and the CLI (kept free of heavy imports).

Error families (the simulation loop catches only these, so a programming error still shows
its traceback instead of being reported as an instability):

- :class:`NumericalFailure`: a solver met a state it cannot continue from (DEM failure flags,
  gas divergence, non-finite drag); the message names the step and the key to change.
- :class:`SimulationStopped`: the run stopped early; the CLI prints it as one line (exit 1).
- :class:`Interrupted`: SIGINT / SIGTERM (exit 128 + signal number: 130 / 143).
"""

import signal as _signal


class SimulationStopped(RuntimeError):
    """The run stopped early (instability); the message says when, where and what to change."""


class NumericalFailure(RuntimeError):
    """A solver cannot continue (NaN, divergence, excessive overlap); the message names the
    step and the configuration key to change."""


class Interrupted(BaseException):
    """The run was stopped by a signal (SIGINT, SIGTERM). A BaseException, like
    KeyboardInterrupt, so that no ``except Exception`` swallows it."""

    def __init__(self, signum: int, where: str = ""):
        self.signum = int(signum)
        self.where = where
        super().__init__(signum, where)

    @property
    def signal_name(self) -> str:
        try:
            return _signal.Signals(self.signum).name
        except ValueError:
            return f"signal {self.signum}"

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    def __str__(self) -> str:
        return f"interrupted by {self.signal_name}" + (f" {self.where}" if self.where else "")
