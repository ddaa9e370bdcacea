"""Tests of geogait.design.schedule: the exact gait model with its Jacobian, gain schedules and files.

Cross-checks are against the library's fast evaluator (``cycle_displacement``), finite
differences of it, the stratified panel ``-A DeltaAlpha_F`` (the local connection, a separate
code path), scipy's own ``RegularGridInterpolator``, and ``control.scaling_field``.
"""

from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator
from scipy.sparse.linalg import spsolve

import geogait as gg
from geogait.mechanics import se2
from geogait.gaits import SIGMA, T0, default_reference
from geogait.design.schedule import Schedule
from geogait.gaits.fields import separable_field
from geogait.gaits.model import GaitModel


@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(20261213)


@pytest.fixture(scope="module")
def trot_model():
    return GaitModel("trot")


@pytest.fixture(scope="module")
def trot_schedule():
    return Schedule.build("trot")


def exact(gait, u):
    """The library's fast evaluator on inputs ``u (n, 4)``."""
    return gg.cycle_displacement(gait, u[:, 0], u[:, 1], u[:, 2], u[:, 3])


# ---------------------------------------------------------------------------- GaitModel
@pytest.mark.parametrize("gait", ["trot", "bound", "pace"])
def test_gait_model_equals_fast_evaluator(gait, rng):
    model = GaitModel(gait)
    u = rng.uniform(-1, 1, size=(200, 4))
    z = np.array([model.jacobian1(v)[0] for v in u])
    assert np.abs(z - exact(gait, u)).max() < 1e-13
    assert model.fit_error < 1e-13


def test_gait_model_jacobian_matches_central_differences(trot_model, rng):
    u = rng.uniform(-0.99, 0.99, size=(40, 4))
    h = 1e-5
    _, J = trot_model.jacobian(u)
    for i in range(4):
        e = np.zeros(4)
        e[i] = h
        d = exact("trot", u + e) - exact("trot", u - e)
        d[:, 2] = se2.wrap(d[:, 2])
        assert np.abs(J[:, :, i] - d / (2 * h)).max() < 1e-7, i


def test_subgait_end_derivative_is_the_panel(trot_model, rng):
    """Moving the stance end ``alpha_pi`` along +DeltaAlpha_F moves the body by the panel
    ``dz = -A DeltaAlpha_F`` (body frame of the end pose): ``dz/ds_pi = (R(theta) dz_xy, dz_theta)``."""
    quad = gg.rigid_quadruped()
    for k, pair in enumerate(gg.GAIT_PAIRS["trot"]):
        st = quad.stance(*pair)
        curve = st.level_set(default_reference("trot", [st, st])[k])
        for u1, u2 in rng.uniform(-1, 1, size=(10, 2)):
            z, jac = trot_model.subgait1(k, u1, u2)
            t0, tpi = T0
            # dz/du1 = t0 z_s0 - tpi z_s1 and dz/du2 = sigma (z_s0 + z_s1)
            z_s1 = (t0 * jac[:, 1] / SIGMA - jac[:, 0]) / (t0 + tpi)
            dz = st.panel(curve(-u1 * tpi + SIGMA * u2))
            c, s = np.cos(z[2]), np.sin(z[2])
            want = [c * dz[0] - s * dz[1], s * dz[0] + c * dz[1], dz[2]]
            assert np.allclose(z_s1, want, atol=1e-11)


def test_gait_model_rejects_inputs_outside_the_box(trot_model):
    with pytest.raises(gg.InputRangeError, match="outside"):
        trot_model.jacobian([1.2, 0, 0, 0])
    with pytest.raises(gg.ShapeInputError):
        trot_model.displacement([np.nan, 0, 0, 0])
    with pytest.raises(gg.UnknownNameError):
        GaitModel("gallop")


# ---------------------------------------------------------------------------- Schedule
def test_default_schedule_is_accurate_to_1e_4_and_small(trot_schedule, rng):
    u = rng.uniform(-1, 1, size=(20000, 4))
    d = trot_schedule.lookup(u) - exact("trot", u)
    d[:, 2] = se2.wrap(d[:, 2])
    assert np.abs(d).max() < 1e-4
    assert trot_schedule.nbytes == 2 * 17 * 17 * 3 * 4  # two float32 tables, 6936 bytes


@pytest.mark.parametrize("gait", ["bound", "pace"])
def test_schedules_of_the_other_gaits_are_accurate(gait, rng):
    sched = Schedule.build(gait)
    u = rng.uniform(-1, 1, size=(3000, 4))
    assert np.abs(sched.lookup(u) - exact(gait, u)).max() < 1e-4


def test_schedule_error_shrinks_with_resolution():
    errs = [Schedule.build("trot", resolution=n, dtype="float64").error(4000)["max"]
            for n in (9, 17, 33)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[1] / errs[2] > 8  # bicubic: about h^4 (16x per halving of the grid step)


def test_schedule_interpolates_its_samples(rng):
    sched = Schedule.build("trot", resolution=9, dtype="float64")
    g = sched.grid
    idx = rng.integers(0, 9, size=(50, 4))
    u = g[idx]
    assert np.abs(sched.lookup(u) - exact("trot", u)).max() < 1e-13


def test_schedule_interpolant_is_scipys_cubic_grid_interpolator(trot_schedule, rng):
    """Our tensor-product spline equals scipy's RegularGridInterpolator(method="cubic") built
    with a direct solver (the default iterative one is only accurate to about 1e-5)."""
    g = trot_schedule.grid
    pts = rng.uniform(-1, 1, size=(500, 2))
    for k in range(2):
        rgi = RegularGridInterpolator((g, g), trot_schedule.tables[k].astype(float),
                                      method="cubic", solver=spsolve)
        ours = trot_schedule.subgait(k, pts[:, 0], pts[:, 1])
        assert np.abs(ours - rgi(pts)).max() < 1e-12


def test_schedule_jacobian_matches_exact_jacobian(trot_schedule, trot_model, rng):
    u = rng.uniform(-1, 1, size=(50, 4))
    zs, Js = trot_schedule.jacobian(u)
    ze, Je = trot_model.jacobian(u)
    assert np.abs(zs - ze).max() < 1e-4
    assert np.abs(Js - Je).max() < 5e-3  # derivatives of a bicubic lose one order
    for v in u[:5]:
        z1, J1 = trot_schedule.jacobian1(v)
        assert np.allclose(z1, trot_schedule.lookup(v), atol=1e-15)


def test_float32_storage_costs_nothing_at_the_default_resolution():
    e32 = Schedule.build("trot", dtype="float32").error(5000)
    e64 = Schedule.build("trot", dtype="float64").error(5000)
    assert e32["bytes"] * 2 == e64["bytes"]
    assert abs(e32["max"] - e64["max"]) < 1e-6


def test_schedule_lookup_shapes_and_bad_input(trot_schedule):
    assert trot_schedule.lookup(np.zeros((2, 3, 4))).shape == (2, 3, 3)
    with pytest.raises(gg.InputRangeError):
        trot_schedule.lookup([0, 0, 1.5, 0])
    with pytest.raises(gg.ShapeInputError):
        trot_schedule.lookup([0, 0, 0])
    with pytest.raises(gg.InputRangeError):
        Schedule.build("trot", resolution=3)
    with pytest.raises(gg.InputRangeError):
        Schedule.build("trot", dtype="float16")


# ---------------------------------------------------------------------------- files
def test_schedule_file_round_trip(trot_schedule, tmp_path):
    path = trot_schedule.save(tmp_path / "trot.npz")
    back = Schedule.load(path, gait="trot")
    assert np.array_equal(back.tables, trot_schedule.tables)
    assert back.tables.dtype == np.float32
    u = np.random.default_rng(1).uniform(-1, 1, size=(100, 4))
    assert np.array_equal(back.lookup(u), trot_schedule.lookup(u))
    with np.load(path) as npz:
        meta = json.loads(str(npz["metadata"][()]))
    for key in ("system", "gait", "t0", "tpi", "sigma", "resolution", "geogait_version", "sha256"):
        assert key in meta
    assert (meta["t0"], meta["tpi"], meta["sigma"]) == (*T0, SIGMA)
    assert meta["geogait_version"] == gg.__version__
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write left nothing behind


def _rewrite(src, dst, edit_meta=None, edit_tables=None, keys=None):
    with np.load(src) as npz:
        meta, tables = json.loads(str(npz["metadata"][()])), npz["tables"].copy()
    if edit_meta:
        edit_meta(meta)
    if edit_tables:
        edit_tables(tables)
    entries = {"metadata": np.array(json.dumps(meta)), "tables": tables}
    np.savez(dst, **(entries if keys is None else {k: v for k, v in zip(keys, entries.values())}))
    return dst


@pytest.fixture()
def saved(trot_schedule, tmp_path):
    return trot_schedule.save(tmp_path / "good.npz")


def test_missing_file_is_a_data_file_error(tmp_path):
    with pytest.raises(gg.DataFileError, match="does not exist"):
        Schedule.load(tmp_path / "nope.npz")


def test_truncated_file_is_a_data_file_error(saved, tmp_path):
    data = saved.read_bytes()
    bad = tmp_path / "cut.npz"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(gg.DataFileError, match="truncated or corrupt"):
        Schedule.load(bad)


def test_corrupt_bytes_are_a_data_file_error(saved, tmp_path):
    data = bytearray(saved.read_bytes())
    with zipfile.ZipFile(saved) as zf:
        info = zf.getinfo("tables.npy")
    at = info.header_offset + 30 + len(info.filename) + info.file_size // 2
    data[at] ^= 0xFF  # flip one byte in the middle of the stored table
    bad = tmp_path / "flip.npz"
    bad.write_bytes(bytes(data))
    with pytest.raises(gg.DataFileError, match="corrupt|checksum"):
        Schedule.load(bad)


def test_changed_tables_fail_the_checksum(saved, tmp_path):
    def nudge(t):
        t[0, 3, 4, 1] += np.float32(1e-3)

    bad = _rewrite(saved, tmp_path / "edited.npz", edit_tables=nudge)
    with pytest.raises(gg.DataFileError, match="checksum"):
        Schedule.load(bad)


def test_changed_metadata_fails_the_checksum(saved, tmp_path):
    bad = _rewrite(saved, tmp_path / "sigma.npz", edit_meta=lambda m: m.update(sigma=0.5))
    with pytest.raises(gg.DataFileError, match="checksum"):
        Schedule.load(bad)


def test_foreign_npz_is_a_data_file_error(tmp_path):
    bad = tmp_path / "foreign.npz"
    np.savez(bad, a=np.zeros(3))
    with pytest.raises(gg.DataFileError, match="not a geogait schedule"):
        Schedule.load(bad)
    other = tmp_path / "schema.npz"
    np.savez(other, metadata=np.array(json.dumps({"schema": "someone.else"})), tables=np.zeros(3))
    with pytest.raises(gg.DataFileError, match="not a geogait schedule"):
        Schedule.load(other)


def test_other_version_is_a_data_file_error(saved, tmp_path):
    from geogait.design.schedule import checksum

    def old(meta):
        meta.pop("sha256")
        meta["geogait_version"] = "0.0.1"

    with np.load(saved) as npz:
        tables = npz["tables"].copy()
    bad = _rewrite(saved, tmp_path / "old.npz", edit_meta=old)
    with np.load(bad) as npz:  # give it a valid checksum, so only the version is wrong
        meta = json.loads(str(npz["metadata"][()]))
    meta["sha256"] = checksum(meta, tables)
    np.savez(bad, metadata=np.array(json.dumps(meta)), tables=tables)
    with pytest.raises(gg.DataFileError, match="0.0.1"):
        Schedule.load(bad)


def test_wrong_gait_is_a_data_file_error(saved):
    with pytest.raises(gg.DataFileError, match="not the bound"):
        Schedule.load(saved, gait="bound")


# ---------------------------------------------------------------------------- separable field
@pytest.mark.parametrize("gait", ["trot", "bound"])
def test_separable_field_equals_control_fields(gait):
    a = separable_field(gait, "scaling", grid=21, fixed=(0.3, -0.2))
    # control.scaling_field is itself separable now: compare with the per-point evaluator
    b = gg.gaits.control.scaling_field(gait, grid=21, u2=(0.3, -0.2), system=gg.rigid_quadruped())
    assert np.abs(a.z - b.z).max() < 1e-13 and np.abs(a.z_sum - b.z_sum).max() < 1e-13
    c = separable_field(gait, "sliding", grid=11, fixed=(-1.0, 1.0))
    d = gg.gaits.control.sliding_field(gait, u1=(-1.0, 1.0), grid=11)
    assert np.abs(c.z - d.z).max() < 1e-13
    with pytest.raises(gg.InputRangeError):
        separable_field(gait, "diagonal")


def test_the_solvers_direct_spline_call_equals_scipys_public_one():
    """GaitModel._jac_lists calls scipy's C evaluator directly; the numbers must be those of
    BSpline.__call__, bit for bit, also outside the fitted range (extrapolation)."""
    from geogait.gaits import model as schedule

    m = schedule.GaitModel("trot")
    s = np.array([0.31, -0.77, 1.2, -1.9])
    if schedule._evaluate_spline is None:
        pytest.skip("this scipy has no scipy.interpolate._dierckx.evaluate_spline")
    got = schedule._evaluate_spline(*m._spline_tck, s, 0, True)
    assert np.array_equal(got, m._spline(s))
    far = np.array([50.0, -50.0])
    assert np.array_equal(schedule._evaluate_spline(*m._spline_tck, far, 0, True), m._spline(far))
