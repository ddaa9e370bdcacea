"""Tests of geogait.audit (emulation, runs, published): the emulated bookkeeping of the
reference implementation.

The published readings come from ``data/published_values.json`` (the authors' saved
outputs, read to the digits shown; each entry names its paper panel and script figure).  The exact side is checked against the library's own
exact evaluators, and the emulation against independent integrations and the geometry of
the world-frame difference (conventions C8).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import geogait as gg
from geogait import audit
from geogait.gaits import control
from geogait.mechanics import se2

QUAD = gg.rigid_quadruped()
S13, S24 = QUAD.stance(1, 3), QUAD.stance(2, 4)


@pytest.fixture(scope="module")
def published():
    return {e["id"]: e for e in audit.load_published()}


@pytest.fixture(scope="module")
def rows():
    return {r["id"]: r for r in audit.audit_entries()}


def _exact_subgait(stance, recipe, u, d):
    """The library's exact subgait over the same stance path (Subgait, eqs. 13-14)."""
    u1, u2 = audit.library_inputs(recipe, u, d)
    return gg.Subgait(stance, u1=float(u1), u2=float(u2))


# --------------------------------------------------------------------------- published readings
@pytest.mark.parametrize("key, k", [("s13_slide_zx", 0), ("s13_slide_zy", 1),
                                    ("s13_slide_ztheta", 2)])
def test_emulated_s13_slide_within_0p01_of_every_published_reading(published, key, k):
    e = published[key]
    u2 = np.array(e["u2"], float)
    z = audit.emulated_sliding_displacement(S13, u2, d=+1)[:, k]
    np.testing.assert_allclose(z, e["value"], atol=audit.AGREEMENT, rtol=0)
    if k < 2:  # the published x and y curves are symmetric in u2: the readings hold at -u2 too
        zm = audit.emulated_sliding_displacement(S13, -u2, d=+1)[:, k]
        np.testing.assert_allclose(zm, e["value"], atol=audit.AGREEMENT, rtol=0)


def test_exact_s13_slide_x_misses_the_reading_at_u2_0_by_far_more_than_the_emulation(published):
    e = published["s13_slide_zx"]
    i = e["u2"].index(0)
    exact = _exact_subgait(S13, "sliding", 0.0, +1).displacement()[0]
    emul = audit.emulated_sliding_displacement(S13, 0.0, d=+1)[0]
    assert abs(exact - e["value"][i]) > 0.05
    assert abs(emul - e["value"][i]) < 0.001


def test_emulated_speed_run_within_0p01_of_the_published_boxes(published):
    y = audit.speed_control_run().gait_end[:, 1]
    np.testing.assert_allclose(y, published["speed_boxes_y"]["value"], atol=audit.AGREEMENT,
                               rtol=0)


def test_emulated_composite_end_matches_published_and_exact_is_far(published):
    pub = np.array(published["composite_end_xy"]["value"])
    emu = audit.steering_composite_run().end
    np.testing.assert_allclose(emu[:2], pub, atol=audit.AGREEMENT, rtol=0)
    assert abs(emu[2]) < 1e-9  # "final heading 0"
    exact = audit.steering_composite_run("exact").end
    assert np.abs(exact[:2] - pub).max() > 1.0


def test_sliding_recipe_at_u2_0_would_miss_the_published_composite(published):
    """Gaits 4, 9, 10, 15 ran through the scaling recipe: the sliding one at u2 = 0 misses."""
    g = np.zeros(3)
    for r in control.labelled_gaits(range(4, 16)):
        if r["u2"] == [0.0, 0.0]:
            d13 = 1 if r["u1"][0] < 0 else -1
            z = se2.compose(audit.emulated_sliding_displacement(S13, 0.0, d13),
                            audit.emulated_sliding_displacement(S24, 0.0, -1))
        else:
            z = audit.emulated_cycle_displacement(r)
        g = se2.compose(g, se2.power(z, r["cycles"]))
    assert np.abs(g[:2] - published["composite_end_xy"]["value"]).max() > 0.3


@pytest.mark.parametrize("key, pair, d", [("s13_slide_alpha_start", (1, 3), +1),
                                          ("s24_slide_alpha_start", (2, 4), -1)])
def test_alpha_start_shapes_match_the_figure_titles(published, key, pair, d):
    e = published[key]
    a = audit.emulated_subgait(QUAD.stance(*pair), "sliding", 1.0, d).alpha_start
    unit = np.array(audit.last_digit(e["value"]))
    assert np.all(np.abs(a - e["value"]) <= 0.5 * unit + 1e-12)


def test_published_slide_curve_symmetry_holds_for_the_emulation_not_for_exact():
    u2 = np.linspace(0.1, 1.0, 7)
    for stance, d in ((S13, +1), (S24, -1)):
        zp = audit.emulated_sliding_displacement(stance, u2, d)
        zm = audit.emulated_sliding_displacement(stance, -u2, d)
        np.testing.assert_allclose(zm[:, :2], zp[:, :2], atol=1e-9)
        np.testing.assert_allclose(zm[:, 2], -zp[:, 2], atol=1e-9)
    c = audit.slide_curves(u2=np.r_[-u2, u2])
    ex_m, ex_p = c.exact[:7], c.exact[7:]
    assert np.abs(ex_m[:, 0] - ex_p[:, 0]).max() > 0.1  # exact x is not even in u2
    np.testing.assert_allclose(ex_m[:, 2], -ex_p[:, 2], atol=1e-9)  # its rotation is odd


# --------------------------------------------------------------------------- exact side
def test_audit_exact_values_are_the_librarys_exact_evaluators(rows, published):
    traj, _ = control.labelled_run(n_per_cycle=4)
    np.testing.assert_allclose(rows["composite_end_xy"]["exact"], traj.pose[-1, :2], atol=1e-9)
    speed = gg.composite([(control.gait_from_record(r), r["cycles"])
                          for r in control.labelled_gaits(range(1, 4))], n_per_cycle=4)
    assert np.isclose(rows["speed_boxes_y"]["exact"][2], speed.pose[-1, 1], atol=1e-9)
    g = np.zeros(3)
    for r, y in zip(control.labelled_gaits(range(1, 4)), rows["speed_boxes_y"]["exact"]):
        g = se2.compose(g, gg.TwoBeatGait("trot", u1=r["u1"]).net_displacement(r["cycles"]))
        assert np.isclose(y, g[1], atol=1e-12)
    for key, k in (("s13_slide_zx", 0), ("s13_slide_zy", 1), ("s13_slide_ztheta", 2)):
        for u2, val in zip(published[key]["u2"], rows[key]["exact"]):
            sg = _exact_subgait(S13, "sliding", u2, +1)
            assert sg.u1 == -1.0 and sg.u2 == -u2  # the library's lateral convention
            assert np.isclose(val, sg.displacement()[k], atol=1e-12)
    sg = _exact_subgait(S13, "sliding", 0.5, +1)  # and one by integrating the connection
    np.testing.assert_allclose([r["exact"][published[r["id"]]["u2"].index(0.5)] for r in
                                (rows["s13_slide_zx"], rows["s13_slide_zy"],
                                 rows["s13_slide_ztheta"])],
                               sg.displacement(method="ode"), atol=1e-9)
    np.testing.assert_allclose(rows["s13_slide_alpha_start"]["exact"],
                               gg.Subgait(S13, u1=-1.0, u2=-1.0).alpha_0, atol=1e-12)
    np.testing.assert_allclose(rows["s24_slide_alpha_start"]["exact"],
                               gg.Subgait(S24, u1=1.0, u2=1.0).alpha_0, atol=1e-12)


def test_comparison_table_exact_columns_are_the_net_displacements():
    tab = audit.labelled_gait_comparison()
    assert [r["label"] for r in tab] == list(range(4, 16))
    for r in tab:
        gait = gg.TwoBeatGait("trot", u1=r["u1"], u2=r["u2"])
        np.testing.assert_allclose(r["exact"], gait.net_displacement(), atol=1e-12)
        assert r["radius_exact"] == pytest.approx(gait.turning_radius(), rel=1e-12) or (
            np.isinf(r["radius_exact"]) and np.isinf(gait.turning_radius()))
        np.testing.assert_allclose(np.subtract(r["emulated"], r["exact"]), r["difference"])
    turning = [r for r in tab if r["label"] in audit.TURNING_LABELS]
    assert all(np.isfinite(r["radius_emulated"]) for r in turning)
    assert all(np.isinf(r["radius_emulated"]) for r in tab if r["label"] in (4, 9, 10, 15))


# --------------------------------------------------------------------------- emulation checks
@pytest.mark.parametrize("stance, d", [(S13, -1), (S24, -1), (S13, +1)])
def test_emulation_is_exact_where_the_window_starts_at_the_identity(stance, d):
    for u1 in (1.0, -1.0):
        z = audit.emulated_scaling_displacement(stance, u1, d)
        np.testing.assert_allclose(z, _exact_subgait(stance, "scaling", u1, d).displacement(),
                                   atol=1e-11)
    z = audit.emulated_sliding_displacement(stance, 1.0, d)
    np.testing.assert_allclose(z, _exact_subgait(stance, "sliding", 1.0, d).displacement(),
                               atol=1e-11)


@settings(max_examples=25, deadline=None)
@given(u=st.floats(-1.0, 1.0), recipe=st.sampled_from(["scaling", "sliding"]),
       which=st.sampled_from([(1, 3, -1), (2, 4, -1), (1, 3, 1), (2, 4, 1)]))
def test_world_frame_difference_is_the_exact_displacement_turned_by_the_start_heading(
        u, recipe, which):
    i, j, d = which
    stance = QUAD.stance(i, j)
    e = audit.emulated_subgait(stance, recipe, u, d)
    sg = _exact_subgait(stance, recipe, u, d)
    # the window is the library's stance path of eqs. 13-14 (reversed for u1 < 0)
    ends = (e.alpha_end, e.alpha_start) if recipe == "scaling" and u < 0 else (
        e.alpha_start, e.alpha_end)
    np.testing.assert_allclose(ends, (sg.alpha_0, sg.alpha_pi), atol=1e-10)
    # w: the exact displacement over the integrated window (the library's stance, or its
    # reverse for u1 < 0); the stored value is w's translation turned by the heading at the
    # window start, same rotation, and negated componentwise for u1 < 0
    reverse = recipe == "scaling" and u < 0
    w = se2.inverse(sg.displacement()) if reverse else sg.displacement()
    a_begin = e.path.shape_and_pose(0.0)[0]
    th_a = stance.stance_displacement(a_begin, e.alpha_start)[2]
    expect = np.r_[se2.rot(th_a) @ w[:2], w[2]]
    np.testing.assert_allclose(e.z, -expect if reverse else expect, atol=1e-10)


@pytest.mark.parametrize("stance, recipe, d, u", [(S13, "sliding", 1, 0.0),
                                                  (S24, "scaling", -1, 0.4)])
def test_emulated_windows_agree_with_integrating_the_connection(stance, recipe, d, u):
    e = audit.emulated_subgait(stance, recipe, u, d)
    a_begin = gg.flow(stance, [0.0, 0.0], -d * e.path.t_back)
    s_a, s_b = e.window
    g_a = gg.integrate_stance(stance, a_begin, d * float(s_a))[1]
    g_b = gg.integrate_stance(stance, a_begin, d * float(s_b))[1]
    z = g_b - g_a
    np.testing.assert_allclose(e.z, -z if recipe == "scaling" and u < 0 else z, atol=1e-9)


def test_ode45_tolerance_variant_differs_by_a_small_measured_amount(rows):
    gaps = [np.max(np.abs(np.subtract(r["emulated_default_tol"], r["emulated"])))
            for r in rows.values()]
    assert 1e-8 < max(gaps) < 1e-3
    z_ex = audit.emulated_sliding_displacement(S13, [-1.0, 0.0, 0.5], 1)
    gap = {tol: np.abs(audit.emulated_sliding_displacement(S13, [-1.0, 0.0, 0.5], 1, tol=tol)
                       - z_ex).max() for tol in ("ode45", (1e-6, 1e-9), (1e-10, 1e-12))}
    assert gap["ode45"] > gap[(1e-6, 1e-9)] > gap[(1e-10, 1e-12)]
    assert gap[(1e-10, 1e-12)] < 1e-8  # tightening the RK45 run converges on the exact path


def test_lateral_gaits_run_s13_with_the_reversed_flow_and_negated_slide():
    rec = control.labelled_gaits([11])[0]
    assert rec["u1"] == [-1.0, 1.0] and rec["u2"] == [0.5, 0.5]
    (r13, u13, d13), (r24, u24, d24) = audit.emulated_inputs(rec)
    assert (r13, u13, d13) == ("sliding", -0.5, 1) and (r24, u24, d24) == ("sliding", 0.5, -1)
    za, zb = audit.emulated_subgait_displacements(rec)
    # same rotation as the exact subgaits of the record (the bookkeeping keeps rotations)
    ex = gg.TwoBeatGait("trot", u1=rec["u1"], u2=rec["u2"]).subgait_displacements()
    np.testing.assert_allclose([za[2], zb[2]], ex[:, 2], atol=1e-10)
    assert audit.emulated_inputs({"u1": [0.4, 0.4], "u2": [0, 0]})[0] == ("scaling", 0.4, -1)
    assert audit.emulated_inputs({"u1": [-0.4, 1], "u2": [0, 0]})[0] == ("scaling", -0.4, -1)


def test_turning_radius_of_the_emulated_gait_fits_the_circle_through_its_cycle_ends():
    for label, r in zip(audit.TURNING_LABELS, audit.turning_radii()):
        z = audit.emulated_cycle_displacement(control.labelled_gaits([label])[0])
        pts = np.array([se2.power(z, k)[:2] for k in range(6)])
        _, rad = control.fit_circle(pts)
        assert rad == pytest.approx(abs(r), rel=1e-9)


def test_sum_bookkeeping_is_eq11_and_agrees_with_the_product_only_without_rotation():
    for rec in control.labelled_gaits(range(4, 16)):
        zs = audit.labelled_cycle_displacement(rec, "sum")
        sub = gg.TwoBeatGait("trot", u1=rec["u1"], u2=rec["u2"]).subgait_displacements()
        np.testing.assert_allclose(zs, sub[0] + sub[1], atol=1e-12)
        zp = audit.labelled_cycle_displacement(rec, "exact")
        if abs(sub[0, 2]) < 1e-12:
            np.testing.assert_allclose(zs, zp, atol=1e-10)
        else:
            assert np.abs(zs - zp).max() > 1e-3


def test_gait_sequence_chains_the_cycles_by_the_group_product():
    run = audit.gait_sequence([5, 11], "emulated")
    assert run.labels == (5, 11) and run.cycles == (3, 3)
    assert run.poses.shape == (7, 3) and run.gait.tolist() == [0, 0, 0, 0, 1, 1, 1]
    for k in range(6):
        nxt = se2.compose(run.poses[k], run.per_cycle[run.gait[k + 1]])
        np.testing.assert_allclose(nxt[:2], run.poses[k + 1, :2], atol=1e-12)
        assert np.isclose(se2.wrap(nxt[2] - run.poses[k + 1, 2]), 0.0, atol=1e-12)
    np.testing.assert_allclose(run.gait_end[0, :2], run.poses[3, :2])
    np.testing.assert_allclose(run.end[:2], run.poses[-1, :2])


# --------------------------------------------------------------------------- audit entries
def test_audit_entries_cover_every_published_id_shaped_like_the_reading(rows, published):
    assert list(rows) == list(published)
    for key, r in rows.items():
        pub = published[key]["value"]
        for k in ("emulated", "emulated_default_tol", "exact"):
            assert isinstance(r[k], list) == isinstance(pub, list)
            if isinstance(pub, list):
                assert len(r[k]) == len(pub) and all(type(v) is float for v in r[k])
        np.testing.assert_allclose(r["exact_minus_published"], np.subtract(r["exact"], pub))
        np.testing.assert_allclose(r["emulated_minus_published"],
                                   np.subtract(r["emulated"], pub))
        assert r["verdict"] and "\n" not in r["verdict"]
    json.dumps(list(rows.values()))  # plain JSON types throughout


def test_verdicts_follow_the_numbers(rows):
    assert rows["composite_end_xy"]["verdict"].startswith("bookkeeping explains it")
    assert rows["s13_slide_alpha_start"]["verdict"].startswith("nothing to explain")
    assert rows["s13_slide_ztheta"]["verdict"].startswith("the bookkeeping does not change it")
    v = audit.verdict
    # readings of 3 decimals: "matches to its last digit" means within 0.0005
    assert v(1.125, 1.1254, 1.13, 2.0).startswith("bookkeeping explains it")
    assert v(1.125, 1.1256, 1.1254, 2.0).startswith("bookkeeping and default tolerances")
    assert v(1.125, 1.13, 1.13, 1.128).startswith("not explained by the bookkeeping")
    assert v(1.125, 1.129, 1.129, 1.5).startswith("bookkeeping explains most of it")
    assert v(1.125, 1.145, 1.145, 1.5).startswith("not explained: the emulation misses")
    assert v([1.125, 2.5], [1.125, 2.58], [1.125, 2.58], [1.125, 2.58]).startswith(
        "the bookkeeping does not change it")


def test_last_digit_reads_the_reading_as_written():
    assert audit.last_digit([0.3328, 1.11, 12.287, 19.74, 5.0]) == [1e-4, 1e-2, 1e-3, 1e-2, 1.0]


def test_unknown_id_is_listed_as_not_audited(tmp_path):
    doc = {"values": [{"id": "new_reading", "what": "w", "source": "s", "value": [1.0, 2.0]}]}
    p = tmp_path / "pv.json"
    p.write_text(json.dumps(doc))
    (row,) = audit.audit_entries(p)
    assert row["emulated"] is None and row["verdict"].startswith("not audited")


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("content", [
    "not json",
    json.dumps([1, 2]),
    json.dumps({"values": []}),
    json.dumps({"values": [{"id": "a", "what": "w", "source": "s"}]}),
    json.dumps({"values": [{"id": "a", "what": "w", "source": "s", "value": [1, "x"]}]}),
    json.dumps({"values": [{"id": "a", "what": "w", "source": "s", "value": [1, 2],
                            "u2": [0]}]}),
    json.dumps({"values": [{"id": "a", "what": "w", "source": "s", "value": 1}] * 2}),
])
def test_malformed_published_file_raises_data_file_error(tmp_path, content):
    p = tmp_path / "pv.json"
    p.write_text(content)
    with pytest.raises(gg.DataFileError):
        audit.load_published(p)


def test_missing_published_file_names_the_file(tmp_path):
    with pytest.raises(gg.DataFileError, match="does not exist"):
        audit.audit_entries(tmp_path / "nope.json")


@pytest.mark.parametrize("call", [
    lambda: audit.emulated_sliding_displacement(S13, 0.0, d=0),
    lambda: audit.emulated_sliding_displacement(S13, 1.5),
    lambda: audit.emulated_scaling_displacement(S13, -1.2),
    lambda: audit.emulated_sliding_displacement(S13, 0.0, tol=(0.0, 1e-6)),
    lambda: audit.emulated_sliding_displacement(S13, 0.0, tol=(1e-3,)),
    lambda: audit.full_stance(S13).shape_and_pose(2.0),
    lambda: audit.emulated_inputs({"u1": [0.5, 1.0], "u2": [0.5, 0.0]}),
])
def test_bad_inputs_raise_input_range_error(call):
    with pytest.raises(gg.InputRangeError):
        call()


@pytest.mark.parametrize("call", [
    lambda: audit.emulated_sliding_displacement(S13, 0.0, tol="rk4"),
    lambda: audit.emulated_subgait(S13, "slide", 0.0),
    lambda: audit.labelled_cycle_displacement(control.labelled_gaits([4])[0], "product"),
    lambda: audit.emulated_cycle_displacement({"gait": "gallop", "u1": [1, 1], "u2": [0, 0]}),
])
def test_unknown_names_raise_unknown_name_error(call):
    with pytest.raises(gg.UnknownNameError):
        call()


def test_bad_shapes_raise_shape_input_error():
    with pytest.raises(gg.ShapeInputError):
        audit.emulated_sliding_displacement(S13, np.nan)
    with pytest.raises(gg.ShapeInputError):
        audit.full_stance(S13, alpha_star=[0.0, 0.0, 0.0])
