"""Writers, callbacks and the checkpointer on their schedules (cfddem.callbacks), on a clock
without physics: the order within a step (writers and callbacks as added, then the
checkpointer), the end-of-run writes after the stop checkpoint, and the run limits."""

import dataclasses
import signal

import pytest

import cfddem.signals
from cfddem.callbacks import Callback, Checkpointer, Writer
from cfddem.errors import Interrupted
from cfddem.io.schedule import Schedule
from cfddem.simulation import Simulation


@dataclasses.dataclass
class _Clock(Simulation):
    """A simulation whose CFD step only moves the clock."""

    def advance(self):
        self.step += 1
        self.t = self.step * self.dt

    def figures(self, wall):
        return {"steps": self.step}


def _sim(n_steps=10, **kw):
    log = []
    sim = _Clock(gas=None, dem=None, coupler=None, dt=1e-3, n_sub=1,
                 end_time=n_steps * 1e-3, **kw)
    # added in the order ck, a, b: the checkpointer still runs after the others
    sim.add(Checkpointer("ck", Schedule(steps=4), lambda s: log.append(("ck", s.step))))
    sim.add(Writer("a", Schedule(steps=2), lambda s: log.append(("a", s.step))))
    sim.add(Callback("b", Schedule(steps=3), lambda s: log.append(("b", s.step))))
    return sim, log


def _expected(first, last, stop_at_end=True):
    """The rule written out: at each step a (every 2), b (every 3), then ck (every 4); at the
    stop the checkpoint (if not written at that step), then the writers (a) not yet written."""
    out = []
    for k in range(first, last + 1):
        out += [(n, k) for n, every in (("a", 2), ("b", 3), ("ck", 4)) if k % every == 0]
    if stop_at_end:
        if last % 4:
            out.append(("ck", last))
        if last % 2:
            out.append(("a", last))
    return out


def test_order_within_a_step_and_at_the_end():
    sim, log = _sim(n_steps=10)
    sim.run(progress=False)
    assert log == _expected(0, 10)
    assert sim.limit_reached is None
    with pytest.raises(ValueError, match="'a' is already added"):
        sim.add(Writer("a", Schedule(steps=1), print))


def test_max_steps_counts_per_call_and_stops_cleanly():
    sim, log = _sim(n_steps=10, max_steps=3)
    sim.run(progress=False)
    assert (sim.step, sim.limit_reached) == (3, "run.max_steps")
    assert log == _expected(0, 3)  # ..., b at 3, then the stop checkpoint, then a's last write
    log.clear()
    sim.run(progress=False)  # goes on from step 3 (the restart path: same objects here)
    assert (sim.step, sim.limit_reached) == (6, "run.max_steps")
    # a wrote at 3 at the end of the first call; nothing is due again at step 3
    assert log == _expected(4, 6)
    log.clear()
    sim.max_steps = 4  # reaches the end time exactly: a completed run, not a pause
    sim.run(progress=False)
    assert (sim.step, sim.limit_reached) == (10, None)
    assert log == _expected(7, 10)


def test_wall_time_limit_stops_after_the_first_step_past_it():
    sim, log = _sim(n_steps=10, max_wall_time=1e-9)
    sim.run(progress=False)
    assert (sim.step, sim.limit_reached) == (1, "run.max_wall_time")
    assert log == _expected(0, 1)


def test_interrupt_writes_the_checkpoint_before_the_last_writes(monkeypatch):
    monkeypatch.setattr(cfddem.signals, "pending",
                        lambda: signal.SIGINT if sim.step >= 5 else None)
    sim, log = _sim(n_steps=10)
    with pytest.raises(Interrupted):
        sim.run(progress=False)
    assert sim.step == 5 and log == _expected(0, 5)


def test_state_dict_keeps_last_step_schedule_and_output():
    rows = []
    w = Writer("m", Schedule(time=2.5e-3), lambda s: rows.append(s.step),
               state=lambda: {"rows": len(rows)})
    sim = _Clock(gas=None, dem=None, coupler=None, dt=1e-3, n_sub=1, end_time=4e-3)
    sim.add(w)
    sim.run(progress=False)
    assert rows == [0, 3, 4]  # 0, first step past 2.5 ms, and the end
    d = w.state_dict()
    assert d == {"last": 4, "schedule": {"next": 5e-3}, "output": {"rows": 3}}
    fresh = Writer("m", Schedule(time=2.5e-3), print)
    fresh.load_state_dict(d)
    assert (fresh.last, fresh.schedule.state_dict()) == (4, {"next": 5e-3})
    assert Callback.saved_output({"callbacks": {"m": d}}, "m") == {"rows": 3}
    assert Callback.saved_output(None, "m") is None
