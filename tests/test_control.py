"""Tests of geogait.gaits.control: displacement fields, gain families and the labelled gaits file."""

from __future__ import annotations

import json

import numpy as np
import pytest

import geogait as gg
from geogait import gaits as control
from geogait.mechanics import se2


# --------------------------------------------------------------------------- fields
def test_scaling_field_shapes_and_grid_orientation():
    f = control.scaling_field(grid=7)
    assert f.subspace == "scaling" and f.gait == "trot"
    assert f.a.shape == f.b.shape == (7, 7)
    assert f.z.shape == f.z_sum.shape == (7, 7, 3)
    g = np.linspace(-1, 1, 7)
    np.testing.assert_array_equal(f.a[:, 0], g)  # a varies along axis 0
    np.testing.assert_array_equal(f.b[0, :], g)
    i, j = 1, 5
    gait = gg.TwoBeatGait("trot", u1=(f.a[i, j], f.b[i, j]))
    np.testing.assert_allclose(f.z[i, j], gait.net_displacement(), atol=1e-12)
    np.testing.assert_allclose(f.z_sum[i, j], gait.sum_approximation(), atol=1e-12)


def test_sliding_field_shapes_and_fixed_scalings():
    grid = np.array([-1.0, -0.2, 0.5, 1.0])
    f = control.sliding_field(u1=(-1.0, 1.0), grid=grid)
    assert f.subspace == "sliding" and f.fixed == (-1.0, 1.0)
    assert f.z.shape == (4, 4, 3)
    gait = gg.TwoBeatGait("trot", u1=(-1.0, 1.0), u2=(f.a[2, 1], f.b[2, 1]))
    np.testing.assert_allclose(f.z[2, 1], gait.net_displacement(), atol=1e-12)


def test_scaling_field_never_rotates():
    f = control.scaling_field(grid=15)
    assert np.abs(f.z[..., 2]).max() < 1e-10


@pytest.mark.parametrize("grid", [1, 0, [0.5]])
def test_field_grid_needs_two_points(grid):
    with pytest.raises(gg.InputRangeError):
        control.scaling_field(grid=grid)


@pytest.mark.parametrize("grid", [[[0.0, 1.0]], [0.0, np.nan]])
def test_field_grid_of_wrong_shape_or_non_finite_raises_shape_input_error(grid):
    with pytest.raises(gg.ShapeInputError):
        control.sliding_field(grid=grid)


def test_field_inputs_are_range_checked_and_options_passed_on():
    with pytest.raises(gg.InputRangeError):
        control.scaling_field(grid=[-1.5, 0.0])
    f = control.scaling_field(grid=[-1.5, 0.0], allow_out_of_range=True)
    gait = gg.TwoBeatGait("trot", u1=(-1.5, 0.0), allow_out_of_range=True)
    np.testing.assert_allclose(f.z[0, 1], gait.net_displacement(), atol=1e-12)
    f = control.sliding_field(u1=(0.5, 0.5), grid=3, t0=0.6, tpi=0.7)
    gait = gg.TwoBeatGait("trot", u1=(0.5, 0.5), u2=(f.a[2, 0], f.b[2, 0]), t0=0.6, tpi=0.7)
    np.testing.assert_allclose(f.z[2, 0], gait.net_displacement(), atol=1e-12)


# --------------------------------------------------------------------------- gain families

@pytest.mark.parametrize("a", [0.1, 0.4, 0.7])
def test_direction_gains_lie_on_circle_of_radius_a(a):
    delta, u = control.direction_gains(a, n=36)
    assert delta.shape == (36,) and u.shape == (36, 2)
    np.testing.assert_allclose(np.linalg.norm(u, axis=1), a, atol=1e-15)
    np.testing.assert_allclose(np.arctan2(u[:, 1], u[:, 0]), se2.wrap(delta), atol=1e-12)


def test_direction_gains_radius_outside_unit_interval_raises():
    with pytest.raises(gg.InputRangeError):
        control.direction_gains(1.5)
    with pytest.raises(gg.InputRangeError):
        control.anisotropy(a=0.0)


def test_non_finite_gain_radius_raises_shape_input_error():
    with pytest.raises(gg.ShapeInputError):
        control.direction_gains(np.nan)
    with pytest.raises(gg.ShapeInputError):
        control.anisotropy(a=np.nan)


@pytest.mark.parametrize("a", [0.1, 0.4, 0.7])
def test_trot_is_anisotropic_and_its_extremes_agree_with_the_ode(a):
    """The ratio max|z_y| / max|z_x| over the circle of gains, with both extremes recomputed
    by integrating the stances on SE(2) (gg.integrate_stance), not by the fast evaluator."""
    r = control.anisotropy("trot", a=a, n=72)
    z = r["z"]
    iy, ix = int(np.argmax(np.abs(z[:, 1]))), int(np.argmax(np.abs(z[:, 0])))
    u = a * np.stack([np.cos(r["delta"]), np.sin(r["delta"])], -1)

    def ode(k):
        sa, sb = gg.TwoBeatGait("trot", u1=u[k]).subgaits
        g = gg.integrate_stance(sa.stance, sa.alpha_0, sa.path_length)[1]
        return gg.integrate_stance(sb.stance, sb.alpha_0, sb.path_length, g0=g)[1]

    y_ode, x_ode = abs(ode(iy)[1]), abs(ode(ix)[0])
    assert r["max_abs_y"] == pytest.approx(y_ode, abs=1e-9)
    assert r["max_abs_x"] == pytest.approx(x_ode, abs=1e-9)
    assert r["ratio"] == pytest.approx(y_ode / x_ode, rel=1e-7)
    assert r["ratio"] > 1  # Sec. IV: the lateral legs push mostly along y
    # the fastest fore-aft motion is at equal gains (delta = pi/4 or 5 pi/4), on the paper's
    # zero contour of x (Fig. 6a)
    assert min(abs(se2.wrap(r["delta"][iy] - d)) for d in (np.pi / 4, 5 * np.pi / 4)) < 0.1


def test_anisotropy_grows_with_the_gain_radius():
    """Fore-aft motion is first order in the gain, sideways motion higher order (Sec. IV), so
    the ratio falls as the circle grows; measured 0.1 -> 0.4 -> 0.7 strictly decreasing."""
    ratios = [control.anisotropy("trot", a=a, n=72)["ratio"] for a in (0.1, 0.4, 0.7)]
    assert ratios[0] > ratios[1] > ratios[2] > 1


# --------------------------------------------------------------------------- labelled gaits
def test_speed_gaits_1_to_3_are_ordered_slowest_to_fastest():
    recs = control.labelled_gaits([1, 2, 3])
    z = np.array([control.gait_from_record(r).net_displacement() for r in recs])
    assert np.all(np.abs(z[:, [0, 2]]) < 1e-10)
    assert np.all(z[:, 1] > 0) and np.all(np.diff(z[:, 1]) > 0)


def test_labelled_gaits_file_has_labels_1_to_15():
    assert [r["label"] for r in control.labelled_gaits()] == list(range(1, 16))


def test_unknown_label_raises_unknown_name_error_listing_the_labels():
    with pytest.raises(gg.UnknownNameError, match="99") as e:
        control.labelled_gaits([3, 99])
    assert ", ".join(map(str, range(1, 16))) in str(e.value)


def _write(tmp_path, doc, text=None):
    p = tmp_path / "gaits.json"
    p.write_text(text if text is not None else json.dumps(doc))
    return p


def _good_doc():
    return json.loads((control.DATA_DIR / "gaits.json").read_text())


def test_load_gaits_reads_a_valid_copy(tmp_path):
    p = _write(tmp_path, _good_doc())
    assert len(control.load_gaits(p)["gaits"]) == 15


def test_load_gaits_missing_file_raises(tmp_path):
    with pytest.raises(gg.DataFileError, match="does not exist"):
        control.load_gaits(tmp_path / "nope.json")


def test_load_gaits_malformed_json_raises(tmp_path):
    with pytest.raises(gg.DataFileError):
        control.load_gaits(_write(tmp_path, None, text="{not json"))


def test_load_gaits_wrong_version_raises(tmp_path):
    doc = _good_doc()
    doc["version"] = 999
    with pytest.raises(gg.DataFileError):
        control.load_gaits(_write(tmp_path, doc))


def test_load_gaits_wrong_schema_raises(tmp_path):
    doc = _good_doc()
    doc["schema"] = "something.else"
    with pytest.raises(gg.DataFileError):
        control.load_gaits(_write(tmp_path, doc))


def test_load_gaits_malformed_record_raises(tmp_path):
    doc = _good_doc()
    doc["gaits"][3]["u1"] = [1.0]
    with pytest.raises(gg.DataFileError):
        control.load_gaits(_write(tmp_path, doc))
    doc = _good_doc()
    del doc["gaits"][0]["cycles"]
    with pytest.raises(gg.DataFileError):
        control.load_gaits(_write(tmp_path, doc))


def test_data_file_error_is_a_geogait_error():
    assert issubclass(gg.DataFileError, gg.GeogaitError)


# --------------------------------------------------------------------------- labelled run (Fig. 6f)
@pytest.fixture(scope="module")
def steering():
    return control.labelled_run(n_per_cycle=20)


def test_labelled_run_covers_gaits_4_to_15_three_cycles_each(steering):
    tr, recs = steering
    assert [r["label"] for r in recs] == list(range(4, 16))
    assert sorted(set(tr.segment.tolist())) == list(range(12))
    for k in range(12):
        cycles = np.unique(tr.cycle[tr.segment == k])
        assert len(cycles) == 3
    assert tr.cycle.max() == 12 * 3 - 1


def test_labelled_run_starts_at_g0_and_follows_the_given_labels():
    g0 = np.array([1.0, -2.0, 0.5])
    tr, recs = control.labelled_run([2, 1], n_per_cycle=10, g0=g0)
    assert [r["label"] for r in recs] == [1, 2]  # file order
    np.testing.assert_allclose(tr.pose[0], g0, atol=1e-12)
    g = g0
    for r in recs:
        g = se2.compose(g, control.gait_from_record(r).net_displacement(cycles=int(r["cycles"])))
    end = tr.pose[-1].copy()
    end[2] = se2.wrap(end[2])
    np.testing.assert_allclose(end, g, atol=1e-10)


def test_labelled_run_ends_at_product_of_each_gaits_cycles(steering):
    tr, recs = steering
    g = np.zeros(3)
    for r in recs:
        g = se2.compose(g, control.gait_from_record(r).net_displacement(cycles=int(r["cycles"])))
    end = tr.pose[-1].copy()
    end[2] = se2.wrap(end[2])
    np.testing.assert_allclose(end, g, atol=1e-10)


def test_steering_gaits_turn_and_straight_ones_do_not():
    recs = {r["label"]: r for r in control.labelled_gaits()}
    for lab in (4, 9, 10, 15):
        assert control.gait_from_record(recs[lab]).turning_radius() == np.inf
    for lab in (5, 6, 7, 8, 11, 12, 13, 14):
        assert np.isfinite(control.gait_from_record(recs[lab]).turning_radius())
    # opposite slides steer to opposite sides: the x-mirror of gait 5 is gait 7's subgaits in
    # the other order (S24 first), which turns by the same angle but about another centre,
    # so only the rotation (not the radius) of gait 7 itself is the mirror of gait 5's
    z5 = control.gait_from_record(recs[5]).net_displacement()
    g7 = control.gait_from_record(recs[7])
    za7, zb7 = g7.subgait_displacements()
    assert g7.net_displacement()[2] == pytest.approx(-z5[2], abs=1e-12)
    np.testing.assert_allclose(se2.compose(zb7, za7), z5 * np.array([-1.0, 1.0, -1.0]), atol=1e-12)
    assert float(gg.turning_radius(se2.compose(zb7, za7))) == pytest.approx(
        -control.gait_from_record(recs[5]).turning_radius(), rel=1e-9)


# --- circle fit (turning-radius cross-check) and diagonal profiles ------------------------


def test_fit_circle_recovers_an_exact_circle():
    t = np.array([0.1, 0.9, 2.0, 3.5, 5.0])
    center, radius = control.fit_circle(np.c_[-2.0 + 3.5 * np.cos(t), 0.5 + 3.5 * np.sin(t)])
    np.testing.assert_allclose(center, [-2.0, 0.5], atol=1e-12)
    assert abs(radius - 3.5) < 1e-12


def test_fit_circle_on_noisy_points_is_close_to_the_true_circle():
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 2 * np.pi, 200, endpoint=False)
    p = np.c_[4.0 + 10.0 * np.cos(t), -1.0 + 10.0 * np.sin(t)] + rng.normal(0.0, 0.01, (200, 2))
    center, radius = control.fit_circle(p)
    assert np.max(np.abs(center - [4.0, -1.0])) < 5e-3
    assert abs(radius - 10.0) < 5e-3


def test_fit_circle_matches_the_turning_radius_of_a_steering_gait():
    g = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(1.0, -1.0))
    ends = np.array([se2.power(g.net_displacement(), k) for k in range(6)])
    _, radius = control.fit_circle(ends[:, :2])
    assert abs(radius - abs(g.turning_radius())) < 1e-9 * abs(g.turning_radius())


@pytest.mark.parametrize("points", [
    [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [-3.0, -3.0]],   # collinear
    [[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]],                 # one point repeated
    [[0.0, 0.0], [1.0, 0.0]],                             # too few
])
def test_fit_circle_rejects_points_without_a_finite_circle(points):
    with pytest.raises(gg.errors.InputRangeError):
        control.fit_circle(points)


@pytest.mark.parametrize("points", [
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],  # 3-D points
    [[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]],               # an extra axis
    [[0.0, 0.0], [1.0, np.nan], [0.0, 1.0]],              # NaN
])
def test_fit_circle_rejects_badly_shaped_or_non_finite_points(points):
    with pytest.raises(gg.ShapeInputError):
        control.fit_circle(points)


def test_diagonal_profile_sorts_the_diagonal_and_reads_theta():
    f = control.sliding_field("trot", u1=(1.0, 1.0), grid=9)
    for sign in (1, -1):
        u, th = control.diagonal_profile(f, sign)
        assert np.all(np.diff(u) > 0) and len(u) == 9
        for ui, ti in zip(u, th):
            z = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(ui, sign * ui)).net_displacement()
            assert abs(ti - z[2]) < 1e-10
    with pytest.raises(gg.errors.InputRangeError):
        control.diagonal_profile(f, 0)


# --------------------------------------------------------------------------- the gaits file, whole
def _edited(edit):
    doc = _good_doc()
    edit(doc)
    return json.dumps(doc)


BAD_GAIT_FILES = {
    "binary": b"\x89PNG\r\n\x1a\n\x00\xff\xfe binary",
    "latin-1": '{"schema": "geogait.gaits", "role": "vitesse \xe9lev\xe9e"}'.encode("latin-1"),
    "NaN": _edited(lambda d: d["gaits"][2].update(u1=[0.7, 0.7])).replace("0.7, 0.7", "NaN, 0.7"),
    "Infinity": _edited(lambda d: None).replace('"cycles": 5', '"cycles": Infinity', 1),
    "1e999": _edited(lambda d: None).replace("[0.1, 0.1]", "[1e999, 0.1]", 1),
    "duplicate label": _edited(lambda d: d["gaits"][5].update(label=3)),
    "u1 out of range": _edited(lambda d: d["gaits"][0].update(u1=[1.5, 0.1])),
    "u2 out of range": _edited(lambda d: d["gaits"][6].update(u2=[-1.0, -7.0])),
    "unknown gait": _edited(lambda d: d["gaits"][0].update(gait="gallop")),
    "huge cycles": _edited(lambda d: d["gaits"][4].update(cycles=10**9)),
    "zero cycles": _edited(lambda d: d["gaits"][4].update(cycles=0)),
    "float cycles": _edited(lambda d: d["gaits"][4].update(cycles=2.5)),
    "bool label": _edited(lambda d: d["gaits"][0].update(label=True)),
    "negative label": _edited(lambda d: d["gaits"][0].update(label=-1)),
    "role not text": _edited(lambda d: d["gaits"][0].update(role=[1, 2])),
    "record not an object": _edited(lambda d: d["gaits"].append([1, "trot"])),
    "u1 of strings": _edited(lambda d: d["gaits"][0].update(u1=["1", "1"])),
    "gaits not a list": _edited(lambda d: d.update(gaits={"1": {}})),
    "deep nesting": "[" * 100_000 + "]" * 100_000,
}


@pytest.mark.parametrize("case", BAD_GAIT_FILES)
def test_a_bad_gaits_file_is_refused_whole_on_load_with_a_data_file_error(tmp_path, case):
    data = BAD_GAIT_FILES[case]
    p = tmp_path / "gaits.json"
    p.write_bytes(data if isinstance(data, bytes) else data.encode())
    with pytest.raises(gg.DataFileError) as e:
        control.load_gaits(p)
    assert str(p) in str(e.value) and "\n" not in str(e.value)
    with pytest.raises(gg.DataFileError):
        control.labelled_gaits(path=p)  # the listing sees the same check


def test_a_gaits_file_that_is_a_folder_is_a_data_file_error(tmp_path):
    with pytest.raises(gg.DataFileError, match="folder"):
        control.load_gaits(tmp_path)


@pytest.mark.parametrize("path", [None, 3.5, ["gaits.json"]])
def test_load_gaits_path_must_be_a_path(path):
    if path is None:
        assert len(control.load_gaits(path)["gaits"]) == 15  # None: the repository's file
    else:
        with pytest.raises(gg.ShapeInputError):
            control.load_gaits(path)


def test_bad_record_messages_say_which_record_and_what_is_wrong(tmp_path):
    p = tmp_path / "gaits.json"
    p.write_text(BAD_GAIT_FILES["duplicate label"])
    with pytest.raises(gg.DataFileError, match=r"record 6 .*label 3 appears twice"):
        control.load_gaits(p)
    p.write_text(BAD_GAIT_FILES["u1 out of range"])
    with pytest.raises(gg.DataFileError, match=r"record 1 .*\[-1, 1\]"):
        control.load_gaits(p)
    p.write_text(BAD_GAIT_FILES["huge cycles"])
    with pytest.raises(gg.DataFileError, match=str(control.MAX_LABELLED_CYCLES)):
        control.load_gaits(p)


@pytest.mark.timeout(60)
@pytest.mark.parametrize("case", ["binary", "duplicate label", "NaN", "u1 out of range",
                                  "unknown gait", "huge cycles"])
@pytest.mark.parametrize("argv", [["gaits"], ["gaits", "--json"], ["trajectory", "--labels", "4-6"]])
def test_cli_with_a_bad_gaits_file_exits_2_with_one_line_and_does_not_hang(
        capsys, tmp_path, monkeypatch, case, argv):
    data = BAD_GAIT_FILES[case]
    (tmp_path / "gaits.json").write_bytes(data if isinstance(data, bytes) else data.encode())
    monkeypatch.setattr(control.labelled, "DATA_DIR", tmp_path)
    code = gg.cli.main.main(argv)
    out = capsys.readouterr()
    assert code == 2 and out.out == ""
    assert out.err.count("\n") == 1 and out.err.startswith("geogait: error: gait")
    assert str(tmp_path / "gaits.json") in out.err


# --------------------------------------------------------------------------- bounded work
def test_fields_gains_and_records_refuse_work_beyond_their_stated_limits():
    with pytest.raises(gg.InputRangeError, match=str(control.MAX_GRID)):
        control.scaling_field(grid=control.MAX_GRID + 1)
    with pytest.raises(gg.InputRangeError, match=str(control.MAX_GRID)):
        control.sliding_field(grid=np.linspace(-1, 1, control.MAX_GRID + 1))
    with pytest.raises(gg.InputRangeError, match=str(control.MAX_DIRECTIONS)):
        control.direction_gains(0.5, n=control.MAX_DIRECTIONS + 1)
    with pytest.raises(gg.InputRangeError, match="limit"):
        control.labelled_run([4], n_per_cycle=gg.gaits.trajectory.MAX_SAMPLES)


@pytest.mark.parametrize("call", [
    lambda: control.scaling_field(u2=(1,), grid=3),
    lambda: control.scaling_field(u2="ab", grid=3),
    lambda: control.sliding_field(u1=(1, 1, 1), grid=3),
    lambda: control.direction_gains(0.5, n=-3),
    lambda: control.direction_gains(0.5, n=2.5),
    lambda: control.direction_gains([0.5, 0.2]),
    lambda: control.anisotropy(n=0),
    lambda: control.anisotropy(n=3),
    lambda: control.anisotropy(n=True),
    lambda: control.fit_circle([[0.0, 0.0], [1.0, np.nan], [0.0, 1.0]]),
    lambda: control.fit_circle([[0.0, 0.0], [1.0, np.inf], [0.0, 1.0]]),
    lambda: control.fit_circle("abc"),
    lambda: control.diagonal_profile("not a field"),
    lambda: control.labelled_gaits(5),
    lambda: control.labelled_gaits("4-15"),
    lambda: control.labelled_gaits([4.5]),
    lambda: control.gait_from_record({"label": 1}),
    lambda: control.scaling_field(grid=3, bogus=1),
])
def test_bad_arguments_raise_named_errors(call):
    with pytest.raises(gg.GeogaitError) as e:
        call()
    assert type(e.value) is not gg.GeogaitError  # a named subclass, one meaning each


def test_fit_circle_on_huge_and_tiny_coordinates_stays_exact_and_quiet(capfd):
    t = np.array([0.3, 1.7, 2.9, 4.4])
    for scale in (1e200, 1e-200, 1e150):
        c0, r0 = np.array([3.0, -2.0]) * scale, 5.0 * scale
        c, r = control.fit_circle(np.c_[c0[0] + r0 * np.cos(t), c0[1] + r0 * np.sin(t)])
        np.testing.assert_allclose(c, c0, rtol=1e-10)
        assert r == pytest.approx(r0, rel=1e-10)
    assert capfd.readouterr().err == ""  # no LAPACK chatter


@pytest.mark.parametrize("gait", ["trot", "bound", "pace"])
@pytest.mark.parametrize("u2", [(0.0, 0.0), (0.3, -0.5)])
def test_fast_scaling_field_equals_the_per_point_evaluator_to_1e_12(gait, u2):
    """The 201 x 201 field (separable: 2 x 201 subgaits, one product per point) against
    both subgaits evaluated at every grid point, and their group product and sum."""
    f = control.scaling_field(gait, grid=201, u2=u2)
    g = np.linspace(-1.0, 1.0, 201)
    A, B = np.meshgrid(g, g, indexing="ij")
    assert np.array_equal(f.a, A) and np.array_equal(f.b, B) and f.fixed == u2
    pairs = gg.GAIT_PAIRS[gait]
    quad = gg.rigid_quadruped()
    stances = [quad.stance(*p) for p in pairs]
    refs = gg.gaits.default_reference(gait, stances)
    za, zb = (gg.subgait_displacement(st, a, u1, v) for st, a, u1, v in
              zip(stances, refs, (A, B), u2))
    z = gg.cycle_displacement(gait, A, B, *u2)
    d = f.z - z
    d[..., 2] = se2.wrap(d[..., 2])
    assert np.abs(d).max() <= 1e-12
    assert np.abs(f.z - se2.compose(za, zb)).max() <= 1e-12
    assert np.abs(f.z_sum - (za + zb)).max() <= 1e-12


# --------------------------------------------------------------------------- messages
_F = control.sliding_field(grid=3)
CONTROL_MESSAGES = [
    (lambda: control.scaling_field(grid=1), gg.InputRangeError,
     r"^grid \(points per axis\) must be between 2 and 1001; got 1$"),
    (lambda: control.scaling_field(grid=True), gg.ShapeInputError, r"^grid must hold real"),
    (lambda: control.scaling_field(grid=[[0.0, 1.0]]), gg.ShapeInputError,
     r"^grid must be an int or a 1-D array of input values; got shape \(1, 2\)$"),
    (lambda: control.scaling_field(grid=[0.5]), gg.InputRangeError,
     r"^grid must have between 2 and 1001 input values; got 1$"),
    (lambda: control.scaling_field(grid=[0.0, np.nan]), gg.ShapeInputError, r"^grid must be finite"),
    (lambda: control.scaling_field(grid=3, u2=(1.0,)), gg.ShapeInputError,
     r"^u2 must be a pair of numbers, one per subgait; got shape \(1,\)"),
    (lambda: control.sliding_field(grid=3, u1=(1.0, np.nan)), gg.ShapeInputError,
     r"^u1 must be finite"),
    (lambda: control.scaling_field(grid=3, speed=2), gg.UnknownNameError,
     r"^unknown option 'speed'; choose among system, t0, tpi, sigma, alpha_star, "
     r"allow_out_of_range$"),
    (lambda: control.sliding_field(grid=3, u1=(1, 1), speed=2), gg.UnknownNameError,
     r"^unknown option 'speed'"),
    (lambda: control.anisotropy(a=0.5, n=8, speed=2), gg.UnknownNameError, r"^unknown option"),
    (lambda: control.diagonal_profile({}), gg.ShapeInputError, r"^field must be a Field; got dict$"),
    (lambda: control.diagonal_profile(_F, 0), gg.InputRangeError,
     r"^sign must be \+1 or -1; got 0$"),
    (lambda: control.diagonal_profile(_F, True), gg.InputRangeError, r"^sign must be"),
    (lambda: control.diagonal_profile(_F, "1"), gg.InputRangeError, r"^sign must be"),
    (lambda: control.direction_gains(1.5), gg.InputRangeError,
     r"^the gain radius a = 1.5 must be in \[0, 1\] so that the inputs stay in \[-1, 1\]$"),
    (lambda: control.direction_gains(-0.1), gg.InputRangeError, r"^the gain radius a = -0.1"),
    (lambda: control.direction_gains([0.5, 0.2]), gg.ShapeInputError,
     r"^the gain radius a must be one number"),
    (lambda: control.direction_gains(0.5, 0), gg.InputRangeError,
     r"^n \(directions\) must be between 1 and 100000; got 0$"),
    (lambda: control.anisotropy(a=0.0), gg.InputRangeError,
     r"^the gain radius a = 0 must be in \(0, 1\] for an anisotropy ratio$"),
    (lambda: control.anisotropy(a=1.01), gg.InputRangeError, r"^the gain radius a = 1.01"),
    (lambda: control.anisotropy(n=3), gg.InputRangeError, r"^n \(directions\) must be between 4"),
    (lambda: control.anisotropy("pace", a=0.5, n=8), gg.InputRangeError,
     r"^the pace moves no sideways distance on this circle of gains"),
    (lambda: control.fit_circle([[0.0, 0.0], [1.0, 0.0]]), gg.InputRangeError,
     r"^a circle needs at least 3 points; got 2$"),
    (lambda: control.fit_circle([[1.0, 1.0]] * 3), gg.InputRangeError, r"^the points are collinear"),
    (lambda: control.fit_circle([[[0.0, 0.0]] * 3]), gg.ShapeInputError,
     r"^xy must be points shaped \(k, 2\); got shape \(1, 3, 2\)$"),
    (lambda: control.labelled_gaits("4-15"), gg.ShapeInputError,
     r"^labels must be a list of integer labels; got '4-15'$"),
    (lambda: control.labelled_gaits(7), gg.ShapeInputError, r"^labels must be a list"),
    (lambda: control.labelled_gaits([2.0]), gg.ShapeInputError, r"^label must be a whole number"),
    (lambda: control.labelled_gaits([3, 99, 98]), gg.UnknownNameError,
     r"^unknown labelled gait 98; the gait file has labels 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, "
     r"13, 14, 15$"),
    (lambda: control.gait_from_record({"label": 1}), gg.DataFileError,
     r"^gait record is malformed: gait must be one of bound, pace, trot; got None$"),
    (lambda: control.gait_from_record([]), gg.DataFileError,
     r"^gait record is malformed: it must be an object"),
]


@pytest.mark.parametrize("k", range(len(CONTROL_MESSAGES)))
def test_each_bad_argument_of_control_gets_its_named_error_and_message(k):
    call, cls, pattern = CONTROL_MESSAGES[k]
    with pytest.raises(cls, match=pattern):
        call()


def test_limits_of_fields_and_gains_are_inclusive(monkeypatch):
    monkeypatch.setattr(control.fields, "MAX_GRID", 4)
    assert control.scaling_field(grid=4).z.shape == (4, 4, 3)
    assert control.scaling_field(grid=[-1.0, 0.0, 0.5, 1.0]).z.shape == (4, 4, 3)
    with pytest.raises(gg.InputRangeError, match="between 2 and 4"):
        control.scaling_field(grid=5)
    with pytest.raises(gg.InputRangeError, match="between 2 and 4"):
        control.scaling_field(grid=np.linspace(-1, 1, 5))
    monkeypatch.setattr(control.fields, "MAX_DIRECTIONS", 6)
    assert control.direction_gains(0.5, 6)[1].shape == (6, 2)
    assert control.anisotropy(a=0.5, n=6)["z"].shape == (6, 3)
    with pytest.raises(gg.InputRangeError, match="between 1 and 6"):
        control.direction_gains(0.5, 7)


def test_edges_of_the_gain_radius():
    np.testing.assert_allclose(control.direction_gains(0.0, 4)[1], 0.0)
    assert np.allclose(np.linalg.norm(control.direction_gains(1.0, 5)[1], axis=1), 1.0)
    assert control.anisotropy(a=1.0, n=8)["a"] == 1.0
    assert control.anisotropy(a=0.5, n=4)["z"].shape == (4, 3)


def test_labelled_records_at_the_edges_are_valid(tmp_path):
    doc = _good_doc()
    doc["gaits"][0].update(u1=[-1.0, 1.0], u2=[1.0, -1.0], cycles=control.MAX_LABELLED_CYCLES)
    doc["gaits"][1].update(label=10**9, cycles=1)
    doc["gaits"][2].pop("role")
    doc["gaits"][3].update(u1=[0, 1])  # integers are numbers too
    p = _write(tmp_path, doc)
    recs = control.load_gaits(p)["gaits"]
    assert recs[0]["cycles"] == control.MAX_LABELLED_CYCLES and recs[1]["label"] == 10**9
    for case, edit in {
        "cycles one too many": lambda d: d["gaits"][0].update(cycles=control.MAX_LABELLED_CYCLES + 1),
        "label 0": lambda d: d["gaits"][0].update(label=0),
        "label past 10**9": lambda d: d["gaits"][0].update(label=10**9 + 1),
        "u1 of three": lambda d: d["gaits"][0].update(u1=[0.1, 0.1, 0.1]),
        "u2 just past 1": lambda d: d["gaits"][0].update(u2=[0.0, 1.0000001]),
        "u2 just below -1": lambda d: d["gaits"][0].update(u2=[-1.0000001, 0.0]),
        "u1 a bool": lambda d: d["gaits"][0].update(u1=[True, 0.5]),
        "figure a number": lambda d: d["gaits"][0].update(figure=6),
        "cycles a bool": lambda d: d["gaits"][0].update(cycles=True),
    }.items():
        d = _good_doc()
        edit(d)
        with pytest.raises(gg.DataFileError, match=r"record 1 .* malformed"):
            control.load_gaits(_write(tmp_path, d))


# ------------------------------------------------------------------ mutation survivors
# Tests written against the survivors of the mutation session (nox -s mutation -- control).

def test_direction_gains_default_to_72_directions_five_degrees_apart():
    delta, u = control.direction_gains(0.5)
    assert u.shape == (72, 2) and np.allclose(np.diff(delta), 2 * np.pi / 72)
    assert np.allclose(u, 0.5 * np.stack([np.cos(delta), np.sin(delta)], -1), atol=1e-15)


def test_a_nan_gain_radius_is_named_in_the_message():
    with pytest.raises(gg.ShapeInputError, match=r"^a must be finite"):
        control.direction_gains(np.nan)


def test_a_long_bad_value_in_a_gait_record_is_shortened_in_the_message():
    with pytest.raises(gg.DataFileError, match=r"got 'x{20,}\.\.\.") as e:
        control.gait_from_record({"label": 1, "gait": "x" * 500, "u1": [1, 1], "u2": [0, 0],
                                  "cycles": 1})
    assert len(str(e.value)) < 300


def test_a_gait_file_of_another_version_says_what_it_should_be(tmp_path):
    doc = _good_doc()
    doc["version"] = 99
    with pytest.raises(gg.DataFileError, match=r"is not a geogait\.gaits version 1 file; "
                                               r"regenerate or restore it"):
        control.load_gaits(_write(tmp_path, doc))


@pytest.mark.parametrize("kw", [{"t0": 0.6}, {"sigma": 0.3}, {"tpi": 0.7}])
def test_scaling_field_with_other_flow_times_matches_the_per_point_evaluator(kw):
    """Non-default options take the general path; it must still be exact (an independent
    evaluation at every grid point)."""
    f = control.scaling_field("trot", grid=5, u2=(0.2, -0.3), **kw)
    assert f.subspace == "scaling" and f.gait == "trot"
    z = gg.cycle_displacement("trot", f.a, f.b, 0.2, -0.3, **kw)
    d = f.z - z
    d[..., 2] = se2.wrap(d[..., 2])
    assert np.abs(d).max() <= 1e-12


def test_an_in_range_scaling_field_is_the_separable_one_bit_for_bit():
    from geogait.gaits.fields import separable_field

    g = np.linspace(-1.0, 1.0, 7)
    f = control.scaling_field(grid=g, u2=(0.5, -0.5))
    s = separable_field("trot", "scaling", g, fixed=(0.5, -0.5))
    assert np.array_equal(f.z, s.z) and np.array_equal(f.a, s.a)
    # out of range (allowed) it is evaluated point by point: equal to rounding
    wide = control.scaling_field(grid=g, u2=(0.5, -0.5), allow_out_of_range=True)
    np.testing.assert_allclose(wide.z, s.z, rtol=0, atol=1e-12)
