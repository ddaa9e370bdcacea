"""Tests of geogait.design.planning: inverse design, the reachable set, reference paths, path following.

Forward is always the library's fast evaluator (``cycle_displacement``).  The effort rule is
checked against the forward input itself (it lies on the family), against the family traced
independently by scipy's root finder, and by first-order optimality; the nearest reachable
point against many sampled displacements.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import least_squares

import geogait as gg
import geogait.design as pl
from geogait.mechanics import se2


@pytest.fixture
def rng():
    """A fresh seeded generator per test: its draws do not depend on which tests ran first
    (a module-wide one made the draws, and a local-minimum case, depend on xdist's split)."""
    return np.random.default_rng(1313)


def exact(u, gait="trot"):
    u = np.asarray(u, float)
    return gg.cycle_displacement(gait, u[..., 0], u[..., 1], u[..., 2], u[..., 3])


def wrapped(d):
    d = np.array(d, float)
    d[..., 2] = se2.wrap(d[..., 2])
    return d


# ---------------------------------------------------------------------------- inverse design
def test_inverse_of_forward_is_exact_and_no_more_effort(rng):
    for u in rng.uniform(-1, 1, size=(25, 4)):
        z = exact(u)
        d = pl.design_gait(z)
        assert np.all(np.abs(d.u) <= 1.0)
        assert np.abs(wrapped(exact(d.u) - z)).max() < 1e-10
        assert d.residual < 1e-10 and not d.clipped and d.distance == 0.0
        # the forward input is itself on the family, so the rule cannot need more effort
        assert d.effort <= u @ u + 1e-12


def _trace_family(z, u0, step=0.04):
    """The connected piece of {u in [-1, 1]^4 : z(u) = z} through u0, traced independently:
    continuation in the input the family moves fastest in, solving for the other three with
    scipy's least_squares (finite-difference Jacobian) from the previous point."""
    mdl = pl.default_model()
    h = 1e-6
    J = np.stack([wrapped(exact(u0 + h * e) - exact(u0 - h * e)) / (2 * h) for e in np.eye(4)], -1)
    i = int(np.argmax(np.abs(np.linalg.svd(J)[2][-1])))
    free = [k for k in range(4) if k != i]
    pts = [np.array(u0, float)]
    for direction in (1.0, -1.0):
        prev = np.array(u0, float)
        while abs(prev[i] + direction * step) <= 1.0:
            v = prev[i] + direction * step

            def res(x, v=v):
                u = np.empty(4)
                u[i], u[free] = v, x
                return wrapped(mdl.jacobian1(u)[0] - z)

            sol = least_squares(res, prev[free], bounds=(-1, 1), xtol=1e-15, ftol=1e-15,
                                gtol=1e-15)
            if np.abs(sol.fun).max() > 1e-10 or np.abs(sol.x - prev[free]).max() > 0.2:
                break
            prev = np.empty(4)
            prev[i], prev[free] = v, sol.x
            pts.append(prev)
    return np.array(pts)


def test_inverse_effort_is_least_on_the_independently_traced_family(rng):
    for u in rng.uniform(-0.9, 0.9, size=(3, 4)):
        z = exact(u)
        d = pl.design_gait(z)
        fam = _trace_family(z, u)
        assert len(fam) > 5
        assert np.abs(wrapped(exact(fam) - z)).max() < 1e-9  # they are solutions
        assert d.effort <= (fam ** 2).sum(1).min() + 1e-9


def test_inverse_solution_is_first_order_optimal(rng):
    """Interior least-effort point: the effort gradient u is orthogonal to the family's tangent
    (the null space of dz/du, here from finite differences of the fast evaluator)."""
    checked = 0
    for u in rng.uniform(-0.8, 0.8, size=(10, 4)):
        d = pl.design_gait(exact(u))
        if np.abs(d.u).max() > 1 - 1e-6:
            continue  # on the box, the optimality condition has a multiplier
        h = 1e-6
        J = np.stack([wrapped(exact(d.u + h * e) - exact(d.u - h * e)) / (2 * h)
                      for e in np.eye(4)], -1)
        n = np.linalg.svd(J)[2][-1]
        assert abs(n @ d.u) < 1e-6
        checked += 1
    assert checked >= 5


def test_inverse_result_fields_and_json(rng):
    d = pl.design_gait(exact([0.2, 0.7, -0.3, 0.1]))
    out = d.to_dict()
    assert out["u1"] == list(d.u1) and out["u2"] == list(d.u2) and len(out["z"]) == 3
    assert out["residual"] < 1e-10
    assert d.u1 == (d.u[0], d.u[1]) and d.u2 == (d.u[2], d.u[3])


def test_inverse_is_deterministic(rng):
    z = exact(rng.uniform(-1, 1, 4))
    a, b = pl.design_gait(z), pl.design_gait(z)
    assert np.array_equal(a.u, b.u) and np.array_equal(a.z, b.z)


@pytest.mark.parametrize("gait", ["bound", "pace"])
def test_inverse_of_forward_for_bound_and_pace(gait, rng):
    for u in rng.uniform(-1, 1, size=(6 if gait == "bound" else 3, 4)):
        z = exact(u, gait)
        d = pl.design_gait(z, gait)
        assert np.abs(wrapped(exact(d.u, gait) - z)).max() < 1e-10
        assert d.effort <= u @ u + 1e-9


def test_pace_cannot_turn(rng):
    """Pace subgaits never rotate (a parallelogram linkage), so any turn is unreachable and
    its nearest reachable point is the same translation without the turn."""
    z = exact(rng.uniform(-1, 1, 4), "pace")
    with pytest.raises(gg.UnreachableError) as e:
        pl.design_gait(z + [0, 0, 0.1], "pace")
    assert abs(e.value.nearest[2]) < 1e-12
    assert e.value.distance == pytest.approx(0.1, abs=1e-9)


def test_inverse_against_the_schedule_is_exact_on_the_schedule(rng):
    u = rng.uniform(-1, 1, 4)
    z = exact(u)
    d = pl.design_gait(z, model="schedule")
    sched = pl.default_schedule()
    assert np.abs(wrapped(sched.lookup(d.u) - z)).max() < 1e-10
    assert np.abs(wrapped(exact(d.u) - z)).max() < 1e-4


def test_inverse_rejects_bad_input():
    with pytest.raises(gg.ShapeInputError):
        pl.design_gait([np.nan, 1.0, 0.0])
    with pytest.raises(gg.ShapeInputError):
        pl.design_gait([0.0, 1.0])
    with pytest.raises(gg.UnknownNameError):
        pl.design_gait([0.0, 1.0, 0.0], gait="gallop")
    with pytest.raises(gg.InputRangeError):
        pl.design_gait([0.0, 1.0, 0.0], model="magic")


# ---------------------------------------------------------------------------- unreachable
@pytest.fixture(scope="module")
def samples():
    rs = pl.reachable_set(n=13)
    u = np.random.default_rng(99).uniform(-1, 1, size=(20000, 4))
    return np.concatenate([rs.z, exact(u)])


@pytest.mark.parametrize("target", [[0.0, 2.5, 0.0], [0.9, 0.0, 0.0], [0.3, 1.0, 0.6],
                                    [0.0, 0.0, 0.5]])
def test_unreachable_target_raises_with_the_nearest_reachable_point(target, samples):
    with pytest.raises(gg.UnreachableError) as info:
        pl.design_gait(target)
    e = info.value
    assert isinstance(e, gg.GeogaitError)
    assert "nearest reachable displacement" in str(e) and f"{e.distance:.6g}" in str(e)
    # the nearest point is reachable: its inputs are in the box and reach it exactly
    assert np.all(np.abs(e.u) <= 1.0)
    assert np.abs(wrapped(exact(e.u) - e.nearest)).max() < 1e-12
    assert e.distance == pytest.approx(np.linalg.norm(wrapped(e.nearest - target)), abs=1e-12)
    # and no sampled reachable displacement is closer
    d = np.linalg.norm(wrapped(samples - target), axis=-1)
    assert e.distance <= d.min() + 1e-9
    # the planner's clipping uses the same point
    c = pl.design_gait(target, clip=True)
    assert c.clipped and np.allclose(c.z, e.nearest, atol=1e-12)
    assert c.distance == pytest.approx(e.distance, abs=1e-12)


def test_theta_weight_changes_the_nearest_point():
    target = [0.3, 1.0, 0.6]
    a = pl.design_gait(target, clip=True)
    b = pl.design_gait(target, clip=True, theta_weight=10.0)
    assert abs(b.z[2] - 0.6) < abs(a.z[2] - 0.6)  # a heavier angle is matched more closely


# ---------------------------------------------------------------------------- reachable set
def test_reachable_set_samples_are_exact(rng):
    rs = pl.reachable_set(n=5)
    idx = rng.integers(0, len(rs.u), size=50)
    assert np.abs(wrapped(rs.z[idx] - exact(rs.u[idx]))).max() < 1e-13
    xy = rs.slice(0.0, 0.01)
    assert xy.shape[1] == 2 and len(xy) > 0


def test_reachable_extent_is_symmetric_and_bounds_the_samples(samples):
    ext = pl.reachable_extent("trot", samples=pl.reachable_set(n=9))
    # the fiducial forward trot u = (1, 1, 0, 0) is the fastest straight forward motion
    assert ext["forward"]["pure"]["value"] == pytest.approx(1.734284, abs=1e-6)
    assert np.allclose(ext["forward"]["pure"]["u"], [1, 1, 0, 0], atol=1e-6)
    for a, b in (("forward", "backward"), ("right", "left"), ("turn_left", "turn_right")):
        for kind in ("any", "pure"):
            assert ext[a][kind]["value"] == pytest.approx(-ext[b][kind]["value"], abs=1e-7)
    k = {"forward": (1, 1), "backward": (1, -1), "right": (0, 1), "left": (0, -1),
         "turn_left": (2, 1), "turn_right": (2, -1)}
    for name, (i, s) in k.items():
        assert s * ext[name]["any"]["value"] >= (s * samples[:, i]).max() - 1e-9
        z = exact(ext[name]["any"]["u"])
        assert z[i] == pytest.approx(ext[name]["any"]["value"], abs=1e-12)


# ---------------------------------------------------------------------------- paths
@pytest.mark.parametrize("name", sorted(pl.PATH_NAMES))
def test_named_paths_start_at_the_identity(name):
    p = pl.reference_path(name)
    assert p.cycles == pl.PATH_NAMES[name] and p.poses.shape == (p.cycles + 1, 3)
    assert np.allclose(p.poses[0], 0.0, atol=1e-9)
    assert np.all(np.diff(p.dense_cycle) > 0)


@pytest.mark.parametrize("name", ["circle", "figure8", "lane_change"])
def test_tangent_paths_head_along_the_path_at_constant_speed(name):
    p = pl.reference_path(name)
    d = np.diff(p.dense[:, :2], axis=0)
    fwd = np.stack([-np.sin(p.dense[:-1, 2]), np.cos(p.dense[:-1, 2])], -1)  # body +y
    cosang = np.einsum("ij,ij->i", d, fwd) / np.linalg.norm(d, axis=1)
    assert cosang.min() > 0.999
    steps = np.linalg.norm(np.diff(p.poses[:, :2], axis=0), axis=1)
    assert steps.max() - steps.min() < 0.01 * steps.mean()


def test_circle_closes_after_one_lap():
    p = pl.reference_path("circle")
    assert np.allclose(p.poses[-1], [0.0, 0.0, 2 * np.pi], atol=1e-6)
    r = np.linalg.norm(p.dense[:, :2] - [-6.0, 0.0], axis=1)  # centre to the left of the start
    assert np.allclose(r, 6.0, atol=1e-6)


def test_parallel_park_only_translates():
    p = pl.reference_path("parallel_park")
    assert np.allclose(p.poses[:, 2], 0.0)
    assert p.poses[-1, 0] == pytest.approx(2.5) and abs(p.poses[-1, 1]) < 1e-9


def test_unknown_path_and_bad_poses():
    with pytest.raises(gg.UnknownNameError, match="figure8"):
        pl.reference_path("spiral")
    with pytest.raises(gg.ShapeInputError):
        pl.reference_path(np.zeros((1, 3)))
    with pytest.raises(gg.InputRangeError):
        pl.reference_path("circle", cycles=0)


def test_cross_track_error_on_a_circle():
    p = pl.reference_path("circle")
    c = np.array([-6.0, 0.0])
    g = p.poses.copy()
    out = c + (g[:, :2] - c) * (6.2 / 6.0)  # 0.2 outward: to the right of a left turn
    ct, hd, pos = pl.tracking_errors(p, np.column_stack([out, g[:, 2] + 0.05]))
    assert np.allclose(ct, -0.2, atol=1e-3) and np.allclose(hd, 0.05, atol=1e-3)
    assert np.allclose(pos, 0.2, atol=1e-9)


# ---------------------------------------------------------------------------- following
@pytest.fixture(scope="module")
def figure8_runs():
    return pl.compare_loops("figure8")


def test_closed_loop_stays_bounded_while_open_loop_drifts(figure8_runs):
    closed, opened = figure8_runs["closed"], figure8_runs["open"]
    n = closed.path.cycles
    assert closed.clipped.sum() == 0
    # closed loop: every cycle's error is about one cycle's slip (10 % of a ~1.2 step)
    assert np.abs(closed.position_error).max() < 0.2
    assert np.abs(closed.cross_track).max() < 0.1
    # one cycle's heading slip: |e| <= 0.02 plus |f - 1| <= 0.1 of the planned turn
    assert np.abs(closed.heading_error).max() <= 0.02 + 0.1 * np.abs(closed.z_planned[:, 2]).max()
    # open loop: the same slips accumulate
    assert abs(opened.position_error[-1]) > 5 * np.abs(closed.position_error).max()
    assert np.abs(opened.cross_track[n // 2:]).max() > 10 * np.abs(closed.cross_track).max()
    late, early = opened.position_error[3 * n // 4:].mean(), opened.position_error[: n // 4].mean()
    assert late > 3 * early  # drifting, not bounded


def test_same_inputs_give_the_same_plan_bit_for_bit(figure8_runs):
    again = pl.follow("figure8", closed_loop=True)
    ref = figure8_runs["closed"]
    for name in ("u", "z_planned", "z_executed", "poses", "cross_track", "heading_error"):
        assert np.array_equal(getattr(again, name), getattr(ref, name)), name
    other = pl.follow("figure8", closed_loop=True, slip=pl.SlipModel(seed=1))
    assert not np.array_equal(other.poses, ref.poses)


def test_without_slip_the_exact_planner_hits_every_reference_pose():
    res = pl.follow("lane_change", slip=pl.SlipModel(scale=(1.0, 1.0), heading=0.0),
                    model="exact")
    assert np.abs(wrapped(res.poses - res.path.poses)).max() < 1e-9
    assert np.abs(res.cross_track).max() < 1e-6


def test_open_loop_without_slip_equals_closed_loop():
    kw = dict(slip=pl.SlipModel(scale=(1.0, 1.0), heading=0.0), model="exact")
    a = pl.follow("parallel_park", closed_loop=True, **kw)
    b = pl.follow("parallel_park", closed_loop=False, **kw)
    assert np.abs(a.poses - b.poses).max() < 1e-9


def test_unreachable_steps_are_clipped_to_the_nearest_point():
    p = pl.ReferencePath.from_poses([[0, 0, 0], [0, 3.0, 0], [0, 6.0, 0]])
    res = pl.follow(p, slip=pl.SlipModel(scale=(1.0, 1.0), heading=0.0), model="exact")
    assert res.clipped.all() and np.all(res.clip_distance > 1.0)
    assert res.summary()["clipped_cycles"] == 2


def test_slip_model_is_seeded_and_bounded():
    f, e = pl.SlipModel(seed=5).draw(1000)
    f2, e2 = pl.SlipModel(seed=5).draw(1000)
    assert np.array_equal(f, f2) and np.array_equal(e, e2)
    assert f.min() >= 0.9 and f.max() <= 1.1 and np.abs(e).max() <= 0.02
    assert np.allclose(pl.SlipModel.apply([1.0, 2.0, 0.1], 1.1, 0.01), [1.1, 2.2, 0.12])


def test_solution_family_is_a_curve_of_solutions_with_least_effort_at_the_design():
    zt = np.array([0.1, 1.2, 0.05])
    s, u = pl.solution_family(zt, step=0.02)
    assert len(s) > 20 and np.all(np.diff(s) > 0) and np.abs(u).max() <= 1.0
    assert np.abs(wrapped(exact(u) - zt)).max() < 1e-10  # another evaluator agrees
    gaps = np.linalg.norm(np.diff(u, axis=0), axis=1)
    assert np.allclose(gaps, np.diff(s), atol=1e-12) and gaps.max() < 0.03
    # both branches run to (within a step or two of) a face of the box
    assert np.abs(u[0]).max() > 0.95 and np.abs(u[-1]).max() > 0.95
    d = pl.design_gait(zt)
    i0 = int(np.argmin(np.abs(s)))
    assert s[i0] == 0.0 and np.array_equal(u[i0], d.u)
    assert (u ** 2).sum(1).min() >= d.effort - 1e-12
    with pytest.raises(gg.InputRangeError, match="solve"):
        pl.solution_family(zt, u0=[1.0, 1.0, 0.0, 0.0])


def test_executed_trajectory_passes_the_cycle_ends_and_pins_feet_without_slip():
    still = pl.follow("lane_change", cycles=16, slip=pl.SlipModel(scale=(1, 1), heading=0.0))
    tr = still.trajectory(12, cycles=range(4, 9))
    assert len(tr) == 5 * 12 + 1 and tr.cycle[0] == 4 and tr.cycle[-1] == 8
    assert np.allclose(tr.pose[::12], still.poses[4:10], atol=1e-12)
    # without slip each cycle is the gait's own trajectory from the measured pose
    g = gg.TwoBeatGait("trot", u1=tuple(still.u[6, :2]), u2=tuple(still.u[6, 2:]))
    own = g.trajectory(1, 12, g0=still.poses[6])
    assert np.allclose(tr.pose[24:37], own.pose, atol=1e-12)
    # ... so a standing foot does not move
    for k in range(4):
        on = tr.contact[:, k]
        runs = np.split(np.arange(len(on)), np.nonzero(np.diff(on.astype(int)))[0] + 1)
        for r in runs:
            if on[r[0]]:
                assert np.ptp(tr.feet[r, k], axis=0).max() < 1e-9
    slipping = pl.follow("lane_change", cycles=16)
    tr = slipping.trajectory(12)
    assert np.allclose(tr.pose[::12], slipping.poses, atol=1e-12)
    with pytest.raises(gg.InputRangeError):
        slipping.trajectory(12, cycles=range(10, 20))


@pytest.mark.parametrize("call", [
    lambda: pl.Schedule.build("gallop", resolution=4),
    lambda: pl.reachable_set("gallop", n=2),
    lambda: pl.default_schedule("gallop"),
])
def test_design_checks_the_gait_with_the_one_message(call):
    with pytest.raises(gg.UnknownNameError) as e:
        call()
    assert str(e.value) == "unknown gait 'gallop'; choose one of bound, pace, trot"


def test_schedule_tables_are_the_evaluators_subgaits():
    from geogait.gaits import CycleEvaluator

    sched = pl.Schedule.build("bound", resolution=5, dtype="float64")
    U1, U2 = np.meshgrid(sched.grid, sched.grid, indexing="ij")
    ev = CycleEvaluator("bound")
    assert all(np.array_equal(sched.tables[k], ev.subgait(k, U1, U2)) for k in (0, 1))


def _distance_to_polyline(p, dense):
    """Brute force: the distance from the point ``p`` (2,) to every segment of ``dense``."""
    a, b = dense[:-1, :2], dense[1:, :2]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
    return float(np.hypot(*(p - (a + t[:, None] * ab)).T).min())


def test_cross_track_on_a_closed_path_is_the_distance_to_the_path_past_its_end():
    """The closed-loop figure-eight ends a little past its start: the error of that last pose
    is its distance to the path (which continues through the start), not the distance along
    the track back to the path's last point."""
    run = pl.follow("figure8", closed_loop=True)
    last = run.poses[-1, :2]
    to_path = _distance_to_polyline(last, run.path.dense)
    to_end = float(np.hypot(*(last - run.path.dense[-1, :2])))
    assert to_path < to_end  # it does overshoot
    assert abs(abs(run.cross_track[-1]) - to_path) < 1e-12
