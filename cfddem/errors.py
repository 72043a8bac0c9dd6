"""cfddem's errors: one hierarchy, kept free of heavy imports.

Families (each carries ``key``, the dotted configuration key it concerns, and ``where``, the
location: step, time, particle, file; either may be None):

- :class:`ConfigError` (a ``ValueError``): a bad input; the message names the key and the
  allowed values. The CLI prints it as one line (exit 2).
- :class:`NumericalFailure` (a ``RuntimeError``): a solver met a state it cannot continue
  from (DEM failure flags, gas divergence, non-finite drag, an ODE of the pair theory that
  did not finish); the message names the step and the key to change. The gas solver's
  is :class:`DivergenceError`.
- :class:`SimulationStopped` (a ``RuntimeError``): the run stopped early because of a
  ``NumericalFailure`` (an unstable run); the CLI prints it as one line (exit 1).
- :class:`OutputError` (an ``OSError``): an output or restart file is not what it should be
  (a monitors table or a .pvd series shorter than the checkpoint says).
- :class:`RunWarning` (a ``UserWarning``, not an error): the run goes on, its accuracy may
  suffer; the CLI prints it as one line.
- :class:`Interrupted`: SIGINT / SIGTERM (exit 128 + signal number: 130 / 143); a
  ``BaseException``, outside the hierarchy, like ``KeyboardInterrupt``.

The simulation loop catches ``NumericalFailure`` only, so a programming error (say a
``NotImplementedError`` or a ``TypeError``) still shows its traceback instead of being
reported as an instability.
"""

import signal as _signal


class CfddemError(Exception):
    """Base of cfddem's errors (not of :class:`Interrupted`).

    Parameters
    ----------
    message : str
        One line: what is wrong, where, and what is allowed or what to change.
    key : str, optional
        The dotted configuration key concerned (e.g. ``contact.dt_dem``).
    where : str, optional
        The location (``step 120``, ``t = 0.01 s``, ``particle 7``, a file path).
    """

    def __init__(self, message: str = "", *, key: str | None = None,
                 where: str | None = None):
        super().__init__(message)
        self.key = key
        self.where = where


class ConfigError(CfddemError, ValueError):
    """A bad input: the message names the key (dotted path) and what is allowed."""


class NumericalFailure(CfddemError, RuntimeError):
    """A solver cannot continue (NaN, divergence, excessive overlap); the message names the
    step and the configuration key to change."""


class DivergenceError(NumericalFailure):
    """The gas solver diverged (SIMPLE iterations, or a pressure solve that did not converge);
    the message names the equation, where and what to change."""


class SimulationStopped(CfddemError, RuntimeError):
    """The run stopped early (instability); the message says when, where and what to change."""


class OutputError(CfddemError, OSError):
    """An output or restart file is inconsistent; ``where`` (and ``filename``) is its path."""

    def __init__(self, message: str = "", *, key: str | None = None,
                 where: str | None = None):
        super().__init__(message, key=key, where=where)
        self.filename = where

    def __str__(self) -> str:  # OSError's own form would show '[Errno None]'
        return str(self.args[0]) if self.args else ""


class RunWarning(UserWarning):
    """The run goes on, but a setting or a state may cost accuracy (a DEM step above the
    automatic one, a clipped void fraction); the message names the key. The CLI prints it as
    one line, ``cfddem run: warning: ...``."""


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
