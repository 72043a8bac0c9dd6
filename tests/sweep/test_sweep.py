"""cfddem.sweep on a LocalCluster of 2 workers: 4 pair points, a resume that runs nothing, a
failing point that leaves the others done. Each row is checked against the pair scene
evaluated in this process (the exact e does not depend on where it ran)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import cfddem
from cfddem.cli import main as cli
from cfddem.config import ConfigError
from cfddem.pair import scene
from cfddem.sweeps.points import combine, config_hash, parse_vary, resolve_points
from cfddem.sweeps.runner import _local_cluster

CASE = Path(__file__).resolve().parents[2] / "cases" / "pair_fcc"
VARY = {"collision.e_c": [0.5, 0.9], "collision.v0_over_ut": [0.2, 1.0]}
FAST = ["output.figure=false", "output.n_points=20"]


@pytest.fixture(scope="module")
def client():
    from distributed import Client

    cluster = _local_cluster(2, 1)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_local_cluster_listens_on_loopback_only(client):
    """Every socket the local sweep's cluster listens on (scheduler, its HTTP server, the
    workers, their nannies and HTTP servers) is bound to 127.0.0.1, as the OS reports them."""
    import psutil

    me = psutil.Process()
    workers = [p for p in me.children(recursive=True) if p.is_running()]
    listening = {(p.pid, c.laddr.ip, c.laddr.port) for p in [me, *workers]
                 for c in p.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN}
    http_port = client.cluster.scheduler.http_server.port
    assert http_port in {port for _, _, port in listening}  # the scheduler's HTTP server seen
    assert len({pid for pid, _, _ in listening}) >= 3  # this process and two workers
    assert {ip for _, ip, _ in listening} == {"127.0.0.1"}, listening


def _expected_e(values: dict) -> float:
    _, (p,) = resolve_points(CASE, [values], FAST)
    return scene.evaluate(p.config)["exact"]["e"]


def _stamps(out: Path) -> dict:
    """(mtime_ns, size) of every point's result.json and log.txt."""
    return {str(f.relative_to(out)): (f.stat().st_mtime_ns, f.stat().st_size)
            for f in sorted(out.glob("*/*")) if f.name in ("result.json", "log.txt")}


def test_four_points_then_resume_runs_nothing(client, tmp_path):
    out = tmp_path / "sw"
    df = cfddem.sweep(CASE, VARY, out=out, overrides=FAST, client=client, progress=False)
    assert len(df) == 4 and list(df["status"]) == ["done"] * 4
    assert list(df.attrs["vary"]) == list(VARY)
    for _, row in df.iterrows():
        values = {k: row[k] for k in VARY}
        assert row["exact.e"] == _expected_e(values)  # same code, same inputs: bitwise
        folder = out / row["point"]
        cfg = json.loads((folder / "config.resolved.json").read_text())
        assert config_hash("pair", cfg).startswith(row["point"])
        assert cfg["collision"]["e_c"] == values["collision.e_c"]
        assert json.loads((folder / "result.json").read_text())["status"] == "done"
        assert (folder / "pair.json").is_file()
    table = (out / "sweep.csv").read_text().splitlines()
    assert len(table) == 5 and table[0].startswith("collision.e_c,collision.v0_over_ut,status")

    before = _stamps(out)
    assert len(before) == 8
    again = cfddem.sweep(CASE, VARY, out=out, overrides=FAST, client=client, progress=False)
    assert _stamps(out) == before  # no point ran: its log would have grown
    assert again["exact.e"].tolist() == df["exact.e"].tolist()

    # the CLI on the finished sweep: resumes without starting a cluster
    assert cli(["sweep", str(CASE), "--vary", "collision.e_c=0.5,0.9",
                "--vary", "collision.v0_over_ut=0.2,1.0", "--out", str(out), "--no-progress"]
               + [a for o in FAST for a in ("--set", o)]) == 0
    assert _stamps(out) == before
    assert cli(["sweep", str(CASE), "--vary", "collision.e_c=0.5,0.9,0.7",
                "--vary", "collision.v0_over_ut=0.2,1.0", "--out", str(out), "--dry-run"]
               + [a for o in FAST for a in ("--set", o)]) == 0
    assert _stamps(out) == before and len(list(out.glob("*/"))) == 4  # listed, nothing run

    # the figure: one line per v0_over_ut, through the table's exact.e against e_c
    fig = cfddem.plot_sweep(out, "exact.e")
    assert (out / "exact.e.png").is_file()
    lines = fig.axes[0].get_lines()
    assert len(lines) == 2
    for line, (_, g) in zip(lines, df.groupby("collision.v0_over_ut")):
        g = g.sort_values("collision.e_c")
        assert list(line.get_xdata()) == list(g["collision.e_c"])
        assert list(line.get_ydata()) == list(g["exact.e"])
    with pytest.raises(ConfigError, match="not a column"):
        cfddem.plot_sweep(df, "exact.ee")

    # a lost result: only that point runs again
    victim = df["point"][2]
    (out / victim / "result.json").unlink()
    third = cfddem.sweep(CASE, VARY, out=out, overrides=FAST, client=client, progress=False)
    after = _stamps(out)
    changed = {k.split("/")[0] for k in after if after[k] != before.get(k)}
    assert changed == {victim}
    assert third["exact.e"].tolist() == df["exact.e"].tolist()


def test_failing_point_is_retried_once_and_recorded(client, tmp_path):
    # h0 = 0.05 R below h_min = 0.1 R: valid keys, refused when the scene builds the pair
    points = [{"collision.e_c": 0.5}, {"collision.e_c": 0.9},
              {"collision.e_c": 0.7, "near_contact.h0_over_r": 0.05}, {"collision.e_c": 0.3}]
    out = tmp_path / "sw"
    df = cfddem.sweep(CASE, points=points, out=out, overrides=FAST, client=client,
                      progress=False)
    assert df["status"].tolist() == ["done", "done", "failed", "done"]
    bad = df.iloc[2]
    assert bad["attempts"] == 2 and "h_min" in bad["error"] and "h0" in bad["error"]
    assert (out / bad["point"] / "log.txt").read_text().count("Traceback") == 2
    for i in (0, 1, 3):
        assert df["exact.e"][i] == _expected_e(points[i])
        # what the scene reports (logging) is in the point's own log, and only there
        log = (out / df["point"][i] / "log.txt").read_text().splitlines()
        assert [x for x in log if x.startswith("pair: St = ")] == [
            x for x in log if "wrote" in x and x.endswith(f"{df['point'][i]}/pair.json")]
        assert len(log) == 1 and "Traceback" not in log[0]
    rec = json.loads((out / bad["point"] / "result.json").read_text())
    assert rec["status"] == "failed" and rec["summary"] is None
    # a re-run tries the failed point again (once more, with its retry) and skips the others
    before = _stamps(out)
    cfddem.sweep(CASE, points=points, out=out, overrides=FAST, client=client, progress=False,
                 retries=0)
    after = _stamps(out)
    assert {k.split("/")[0] for k in after if after[k] != before[k]} == {bad["point"]}


def test_vary_parsing_and_refusals(tmp_path):
    assert parse_vary("collision.e_c=0.5, 0.9,1") == ("collision.e_c", [0.5, 0.9, 1])
    assert parse_vary("near_contact.law=k1,'slip'")[1] == ["k1", "slip"]
    assert parse_vary("inlet.profile=[[0, 1], [1, 2]],[[0, 3]]")[1] == [[[0, 1], [1, 2]],
                                                                        [[0, 3]]]
    assert combine({"a.b": [1, 2], "c.d": [3, 4]}, zipped=True) == [{"a.b": 1, "c.d": 3},
                                                                   {"a.b": 2, "c.d": 4}]
    assert len(combine({"a.b": [1, 2], "c.d": [3, 4, 5]})) == 6
    with pytest.raises(ConfigError, match="same number of values"):
        combine({"a.b": [1, 2], "c.d": [3]}, zipped=True)
    with pytest.raises(ConfigError, match="same configuration"):
        resolve_points(CASE, [{"collision.e_c": 0.5}, {"collision.e_c": 0.5}])
    with pytest.raises(ConfigError, match=r"collision\.e_cc: unknown key"):
        resolve_points(CASE, [{"collision.e_cc": 0.5}])
    with pytest.raises(ConfigError, match=r"collision\.e_c = 1\.5: out of range"):
        resolve_points(CASE, [{"collision.e_c": 1.5}])
    # a typo is refused before any cluster starts: exit code 2, nothing written
    assert cli(["sweep", str(CASE), "--vary", "collision.e_cc=0.5",
                "--out", str(tmp_path / "x")]) == 2
    assert not (tmp_path / "x").exists()


def test_bed_scene_points(client, tmp_path):
    """The bed scene through the same engine: two inlet velocities of cases/bed_2d, 10 CFD
    steps each; every summary scalar in the table is the one the scene wrote to summary.json.
    bed.method = place: the lattice at rest, so no settled-bed file is read or written."""
    bed = CASE.parent / "bed_2d"
    out = tmp_path / "bed"
    df = cfddem.sweep(bed, {"inlet.velocity": [0.8, 1.2]}, out=out, client=client,
                      progress=False,
                      overrides=["bed.method=place", "run.end_time=0.002", "run.progress=false",
                                 "output.snapshot=false", "output.vtk=false"])
    assert df["status"].tolist() == ["done", "done"]
    for _, row in df.iterrows():
        summary = json.loads((out / row["point"] / "summary.json").read_text())
        assert summary["status"] == "completed" and row["summary.status"] == "completed"
        for key in ("final_dp_bed", "final_bed_height", "steps", "n_particles"):
            assert row[key] == summary[key]
        cfg = json.loads((out / row["point"] / "config.resolved.json").read_text())
        assert cfg["inlet"]["velocity"] == row["inlet.velocity"]
    assert df["final_dp_bed"][0] != df["final_dp_bed"][1]


def test_cold_cache_runs_the_first_point_alone(client, tmp_path, monkeypatch):
    from cfddem.sweeps import runner

    monkeypatch.setattr(runner, "numba_cache_cold", lambda: True)
    out = tmp_path / "cold"
    df = cfddem.sweep(CASE, {"collision.e_c": [0.4, 0.6, 0.8]}, out=out, overrides=FAST,
                      client=client, progress=False)
    rec = [json.loads((out / p / "result.json").read_text()) for p in df["point"]]
    assert [r["status"] for r in rec] == ["done"] * 3
    assert min(r["started"] for r in rec[1:]) >= rec[0]["ended"]


def test_a_second_sweep_in_the_same_process_gets_its_own_thread_count(tmp_path):
    """The dask nanny writes its pre-spawn environment (NUMBA_NUM_THREADS) into os.environ
    and lets os.environ win over it next time: a 2-thread sweep after a 1-thread one in the
    same process used to run on 1 thread. Each must get its own, and os.environ is left as
    it was."""
    import os

    before = os.environ.get("NUMBA_NUM_THREADS")
    for i, th in enumerate((1, 2)):
        out = tmp_path / f"t{i}"
        df = cfddem.sweep(CASE, {"collision.e_c": [0.5]}, out=out, overrides=FAST, workers=1,
                          threads=th, progress=False)
        assert json.loads((out / df["point"][0] / "result.json").read_text())["threads"] == th
    assert os.environ.get("NUMBA_NUM_THREADS") == before
