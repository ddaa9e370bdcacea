"""Tests of the planning commands: ``schedule``, ``inverse`` and ``follow`` (geogait.cli.planning).

Every command runs in-process through ``geogait.cli.main`` (the one error path), and once in
a real ``python -m geogait`` process.  Library results are checked with evaluators other than
the ones the commands use (``TwoBeatGait.net_displacement``, the group product of the
executed cycles, the schedule file read back).
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import geogait as gg
from geogait.cli import main as cli
from geogait.design import planning
from geogait.output import recording
from geogait.mechanics import se2
from geogait.design.schedule import Schedule


def run(capsys, *argv):
    """``geogait.cli.main(argv)`` in-process: (exit code, stdout, stderr)."""
    code = cli.main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def one_line_error(code, err):
    return (code == 2 and err.count("\n") == 1 and err.startswith("geogait: error:")
            and "Traceback" not in err)


def wrapped(d):
    d = np.array(d, float)
    d[..., 2] = se2.wrap(d[..., 2])
    return d


@pytest.mark.parametrize("command", ["schedule", "inverse", "follow"])
def test_planning_commands_have_help_and_are_listed(capsys, command):
    code, out, _ = run(capsys, command, "--help")
    assert code == 0 and "usage:" in out and command in out
    code, out, _ = run(capsys, "--help")
    assert code == 0 and command in out


# --------------------------------------------------------------------------- schedule
def test_schedule_writes_a_checked_file_that_loads_back(capsys, tmp_path):
    out = tmp_path / "trot_schedule.npz"
    code, text, _ = run(capsys, "schedule", "--gait", "trot", "--out", out)
    assert code == 0 and str(out) in text and "6936 bytes" in text  # 2 tables 17 x 17 x 3 float32
    sched = Schedule.load(out, gait="trot")
    assert sched.resolution == 17 and sched.nbytes == 2 * 17 * 17 * 3 * 4
    # the loaded schedule reproduces the exact displacement to 1e-4 per cycle
    u = np.random.default_rng(5).uniform(-1, 1, size=(500, 4))
    exact = gg.cycle_displacement("trot", u[:, 0], u[:, 1], u[:, 2], u[:, 3])
    assert np.abs(wrapped(sched.lookup(u) - exact)).max() < 1e-4


def test_schedule_json_reports_metadata_and_error(capsys, tmp_path):
    out = tmp_path / "bound.npz"
    code, text, _ = run(capsys, "schedule", "--gait", "bound", "--resolution", "9",
                        "--dtype", "float64", "--out", out, "--json")
    assert code == 0
    rep = json.loads(text)
    meta = rep["metadata"]
    assert (meta["gait"], meta["resolution"], meta["dtype"]) == ("bound", 9, "float64")
    assert meta["pairs"] == [list(p) for p in gg.GAIT_PAIRS["bound"]]
    assert rep["table_bytes"] == 2 * 9 * 9 * 3 * 8 and rep["file_bytes"] == out.stat().st_size
    assert 0 < rep["error"]["max"] < 1e-2
    assert Schedule.load(out).gait == "bound"


@pytest.mark.parametrize("argv", [
    ["schedule", "--out", "s.txt"],
    ["schedule", "--gait", "canter", "--out", "s.npz"],
    ["schedule", "--resolution", "0", "--out", "s.npz"],
    ["schedule", "--resolution", "3", "--degree", "5", "--out", "s.npz"],
    ["inverse", "--to", "nan", "1", "0"],
    ["inverse", "--to", "0", "1", "inf"],
    ["inverse", "--to", "0", "1"],
    ["inverse", "--to", "0", "3", "0"],  # unreachable, no --clip
    ["inverse", "--to", "0", "1", "0", "--schedule", "missing.npz"],
    ["follow", "--path", "figure9"],
    ["follow", "--cycles", "0"],
    ["follow", "--out", "x.rrd"],  # --out without --record
    ["follow", "--gait", "gallop"],
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert one_line_error(code, err), err
    assert out == "" and not list(tmp_path.iterdir())


def test_corrupt_or_foreign_schedule_file_exits_2(capsys, tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"PK\x03\x04 not really a zip")
    code, _, err = run(capsys, "inverse", "--to", "0", "1", "0", "--schedule", bad)
    assert one_line_error(code, err) and "truncated or corrupt" in err
    good = tmp_path / "trot.npz"
    Schedule.build("trot", resolution=9).save(good)
    code, _, err = run(capsys, "inverse", "--to", "0", "1", "0", "--gait", "pace",
                       "--schedule", good)
    assert one_line_error(code, err) and "not the pace" in err


# --------------------------------------------------------------------------- inverse
def test_inverse_json_inputs_give_the_target_exactly(capsys):
    target = [0.1, 1.2, 0.05]
    code, out, _ = run(capsys, "inverse", "--to", *target, "--json")
    assert code == 0
    rep = json.loads(out)
    assert len(rep["u1"]) == 2 and len(rep["u2"]) == 2
    # an evaluator the command does not use: the gait's own subgaits and their group product
    z = gg.TwoBeatGait("trot", u1=tuple(rep["u1"]), u2=tuple(rep["u2"])).net_displacement()
    assert np.abs(wrapped(z - target)).max() < 1e-10
    assert np.allclose(rep["z"], z, atol=1e-12)
    assert rep["residual"] == pytest.approx(np.abs(wrapped(np.array(rep["z"]) - target)).max(),
                                            abs=1e-15)
    assert rep["residual"] < 1e-10 and rep["clipped"] is False
    assert all(abs(v) <= 1 for v in rep["u1"] + rep["u2"])


def test_inverse_of_a_gaits_displacement_needs_no_more_effort(capsys):
    u1, u2 = (0.3, 0.9), (-0.2, 0.4)
    z = gg.TwoBeatGait("trot", u1=u1, u2=u2).net_displacement()
    code, out, _ = run(capsys, "inverse", "--to", *z, "--json")
    rep = json.loads(out)
    assert code == 0 and rep["residual"] < 1e-10
    assert sum(v * v for v in rep["u1"] + rep["u2"]) <= sum(v * v for v in u1 + u2) + 1e-12


def test_inverse_human_output_names_the_subgaits(capsys):
    code, out, _ = run(capsys, "inverse", "--to", "0", "1", "0")
    assert code == 0 and "u1 (S13, S24)" in out and "u2 (S13, S24)" in out
    assert "residual" in out


def test_unreachable_target_names_the_nearest_point_and_clip_returns_it(capsys):
    target = [0.0, 3.0, 0.0]
    with pytest.raises(gg.UnreachableError) as e:
        planning.design_gait(target)
    code, _, err = run(capsys, "inverse", "--to", *target)
    assert one_line_error(code, err) and "not reachable" in err and "nearest" in err
    code, out, _ = run(capsys, "inverse", "--to", *target, "--clip", "--json")
    rep = json.loads(out)
    assert code == 0 and rep["clipped"] is True
    assert np.allclose(rep["z"], e.value.nearest, atol=1e-9)
    assert rep["distance"] == pytest.approx(e.value.distance, abs=1e-9)
    assert rep["distance"] == pytest.approx(np.linalg.norm(wrapped(np.array(rep["z"]) - target)),
                                            abs=1e-9)
    # the nearest point really is reachable: its inputs give it
    z = gg.TwoBeatGait("trot", u1=tuple(rep["u1"]), u2=tuple(rep["u2"])).net_displacement()
    assert np.allclose(z, rep["z"], atol=1e-12)


def test_inverse_against_a_saved_schedule(capsys, tmp_path):
    path = tmp_path / "trot.npz"
    Schedule.build("trot").save(path)
    code, out, _ = run(capsys, "inverse", "--to", "0.1", "1.2", "0.05", "--model", "schedule",
                       "--schedule", path, "--json")
    rep = json.loads(out)
    assert code == 0 and rep["model"] == "schedule" and rep["model_residual"] < 1e-10
    assert 0 < rep["residual"] < 1e-4  # the schedule is 1e-4 accurate, the report is exact


# --------------------------------------------------------------------------- follow
def test_follow_json_is_a_consistent_deterministic_run(capsys):
    argv = ["follow", "--path", "lane_change", "--cycles", "16", "--closed-loop", "--json"]
    code, out, _ = run(capsys, *argv)
    assert code == 0
    rep = json.loads(out)
    assert rep["closed_loop"] and rep["cycles"] == 16 and len(rep["u"]) == 16
    assert np.allclose(rep["reference"], planning.reference_path("lane_change", 16).poses)
    poses, ze = np.array(rep["poses"]), np.array(rep["z_executed"])
    assert np.allclose(poses[0], 0) and len(poses) == 17
    # the poses are the product of the executed cycles, each the gait's displacement slipped
    g = np.zeros(3)
    slip = planning.SlipModel()
    f, e = slip.draw(16)
    for k, u in enumerate(rep["u"]):
        z = gg.TwoBeatGait("trot", u1=tuple(u[:2]), u2=tuple(u[2:])).net_displacement()
        assert np.allclose(ze[k], [f[k] * z[0], f[k] * z[1], f[k] * z[2] + e[k]], atol=1e-12)
        g = se2.compose(g, ze[k])
        assert np.allclose(wrapped(g - poses[k + 1]), 0, atol=1e-12)
    assert len(rep["cross_track"]) == len(rep["heading_error"]) == 17
    assert rep["summary"]["cross_track"]["max"] == pytest.approx(
        np.abs(rep["cross_track"]).max(), abs=0)
    code2, out2, _ = run(capsys, *argv)
    assert code2 == 0 and out2 == out  # the same inputs give the same plan, bit for bit


def test_follow_closed_loop_beats_open_loop_on_the_figure_eight(capsys):
    runs = {}
    for flag in ([], ["--closed-loop"]):
        code, out, _ = run(capsys, "follow", "--path", "figure8", *flag, "--json")
        assert code == 0
        runs["closed" if flag else "open"] = json.loads(out)
    closed, opened = (np.abs(runs[k]["cross_track"]) for k in ("closed", "open"))
    assert closed.max() < 0.1 < 1.0 < opened.max()
    assert opened[-1] > 10 * closed[-1]


def test_follow_without_slip_hits_the_targets(capsys):
    code, out, _ = run(capsys, "follow", "--path", "parallel_park", "--no-slip", "--json")
    rep = json.loads(out)
    assert code == 0 and rep["summary"]["position"]["max"] < 1e-3


def test_follow_table_prints_every_cycles_errors(capsys):
    code, out, _ = run(capsys, "follow", "--path", "lane_change", "--cycles", "16")
    assert code == 0
    lines = out.splitlines()
    rows = [ln.split() for ln in lines[2:-1]]
    assert [int(r[0]) for r in rows] == list(range(1, 17))
    res = planning.follow("lane_change", cycles=16, closed_loop=False)
    assert np.allclose([float(r[5]) for r in rows], res.cross_track[1:], atol=1e-5)
    assert np.allclose([float(r[6]) for r in rows], res.heading_error[1:], atol=1e-5)
    assert lines[-1].startswith("cross-track max")


def test_follow_record_writes_a_checked_recording(capsys, tmp_path):
    code, out, _ = run(capsys, "follow", "--path", "lane_change", "--cycles", "12",
                       "--closed-loop", "--record", "--smoke", "--out", tmp_path)
    assert code == 0
    path = tmp_path / "lane_change_closed_loop_x12.rrd"
    assert f"wrote {path}" in out
    info = recording.check_recording(path)
    assert "/world/plan/executed" in info["entities"]
    assert info["sidecar"]["params"]["closed_loop"] is True
    assert info["sidecar"]["params"]["cycles"] == 12


def test_python_m_geogait_inverse_in_a_subprocess(repo_root):
    res = subprocess.run([sys.executable, "-m", "geogait", "inverse", "--to", "0", "1", "0",
                          "--json"], capture_output=True, text=True, cwd=repo_root, timeout=300)
    assert res.returncode == 0, res.stderr
    rep = json.loads(res.stdout)
    assert rep["residual"] < 1e-10 and abs(rep["z"][1] - 1.0) < 1e-10
    res = subprocess.run([sys.executable, "-m", "geogait", "follow", "--path", "nowhere"],
                         capture_output=True, text=True, cwd=repo_root, timeout=300)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and res.stdout == ""
