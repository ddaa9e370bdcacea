"""Tests of the command line (geogait.cli.main, python -m geogait)."""

from __future__ import annotations

import csv
import errno
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import geogait as gg
from geogait import audit
from geogait.cli import common
from geogait.cli import main as cli
from geogait.gaits import control
from geogait.mechanics import se2


def run(capsys, *argv):
    """Run ``geogait.cli.main(argv)`` in-process; return (exit code, stdout, stderr)."""
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


# --------------------------------------------------------------------------- help
@pytest.mark.parametrize("command", ["displacement", "field", "trajectory", "gaits", "audit"])
def test_every_subcommand_has_help(capsys, command):
    code, out, _ = run(capsys, command, "--help")
    assert code == 0 and "usage:" in out and command in out


def test_top_level_help_lists_the_subcommands(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0
    for command in ("displacement", "field", "trajectory", "gaits", "audit"):
        assert command in out


# --------------------------------------------------------------------------- displacement
def ode_cycle(gait):
    """``(z_a, z_b, z)`` of one cycle by integrating both stances on SE(2) (no closed form, no
    se2.compose): the second stance starts from the pose where the first ended."""
    sa, sb = gait.subgaits
    za = gg.integrate_stance(sa.stance, sa.alpha_0, sa.path_length)[1]
    zb = gg.integrate_stance(sb.stance, sb.alpha_0, sb.path_length)[1]
    z = gg.integrate_stance(sb.stance, sb.alpha_0, sb.path_length, g0=za)[1]
    return za, zb, z


def test_displacement_json_matches_an_independent_ode_integration(capsys):
    code, out, _ = run(capsys, "displacement", "--gait", "trot", "--scale", "1", "0.6",
                       "--slide", "-1", "1", "--cycles", "3", "--json")
    assert code == 0
    rep = json.loads(out)
    za, zb, z = ode_cycle(gg.TwoBeatGait("trot", u1=(1.0, 0.6), u2=(-1.0, 1.0)))
    assert rep["gait"] == "trot" and rep["cycles"] == 3
    assert rep["inputs"]["u1"] == [1.0, 0.6] and rep["inputs"]["u2"] == [-1.0, 1.0]
    assert rep["inputs"]["sigma"] == 0.4 and [rep["inputs"]["t0"], rep["inputs"]["tpi"]] == [0.8, 0.8]
    np.testing.assert_allclose(rep["subgaits"]["S13"], za, atol=1e-9)
    np.testing.assert_allclose(rep["subgaits"]["S24"], zb, atol=1e-9)
    np.testing.assert_allclose(rep["net_displacement"], z, atol=1e-9)
    # three cycles: the ODE again, each cycle from the pose where the last ended
    ends = [np.zeros(3)]
    sa, sb = gg.TwoBeatGait("trot", u1=(1.0, 0.6), u2=(-1.0, 1.0)).subgaits
    for _ in range(3):
        g = gg.integrate_stance(sa.stance, sa.alpha_0, sa.path_length, g0=ends[-1])[1]
        ends.append(gg.integrate_stance(sb.stance, sb.alpha_0, sb.path_length, g0=g)[1])
    np.testing.assert_allclose(rep["net_displacement_cycles"], ends[3], atol=1e-8)
    # paper eq. 11 reads the cycle as the plain sum of the two subgaits: the ODE subgaits added
    np.testing.assert_allclose(rep["sum_approximation"], za + zb, atol=1e-9)
    assert rep["sum_approximation"][2] == pytest.approx(z[2], abs=1e-9)  # rotations commute
    # paper eq. 16 against the circumcircle of the positions after cycles 1, 2, 3 (a turning gait
    # repeats one rigid motion, so its cycle ends lie on one circle)
    p, q, r = (e[:2] for e in ends[1:])
    a_, b_, c_ = np.linalg.norm(q - p), np.linalg.norm(r - q), np.linalg.norm(p - r)
    area = abs((q - p)[0] * (r - p)[1] - (q - p)[1] * (r - p)[0]) / 2
    assert abs(rep["turning_radius"]) == pytest.approx(a_ * b_ * c_ / (4 * area), rel=1e-7)
    assert np.sign(rep["turning_radius"]) == np.sign(z[2])


def test_displacement_json_turning_radius_is_null_without_rotation(capsys):
    code, out, _ = run(capsys, "displacement", "--json")
    rep = json.loads(out)
    assert code == 0 and rep["turning_radius"] is None
    assert abs(rep["net_displacement"][0]) < 1e-10 and rep["net_displacement"][1] > 0


def test_displacement_human_readable_names_each_quantity(capsys):
    code, out, _ = run(capsys, "displacement", "--scale", "-1", "1")
    assert code == 0
    for word in ("net displacement", "S13", "S24", "sum approximation", "turning radius"):
        assert word in out
    x = gg.TwoBeatGait("trot", u1=(-1.0, 1.0)).net_displacement()[0]
    assert f"x = {x:+.6f}" in out


@pytest.mark.parametrize("name,pairs", [("bound", ("S12", "S34")), ("pace", ("S23", "S14"))])
def test_displacement_of_bound_and_pace(capsys, name, pairs):
    code, out, _ = run(capsys, "displacement", "--gait", name, "--json")
    rep = json.loads(out)
    assert code == 0 and set(rep["subgaits"]) == set(pairs)
    np.testing.assert_allclose(rep["net_displacement"], gg.TwoBeatGait(name).net_displacement(),
                               atol=1e-12)


def test_out_of_range_allowed_with_flag(capsys):
    code, out, _ = run(capsys, "displacement", "--scale", "1.2", "1.2", "--allow-out-of-range",
                       "--json")
    assert code == 0
    ref = gg.TwoBeatGait("trot", u1=(1.2, 1.2), allow_out_of_range=True).net_displacement()
    np.testing.assert_allclose(json.loads(out)["net_displacement"], ref, atol=1e-12)


# --------------------------------------------------------------------------- field
def test_field_csv_matches_scaling_field(capsys, tmp_path):
    out = tmp_path / "field.csv"
    code, _, _ = run(capsys, "field", "--subspace", "scaling", "--grid", "5", "--slide", "0.5",
                     "-0.5", "--out", str(out))
    assert code == 0
    header, data = read_csv(out)
    assert header == ["u_a", "u_b", "x", "y", "theta"]
    f = control.scaling_field(grid=5, u2=(0.5, -0.5))
    assert data.shape == (25, 5)
    np.testing.assert_allclose(data[:, :2], np.c_[f.a.ravel(), f.b.ravel()], atol=0)
    np.testing.assert_allclose(data[:, 2:], f.z.reshape(-1, 3), atol=1e-15)
    assert not list(tmp_path.glob("*.tmp"))  # the temporary file was renamed


def test_field_npz_has_arrays_and_metadata(capsys, tmp_path):
    out = tmp_path / "field.npz"
    code, _, _ = run(capsys, "field", "--subspace", "sliding", "--grid", "4", "--scale", "-1", "1",
                     "--out", str(out))
    assert code == 0
    with np.load(out) as d:
        meta = json.loads(str(d["metadata"]))
        f = control.sliding_field(u1=(-1.0, 1.0), grid=4)
        np.testing.assert_array_equal(d["a"], f.a)
        np.testing.assert_array_equal(d["b"], f.b)
        np.testing.assert_allclose(d["z"], f.z, atol=1e-15)
    assert meta["geogait_version"] == gg.__version__
    assert meta["subspace"] == "sliding" and meta["fixed"] == [-1.0, 1.0] and meta["grid"] == 4
    assert meta["sigma"] == gg.gaits.SIGMA


def test_field_rejects_the_wrong_fixed_input(capsys, tmp_path):
    code, _, err = run(capsys, "field", "--subspace", "scaling", "--scale", "1", "1",
                       "--out", str(tmp_path / "f.csv"))
    assert code == 2 and err.count("\n") == 1


def test_field_rejects_unknown_extension(capsys, tmp_path):
    code, _, err = run(capsys, "field", "--out", str(tmp_path / "f.txt"))
    assert code == 2 and ".csv or .npz" in err
    assert not (tmp_path / "f.txt").exists()


# --------------------------------------------------------------------------- trajectory
def test_trajectory_csv_matches_the_library(capsys, tmp_path):
    out = tmp_path / "traj.csv"
    code, _, _ = run(capsys, "trajectory", "--scale", "1", "0.8", "--slide", "0.3", "-0.3",
                     "--cycles", "2", "--samples", "20", "--out", str(out))
    assert code == 0
    header, data = read_csv(out)
    assert header == (["tau", "cycle", "x", "y", "theta"] + [f"alpha_{k}" for k in range(1, 5)]
                      + [f"contact_{k}" for k in range(1, 5)])
    tr = gg.TwoBeatGait("trot", u1=(1.0, 0.8), u2=(0.3, -0.3)).trajectory(2, 20)
    assert data.shape == (len(tr), 13)
    np.testing.assert_allclose(data[:, 0], tr.tau, atol=0)
    np.testing.assert_array_equal(data[:, 1], tr.cycle)
    np.testing.assert_allclose(data[:, 2:5], tr.pose, atol=0)
    np.testing.assert_allclose(data[:, 5:9], tr.alpha, atol=0)
    np.testing.assert_array_equal(data[:, 9:].astype(bool), tr.contact)


def test_trajectory_labels_build_the_steering_composite(capsys, tmp_path):
    out = tmp_path / "steer.csv"
    code, _, _ = run(capsys, "trajectory", "--labels", "4-15", "--samples", "10", "--out", str(out))
    assert code == 0
    _, data = read_csv(out)
    tr, recs = control.labelled_run(range(4, 16), n_per_cycle=10)
    assert data.shape[0] == len(tr)
    assert int(data[:, 1].max()) == sum(int(r["cycles"]) for r in recs) - 1
    np.testing.assert_allclose(data[-1, 2:5], tr.pose[-1], atol=0)


def test_trajectory_to_stdout(capsys):
    code, out, _ = run(capsys, "trajectory", "--samples", "4")
    lines = out.strip().splitlines()
    assert code == 0 and lines[0].startswith("tau,cycle,x,y,theta") and len(lines) == 1 + 4 + 1


def test_parse_labels_accepts_ranges_and_lists():
    assert common.parse_labels("4-6,9") == [4, 5, 6, 9]
    assert common.parse_labels("7") == [7]


# --------------------------------------------------------------------------- gaits
def test_gaits_json_lists_the_data_file(capsys):
    code, out, _ = run(capsys, "gaits", "--json")
    assert code == 0 and json.loads(out) == control.labelled_gaits()


def test_gaits_table_has_one_row_per_gait(capsys):
    code, out, _ = run(capsys, "gaits")
    assert code == 0 and len(out.strip().splitlines()) == 1 + 15


# --------------------------------------------------------------------------- audit
def _published_file(path, entries):
    path.write_text(json.dumps({"about": "test", "values": entries}))
    return str(path)


@pytest.fixture(scope="module")
def audit_json():
    """``audit --json`` over the repository's published_values.json, run once."""
    import contextlib
    import io

    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        code = cli.main(["audit", "--json"])
    assert code == 0, err.getvalue()
    return json.loads(buf.getvalue())


def test_audit_json_has_one_object_per_published_entry_shaped_like_it(audit_json):
    entries = audit.load_published()
    assert [o["id"] for o in audit_json] == [e["id"] for e in entries]
    for o, e in zip(audit_json, entries):
        assert tuple(o) == cli.AUDIT_KEYS
        assert o["published"] == e["value"]
        for key in ("emulated", "emulated_default_tol", "exact"):
            assert isinstance(o[key], list) == isinstance(e["value"], list)
            assert len(o[key]) == len(e["value"])
            assert all(isinstance(v, float) for v in o[key])
        assert isinstance(o["verdict"], str) and o["verdict"] and "\n" not in o["verdict"]


def test_audit_json_exact_values_are_the_librarys_independent_evaluators(audit_json):
    rows = {o["id"]: o for o in audit_json}
    traj, _ = control.labelled_run(range(4, 16), n_per_cycle=4)  # sampled trajectory
    np.testing.assert_allclose(rows["composite_end_xy"]["exact"], traj.pose[-1, :2], atol=1e-9)
    g = np.zeros(3)
    for r, y in zip(control.labelled_gaits(range(1, 4)), rows["speed_boxes_y"]["exact"]):
        g = se2.compose(g, gg.TwoBeatGait("trot", u1=r["u1"]).net_displacement(r["cycles"]))
        assert y == pytest.approx(g[1], abs=1e-12)
    # the emulation lands within 0.01 of the published end point (issue 9)
    assert np.abs(np.subtract(rows["composite_end_xy"]["emulated"],
                              rows["composite_end_xy"]["published"])).max() < 0.01


def test_audit_json_scalar_readings_and_unknown_ids(capsys, tmp_path):
    path = _published_file(tmp_path / "pv.json", [
        {"id": "speed_boxes_y", "what": "w", "source": "s", "value": [1.114, 5.41, 12.287]},
        {"id": "a_new_reading", "what": "w", "source": "s", "value": 2.5},
    ])
    code, out, err = run(capsys, "audit", "--json", "--published", path)
    assert code == 0 and "auditing 2 published readings" in err
    speed, new = json.loads(out)
    assert speed["published"] == [1.114, 5.41, 12.287] and len(speed["emulated"]) == 3
    assert new["published"] == 2.5 and new["exact"] is None and new["emulated"] is None
    assert new["verdict"].startswith("not audited")


def test_audit_table_prints_each_number_and_a_verdict(capsys, tmp_path):
    path = _published_file(tmp_path / "pv.json", [
        {"id": "composite_end_xy", "what": "w", "source": "s", "value": [19.74, 15.25]}])
    code, out, _ = run(capsys, "audit", "--published", path)
    lines = out.strip().splitlines()
    (row,) = audit.audit_entries(path)
    assert code == 0 and len(lines) == 1 + 2 + 1
    for k, line in enumerate(lines[1:3]):
        cells = line.split()[1:] if k == 0 else line.split()
        assert cells == [f"{row['published'][k]:g}"] + [
            f"{row[c][k]:.6f}" for c in ("emulated", "emulated_default_tol", "exact")]
    assert lines[0].split()[0] == "reading" and lines[1].split()[0] == "composite_end_xy"
    assert lines[3].split(None, 1) == ["verdict:", row["verdict"]]


@pytest.mark.parametrize("content", [None, "{not json", json.dumps({"values": [{"id": 3}]})])
def test_audit_bad_published_file_exits_2_with_one_line_naming_it(capsys, tmp_path, content):
    path = tmp_path / "published.json"
    if content is not None:
        path.write_text(content)
    code, out, err = run(capsys, "audit", "--published", str(path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("geogait: error:") and str(path) in err


def test_audit_bad_option_exits_2_with_one_line(capsys):
    code, out, err = run(capsys, "audit", "--jsn")
    assert code == 2 and out == "" and err.count("\n") == 1 and err.startswith("geogait: error:")


# --------------------------------------------------------------------------- errors
@pytest.mark.parametrize("argv", [
    ["displacement", "--scale", "2", "1"],
    ["displacement", "--slide", "0", "nan"],
    ["displacement", "--gait", "gallop"],
    ["displacement", "--cycles", "0"],
    ["displacement", "--scale", "1"],
    ["field", "--grid", "1", "--out", "unused.csv"],
    ["trajectory", "--labels", "x-y"],
    ["trajectory", "--labels", "99"],
    ["record"],
    ["record", "moonwalk"],
    ["record", "forward_trot", "--gait", "trot"],
    ["replay", "forward_trot"],
    ["nonsense"],
    [],
])
def test_bad_arguments_exit_2_with_one_line_error(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("geogait: error:") and "Traceback" not in err
    assert not list(tmp_path.iterdir())  # nothing written


def one_line_error(err):
    """The error output is one line with the program's prefix, and no traceback."""
    return err.count("\n") == 1 and err.startswith("geogait: error:") and "Traceback" not in err


def refuse_work(monkeypatch):
    """Make every field and trajectory computation fail loudly: a check must come first."""
    def boom(*a, **k):
        raise AssertionError("the computation ran before the destination was checked")

    for name in ("scaling_field", "sliding_field", "labelled_run"):
        monkeypatch.setattr(control, name, boom)
    monkeypatch.setattr(gg.TwoBeatGait, "trajectory", boom)


@pytest.mark.parametrize("argv", [["field", "--grid", "3"], ["trajectory", "--samples", "4"]])
def test_out_in_a_missing_folder_exits_2_before_any_work_naming_the_users_path(
        capsys, tmp_path, monkeypatch, argv):
    refuse_work(monkeypatch)
    target = tmp_path / "no" / "f.csv"
    code, _, err = run(capsys, *argv, "--out", str(target))
    assert code == 2 and one_line_error(err)
    assert str(target) in err and "does not exist" in err
    assert ".geogait-partial" not in err and ".tmp" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv", [["field", "--grid", "3"], ["trajectory", "--samples", "4"]])
def test_out_in_a_read_only_folder_exits_2_before_any_work(capsys, monkeypatch, read_only_dir,
                                                            argv):
    refuse_work(monkeypatch)
    target = read_only_dir / "f.csv"
    code, _, err = run(capsys, *argv, "--out", str(target))
    assert code == 2 and one_line_error(err)
    assert str(target) in err and "not writable" in err


def test_out_that_is_a_folder_exits_2(capsys, tmp_path, monkeypatch):
    refuse_work(monkeypatch)
    (tmp_path / "d.csv").mkdir()
    code, _, err = run(capsys, "trajectory", "--out", str(tmp_path / "d.csv"))
    assert code == 2 and one_line_error(err) and "is a folder" in err


def test_a_write_that_fails_midway_exits_1_naming_the_users_path_and_leaves_nothing(
        capsys, tmp_path, monkeypatch):
    def full_disk(fh, **arrays):
        fh.write(b"PK half an archive")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez", full_disk)
    target = tmp_path / "f.npz"
    code, _, err = run(capsys, "field", "--grid", "3", "--out", str(target))
    assert code == 1 and one_line_error(err)
    assert str(target) in err and "No space left on device" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("interrupt_in", ["computation", "write"])
def test_ctrl_c_stops_with_one_line_exit_130_and_leaves_nothing(capsys, tmp_path, monkeypatch,
                                                                 interrupt_in):
    def interrupted(*a, **k):
        if interrupt_in == "write":
            a[0].write(b"PK half an archive")
        raise KeyboardInterrupt

    if interrupt_in == "computation":
        monkeypatch.setattr(control, "scaling_field", interrupted)
    else:
        monkeypatch.setattr(np, "savez", interrupted)
    code, out, err = run(capsys, "field", "--grid", "3", "--out", str(tmp_path / "f.npz"))
    assert code == 130 and one_line_error(err) and "interrupted" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.timeout(300)
def test_sigint_to_a_real_process_gives_one_line_and_no_partial_file(repo_root, tmp_path):
    target = tmp_path / "big.npz"
    # --allow-out-of-range takes the per-point evaluator (seconds at 1001 x 1001; the default
    # separable path would finish before the signal arrives)
    proc = subprocess.Popen([sys.executable, "-m", "geogait", "field", "--grid", "1001",
                             "--allow-out-of-range", "--out", str(target)], cwd=repo_root,
                            stderr=subprocess.PIPE,
                            text=True, env=dict(os.environ, PYTHONPATH=str(repo_root)))
    try:  # its progress line says the work has started
        assert proc.stderr.readline().startswith("computing the scaling field")
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        err = proc.stderr.read()
        proc.wait(timeout=240)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert one_line_error(err) and "interrupted" in err
    assert list(tmp_path.iterdir()) == []


INTERRUPT_IMPORT = """
import runpy, sys
class Interrupt:  # Ctrl-C arriving while geogait.cli.main is being imported
    def find_spec(self, name, path=None, target=None):
        if name == "geogait.cli.main":
            raise KeyboardInterrupt
sys.meta_path.insert(0, Interrupt())
sys.argv = ["geogait", "gaits"]
runpy.run_module("geogait", run_name="__main__")
"""


def test_sigint_while_importing_gives_one_line(repo_root):
    res = subprocess.run([sys.executable, "-c", INTERRUPT_IMPORT], capture_output=True, text=True,
                         cwd=repo_root, env=dict(os.environ, PYTHONPATH=str(repo_root)),
                         timeout=120)
    assert res.returncode == 130 and one_line_error(res.stderr) and res.stdout == ""


def test_grid_beyond_the_limit_is_refused_up_front_with_the_limit(capsys, tmp_path, monkeypatch):
    refuse_work(monkeypatch)
    code, _, err = run(capsys, "field", "--grid", "100000", "--out", str(tmp_path / "f.csv"))
    assert code == 2 and one_line_error(err) and str(control.MAX_GRID) in err
    assert control.MAX_GRID == 1001  # stated on the API page (book/api.md) and in --help


def test_trajectory_beyond_the_sample_limit_is_refused_up_front(capsys, monkeypatch):
    refuse_work(monkeypatch)
    code, _, err = run(capsys, "trajectory", "--cycles", "1000000000")
    assert code == 2 and one_line_error(err) and str(gg.gaits.trajectory.MAX_SAMPLES) in err
    code, _, err = run(capsys, "trajectory", "--labels", "1-1000000000")
    assert code == 2 and one_line_error(err) and str(common.MAX_LABELS) in err


@pytest.mark.parametrize("text", ["-1e-1", "-1E-1", "-.5", "-5e-1", "-0.", "-1.", "-1", "-0",
                                  "-2.5e-01", "-1e0"])
def test_negative_numbers_in_any_notation_are_values(capsys, text):
    code, out, err = run(capsys, "displacement", "--scale", text, "1", "--slide", text, "0",
                         "--json")
    assert code == 0, err
    rep = json.loads(out)
    assert rep["inputs"]["u1"][0] == float(text) and rep["inputs"]["u2"][0] == float(text)


@pytest.mark.parametrize("text", ["-inf", "-Infinity", "inf", "nan", "-nan", "1e999"])
def test_non_finite_numbers_are_named_not_mistaken_for_options(capsys, text):
    code, _, err = run(capsys, "displacement", "--slide", "0", text)
    assert code == 2 and one_line_error(err)
    assert "expected 2 arguments" not in err and "finite" in err and "--slide" in err


def test_out_of_range_hint_names_the_commands_flag_not_the_api_keyword(capsys, tmp_path):
    for argv in (["displacement", "--scale", "2", "1"],
                 ["field", "--slide", "1.5", "0", "--grid", "3", "--out", str(tmp_path / "f.csv")]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and one_line_error(err)
        assert "--allow-out-of-range" in err and "allow_out_of_range" not in err
    # `record` has no such flag: no hint at all
    code, _, err = run(capsys, "record", "--gait", "trot", "--scale", "2", "1",
                       "--out", str(tmp_path / "r.rrd"))
    assert code == 2 and one_line_error(err)
    assert "allow-out-of-range" not in err and "allow_out_of_range" not in err
    assert list(tmp_path.iterdir()) == []


def test_field_allows_out_of_range_fixed_inputs_on_request(capsys, tmp_path):
    code, _, _ = run(capsys, "field", "--slide", "1.2", "0", "--grid", "3", "--allow-out-of-range",
                     "--out", str(tmp_path / "f.npz"))
    assert code == 0
    with np.load(tmp_path / "f.npz") as d:
        z = d["z"]
    g = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(1.2, 0.0), allow_out_of_range=True)
    np.testing.assert_allclose(z[2, 2], g.net_displacement(), atol=1e-12)


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_written_files_follow_the_umask(capsys, tmp_path, umask):
    old = os.umask(umask)
    try:
        assert run(capsys, "field", "--grid", "3", "--out", str(tmp_path / "f.npz"))[0] == 0
        assert run(capsys, "trajectory", "--samples", "4", "--out", str(tmp_path / "t.csv"))[0] == 0
    finally:
        os.umask(old)
    for name in ("f.npz", "t.csv"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask


def test_help_states_the_exit_codes(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and " ".join(common.EXIT_CODES.split()) in " ".join(out.split())


def test_out_of_range_error_names_the_value(capsys):
    _, _, err = run(capsys, "displacement", "--scale", "2", "1")
    assert err.startswith("geogait: error:") and "2" in err and "[-1, 1]" in err


def test_swing_limit_error_is_reported_not_raised(capsys):
    code, _, err = run(capsys, "displacement", "--scale", "5", "5", "--allow-out-of-range")
    assert code == 2 and "swing limits" in err


# --------------------------------------------------------------------------- real process
def test_python_m_geogait_runs_in_a_subprocess(repo_root):
    res = subprocess.run([sys.executable, "-m", "geogait", "displacement", "--json"],
                         capture_output=True, text=True, cwd=repo_root, timeout=120)
    assert res.returncode == 0, res.stderr
    z = json.loads(res.stdout)["net_displacement"]
    np.testing.assert_allclose(z, gg.TwoBeatGait("trot").net_displacement(), atol=1e-12)


def test_python_m_geogait_bad_argument_exits_2_without_traceback(repo_root):
    res = subprocess.run([sys.executable, "-m", "geogait", "displacement", "--scale", "2", "1"],
                         capture_output=True, text=True, cwd=repo_root, timeout=120)
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "Traceback" not in res.stderr and res.stdout == ""
