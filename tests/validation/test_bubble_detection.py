"""Bubble detection and tracking of validation/coupled/bubbling_bed.py on synthetic frames
whose bubble size, position and rise speed are known."""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

_path = Path(__file__).resolve().parents[2] / "validation" / "coupled" / "bubbling_bed.py"
_spec = importlib.util.spec_from_file_location("bubbling_bed_validation", _path)
bb = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bb)

NX, NY, DX, DY = 15, 30, 0.003, 0.003


def frame(j0, with_jet=True, bubble=True):
    eps = np.full((NX, NY), 0.45)
    if with_jet:
        eps[7, 0:3] = 0.95                  # attached to the distributor: a jet
    if bubble:
        eps[6:9, j0:j0 + 3] = 0.9           # 3 x 3 cells: A = 9 dx dy
    eps[2, 10] = 0.9                        # one cell: below MIN_CELLS, noise
    return eps


def test_detects_size_and_position_and_sorts_out_jets_and_eruptions():
    bubbles, jets, erupting = bb.detect_bubbles(frame(5), DX, DY, h_bed=0.06)
    assert (jets, erupting, len(bubbles)) == (1, 0, 1)
    b = bubbles[0]
    assert b["d_eq"] == pytest.approx(math.sqrt(4 * 9 * DX * DY / math.pi))
    assert b["x"] == pytest.approx(7.5 * DX) and b["y"] == pytest.approx(6.5 * DY)
    # the same bubble reaching the bed surface (rows below h_bed = 7 cells) is erupting
    _, _, erupting = bb.detect_bubbles(frame(5), DX, DY, h_bed=7 * DY)
    assert erupting == 1


def test_tracks_give_the_rise_velocity():
    rise = 0.45                             # m/s: 1.5 cells per 10 ms frame
    times = 0.01 * np.arange(8)
    frames = []
    for t in times:
        j0 = 4 + int(round(rise * t / DY))
        frames.append(bb.detect_bubbles(frame(j0), DX, DY, h_bed=0.08)[0])
    tracks = bb.track_bubbles(frames, times, DX, DY)
    assert len(tracks) == 1 and len(tracks[0]) == len(times)
    slope = np.polyfit(times, [b["y"] for _, b in tracks[0]], 1)[0]
    assert slope == pytest.approx(rise, rel=0.1)   # frames snap to whole cells


def test_window_rule():
    cfg = {"inlet": {"velocity": 0.9, "ramp_time": 0.05}}
    assert bb.window_start(cfg, 0.027, 0.546) == pytest.approx(0.05 + 5 * 0.027 / 0.354)
    with pytest.raises(ValueError, match="inlet.velocity"):
        bb.window_start(cfg, 0.027, 1.0)
