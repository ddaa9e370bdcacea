"""Tests of the rerun recordings, the record/replay commands and the HTML animation.

Everything runs headless: no display, no viewer window.  Recordings are read back with
rerun's own reader (``rerun.chunk.RrdReader``).  The smoke scenarios keep this fast.
"""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

import geogait as gg
from geogait.cli import main as cli
from geogait.cli import record as cli_record
from geogait.output import recording, rerun_log
from geogait.output import scenarios as scn
from geogait._io import atomic_paths
from geogait.output.geometry import world_geometry


@pytest.fixture(autouse=True)
def no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """Every smoke scenario recorded once: name -> (scenario, path)."""
    for var in ("DISPLAY", "WAYLAND_DISPLAY"):
        os.environ.pop(var, None)
    out = tmp_path_factory.mktemp("recordings")
    res = {}
    for name in scn.SCENARIOS:
        sc = scn.get(name, smoke=True)
        res[name] = (sc, recording.record(sc, out / f"{name}.rrd"))
    return res


def read(path) -> dict:
    """Entity path -> list of record batches, from rerun's own reader."""
    out = defaultdict(list)
    for ch in RrdReader(path).stream().to_chunks():
        out[str(ch.entity_path)].append(ch.to_record_batch())
    return out


def series(batches, entity, column="Scalars:scalars"):
    """(step, values) of a temporal entity, sorted by step."""
    steps, vals = [], []
    for rb in batches[entity]:
        if "step" not in rb.schema.names or column not in rb.schema.names:
            continue
        steps += rb.column("step").to_pylist()
        vals += rb.column(column).to_pylist()
    order = np.argsort(steps, kind="stable")
    return np.asarray(steps)[order], [vals[k] for k in order]


def scalars(batches, entity):
    steps, vals = series(batches, entity)
    return steps, np.array([v[0] for v in vals], dtype=float)


# ---------------------------------------------------------------------- recordings


def test_recording_is_written_headless_without_display_or_viewer(recorded, tmp_path):
    assert "DISPLAY" not in os.environ and "WAYLAND_DISPLAY" not in os.environ
    for sc, path in recorded.values():
        info = recording.check_recording(path)
        assert info["rerun_version"] == rr.__version__
        assert path.stat().st_size > 0
    # nothing but the recordings and their sidecars: no temporary file left behind
    names = {p.name for p in path.parent.iterdir()}
    assert names == {f"{n}.{ext}" for n in recorded for ext in ("rrd", "json")}


@pytest.mark.parametrize("name", list(scn.SCENARIOS))
def test_logged_body_poses_equal_the_computed_trajectory(recorded, name):
    sc, path = recorded[name]
    b = read(path)
    n = len(sc.trajectory)
    for k, key in enumerate(("x", "y", "theta")):
        steps, v = scalars(b, f"/plots/pose/{key}")
        assert steps.tolist() == list(range(n))
        assert np.max(np.abs(v - sc.trajectory.pose[:, k])) <= 1e-12


@pytest.mark.parametrize("name", list(scn.SCENARIOS))
def test_logged_contact_state_matches_the_gait_phase(recorded, name):
    sc, path = recorded[name]
    b = read(path)
    n = sc.params["n_per_cycle"]
    steps, phase = scalars(b, "/plots/gait/phase")
    # analytic phase of sample i: 2 pi (i mod n) / n
    assert np.allclose(phase, 2 * np.pi * (steps % n) / n, atol=1e-12)
    first_half = phase < np.pi - 1e-9  # pair 0 stands on [0, pi), pair 1 on [pi, 2 pi)
    for k in range(sc.trajectory.contact.shape[1]):
        _, c = scalars(b, f"/plots/gait/contact/{k + 1}")
        legs = [set(s.pair) for s in sc.stances]
        if k + 1 in legs[0]:
            expected = first_half
        elif len(legs) > 1 and k + 1 in legs[1]:
            expected = ~first_half
        else:
            pytest.fail(f"leg {k + 1} is in no stance pair of {name}")
        # tau = pi exactly ends the first stance and starts the second
        assert np.array_equal(c.astype(bool), expected), f"leg {k + 1}"


def test_forward_trot_final_pose_is_the_net_displacement_to_the_fifth(recorded):
    sc, path = recorded["forward_trot"]
    b = read(path)
    final = [scalars(b, f"/plots/pose/{k}")[1][-1] for k in ("x", "y", "theta")]
    expected = gg.se2.power(gg.TwoBeatGait("trot", u1=(1, 1)).net_displacement(), 5)
    assert np.allclose(final, expected, atol=1e-12)


def test_stance_feet_are_large_red_and_pinned_swing_feet_small_blue(recorded):
    sc, path = recorded["forward_trot"]
    b = read(path)
    tr = sc.trajectory
    for k in range(4):
        ent = f"/plots/gait/contact/{k + 1}"
        _, contact = scalars(b, ent)
        _, radii = series(b, f"/world/robot/legs/{k + 1}/foot", "Points2D:radii")
        _, colors = series(b, f"/world/robot/legs/{k + 1}/foot", "Points2D:colors")
        _, pos = series(b, f"/world/robot/legs/{k + 1}/foot", "Points2D:positions")
        radii = np.array([r[0] for r in radii])
        colors = np.array([c[0] for c in colors])
        pos = np.array([p[0] for p in pos])
        on = contact.astype(bool)
        assert np.all(radii[on] > radii[~on].max())
        assert len(set(colors[on])) == 1 and len(set(colors[~on])) == 1
        assert colors[on][0] != colors[~on][0]
        assert np.allclose(pos, tr.feet[:, k], atol=1e-5)  # float32 storage
        # a pinned foot does not move while it stands
        runs = np.split(np.arange(len(on)), np.nonzero(np.diff(on.astype(int)))[0] + 1)
        for r in runs:
            if on[r[0]]:
                assert np.ptp(pos[r], axis=0).max() < 1e-5


def test_footholds_and_path_are_logged(recorded):
    sc, path = recorded["forward_trot"]
    b = read(path)
    geom = world_geometry(sc.trajectory)
    steps, holds = series(b, "/world/footholds", "Points2D:positions")
    assert np.allclose(np.array(holds[-1]), geom.foothold, atol=1e-5)
    counts = [len(h) for h in holds]
    assert counts == sorted(counts)  # the set only grows
    full = [rb for rb in b["/world/path/full"] if "LineStrips2D:strips" in rb.schema.names]
    strip = np.array(full[0].column("LineStrips2D:strips").to_pylist()[0][0])
    assert np.allclose(strip, sc.trajectory.pose[:, :2], atol=1e-5)
    _, trace = series(b, "/world/path/trace", "LineStrips2D:strips")
    assert np.allclose(trace[-1][0][-1], sc.trajectory.pose[-1, :2], atol=1e-5)


@pytest.mark.parametrize("name", ["fourbar_gait", "forward_trot"])
def test_each_stance_pair_has_a_shape_space_view(recorded, name):
    sc, path = recorded[name]
    b = read(path)
    for st in sc.stances:
        base = f"/shape/{st.name}"
        cont = [rb for rb in b[f"{base}/contours"] if "LineStrips2D:strips" in rb.schema.names]
        strips = cont[0].column("LineStrips2D:strips").to_pylist()[0]
        assert len(strips) >= 4
        F = [st.F(np.array(s)) for s in strips]
        assert max(float(np.ptp(f)) for f in F) < 1e-4  # each strip on one level (float32)
        cols = [k - 1 for k in st.pair]
        _, cur = series(b, f"{base}/current", "Points2D:positions")
        assert np.allclose(np.array([c[0] for c in cur]), sc.trajectory.alpha[:, cols], atol=1e-6)
        assert f"{base}/path" in b and f"{base}/window" in b


def test_timelines_step_gait_time_and_cycle(recorded):
    sc, path = recorded["speed_control"]
    b = read(path)
    rb = next(r for r in b["/plots/pose/x"] if "gait_time" in r.schema.names)
    assert str(rb.schema.field("gait_time").type).startswith("duration")
    steps = np.array(rb.column("step").to_pylist())
    ns = np.array(rb.column("gait_time").cast("int64").to_pylist())
    cyc = np.array(rb.column("cycle").to_pylist())
    n = sc.params["n_per_cycle"]
    assert np.allclose(ns * 1e-9, steps / n, atol=1e-9)  # one gait cycle = one second
    assert np.array_equal(cyc, np.minimum(steps // n, 14))


def test_blueprint_description_and_sidecar(recorded):
    sc, path = recorded["direction_control"]
    assert RrdReader(path).blueprints()
    b = read(path)
    text = b["/description"][0].column("TextDocument:text").to_pylist()[0][0]
    assert sc.title in text and "Fig. 6c" in text and '"gains"' in text
    side = json.loads(recording.sidecar_path(path).read_text())
    assert side["rerun_sdk"] == rr.__version__ and side["geogait"] == gg.__version__
    assert side["params"] == sc.params and side["name"] == sc.name


def _points_at_steps(batches, entity):
    """(steps, list of (k, 2) arrays) of a Points2D entity logged over time."""
    steps, pts = series(batches, entity, "Points2D:positions")
    return steps, [np.array(p, float).reshape(-1, 2) for p in pts]


def test_path_following_recording_shows_reference_plan_and_execution(recorded):
    sc, path = recorded["figure8_closed_loop"]
    res, n = sc.following, sc.params["n_per_cycle"]
    b = read(path)
    # the reference path (static) and its target poses, one per cycle
    strip = [rb for rb in b["/world/reference/path"] if "LineStrips2D:strips" in rb.schema.names]
    ref = np.array(strip[0].column("LineStrips2D:strips").to_pylist()[0][0])
    assert np.allclose(ref, res.path.dense[:, :2], atol=1e-5)
    tgt = [rb for rb in b["/world/reference/targets"] if "Points2D:positions" in rb.schema.names]
    assert np.allclose(np.array(tgt[0].column("Points2D:positions").to_pylist()[0]),
                       res.path.poses[:, :2], atol=1e-5)
    # the executed cycle ends grow by one per cycle and are the robot's own pose there
    steps, executed = _points_at_steps(b, "/world/plan/executed")
    assert steps.tolist() == [k * n for k in range(res.path.cycles + 1)]
    assert [len(p) for p in executed] == list(range(1, res.path.cycles + 2))
    _, x = scalars(b, "/plots/pose/x")
    _, y = scalars(b, "/plots/pose/y")
    assert np.allclose(executed[-1], np.c_[x[::n], y[::n]], atol=1e-5)
    # each executed end is the previous one moved by the cycle's slipped exact displacement
    z = np.array([g.net_displacement() for g, _ in sc.gaits])
    f, e = res.slip_scale, res.slip_heading
    _, th = scalars(b, "/plots/pose/theta")
    ends = np.c_[x[::n], y[::n], th[::n]]
    moved = gg.se2.compose(ends[:-1], np.c_[f[:, None] * z[:, :2], f * z[:, 2] + e])
    assert np.allclose(moved[:, :2], ends[1:, :2], atol=1e-9)
    # the planned end of cycle k is logged when the plan is made, at its start
    steps, planned = _points_at_steps(b, "/world/plan/planned")
    N = res.path.cycles
    assert steps.tolist() == [k * n for k in range(N + 1)]
    assert [len(p) for p in planned] == [min(k + 1, N) for k in range(N + 1)]
    assert np.allclose(planned[-1], res.planned_ends[:, :2], atol=1e-5)
    if res.closed_loop:  # planned from the measured pose: planned end = pose * planned z
        pz = gg.se2.compose(ends[:-1], res.z_planned)
        assert np.allclose(planned[-1], pz[:, :2], atol=1e-5)
    # tracking errors per cycle end, and a view for them in the blueprint
    for key, values in (("cross_track", res.cross_track), ("heading", res.heading_error)):
        steps, v = scalars(b, f"/plots/tracking/{key}")
        assert steps.tolist() == [k * n for k in range(res.path.cycles + 1)]
        assert np.allclose(v, values, atol=1e-12)
    assert RrdReader(path).blueprints()
    text = b["/description"][0].column("TextDocument:text").to_pylist()[0][0]
    assert "no counterpart in the paper" in text and "reference path" in text


def test_following_recording_needs_the_runs_own_trajectory(recorded, tmp_path):
    sc, _ = recorded["figure8_closed_loop"]
    with pytest.raises(gg.RecordingError, match="n_per_cycle"):
        recording.record_trajectory(sc.trajectory, tmp_path / "x.rrd", "x",
                                    params={**sc.params, "n_per_cycle": 7},
                                    following=sc.following)
    assert not list(tmp_path.iterdir())


def test_a_dense_trajectory_is_recorded_at_every_stride_th_sample(tmp_path):
    """200 samples per cycle are logged every 5th (40 per cycle), on the trajectory's own
    sample indices, with both stance changes of every cycle among them."""
    n, cycles = 200, 2
    tr = gg.TwoBeatGait("trot", u1=(1.0, 0.5)).trajectory(cycles=cycles, n_per_cycle=n)
    path = recording.record_trajectory(tr, tmp_path / "dense.rrd", "dense",
                                       params={"n_per_cycle": n}, smoke=True)
    side = json.loads(recording.sidecar_path(path).read_text())
    assert side["stride"] == 5 and side["samples"] == n * cycles // 5 + 1
    b = read(path)
    for k, key in enumerate(("x", "y", "theta")):
        steps, v = scalars(b, f"/plots/pose/{key}")
        assert steps.tolist() == list(range(0, n * cycles + 1, 5))
        assert np.max(np.abs(v - tr.pose[::5, k])) <= 1e-12
    steps, c = scalars(b, "/plots/gait/contact/1")
    assert {0, n // 2, n, 3 * n // 2, 2 * n} <= set(steps.tolist())
    assert np.array_equal(c.astype(bool), tr.contact[steps, 0])
    # a sparse trajectory is logged whole
    sparse = recording.record_trajectory(tr, tmp_path / "all.rrd", "all", smoke=True)
    assert json.loads(recording.sidecar_path(sparse).read_text())["stride"] == 1


# ---------------------------------------------------------------------- bad inputs


def test_missing_recording_is_reported(tmp_path):
    with pytest.raises(gg.RecordingError, match="does not exist"):
        recording.check_recording(tmp_path / "nope.rrd")


@pytest.mark.parametrize("cut, says", [(10, "no RRF2 header"), (200, "no end-of-file footer"),
                                       ("half", "no end-of-file footer"),
                                       (-10, "no end-of-file footer"),
                                       (-1, "no end-of-file footer")])
def test_truncated_recording_is_reported(recorded, tmp_path_factory, cut, says):
    data = recorded["forward_trot"][1].read_bytes()
    n = len(data) // 2 if cut == "half" else (cut if cut > 0 else len(data) + cut)
    p = tmp_path_factory.mktemp("rec") / "x.rrd"  # a path free of the words looked for
    p.write_bytes(data[:n])
    with pytest.raises(gg.RecordingError) as e:
        recording.check_recording(p)
    msg = str(e.value).replace(str(p), "<path>")
    assert "\n" not in msg and msg.startswith("<path> ")
    assert says in msg
    if says.endswith("footer"):
        assert "truncated" in msg


def test_recording_of_another_rerun_version_is_reported(recorded, tmp_path):
    data = bytearray(recorded["forward_trot"][1].read_bytes())
    assert data[:4] == b"RRF2" and tuple(data[4:7]) == tuple(
        map(int, rr.__version__.split(".")[:3])
    )
    data[5] -= 1  # minor version byte
    p = tmp_path / "old.rrd"
    p.write_bytes(bytes(data))
    with pytest.raises(gg.RecordingError, match=r"written by rerun 0\.40\.0"):
        recording.check_recording(p)


def test_sidecar_of_another_rerun_version_is_reported(recorded, tmp_path):
    src = recorded["forward_trot"][1]
    p = tmp_path / "trot.rrd"
    p.write_bytes(src.read_bytes())
    doc = json.loads(recording.sidecar_path(src).read_text())
    doc["rerun_sdk"] = "0.39.1"
    recording.sidecar_path(p).write_text(json.dumps(doc))
    with pytest.raises(gg.RecordingError, match="0.39.1"):
        recording.check_recording(p)
    recording.sidecar_path(p).write_text("{not json")
    with pytest.raises(gg.RecordingError, match="malformed"):
        recording.check_recording(p)


def test_junk_file_is_not_a_recording(tmp_path):
    p = tmp_path / "junk.rrd"
    p.write_bytes(b"hello world " * 10)
    with pytest.raises(gg.RecordingError, match="not a rerun recording"):
        recording.check_recording(p)


def test_unknown_scenario_name_is_reported():
    with pytest.raises(gg.UnknownNameError, match="forward_trot"):
        scn.get("moonwalk")


def test_interrupted_recording_leaves_no_file_under_the_final_name(monkeypatch, tmp_path, recorded):
    sc = recorded["forward_trot"][0]

    def boom(*a, **k):
        raise KeyboardInterrupt("simulated interruption mid-write")

    monkeypatch.setattr(recording, "log_plots", boom)
    target = tmp_path / "trot.rrd"
    with pytest.raises(KeyboardInterrupt):
        recording.record(sc, target)
    assert not target.exists() and not recording.sidecar_path(target).exists()
    assert list(tmp_path.iterdir()) == []
    # an earlier complete recording survives an interrupted re-recording untouched
    monkeypatch.undo()
    recording.record(sc, target)
    before = target.read_bytes()
    monkeypatch.setattr(recording, "log_plots", boom)
    with pytest.raises(KeyboardInterrupt):
        recording.record(sc, target)
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trot.json", "trot.rrd"]


def test_recording_into_a_read_only_folder_is_an_os_error_naming_the_path(read_only_dir,
                                                                            recorded):
    sc = recorded["fourbar_gait"][0]
    target = read_only_dir / "x.rrd"
    with pytest.raises(OSError) as e:
        recording.record(sc, target)
    assert not isinstance(e.value, RuntimeError) and str(target) in str(e.value)
    assert ".geogait-partial" not in str(e.value)


def test_cli_record_into_a_read_only_folder_exits_2_with_one_line(capsys, read_only_dir,
                                                                   monkeypatch):
    def boom(*a, **k):
        raise AssertionError("the scenario was built before the destination was checked")

    monkeypatch.setattr(scn, "get", boom)
    for out in (read_only_dir / "x.rrd", read_only_dir / "new" / "x.rrd", read_only_dir):
        assert run(["record", "forward_trot", "--smoke", "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("geogait: error: cannot write")
        assert "not writable" in err and "Traceback" not in err


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_recordings_follow_the_umask(recorded, tmp_path, umask):
    old = os.umask(umask)
    try:
        p = recording.record(recorded["fourbar_gait"][0], tmp_path / "x.rrd")
    finally:
        os.umask(old)
    for f in (p, recording.sidecar_path(p)):
        assert f.stat().st_mode & 0o777 == 0o666 & ~umask, f.name


@pytest.mark.timeout(300)
def test_a_recording_killed_mid_write_is_cleaned_by_the_next_one(tmp_path, repo_root):
    target = tmp_path / "x.rrd"
    env = dict(os.environ, PYTHONPATH=str(repo_root))
    proc = subprocess.Popen([sys.executable, "-m", "geogait", "record", "--gait", "trot",
                             "--cycles", "300", "--out", str(target)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 200
        while not any(p.stat().st_size > 100_000 for p in tmp_path.iterdir()
                      if p.name.endswith(".geogait-partial")):
            assert proc.poll() is None and time.monotonic() < deadline, "nothing was written"
            time.sleep(0.05)
        proc.kill()  # SIGKILL mid-write: the process cannot clean up
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left and all(re.fullmatch(rf"\.x\.(rrd|json)\.{proc.pid}\.[0-9a-f]{{8}}"
                                     r"\.geogait-partial", n) for n in left), left
    assert not target.exists()
    assert run(["record", "fourbar_gait", "--smoke", "--out", str(target)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.json", "x.rrd"]


def test_recording_and_sidecar_are_replaced_together_or_not_at_all(tmp_path):
    rrd, side = tmp_path / "a.rrd", tmp_path / "a.json"
    with atomic_paths(rrd, side) as (t1, t2):
        t1.write_bytes(b"one")
        t2.write_text("1")
        assert not rrd.exists() and not side.exists()  # nothing under the final names yet
    assert (rrd.read_bytes(), side.read_text()) == (b"one", "1")
    with pytest.raises(RuntimeError):
        with atomic_paths(rrd, side) as (t1, t2):
            t1.write_bytes(b"two")  # the recording is complete, the sidecar is not
            raise RuntimeError("interrupted before the sidecar")
    assert (rrd.read_bytes(), side.read_text()) == (b"one", "1")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "a.rrd"]


def test_growing_sets_grow_by_start_step_and_respect_the_cap():
    pts = np.arange(40.0).reshape(20, 2)
    flat, lengths = rerun_log.growing(pts, np.arange(20), 20)
    assert lengths.tolist() == list(range(1, 21))
    assert np.array_equal(flat[-20:], pts)
    flat, lengths = rerun_log.growing(pts, np.arange(20), 20, max_points=5)
    assert lengths.max() <= 6
    assert np.array_equal(flat[-1], pts[-1])  # the newest point is always kept


def test_gait_time_is_one_second_per_cycle():
    tau = np.array([0.0, np.pi, 2 * np.pi, 7 * np.pi])
    assert np.allclose(rerun_log.gait_seconds(tau), [0.0, 0.5, 1.0, 3.5])
    assert np.allclose(rerun_log.gait_phase(tau), [0.0, np.pi, 0.0, np.pi])


# ---------------------------------------------------------------------- command line


def run(argv):
    """``python -m geogait ARGV`` in-process: the one error path of ``geogait.cli.main``."""
    return cli.main(argv)


def test_cli_record_list(capsys):
    assert run(["record", "--list"]) == 0
    out = capsys.readouterr().out
    for name, spec in scn.SCENARIOS.items():
        assert name in out and spec.title in out and spec.figure in out


def test_cli_record_scenario_and_custom_gait(capsys, tmp_path):
    assert run(["record", "fourbar_gait", "--smoke", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    p = tmp_path / "fourbar_gait.rrd"
    assert str(p) in out and ("kB" in out or "MB" in out)
    recording.check_recording(p)
    target = tmp_path / "mine.rrd"
    argv = [
        "record",
        "--gait",
        "trot",
        "--scale",
        "-1",
        "1",
        "--slide",
        "0",
        "0",
        "--cycles",
        "2",
        "--smoke",
        "--out",
        str(target),
    ]
    assert run(argv) == 0
    b = read(target)
    x = scalars(b, "/plots/pose/x")[1][-1]
    z = gg.TwoBeatGait("trot", u1=(-1, 1)).net_displacement()
    assert x == pytest.approx(gg.se2.power(z, 2)[0], abs=1e-12)


def test_cli_record_default_folder(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert run(["record", "forward_trot", "--smoke"]) == 0
    assert (tmp_path / "build" / "recordings" / "forward_trot.rrd").is_file()


def test_cli_record_bad_inputs_exit_2(capsys, tmp_path):
    assert run(["record", "moonwalk", "--out", str(tmp_path)]) == 2
    assert "forward_trot" in capsys.readouterr().err
    assert (
        run(["record", "--gait", "trot", "--scale", "2", "1", "--out", str(tmp_path)]) == 2
    )
    assert "outside the allowed range" in capsys.readouterr().err
    assert run(["record"]) == 2
    assert list(tmp_path.iterdir()) == []


def test_cli_replay_resolves_names_and_checks(capsys, tmp_path, monkeypatch, recorded):
    assert cli_record.resolve_recording("forward_trot") == Path("build/recordings/forward_trot.rrd")
    assert cli_record.resolve_recording("x/y.rrd") == Path("x/y.rrd")
    monkeypatch.chdir(tmp_path)
    assert run(["replay", "forward_trot"]) == 2  # not recorded here
    assert "does not exist" in capsys.readouterr().err
    args = cli.build_parser().parse_args(["replay", "forward_trot", "--web", "--port", "9191"])
    assert args.web and args.port == 9191


def test_cli_replay_without_display_suggests_web(capsys, recorded):
    path = recorded["forward_trot"][1]
    assert run(["replay", str(path)]) == 2
    err = capsys.readouterr().err
    assert "no display" in err and "--web" in err


def test_cli_replay_web_refuses_a_busy_port(capsys, recorded):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert run(["replay", str(recorded["forward_trot"][1]), "--web", "--port", str(port)]) == 2
    assert f"port {port} on 127.0.0.1 is in use" in capsys.readouterr().err


@pytest.mark.timeout(120)
@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_cli_replay_web_serves_on_localhost_until_stopped(recorded, stop):
    cmd = [sys.executable, "-m", "geogait", "replay", str(recorded["forward_trot"][1]), "--web",
           "--port", "0"]
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    try:
        proc.stdout.readline()  # the recording's summary
        base = re.search(r"http://127\.0\.0\.1:(\d+)/", proc.stdout.readline())
        port, deadline = int(base.group(1)), time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(base.group(0), timeout=10) as r:
                    assert r.status == 200 and b"<html" in r.read(2000).lower()
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline, "viewer not served"
                time.sleep(0.2)
        proc.send_signal(stop)
        proc.wait(timeout=20)  # the viewer is this very process (exec), nothing is left
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", port), timeout=2).close()


