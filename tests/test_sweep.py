"""Tests of geogait.mobility.sweep: the Dask sweep over body geometry.

One two-worker LocalCluster is shared by the module (starting one takes seconds); the
worker-count test starts its own one-worker cluster through ``sweep(workers=1)``.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

import geogait as gg
from geogait.mobility import claim
from geogait.mobility import metrics as mb
from geogait.mobility.body import Body
from geogait.mobility import sweep as sw

# 2 x 2 x 2 bodies, trot and bound (16 cells); the fiducial body is cell (1, 0, 0), and the
# bound of body (0, 1, 1) has no reference shape inside the window (a failed cell)
GRID = sw.Grid(aspect=(0.5, 1.0), hind_ratio=(1.0, 2.0), hip_angle=(0.0, math.pi / 6))


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import Client, LocalCluster

    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                     dashboard_address=":0")
    with Client(c) as client:
        assert len(client.scheduler_info()["workers"]) == 2
    yield c
    c.close()


@pytest.fixture(scope="module")
def two(cluster, tmp_path_factory):
    """The sweep of GRID on the two-worker cluster, with the tasks' workers recorded."""
    from dask.distributed import Client, get_task_stream

    out = tmp_path_factory.mktemp("two") / "r.json"
    with Client(cluster) as client, get_task_stream(client) as ts:
        rep = sw.sweep(GRID, out, scheduler=cluster.scheduler_address, progress=False)
    workers = {t["worker"] for t in ts.data if t["key"].startswith("run_cell")}
    return rep, out, workers


def test_two_workers_and_one_worker_write_identical_bytes(two, tmp_path, capsys):
    rep2, out2, workers = two
    assert len(workers) == 2                       # both workers computed cells
    out1 = tmp_path / "one.json"
    rep1 = sw.sweep(GRID, out1, workers=1, progress=True)
    assert "mobility sweep" in capsys.readouterr().err        # the progress bar
    assert rep1.computed == rep2.computed == 16 and rep1.reused == 0
    assert out1.read_bytes() == out2.read_bytes()


def test_result_is_in_grid_order_and_holds_the_metrics(two):
    rep, out, _ = two
    doc = sw.load_result(out)
    assert doc["grid"]["aspect"] == [0.5, 1.0] and doc["grid"]["gaits"] == ["trot", "bound"]
    assert doc["versions"]["geogait"] == gg.__version__ and "dask" in doc["versions"]
    m = doc["gaits"]["trot"]["metrics"]
    assert m["forward"].shape == (2, 2, 2) and m["anisotropy"].shape == (2, 2, 2, 3)
    assert round(float(m["forward"][1, 0, 0]), 6) == 1.734284          # the fiducial body
    ref = mb.metrics(Body(0.5, 2.0, math.pi / 6), "trot")             # an asymmetric cell
    assert m["forward"][0, 1, 1] == pytest.approx(ref.forward, rel=1e-11)
    assert m["pure_ratio"][0, 1, 1] == pytest.approx(ref.pure_ratio, rel=1e-11)
    assert m["turning_radius"][0, 1, 1] == pytest.approx(ref.turning_radius, rel=1e-11)


def test_failed_cell_is_marked_with_the_named_error_and_the_rest_is_computed(two):
    rep, out, _ = two
    doc = sw.load_result(out)
    b = doc["gaits"]["bound"]
    assert rep.failed == b["failed"] == 1 and doc["gaits"]["trot"]["failed"] == 0
    assert b["status"][0][1][1] == "failed" and not b["ok"][0, 1, 1]
    assert b["errors"]["0,1,1"].startswith("LevelSetError: S34:")
    assert np.isnan(b["metrics"]["forward"][0, 1, 1])
    assert np.isnan(b["metrics"]["anisotropy"][0, 1, 1]).all()
    assert np.isfinite(b["metrics"]["forward"][b["ok"]]).all()


def test_text_is_deterministic_json_without_timestamps(two):
    rep, out, _ = two
    text = out.read_text()
    doc = json.loads(text)
    assert text == json.dumps(doc, sort_keys=True, separators=(",", ":")) + "\n"
    assert not re.search(r"\d{4}-\d{2}-\d{2}|worker|host|seconds|tcp://", text)
    assert set(doc) >= {"schema", "version", "key", "versions", "grid", "settings", "body"}


def test_interrupted_sweep_resumes_without_recomputing_finished_cells(cluster, two, tmp_path):
    out = tmp_path / "r.json"
    calls = []

    def stop_after_three(cell, done, todo):
        calls.append(cell.name)
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sw.sweep(GRID, out, scheduler=cluster.scheduler_address, progress=False,
                 on_cell=stop_after_three)
    assert not out.exists()
    folder = tmp_path / "r.json.cells" / sw.sweep_key(GRID)
    saved = {p.name: p.stat().st_mtime_ns for p in folder.glob("*.json")}
    assert len(saved) == 3 and len(calls) == 3
    again = []
    rep = sw.sweep(GRID, out, scheduler=cluster.scheduler_address, progress=False,
                   on_cell=lambda c, d, t: again.append(c.name))
    assert rep.reused == 3 and rep.computed == 13 and len(again) == 13
    assert not set(again) & {n[:-5] for n in saved}                   # nothing recomputed
    assert all(p.stat().st_mtime_ns == saved[p.name] for p in folder.glob("*.json")
               if p.name in saved)
    assert out.read_bytes() == two[1].read_bytes()           # same as the uninterrupted run
    rep = sw.sweep(GRID, out, scheduler=cluster.scheduler_address, progress=False)
    assert rep.computed == 0 and rep.reused == 16


def test_foreign_cell_file_is_refused(cluster, tmp_path):
    grid = sw.Grid((1.0,), (1.0,), (0.0,), ("trot",))
    folder = tmp_path / "cells" / sw.sweep_key(grid)
    folder.mkdir(parents=True)
    (folder / "trot-000-000-000.json").write_text('{"schema": "something else"}')
    with pytest.raises(gg.DataFileError, match="delete it"):
        sw.sweep(grid, tmp_path / "r.json", cache=tmp_path / "cells", progress=False,
                 scheduler=cluster.scheduler_address)


def test_other_settings_use_another_cache_folder(tmp_path):
    assert sw.sweep_key(GRID) != sw.sweep_key(GRID, {"grid": 21})
    assert sw.sweep_key(GRID) != sw.sweep_key(sw.Grid((0.5, 1.0), (1.0, 2.0), (0.0, 0.5)))
    assert sw.sweep_key(GRID) == sw.sweep_key(GRID, dict(sw.DEFAULT_SETTINGS))


def test_claim_check_on_the_sweep(two):
    doc = sw.load_result(two[1])
    c = claim.hind_limb_claim(doc, "trot")
    assert c["cells"] == 8 and c["equal_legs_max_dev"] < 1e-9
    assert c["worst"]["limb_ratio"] == 2.0 and c["max_abs_dev"] > 0.5
    assert 0 < c["exponent"] < 1 and 0 < c["exponent_half"] < c["exponent"]
    assert [r["hind_ratio"] for r in c["by_hind_ratio"]] == [1.0, 2.0]


def test_run_cell_reports_failures_instead_of_raising():
    r = sw.run_cell("bound", 0.5, 2.0, math.pi / 6)
    assert r["status"] == "failed" and r["error"].startswith("LevelSetError")
    ok = sw.run_cell("trot", 1.0, 1.0, 0.0)
    assert ok["status"] == "ok" and round(ok["metrics"]["right"], 6) == 0.488595


def test_default_grid_holds_the_fiducial_body():
    g = sw.default_grid()
    assert g.shape == (41, 41, 5) and g.gaits == ("trot", "bound")
    assert g.aspect[20] == 1.0 and g.hind_ratio[20] == 1.0 and g.hip_angle[2] == 0.0
    assert g.aspect[0] == 0.5 and g.aspect[-1] == 2.0
    assert len(g.cells()) == 2 * 41 * 41 * 5
    assert sw.smoke_grid().shape == (3, 3, 2)


@pytest.mark.parametrize("kw, err", [
    (dict(aspect=()), gg.InputRangeError),
    (dict(aspect=(1.0, 0.5)), gg.InputRangeError),
    (dict(hind_ratio=(-1.0,)), gg.InputRangeError),
    (dict(hip_angle=(2.0,)), gg.InputRangeError),
    (dict(gaits=("gallop",)), gg.UnknownNameError),
    (dict(gaits=("trot", "trot")), gg.InputRangeError),
])
def test_bad_grid_raises_named_errors(kw, err):
    args = dict(aspect=(1.0,), hind_ratio=(1.0,), hip_angle=(0.0,)) | kw
    with pytest.raises(err):
        sw.Grid(**args)


def test_bad_sweep_arguments_raise_named_errors(tmp_path, monkeypatch):
    grid = sw.Grid((1.0,), (1.0,), (0.0,), ("trot",))
    out = tmp_path / "r.json"
    for kw in (dict(workers=0), dict(workers=1.5), dict(workers=1, scheduler="tcp://x:1"),
               dict(settings={"speed": 1}), dict(settings={"grid": 2}),
               dict(settings={"t0": -1.0}), dict(settings={"method": "exact"})):
        with pytest.raises(gg.InputRangeError):
            sw.sweep(grid, out, progress=False, **kw)
    with pytest.raises(gg.InputRangeError):
        sw.sweep("grid", out)
    with pytest.raises(gg.InputRangeError):
        sw.default_grid(0)
    monkeypatch.setattr(sw, "CONNECT_TIMEOUT", "1s")
    with pytest.raises(sw.SchedulerError, match="cannot reach the Dask scheduler"):
        sw.sweep(grid, out, scheduler="tcp://127.0.0.1:9", progress=False)
    assert issubclass(sw.SchedulerError, gg.GeogaitError)


def test_load_result_refuses_bad_files(tmp_path):
    with pytest.raises(gg.DataFileError, match="does not exist"):
        sw.load_result(tmp_path / "missing.json")
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(gg.DataFileError):
        sw.load_result(p)
    p.write_text('{"schema": "geogait.gaits", "version": 1}')
    with pytest.raises(gg.DataFileError, match="not a geogait.sweep"):
        sw.load_result(p)
