"""The DEM's thread count, chosen from measured speed so that a shared machine never makes
two threads slower than one.

Every DEM step opens two parallel regions; each waits for its slowest thread. On a quiet
machine two threads run the settle bed about 1.7x faster than one, but when another
CPU-bound process shares the cores a descheduled thread stalls every region: measured 12x
slower than one thread for 2,000 fine particles beside three busy processes
(validation/bench/contention.py). :class:`ThreadChooser` therefore times chunks of steps
on one thread and on all threads, keeps an exponential moving average of the wall time per
step for each, runs the faster, and re-measures the other every ``PROBE_EVERY`` chunks, so
it follows the load as it changes. A probe runs only ``PROBE_STEPS`` steps, and each probe
that loses by more than ``BACKOFF_RATIO`` doubles the interval to the next one (up to
``PROBE_EVERY_MAX`` chunks), so a bad choice costs a few per cent at most. Results do not
depend on the thread count (the kernels
sum in a fixed order: tests/dem/test_threads.py), so switching never changes a result.
"""

from __future__ import annotations

PROBE_EVERY = 8
PROBE_EVERY_MAX = 256
PROBE_STEPS = 20
BACKOFF_RATIO = 2.0
EMA_WEIGHT = 0.3  # weight of the newest measurement


class ThreadChooser:
    """Pick between 1 and ``n_max`` threads by measured wall time per step."""

    def __init__(self, n_max: int):
        self.candidates = [1] if n_max <= 1 else [1, int(n_max)]
        self.cost: dict[int, float | None] = {c: None for c in self.candidates}
        self.every = PROBE_EVERY
        self.since_probe = 0
        self.probing = False

    def pick(self, steps: int) -> tuple[int, int]:
        """(threads, steps) for the next chunk of at most ``steps`` steps: a short probe of a
        count not yet or not lately measured, else the fastest."""
        self.probing = False
        for c in self.candidates:
            if self.cost[c] is None:
                return c, steps if c == self.candidates[0] else min(steps, PROBE_STEPS)
        best = min(self.candidates, key=lambda c: self.cost[c])
        self.since_probe += 1
        if len(self.candidates) > 1 and self.since_probe >= self.every:
            self.since_probe = 0
            self.probing = True
            return next(c for c in self.candidates if c != best), min(steps, PROBE_STEPS)
        return best, steps

    def record(self, threads: int, seconds_per_step: float) -> None:
        """Wall time per step measured for a chunk run on ``threads`` threads."""
        old = self.cost[threads]
        self.cost[threads] = seconds_per_step if old is None else \
            (1.0 - EMA_WEIGHT) * old + EMA_WEIGHT * seconds_per_step
        if not self.probing:
            return
        best = min(c for c in self.candidates if c != threads)
        if seconds_per_step > BACKOFF_RATIO * self.cost[best]:
            self.every = min(2 * self.every, PROBE_EVERY_MAX)
        elif seconds_per_step < self.cost[best]:
            self.every = PROBE_EVERY
