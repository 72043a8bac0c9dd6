"""The thread chooser runs the faster count, probes the other briefly and backs off."""

from cfddem.dem.threads import BACKOFF_RATIO, PROBE_EVERY, PROBE_STEPS, ThreadChooser


def run(chooser, cost, chunks, steps=200):
    used = []
    for _ in range(chunks):
        threads, k = chooser.pick(steps)
        used.append((threads, k))
        chooser.record(threads, cost[threads])
    return used


def test_picks_the_faster_and_probes_briefly():
    ch = ThreadChooser(2)
    used = run(ch, {1: 1.0, 2: 0.5}, 40)
    assert used[0] == (1, 200) and used[1] == (2, PROBE_STEPS)
    probes = -(-38 // PROBE_EVERY)  # at most one probe of one thread per PROBE_EVERY chunks
    assert sum(t == 2 for t, _ in used[2:]) >= 38 - probes


def test_backs_off_when_the_other_count_is_much_slower():
    ch = ThreadChooser(2)
    used = run(ch, {1: 1.0, 2: 14.0}, 400)  # two threads 14x slower (a loaded machine)
    probes = [k for t, k in used if t == 2]
    assert all(k == PROBE_STEPS for k in probes)
    # probe steps are a few per cent of the steps at most
    assert sum(probes) * 14.0 / sum(k for _t, k in used) < 0.05
    assert ch.every > PROBE_EVERY and 14.0 > BACKOFF_RATIO


def test_one_thread_machine_never_probes():
    ch = ThreadChooser(1)
    assert {t for t, _ in run(ch, {1: 1.0}, 10)} == {1}
