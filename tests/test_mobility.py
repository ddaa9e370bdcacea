"""Tests of geogait.mobility.metrics (metrics of one body and one gait); the walk is in test_walk.py.

Expected values come from the library's own evaluators (TwoBeatGait, the fields and the
anisotropy of geogait.gaits.control that the book's chapters 06-07 show), from the ODE baseline,
from the trots of chapters 04 and 06 (1.734284, 0.488595), chapter 06 (ratios 443, 29, 10.4),
and from symmetries of the body; never from the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import geogait as gg
from geogait.mobility import evaluator
from geogait.mobility import metrics as mb
from geogait.mobility.body import Body
from geogait.mobility.evaluator import GaitEvaluator

BODIES = [Body(1.0, 1.5, 0.0), Body(0.7, 0.6, 0.3), Body(1.8, 2.0, -0.4),
          Body(0.5, 0.5, 0.5)]


@pytest.fixture(scope="module")
def trot():
    return mb.metrics(gait="trot")


@pytest.fixture(scope="module")
def bound():
    return mb.metrics(gait="bound")


# ---------------------------------------------------------------- Body


def test_default_body_is_the_fiducial_rigid_quadruped():
    q, r = Body().system(), gg.rigid_quadruped()
    for k in range(1, 5):
        assert np.allclose(q.leg(k).hip, r.leg(k).hip, atol=1e-15)
        assert q.leg(k).length == r.leg(k).length
        assert q.leg(k).limits == r.leg(k).limits


def test_body_geometry_follows_its_parameters():
    q = Body(aspect=0.5, hind_ratio=1.5, hip_angle=0.2, half_length=2.0).system()
    assert [q.leg(k).length for k in range(1, 5)] == [1.0, 1.0, 1.5, 1.5]
    hips = np.array([q.leg(k).hip for k in range(1, 5)])
    assert np.allclose(np.abs(hips[:, :2]), [1.0, 2.0])          # h_x = aspect * h_y
    # left-right mirror: hip 2 is hip 1 reflected in the y axis (angle pi - phi)
    assert np.isclose(hips[1, 2], np.pi - hips[0, 2]) and np.isclose(hips[0, 2], 0.2)
    # fore-aft: rear-left is front-right turned by pi about the body centre
    assert np.allclose(hips[2], [-hips[0, 0], -hips[0, 1], hips[0, 2] + np.pi])


@pytest.mark.parametrize("kw", [dict(aspect=0.0), dict(aspect=-1.0), dict(hind_ratio=25.0),
                                dict(hind_ratio=float("nan")), dict(hip_angle=math.pi / 2),
                                dict(half_length=0.0), dict(swing=4.0), dict(aspect="wide")])
def test_body_out_of_range_raises_named_error(kw):
    with pytest.raises(gg.InputRangeError, match=next(iter(kw))):
        Body(**kw)


# ---------------------------------------------------------------- fiducial trot


def test_fiducial_trot_speeds_match_the_library_gaits(trot):
    fwd = gg.TwoBeatGait("trot", u1=(1, 1)).net_displacement()
    right = gg.TwoBeatGait("trot", u1=(-1, 1)).net_displacement()
    assert round(trot.forward, 6) == 1.734284 and round(trot.right, 6) == 0.488595
    assert trot.forward == pytest.approx(fwd[1], abs=1e-10)
    assert trot.right == pytest.approx(right[0], abs=1e-10)
    assert trot.forward_u1 == (1.0, 1.0) and trot.right_u1 == (-1.0, 1.0)
    # fore-aft and left-right symmetry of the fiducial body
    assert trot.backward == pytest.approx(trot.forward, abs=1e-10)
    assert trot.left == pytest.approx(trot.right, abs=1e-10)
    assert trot.backward_u1 == (-1.0, -1.0) and trot.left_u1 == (1.0, -1.0)


def test_fiducial_trot_speeds_bound_a_dense_library_field(trot):
    f = gg.gaits.control.scaling_field("trot", grid=201)
    assert f.z[..., 1].max() <= trot.forward + 1e-12
    assert -f.z[..., 1].min() <= trot.backward + 1e-12
    assert f.z[..., 0].max() <= trot.right + 1e-12
    assert trot.forward - f.z[..., 1].max() < 1e-9      # the optimum is a grid corner


def test_fiducial_anisotropy_is_chapter_06s(trot):
    assert trot.radii == (0.1, 0.4, 0.7)
    for a, r, y, x in zip(trot.radii, trot.anisotropy, trot.max_abs_y, trot.max_abs_x):
        ref = gg.gaits.control.anisotropy("trot", a=a, n=360)
        assert r == pytest.approx(ref["ratio"], rel=1e-8)
        assert y == pytest.approx(ref["max_abs_y"], rel=1e-9)
        assert x == pytest.approx(ref["max_abs_x"], rel=1e-8)
    assert [round(trot.anisotropy[0]), round(trot.anisotropy[1]),
            round(trot.anisotropy[2], 1)] == [443, 29, 10.4]


def test_fiducial_steering_matches_the_sliding_field_and_the_ode(trot):
    f = gg.gaits.control.sliding_field("trot", u1=(1, 1), grid=201)
    assert trot.steer_left == pytest.approx(f.z[..., 2].max(), abs=1e-10)
    assert trot.steer_right == pytest.approx(-f.z[..., 2].min(), abs=1e-10)
    assert trot.steering_authority == max(trot.steer_left, trot.steer_right)
    # chapter 07: the turn varies along u2_13 = -u2_24, strongest at the ends
    assert {trot.steer_left_u2, trot.steer_right_u2} == {(1.0, -1.0), (-1.0, 1.0)}
    z = gg.TwoBeatGait("trot", u2=trot.steer_left_u2).net_displacement(method="ode")
    assert z[2] == pytest.approx(trot.steer_left, abs=1e-8)


def test_fiducial_turning_radius_is_the_tightest_on_the_sliding_square(trot):
    f = gg.gaits.control.sliding_field("trot", u1=(1, 1), grid=101)
    r = np.abs(gg.turning_radius(f.z))
    assert abs(trot.turning_radius) <= r.min() + 1e-12
    z = gg.TwoBeatGait("trot", u2=trot.turning_radius_u2).net_displacement()
    assert trot.turning_radius == pytest.approx(gg.turning_radius(z), rel=1e-10)


def test_fiducial_trot_is_a_pure_translation_at_equal_flow_times(trot):
    assert trot.limb_ratio == (1.0, 1.0)
    assert trot.pure_tpi == pytest.approx((0.8, 0.8), abs=1e-10)
    assert trot.pure_ratio == pytest.approx((1.0, 1.0), abs=1e-10)
    assert np.abs(trot.theta_equal).max() < 1e-12
    assert np.abs(trot.z_forward[0::2]).max() < 1e-12


# ---------------------------------------------------------------- fiducial bound


def test_grid_zoom_forward_is_the_smooth_searchs_pure_forward(trot):
    # two searches of the fastest forward trot: grid and zoom on the exact walk here, SLSQP on
    # the gait model's splines in design (its pure extreme keeps sideways and turn at 0)
    from geogait.design import planning

    ext = planning.reachable_extent("trot", samples=planning.reachable_set(n=5))
    assert abs(ext["forward"]["pure"]["value"] - trot.forward) < 1e-9


def test_fiducial_bound_speeds_match_the_library(bound):
    fwd = gg.TwoBeatGait("bound", u1=(1, 1)).net_displacement()
    assert bound.forward == pytest.approx(fwd[1], abs=1e-10)
    assert bound.alpha_star == ((-0.5, -0.5), (0.5, 0.5))     # REFERENCE_NEAR's shapes
    f = gg.gaits.control.scaling_field("bound", grid=101)
    assert f.z[..., 0].max() <= bound.right + 1e-12


def test_interior_optimum_is_a_local_maximum_to_the_stated_accuracy(bound):
    # the bound's sideways optimum lies inside the scaling square: the zoom must find it
    u = np.array(bound.right_u1)
    assert np.all(np.abs(u) < 0.9)
    ang = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    for d in (1e-3, 1e-5):
        p = u + d * np.stack([np.cos(ang), np.sin(ang)], -1)
        x = gg.cycle_displacement("bound", p[:, 0], p[:, 1])[:, 0]
        assert x.max() <= bound.right + 1e-12
    x0 = gg.cycle_displacement("bound", *u)[0]
    assert x0 == pytest.approx(bound.right, abs=1e-11)


# ---------------------------------------------------------------- other bodies


# A left-right symmetric body whose backward trot has two mirror-image optima of equal value
# (u1 = (0.156, -0.455) and (-0.455, 0.156)): the tie rule must pick the same one whichever
# level curves the search runs on (their values differ by about 1e-11).
MIRROR_TIE = Body(aspect=2.0, hind_ratio=1.0, hip_angle=np.pi / 6)


@pytest.mark.parametrize("body, gait", [(BODIES[0], "trot"), (BODIES[1], "bound"),
                                        (BODIES[2], "trot"), (MIRROR_TIE, "trot")])
def test_fast_method_agrees_with_the_library_level_curves(body, gait):
    mf = mb.metrics(body, gait).as_dict()
    ml = mb.metrics(body, gait, method="library").as_dict()
    assert mf["fallbacks"] == 0
    for k, v in mf.items():
        if k in ("gait", "method", "fallbacks"):
            continue
        a, b = np.array(v, float), np.array(ml[k], float)
        assert np.array_equal(np.isnan(a), np.isnan(b)), k
        fin = np.isfinite(a)
        assert np.array_equal(a[~fin], b[~fin]), k
        tol = 1e-8 * np.maximum(1.0, np.abs(b[fin])) if k == "anisotropy" else 1e-8
        assert np.all(np.abs(a[fin] - b[fin]) <= tol), (k, a, b)


def test_fast_subgait_matches_the_ode_on_a_longer_hind_leg_body():
    ev = GaitEvaluator(Body(1.0, 1.5, 0.2).system(), "trot")
    st, a_star = ev.stances[0], ev.alpha_star[0]
    z = ev.subgait(0, 0.7, -0.5)[0]
    s0, spi = gg.gaits.subgaits.stance_arc(0.7, -0.5)
    a0 = gg.flow(st, a_star, s0)
    assert np.abs(z - gg.integrate_stance(st, a0, spi - s0)[1]).max() < 1e-9


# ---------------------------------------------------------------- symmetries and the claim


@pytest.mark.parametrize("body", BODIES)
def test_left_right_symmetric_body_trots_forward_without_turning(body):
    m = mb.metrics(body, "trot")
    # S24 is the mirror image of S13: opposite subgait rotations, no net rotation per cycle
    assert m.theta_equal[0] == pytest.approx(-m.theta_equal[1], abs=1e-12)
    assert abs(m.z_forward[2]) < 1e-12
    assert m.pure_ratio[0] == pytest.approx(m.pure_ratio[1], abs=1e-9)
    # with the pure-translation flow times the forward trot neither turns nor drifts
    assert abs(m.z_forward_pure[0]) < 1e-10 and abs(m.z_forward_pure[2]) < 1e-10


def test_unequal_legs_drift_sideways_at_equal_flow_times():
    m = mb.metrics(Body(hind_ratio=1.5), "trot")
    # each subgait turns, the group product leaves a sideways drift per cycle
    assert abs(m.theta_equal[0]) > 1e-2 and abs(m.z_forward[0]) > 1e-2


@pytest.mark.parametrize("body", [Body(0.7, 1.0, 0.3), Body(1.6, 1.0, -0.2)])
@pytest.mark.parametrize("gait", ["trot", "bound"])
def test_equal_legs_need_equal_flow_times(body, gait):
    m = mb.metrics(body, gait)
    assert m.pure_ratio == pytest.approx((1.0, 1.0), abs=1e-9)


def test_pure_flow_times_cancel_the_subgait_rotation_by_the_ode():
    m = mb.metrics(Body(hind_ratio=1.5), "trot")
    st = Body(hind_ratio=1.5).system().stance(1, 3)
    sg = gg.Subgait(st, m.alpha_star[0], u1=1.0, tpi=m.pure_tpi[0])
    assert abs(sg.displacement(method="ode")[2]) < 1e-9
    assert abs(gg.Subgait(st, m.alpha_star[0], u1=1.0).displacement()[2]) > 1e-2


@pytest.mark.parametrize("hind", [0.6, 1.5, 2.0])
def test_needed_ratio_is_not_the_limb_ratio_and_tends_to_one_at_short_strides(hind):
    m = mb.metrics(Body(hind_ratio=hind), "trot")
    need, half = m.pure_ratio[0], m.pure_ratio_half[0]
    assert m.limb_ratio[0] == hind
    assert (need - 1) * (hind - 1) > 0                     # the claim's direction holds
    assert abs(need - hind) > 0.2                          # its size does not
    assert abs(half - 1) < abs(need - 1)                   # shorter strides need less
    # the claim's flow times over-correct: the rotation flips sign and grows
    assert m.theta_claim[0] * m.theta_equal[0] < 0
    assert abs(m.theta_claim[0]) > abs(m.theta_equal[0])


# ---------------------------------------------------------------- bad input and failures


@pytest.mark.parametrize("kw, err", [
    (dict(gait="gallop"), gg.UnknownNameError),
    (dict(grid=2), gg.InputRangeError),
    (dict(grid=5.0), gg.InputRangeError),
    (dict(n_delta=4), gg.InputRangeError),
    (dict(radii=(0.0, 0.5)), gg.InputRangeError),
    (dict(radii=(1.5,)), gg.InputRangeError),
    (dict(u1_steer=(1.0, 2.0)), gg.InputRangeError),
    (dict(t0=-0.8), gg.InputRangeError),
    (dict(sigma=0.0), gg.InputRangeError),
    (dict(method="exact"), gg.InputRangeError),
    (dict(system="rigid"), gg.InputRangeError),
])
def test_bad_arguments_raise_named_errors(kw, err):
    with pytest.raises(err):
        mb.metrics(**kw)


def test_body_without_a_reference_shape_raises_the_finders_error():
    with pytest.raises(gg.LevelSetError, match="theta-panel vanishes only outside"):
        mb.metrics(Body(0.5, 2.0, math.pi / 6), "bound")


def test_input_box_is_where_the_stance_paths_fit_the_window():
    ev = GaitEvaluator(Body(0.5, 0.5, 0.5).system(), "bound")
    (lo, hi), full = ev.scaling_box()
    assert -1 < lo < hi < 1 and full == (-1.0, 1.0)       # S12's window limits its scaling
    assert ev.sliding_box((1.0, 1.0)) is None              # the full stride does not fit
    assert ev.subgait(0, np.array([lo, hi]), 0.0)[1].all()
    assert not ev.subgait(0, np.array([lo - 1e-6, hi + 1e-6]), 0.0)[1].any()
    # the window itself: the stance path leaves the swing limits right beyond it
    st, c = ev.stances[0], ev.curves[0]
    w = ev.windows[0][0]
    assert st.in_window(c(np.array([w + 1e-9]))).all()
    assert not st.in_window(c(np.array([w - 1e-6]))).any()
    m = mb.metrics(Body(0.5, 0.5, 0.5), "bound")
    assert math.isnan(m.steering_authority) and math.isnan(m.turning_radius)
    assert math.isfinite(m.forward) and m.forward_u1[0] <= hi + 1e-12


@pytest.mark.parametrize("t0, tpi", [(0.8, 0.8), (0.8, 0.5), (0.5, 1.1)])
def test_input_boxes_end_exactly_where_a_stance_path_leaves_the_window(t0, tpi):
    # swing limits of +-0.5 rad: the windows bind at both ends
    ev = GaitEvaluator(Body(hind_ratio=1.3, swing=0.5).system(), "trot", t0=t0, tpi=tpi)
    assert all(-0.7 < lo and hi < 0.7 for lo, hi in ev.windows)
    for k in range(2):
        for fixed in (-0.6, 0.0, 0.4):
            for box, args in ((evaluator.feasible_box(ev.windows[k], t0, tpi, ev.sigma, u2=fixed),
                               lambda u: (u, fixed)),
                              (evaluator.feasible_box(ev.windows[k], t0, tpi, ev.sigma, u1=fixed),
                               lambda u: (fixed, u))):
                u = np.linspace(-1, 1, 2001)
                ok = ev.subgait(k, *args(u))[1]
                if box is None:
                    assert not ok.any()
                    continue
                lo, hi = box
                assert np.array_equal(ok, (u >= lo - 1e-12) & (u <= hi + 1e-12))


def test_strict_dict_is_strict_json():
    import json

    m = mb.metrics(Body(0.5, 0.5, 0.5), "bound", grid=9, n_delta=16)   # NaN steering
    d = m.as_dict(strict=True)
    assert d["steering_authority"] is None and d["gait"] == "bound"
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    with pytest.raises(ValueError):
        json.dumps(m.as_dict(), allow_nan=False)


def test_the_pace_never_moves_sideways_so_its_anisotropy_is_infinite():
    # the pace's stance pairs are mirror images across the body's long axis: every cycle's
    # sideways motion cancels to rounding (about 1e-15), so no finite ratio means anything
    m = mb.metrics(gait="pace")
    assert max(m.right, m.left) <= gg.tolerances.TRANSLATION_ZERO
    assert m.forward > 1.0
    assert m.anisotropy == (np.inf,) * len(mb.RADII)
    # nor does it ever turn: no finite turning radius anywhere on its sliding square
    assert m.steering_authority <= gg.tolerances.ROTATION_ZERO
    assert m.turning_radius == np.inf
    # and a subgait that never turns needs no particular flow-time ratio to stop turning
    assert np.all(np.isnan(m.pure_tpi)) and np.all(np.isnan(m.pure_ratio))
    assert np.all(np.isfinite(mb.metrics(gait="trot").anisotropy))
