"""Tests of geogait.scenarios: the named scenarios and the pure drawing helpers."""

from __future__ import annotations

import json

import numpy as np
import pytest

import geogait as gg
from geogait import scenarios as scn


@pytest.fixture(scope="module")
def smoke():
    return {name: scn.get(name, smoke=True) for name in scn.SCENARIOS}


def test_unknown_scenario_name_raises_and_lists_valid_names():
    with pytest.raises(gg.UnknownLegError) as e:
        scn.get("galop")
    for name in scn.SCENARIOS:
        assert name in str(e.value)


def test_every_scenario_has_a_title_and_figure():
    assert set(scn.TITLES) == set(scn.SCENARIOS)
    for name, (title, fig) in scn.TITLES.items():
        assert title and fig.startswith("Fig. ")


def test_scenario_params_are_json_and_sample_counts_match(smoke):
    for name, sc in smoke.items():
        assert sc.name == name
        assert json.loads(json.dumps(sc.params)) == sc.params
        total_cycles = sum(c for _, c in sc.gaits)
        n = sc.params["n_per_cycle"]
        assert len(sc.trajectory) == n * total_cycles + 1 == sc.params["samples"]


def test_smoke_uses_fewer_samples_per_cycle_than_full():
    full = scn.forward_trot()
    small = scn.forward_trot(smoke=True)
    assert len(small.trajectory) < len(full.trajectory)
    assert np.allclose(small.trajectory.pose[-1], full.trajectory.pose[-1], atol=1e-12)


def test_fourbar_reference_is_on_the_diagonal_theta_zero_contour(smoke):
    sc = smoke["fourbar_gait"]
    a = np.array(sc.params["alpha_star"])
    s12 = sc.stances[0]
    assert abs(a[0] - a[1]) < 1e-12
    assert abs(s12.panel(a)[2]) < 1e-12
    # the stance stays inside the window and the body has no net turn per cycle
    n = sc.params["n_per_cycle"]
    assert np.all(np.abs(sc.trajectory.alpha) <= np.pi / 2 + 1e-12)
    assert np.all(np.abs(sc.trajectory.pose[::n, 2]) < 1e-9)


def test_forward_trot_final_pose_is_the_fifth_power_of_the_cycle(smoke):
    sc = smoke["forward_trot"]
    z = gg.TwoBeatGait("trot", u1=(1, 1)).net_displacement()
    assert np.allclose(sc.trajectory.pose[-1], gg.se2.power(z, 5), atol=1e-12)
    assert np.allclose(scn.net_displacement(sc), gg.se2.power(z, 5), atol=1e-12)


def test_speed_control_speeds_up_without_turning(smoke):
    sc = smoke["speed_control"]
    tr = sc.trajectory
    assert np.all(np.abs(tr.pose[:: sc.params["n_per_cycle"], 2]) < 1e-9)  # at every cycle start
    per_cycle = []
    for seg in range(3):
        y = tr.pose[tr.segment == seg, 1]
        per_cycle.append((y[-1] - y[0]) / 5)
    assert per_cycle[0] < per_cycle[1] < per_cycle[2]


def test_direction_control_loops_close_and_gains_lie_on_circles(smoke):
    sc = smoke["direction_control"]
    tr = sc.trajectory
    assert len(sc.gaits) == 24
    for k, (g, _) in enumerate(sc.gaits):
        a = (0.1, 0.4, 0.7)[k // 8]
        assert np.hypot(*g.u1) == pytest.approx(a, abs=1e-12)
    # no net turn per cycle, and the body is back at the start after each gain's eight gaits
    n = sc.params["n_per_cycle"]
    assert np.all(np.abs(tr.pose[::n, 2]) < 1e-9)
    for end in (8, 16, 24):
        assert np.allclose(tr.pose[end * n, :2], 0.0, atol=1e-9)


def test_steering_composite_matches_the_control_module(smoke):
    sc = smoke["steering_composite"]
    tr, recs = gg.control.steering_composite(n_per_cycle=sc.params["n_per_cycle"])
    assert np.array_equal(sc.trajectory.pose, tr.pose)
    assert sc.params["labels"] == list(range(4, 16))
    assert np.allclose(sc.trajectory.pose[-1], scn.net_displacement(sc), atol=1e-9)


def test_custom_gait_name_and_input_errors():
    sc = scn.custom("trot", (-1, 1), (0, 0), 2, smoke=True)
    z = gg.TwoBeatGait("trot", u1=(-1, 1)).net_displacement()
    assert np.allclose(sc.trajectory.pose[-1], gg.se2.power(z, 2), atol=1e-12)
    assert sc.name == "trot_u1_m1_1_u2_0_0_x2"
    with pytest.raises(gg.InputRangeError):
        scn.custom("trot", (1.5, 1), (0, 0), 1, smoke=True)
    with pytest.raises(gg.UnknownLegError):
        scn.custom("canter", (1, 1), (0, 0), 1, smoke=True)
    with pytest.raises(gg.InputRangeError):
        scn.custom("trot", (1, 1), (0, 0), 0, smoke=True)


@pytest.mark.parametrize("pair", [(1, 3), (2, 4)])
def test_shape_space_contours_lie_on_their_level_sets_inside_the_window(pair):
    s = gg.rigid_quadruped().stance(*pair)
    sp = scn.shape_space(s, n_levels=6, n_points=200)
    assert len(sp.contours) >= 6
    lim = s.limits()
    for c, level in zip(sp.contours, sp.contour_levels):
        assert np.allclose(s.F(c), level, atol=1e-9)
        assert np.all((c >= lim[:, 0] - 1e-12) & (c <= lim[:, 1] + 1e-12))
    # the singular maximum of F inside the window (pi/4, pi/4) for S13, its mirror for S24
    sign = 1 if pair == (1, 3) else -1
    assert np.allclose(sp.singular, [[sign * np.pi / 4, sign * np.pi / 4]], atol=1e-9)


def test_shape_space_of_the_four_bar_marks_the_origin_singular():
    sp = scn.shape_space(gg.four_bar().stance(1, 2), n_levels=4, n_points=200)
    assert np.allclose(sp.singular, [[0.0, 0.0]], atol=1e-9)
    assert np.all(sp.contour_levels < 16.0)


def test_world_footholds_stay_fixed_while_pinned(smoke):
    for sc in smoke.values():
        tr = sc.trajectory
        w = scn.world_geometry(tr)
        for step, leg, pos in zip(w.foothold_step, w.foothold_leg, w.foothold):
            k = leg - 1
            end = step
            while end + 1 < len(tr) and tr.contact[end + 1, k]:
                end += 1
            assert np.allclose(tr.feet[step : end + 1, k], pos, atol=1e-9)


def test_world_body_outline_is_centred_on_the_body_pose(smoke):
    tr = smoke["forward_trot"].trajectory
    w = scn.world_geometry(tr)
    assert np.allclose(w.body[:, :-1].mean(1), tr.pose[:, :2], atol=1e-12)
    assert np.allclose(
        np.linalg.norm(w.hips - tr.pose[:, None, :2], axis=-1), np.sqrt(2), atol=1e-12
    )
    b = w.bounds(margin=0.0)
    assert np.all(b[:, 0] <= w.feet.reshape(-1, 2).min(0)) and np.all(
        b[:, 1] >= w.feet.reshape(-1, 2).max(0)
    )


def test_stance_paths_run_from_alpha_0_to_alpha_pi_on_one_level(smoke):
    sc = smoke["speed_control"]
    for k, stance in enumerate(sc.stances):
        paths = scn.stance_paths(sc.trajectory, stance)
        assert len(paths) == 3
        for p, (gait, _) in zip(paths, sc.gaits):
            sg = gait.subgaits[k]
            assert np.allclose(p[0], sg.alpha_0, atol=1e-9)
            assert np.allclose(p[-1], sg.alpha_pi, atol=1e-9)
            assert np.ptp(stance.F(p)) < 1e-9


def test_growing_sets_grow_by_start_step_and_respect_the_cap():
    pts = np.arange(40.0).reshape(20, 2)
    flat, lengths = scn.growing(pts, np.arange(20), 20)
    assert lengths.tolist() == list(range(1, 21))
    assert np.array_equal(flat[-20:], pts)
    flat, lengths = scn.growing(pts, np.arange(20), 20, max_points=5)
    assert lengths.max() <= 6
    assert np.array_equal(flat[-1], pts[-1])  # the newest point is always kept


def test_gait_time_is_one_second_per_cycle():
    tau = np.array([0.0, np.pi, 2 * np.pi, 7 * np.pi])
    assert np.allclose(scn.gait_seconds(tau), [0.0, 0.5, 1.0, 3.5])
    assert np.allclose(scn.gait_phase(tau), [0.0, np.pi, 0.0, np.pi])
