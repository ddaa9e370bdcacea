"""Tests of geogait.output.scenarios: the catalogue and the named scenarios."""

from __future__ import annotations

import json

import numpy as np
import pytest

import geogait as gg
from geogait.output import scenarios as scn


@pytest.fixture(scope="module")
def smoke():
    return {name: scn.get(name, smoke=True) for name in scn.SCENARIOS}


def test_unknown_scenario_name_raises_and_lists_valid_names():
    with pytest.raises(gg.UnknownNameError) as e:
        scn.get("galop")
    for name in scn.SCENARIOS:
        assert name in str(e.value)


def test_every_scenario_takes_title_figure_and_text_from_its_catalogue_entry(smoke):
    for name, spec in scn.SCENARIOS.items():
        sc = smoke[name]
        assert spec.title and (spec.figure.startswith("Fig. ") or (
            spec.figure == "" and "no counterpart in the paper" in sc.description))
        assert (sc.title, sc.figure) == (spec.title, spec.figure)
        # every template field was filled, and source line breaks were joined
        assert "{" not in sc.description.replace("{0.1, 0.4, 0.7}", "")
        for paragraph in sc.description.split("\n\n"):
            assert paragraph.startswith("|") or "\n" not in paragraph


def test_descriptions_state_the_computed_displacement(smoke):
    z = gg.TwoBeatGait("trot", u1=(1, 1)).net_displacement()
    assert f"{z[1]:.6f}" in smoke["forward_trot"].description
    sc = scn.custom("trot", (-1, 0.5), (0.25, -0.5), 2, smoke=True)
    z = gg.TwoBeatGait("trot", u1=(-1, 0.5), u2=(0.25, -0.5)).net_displacement()
    assert f"z = ({z[0]:.6f}, {z[1]:.6f}, {z[2]:.6f})" in sc.description
    assert sc.title == "Custom trot S13<->S24: u1 = (-1, 0.5), u2 = (0.25, -0.5)"
    assert "| 1 | trot | (-1, 0.5) | (0.25, -0.5) | 2 |" in sc.description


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
    # the product of the subgait's per-cycle displacement over the three cycles
    z = sc.gaits[0][0].displacement(method="ode")
    assert np.allclose(sc.displacement(), gg.se2.power(z, 3), atol=1e-9)
    assert np.allclose(sc.trajectory.pose[-1], sc.displacement(), atol=1e-9)


def test_forward_trot_final_pose_is_the_fifth_power_of_the_cycle(smoke):
    sc = smoke["forward_trot"]
    z = gg.TwoBeatGait("trot", u1=(1, 1)).net_displacement()
    assert np.allclose(sc.trajectory.pose[-1], gg.se2.power(z, 5), atol=1e-12)
    assert np.allclose(sc.displacement(), gg.se2.power(z, 5), atol=1e-12)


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
    tr, recs = gg.gaits.control.labelled_run(n_per_cycle=sc.params["n_per_cycle"])
    assert np.array_equal(sc.trajectory.pose, tr.pose)
    assert sc.params["labels"] == list(range(4, 16))
    assert np.allclose(sc.trajectory.pose[-1], sc.displacement(), atol=1e-9)


def test_custom_gait_name_and_input_errors():
    sc = scn.custom("trot", (-1, 1), (0, 0), 2, smoke=True)
    z = gg.TwoBeatGait("trot", u1=(-1, 1)).net_displacement()
    assert np.allclose(sc.trajectory.pose[-1], gg.se2.power(z, 2), atol=1e-12)
    assert sc.name == "trot_u1_m1_1_u2_0_0_x2"
    with pytest.raises(gg.InputRangeError):
        scn.custom("trot", (1.5, 1), (0, 0), 1, smoke=True)
    with pytest.raises(gg.UnknownNameError):
        scn.custom("canter", (1, 1), (0, 0), 1, smoke=True)
    with pytest.raises(gg.InputRangeError):
        scn.custom("trot", (1, 1), (0, 0), 0, smoke=True)


def test_figure8_closed_loop_is_the_follow_run_and_ends_where_the_robot_does(smoke):
    sc = smoke["figure8_closed_loop"]
    res = sc.following
    assert res.closed_loop and res.path.name == "figure8" and len(sc.gaits) == res.path.cycles
    n = sc.params["n_per_cycle"]
    # the trajectory passes through every executed cycle end, and each cycle runs its gait
    assert np.allclose(sc.trajectory.pose[::n], res.poses, atol=1e-12)
    for k in (0, 17, len(res.u) - 1):
        g, _ = sc.gaits[k]
        assert np.allclose([*g.u1, *g.u2], res.u[k], atol=0)
        assert np.allclose(sc.trajectory.alpha[k * n:(k + 1) * n],
                           g.trajectory(1, n).alpha[:-1], atol=1e-12)
    # cycle k's executed displacement is the exact one of its gait, slipped
    z = np.array([g.net_displacement() for g, _ in sc.gaits])
    f, e = res.slip_scale[:, None], res.slip_heading
    slipped = np.c_[f * z[:, :2], f[:, 0] * z[:, 2] + e]
    assert np.allclose(gg.se2.relative(res.poses[:-1], res.poses[1:]), slipped, atol=1e-12)
    assert np.allclose(sc.displacement(), gg.se2.relative(res.poses[0], res.poses[-1]),
                       atol=1e-12)
    assert sc.params["summary"]["cross_track"]["max"] < 0.1  # closed loop stays on the path


def test_following_names_spell_out_non_default_settings():
    assert scn.following_name() == "figure8_closed_loop"
    assert scn.following_name("circle", False, 30, "bound", 2, False, "exact") == (
        "circle_open_loop_x30_bound_seed2_noslip_exact")
    sc = scn.path_following(smoke=True, path="lane_change", cycles=12, closed_loop=False)
    assert sc.name == "lane_change_open_loop_x12" and sc.title == (
        "Path following: lane_change, open loop, 12 cycles")
