"""Output and callback schedules: ``every = {time = 1e-3}`` (simulated seconds) or
``every = {steps = 100}``."""

from __future__ import annotations

import math

from ..config import ConfigError


class Schedule:
    """Fires at step 0 and then every ``steps`` steps or every ``time`` simulated seconds.

    A time schedule fires at the first step whose time reaches the next multiple of ``time``
    (within 1e-9 of a step), so it never drifts and never fires twice for one multiple.
    """

    def __init__(self, time: float | None = None, steps: int | None = None):
        if (time is None) == (steps is None):
            raise ConfigError("every: give exactly one of {time = seconds} or {steps = n}")
        if time is not None and not (time > 0 and math.isfinite(time)):
            raise ConfigError(f"every.time = {time!r}: must be > 0 (unit s)")
        if steps is not None and (isinstance(steps, bool) or not isinstance(steps, int)
                                  or steps < 1):
            raise ConfigError(f"every.steps = {steps!r}: must be an integer >= 1")
        self.time, self.steps = time, steps
        self._next = 0.0

    @classmethod
    def from_table(cls, name: str, table: dict) -> Schedule:
        """Build from a case table such as ``{"time": 1e-3}``; errors name the key ``name``."""
        if not isinstance(table, dict) or set(table) - {"time", "steps"} or len(table) != 1:
            raise ConfigError(f"{name} = {table!r}: expected {{time = seconds}} or "
                              "{steps = n}")
        try:
            return cls(time=table.get("time"), steps=table.get("steps"))
        except ConfigError as exc:
            raise ConfigError(f"{name}: {exc}") from None

    def due(self, step: int, t: float, dt: float = 0.0) -> bool:
        """True if output is due at ``step`` (time ``t``, step size ``dt``)."""
        if self.steps is not None:
            return step % self.steps == 0
        if t + 1e-9 * max(dt, 1e-300) >= self._next:
            self._next = (math.floor(t / self.time + 1e-9) + 1) * self.time
            return True
        return False

    def state_dict(self) -> dict:
        """The next firing time (the only state), for a restart."""
        return {"next": self._next}

    def load_state_dict(self, d: dict) -> None:
        self._next = float(d["next"])
