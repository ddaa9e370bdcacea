"""Tests of the ``mobility`` and ``sweep`` sub-commands (geogait.cli.mobility)."""

from __future__ import annotations

import json
import math

import pytest

from geogait.cli import main as cli
from geogait.mobility import sweep

# The fiducial forward trot per cycle: the book's conventions (C7), the exact group product z13 z24.
TROT_FORWARD_Y = 1.734284


def run(capsys, *argv):
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("command", ["mobility", "sweep"])
def test_help(capsys, command):
    code, out, _ = run(capsys, command, "--help")
    assert code == 0 and "usage:" in out and command in out


def test_mobility_json_fiducial_trot(capsys):
    code, out, err = run(capsys, "mobility", "--gait", "trot", "--json")
    assert code == 0 and err == ""
    d = json.loads(out)
    assert d["forward"] == pytest.approx(TROT_FORWARD_Y, abs=1e-6)
    assert d["backward"] == pytest.approx(d["forward"], rel=1e-12)  # time reversal
    assert d["right"] == pytest.approx(d["left"], rel=1e-9)  # mirror symmetry
    assert d["body"]["aspect"] == 1.0 and d["gait"] == "trot"


def test_mobility_body_changes_the_legs(capsys):
    code, out, _ = run(capsys, "mobility", "--body", "hind_ratio=1.5", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["body"]["hind_ratio"] == 1.5
    assert d["limb_ratio"] == [pytest.approx(1.5), pytest.approx(1.5)]


def test_mobility_pace_never_turns(capsys):
    code, out, _ = run(capsys, "mobility", "--gait", "pace", "--json")
    d = json.loads(out)
    assert code == 0 and abs(d["steering_authority"]) < 1e-12
    assert d["turning_radius"] in (None, "inf", "-inf")


@pytest.mark.parametrize("argv", [
    ["mobility", "--body", "foo=1"],
    ["mobility", "--body", "aspect=0"],
    ["mobility", "--body", "aspect=abc"],
    ["mobility", "--body", "aspect"],
    ["mobility", "--gait", "walk"],
    ["sweep", "--grid", "0", "--out", "x.json"],
    ["sweep", "--grid", "two", "--out", "x.json"],
    ["sweep", "--gaits", "trot,walk", "--out", "x.json"],
    ["sweep", "--gaits", "trot,trot", "--out", "x.json"],
    ["sweep", "--workers", "0", "--out", "x.json"],
    ["sweep", "--workers", "1", "--scheduler", "tcp://127.0.0.1:9", "--out", "x.json"],
    ["sweep", "--grid", "3"],
])
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("geogait: error: ")
    assert not (tmp_path / "x.json").exists()


def test_sweep_unreachable_scheduler_exits_2(capsys, tmp_path):
    code, _, err = run(capsys, "sweep", "--grid", "1", "--angles", "1", "--gaits", "trot",
                       "--scheduler", "tcp://127.0.0.1:9", "--no-progress",
                       "--out", str(tmp_path / "s.json"))
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and err.startswith("geogait: error: ")


def test_sweep_one_cell_on_one_worker_then_resumes(capsys, tmp_path):
    out = tmp_path / "s.json"
    argv = ["sweep", "--grid", "1", "--angles", "1", "--gaits", "trot", "--workers", "1",
            "--no-progress", "--out", str(out)]
    code, text, _ = run(capsys, *argv)
    assert code == 0 and "1 computed" in text
    doc = sweep.load_result(out)
    assert doc["grid"]["aspect"] == [1.0] and doc["grid"]["hip_angle"] == [0.0]
    fwd = float(doc["gaits"]["trot"]["metrics"]["forward"].ravel()[0])
    assert math.isclose(fwd, TROT_FORWARD_Y, abs_tol=1e-6)
    before = out.read_bytes()
    code, text, _ = run(capsys, *argv)  # everything cached: nothing recomputed, same bytes
    assert code == 0 and "0 computed, 1 reused" in text
    assert out.read_bytes() == before
