"""What a run does besides stepping: output writers, callbacks and the checkpointer, each a small
object with a name and a :class:`~cfddem.io.schedule.Schedule` (after Oceananigans'
``Simulation``: output writers and callbacks on schedules, the checkpointer a writer).

- :class:`Callback`: ``fn(sim)`` when its schedule is due after a CFD step (and at step 0).
- :class:`Writer`: a callback that writes output; it runs once more when the run ends (at the
  last step, if not written there already), so every output file ends at the last step.
- :class:`Checkpointer`: writes the checkpoint (``fn(sim)`` returns its path).

Ordering rule (:meth:`cfddem.simulation.Simulation.output`): at every step the writers and
callbacks run in the order they were added, then the checkpointer, so a checkpoint records the
files of its own step. When the run stops before or at ``run.end_time`` (end time reached,
``run.max_steps``, ``run.max_wall_time``, SIGINT / SIGTERM) the checkpoint comes first and the
writers' end-of-run writes after it: a restart from that checkpoint cuts those extra rows and
frames off again (each writer's ``state`` says how far its files reached), so the continued run
equals the uninterrupted one.

Each object has its own ``state_dict`` for an exact restart: the last step it ran, its
schedule's state and, from its ``state`` hook, how far its files reached (rows, frames,
recorder state). ``restart = False`` objects (the progress bar) keep nothing.
"""

from __future__ import annotations

from collections.abc import Callable

from .io.schedule import Schedule


class Callback:
    """``fn(sim)`` on ``schedule``.

    Parameters
    ----------
    name : str
        Unique within a simulation; the key of its state in a checkpoint.
    schedule : Schedule
        When it runs (``every = {steps = n}`` or ``{time = s}``).
    fn : callable
        ``fn(sim)``; its return value is kept as ``result`` (the checkpointer's path).
    state : callable, optional
        ``state() -> dict``: how far its outputs reached, saved with its ``state_dict`` (a
        restart reads it back with :meth:`saved_output` before building the outputs).
    """

    at_end = False  # runs once more when the run ends
    restart = True  # its state goes into checkpoints

    def __init__(self, name: str, schedule: Schedule, fn: Callable,
                 state: Callable[[], dict] | None = None):
        self.name, self.schedule, self.fn, self.state = name, schedule, fn, state
        self.last = -1  # the last CFD step it ran at
        self.result = None

    def due(self, sim, final: bool = False) -> bool:
        """Due at ``sim.step`` (not run there yet, and on schedule, or the run's end for a
        writer). The schedule is asked whenever the step is new, as a time schedule moves its
        next firing time when asked."""
        if self.last == sim.step:
            return False
        return self.schedule.due(sim.step, sim.t, sim.dt) or (final and self.at_end)

    def __call__(self, sim):
        self.result = self.fn(sim)
        self.last = sim.step
        return self.result

    def begin(self, sim) -> None:
        """Called when :meth:`Simulation.run` starts (nothing by default)."""

    def end(self, sim) -> None:
        """Called when :meth:`Simulation.run` returns or raises (nothing by default)."""

    def state_dict(self) -> dict:
        d = {"last": self.last, "schedule": self.schedule.state_dict()}
        if self.state is not None:
            d["output"] = self.state()
        return d

    def load_state_dict(self, d: dict) -> None:
        self.last = int(d["last"])
        self.schedule.load_state_dict(d["schedule"])

    @staticmethod
    def saved_output(checkpoint_state: dict | None, name: str):
        """The ``output`` part of callback ``name``'s state in a checkpoint's simulation state
        (None without a checkpoint): what a restart hands to the writer's files."""
        if checkpoint_state is None:
            return None
        return checkpoint_state["callbacks"][name].get("output")


class Writer(Callback):
    """A callback that writes output files; runs once more at the end of the run."""

    at_end = True


class Checkpointer(Callback):
    """Writes the checkpoint: ``fn(sim)`` saves ``sim.state_dict()`` and returns the path
    (kept as ``result``). Runs after every writer of its step (module docstring)."""


class Progress(Callback):
    """The tqdm progress bar (simulated time, steps/s, ETA; ``tqdm.auto``: a widget in a
    notebook); after every CFD step. Not part of the result: no state in checkpoints."""

    restart = False

    def __init__(self, enabled: bool = True):
        super().__init__("progress", Schedule(steps=1), self._update)
        self.enabled = enabled
        self.bar = None

    def begin(self, sim) -> None:
        import time

        from tqdm.auto import tqdm  # the notebook's bar in Jupyter, the terminal's elsewhere

        self._wall0, self._step0, self._clock = time.perf_counter(), sim.step, time.perf_counter
        self.bar = tqdm(total=sim.n_steps * sim.dt, unit="s(sim)", disable=not self.enabled,
                        bar_format="{l_bar}{bar}| t = {n:.4g}/{total:.4g} s [{elapsed}<"
                                   "{remaining}{postfix}]")
        self.bar.update(sim.step * sim.dt)
        self.last = sim.step  # the starting step is already counted

    def _update(self, sim) -> None:
        self.bar.update(sim.dt)
        if sim.step % 10 == 0:
            el = self._clock() - self._wall0
            self.bar.set_postfix_str(f"{(sim.step - self._step0) / el:.1f} steps/s",
                                     refresh=False)

    def end(self, sim) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
