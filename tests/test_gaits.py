"""Tests of geogait.gaits.subgaits: subgaits, two-beat gaits, the fast evaluator and trajectories.

The checks are symmetry properties of the rigid quadruped (conventions C2, C6, C7),
group laws of the composition, and independent cross-checks (ODE baseline, pinned feet,
circle through the per-cycle positions).  No expected value is copied from the code's output.
"""

from __future__ import annotations

import numpy as np
import pytest

import geogait as gg
from geogait.mechanics import se2

TOL = 1e-10

# x-mirror (reflection about the body's y axis) and y-mirror (about the x axis) of a
# displacement: conjugation by the reflection negates one translation and the rotation.
X_MIRROR = np.array([-1.0, 1.0, -1.0])
Y_MIRROR = np.array([1.0, -1.0, -1.0])


@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(20240613)


@pytest.fixture(scope="module")
def trot():
    return gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(0.0, 0.0))


def random_inputs(rng, n):
    """``n`` random trot inputs ``(u1a, u1b, u2a, u2b)`` in ``[-1, 1]^4`` (all fit the window)."""
    return rng.uniform(-1.0, 1.0, size=(n, 4))


def stance_13_24():
    quad = gg.rigid_quadruped()
    return quad.stance(1, 3), quad.stance(2, 4)


def subgait_pair(name, u1a, u1b, u2a, u2b, alpha_star=None):
    """``(z_a, z_b)`` of many gaits, each pair's subgaits by the fast evaluator."""
    stances = [gg.rigid_quadruped().stance(*p) for p in gg.GAIT_PAIRS[name]]
    refs = gg.gaits.default_reference(name, stances) if alpha_star is None else alpha_star
    return tuple(gg.subgait_displacement(st, r, u1, u2)
                 for st, r, u1, u2 in zip(stances, refs, (u1a, u1b), (u2a, u2b)))


# --------------------------------------------------------------------------- fiducial trots
def test_forward_trot_moves_along_plus_y_only(trot):
    z = trot.net_displacement()
    assert abs(z[0]) < TOL and abs(z[2]) < TOL
    assert z[1] > 0


def test_forward_trot_subgaits_contribute_equal_y_and_opposite_x(trot):
    za, zb = trot.subgait_displacements()
    assert za[1] == pytest.approx(zb[1], abs=TOL)
    assert za[0] == pytest.approx(-zb[0], abs=TOL)
    assert abs(za[2]) < TOL and abs(zb[2]) < TOL


def test_right_trot_moves_along_plus_x_only():
    z = gg.TwoBeatGait("trot", u1=(-1.0, 1.0)).net_displacement()
    assert z[0] > 0
    assert abs(z[1]) < TOL and abs(z[2]) < TOL


def test_backward_trot_is_inverse_of_forward_trot(trot):
    back = gg.TwoBeatGait("trot", u1=(-1.0, -1.0)).net_displacement()
    np.testing.assert_allclose(back, se2.inverse(trot.net_displacement()), atol=1e-12)


# --------------------------------------------------------------------------- gait defaults
def test_slide_unit_and_fiducial_path_lengths_are_the_papers():
    """conventions C6: the slide unit is sigma = 0.4 (the reference implementation's
    (1.5 - 1) t0) and the fiducial path lengths are (t0, tpi) = (0.8, 0.8) (paper Sec. IV)."""
    assert gg.gaits.SIGMA == 0.4
    assert gg.gaits.T0 == (0.8, 0.8)


@pytest.mark.parametrize("gait_u2, k, published", [
    # published_values.json s24_slide_alpha_start: S24's stance start at u2 = +1 (d = -1)
    ((1.0, 1.0), 1, (-1.11, 0.0422)),
    # s13_slide_alpha_start, the lateral convention: S13 reversed = our u1 = -1, u2 negated
    ((-1.0, -1.0), 0, (-0.0422, 1.11)),
])
def test_default_stance_start_under_full_slide_is_the_published_shape(gait_u2, k, published):
    """A default gait puts alpha_0 at arc length u1 t0 + sigma u2 = 0.8 + 0.4 = 1.2 from the
    origin: the published start shapes (3-4 digits) pin t0 + sigma."""
    u1 = (1.0, 1.0) if k == 1 else (-1.0, 1.0)
    sg = gg.TwoBeatGait("trot", u1=u1, u2=gait_u2).subgaits[k]
    np.testing.assert_allclose(sg.alpha_0, published, atol=5e-3)  # 3-4 digit readings


def test_default_stance_path_has_length_t0_plus_tpi_and_is_slid_by_sigma():
    s13 = stance_13_24()[0]
    sg = gg.TwoBeatGait("trot", u1=(0.5, 1.0), u2=(1.0, 0.0)).subgaits[0]
    assert sg.path_length == pytest.approx(-0.5 * (0.8 + 0.8), abs=1e-15)
    np.testing.assert_allclose(sg.alpha_0, s13.flow([0.0, 0.0], 0.5 * 0.8 + 0.4), atol=1e-10)
    np.testing.assert_allclose(sg.alpha_pi, s13.flow([0.0, 0.0], -0.5 * 0.8 + 0.4), atol=1e-10)


# --------------------------------------------------------------------------- u1 sign flip
@pytest.mark.parametrize("u2", [0.0, 0.7, -0.45])
def test_flipping_u1_reverses_the_stance_to_the_group_inverse(rng, u2):
    for stance in stance_13_24():
        for u1 in rng.uniform(-1, 1, 4):
            z = gg.Subgait(stance, u1=u1, u2=u2).displacement()
            zf = gg.Subgait(stance, u1=-u1, u2=u2).displacement()
            np.testing.assert_allclose(zf, se2.inverse(z), atol=1e-12)


def test_flipping_u1_swaps_the_stance_ends_even_when_slid():
    s13 = stance_13_24()[0]
    a = gg.Subgait(s13, u1=0.6, u2=0.8)
    b = gg.Subgait(s13, u1=-0.6, u2=0.8)
    np.testing.assert_allclose(a.alpha_0, b.alpha_pi, atol=1e-12)
    np.testing.assert_allclose(a.alpha_pi, b.alpha_0, atol=1e-12)


def test_flipping_u1_with_unequal_path_lengths_needs_swapped_path_lengths():
    # s0 = u1 t0 + sigma u2, spi = -u1 tpi + sigma u2: -u1 swaps the ends only if t0, tpi swap too
    s13 = stance_13_24()[0]
    z = gg.Subgait(s13, u1=0.7, u2=0.3, t0=0.9, tpi=0.5).displacement()
    zf = gg.Subgait(s13, u1=-0.7, u2=0.3, t0=0.5, tpi=0.9).displacement()
    np.testing.assert_allclose(zf, se2.inverse(z), atol=1e-12)
    zf_same = gg.Subgait(s13, u1=-0.7, u2=0.3, t0=0.9, tpi=0.5).displacement()
    assert np.abs(zf_same - se2.inverse(z)).max() > 1e-3


# --------------------------------------------------------------------------- mirror symmetries
def test_trot_s24_subgait_is_x_mirror_of_s13_for_same_inputs(rng):
    u = rng.uniform(-1, 1, size=(50, 2))
    za, zb = subgait_pair("trot", u[:, 0], u[:, 0], u[:, 1], u[:, 1])
    np.testing.assert_allclose(zb, za * X_MIRROR, atol=1e-12)


def test_trot_net_displacement_mirrors_when_subgait_inputs_swap(rng):
    # the x-mirror maps S13 onto S24, so swapping the subgaits' inputs mirrors each part;
    # the mirror is a group automorphism, but the order of the product then differs:
    # mirror(z(u_a, u_b)) = mirror(z_a) mirror(z_b) = z_b(u_a) z_a(u_b)
    for u in random_inputs(rng, 10):
        z = gg.cycle_displacement("trot", *u)
        za_s, zb_s = subgait_pair("trot", u[1], u[0], u[3], u[2])
        np.testing.assert_allclose(z * X_MIRROR, se2.compose(zb_s, za_s), atol=1e-12)


@pytest.mark.parametrize("pair", [(1, 3), (2, 4)])
def test_half_turn_maps_a_slide_onto_the_opposite_slide_run_backwards(rng, pair):
    # turning the body by pi swaps the diagonal legs and maps the pair onto itself; it
    # carries the stance slid by u2 onto the one slid by -u2, run backwards: so
    # z(-u2) = H z(u2)^-1 H^-1 with H the half-turn = (R(-theta) z_xy, -theta)
    s = gg.rigid_quadruped().stance(*pair)
    u1, u2 = rng.uniform(-1, 1, 20), rng.uniform(-1, 1, 20)
    zp = gg.subgait_displacement(s, s.reference_point(), u1, u2)
    zm = gg.subgait_displacement(s, s.reference_point(), u1, -u2)
    half = np.array([0.0, 0.0, np.pi])  # the half-turn (x, y, theta)
    want = se2.compose(se2.compose(half, se2.inverse(zp)), se2.inverse(half))
    np.testing.assert_allclose(zm[:, :2], want[:, :2], atol=1e-11)
    np.testing.assert_allclose(se2.wrap(zm[:, 2] - want[:, 2]), 0.0, atol=1e-11)
    # so the rotation is odd in u2 and the translation keeps its length, but not its direction
    assert np.abs(np.hypot(*zm[:, :2].T) - np.hypot(*zp[:, :2].T)).max() < 1e-11
    assert np.abs(zm[:, 0] - zp[:, 0]).max() > 1e-2


# --------------------------------------------------------------------------- scaling field
def test_scaling_field_has_paper_zero_contours_and_no_rotation():
    g = np.linspace(-1, 1, 21)
    A, B = np.meshgrid(g, g, indexing="ij")
    z = gg.cycle_displacement("trot", A, B, 0.0, 0.0)
    assert np.abs(z[..., 2]).max() < TOL
    diag, anti = np.isclose(A, B), np.isclose(A, -B)
    assert np.abs(z[diag][:, 0]).max() < TOL
    assert np.abs(z[anti][:, 1]).max() < TOL
    # and x, y really vary off those contours (the zero contours are not trivial)
    assert np.abs(z[..., 0]).max() > 0.1 and np.abs(z[..., 1]).max() > 0.1


# --------------------------------------------------------------------------- sliding fields
def _slide_grid(u1, n=21):
    g = np.linspace(-1, 1, n)
    A, B = np.meshgrid(g, g, indexing="ij")
    return A, B, gg.cycle_displacement("trot", u1[0], u1[1], A, B)


# The sign of a slide's rotation, from the published reading ``s13_slide_ztheta``
# (data/published_values.json): the authors' S13 subgait with its flow reversed
# (d = +1) turns by +0.0981 at u2 = +0.5 and by -0.0989 at u2 = -0.5.  Their reversed flow is
# our u1_13 = -1 with the sign of u2_13 flipped (conventions C7), and flipping u1 gives
# the group inverse (rotation negated); so in our convention S13 at u1 = +1 turns with the sign
# of u2, S13 at u1 = -1 against it, and the S24 mirror image (x-mirror: theta -> -theta)
# the other way round.  The readings carry the authors' bookkeeping (conventions C8), about 1e-3.
PUBLISHED_S13_THETA = {0.5: 0.0981, -0.5: -0.0989}


@pytest.mark.parametrize("u2", [0.5, -0.5])
def test_s13_slide_rotation_matches_the_published_reading_in_sign_and_size(u2):
    s13 = stance_13_24()[0]
    lateral = gg.Subgait(s13, u1=-1.0, u2=-u2).displacement()[2]  # the authors' d = +1 subgait
    assert lateral == pytest.approx(PUBLISHED_S13_THETA[u2], abs=2e-3)
    forward = gg.Subgait(s13, u1=1.0, u2=u2).displacement()[2]
    assert np.sign(forward) == np.sign(u2)


def test_forward_trot_slides_rotate_only_off_the_diagonal():
    A, B, z = _slide_grid((1.0, 1.0))
    th = z[..., 2]
    assert np.abs(th[np.isclose(A, B)]).max() < TOL
    # u2_13 > u2_24: S13 turns with +u2_13, S24 with -u2_24, both anticlockwise (left)
    above, below = th[A > B + 1e-9], th[A < B - 1e-9]
    assert above.min() > 1e-6 and below.max() < -1e-6
    anti = th[np.arange(21), np.arange(21)[::-1]]  # u2_13 from -1 to 1, u2_24 = -u2_13
    assert np.all(np.diff(anti) > 0)
    assert anti[0] < -0.1 and anti[-1] > 0.1


def test_right_trot_slides_swap_diagonals():
    # conventions C7: for u1 = (-1, 1) rotation varies along u2_13 = +u2_24
    A, B, z = _slide_grid((-1.0, 1.0))
    th = z[..., 2]
    assert np.abs(th[np.isclose(A, -B)]).max() < TOL
    # S13 at u1 = -1 turns against u2_13, S24 at u1 = +1 against u2_24: both clockwise above
    above, below = th[A > -B + 1e-9], th[A < -B - 1e-9]
    assert above.max() < -1e-6 and below.min() > 1e-6
    diag = th[np.arange(21), np.arange(21)]
    assert np.all(np.diff(diag) < 0)
    assert diag[0] > 0.1 and diag[-1] < -0.1


# --------------------------------------------------------------------------- fast vs ODE
def test_fast_evaluator_equals_ode_baseline_on_random_trots(rng):
    u = random_inputs(rng, 20)
    z = gg.cycle_displacement("trot", u[:, 0], u[:, 1], u[:, 2], u[:, 3])
    za, zb = subgait_pair("trot", u[:, 0], u[:, 1], u[:, 2], u[:, 3])
    for k in range(len(u)):
        gait = gg.TwoBeatGait("trot", u1=u[k, :2], u2=u[k, 2:])
        np.testing.assert_allclose(gait.subgait_displacements(method="ode"),
                                   np.stack([za[k], zb[k]]), atol=1e-9)
        np.testing.assert_allclose(gait.net_displacement(method="ode"), z[k], atol=1e-9)


@pytest.mark.parametrize("name", ["bound", "pace"])
def test_fast_evaluator_equals_ode_baseline_for_bound_and_pace(rng, name):
    for u in rng.uniform(-0.9, 0.9, size=(3, 4)):
        gait = gg.TwoBeatGait(name, u1=u[:2], u2=u[2:])
        z = gg.cycle_displacement(name, *u)
        np.testing.assert_allclose(gait.net_displacement(method="ode"), z, atol=1e-9)


def test_one_subgait_integrated_equals_its_closed_form():
    """The ODE method on its own (one solve; the sweeps above are slow, and the mutation
    session leaves them out): integrating the connection along one slid, scaled stance gives
    the closed-form holonomy of the pinned feet."""
    s13 = gg.rigid_quadruped().stance(1, 3)
    sub = gg.Subgait(s13, u1=0.7, u2=-0.4)
    z_ode = sub.displacement(method="ode")
    np.testing.assert_allclose(z_ode, sub.displacement(), rtol=0, atol=1e-9)
    assert abs(z_ode[2]) > 1e-3        # a stance that turns: not a trivially zero check


def test_a_trajectory_follows_each_subgaits_stance_pose_from_its_start_pose():
    gait = gg.TwoBeatGait("trot", u1=(0.8, 0.6), u2=(0.3, -0.2))
    g0 = np.array([0.5, -1.0, 0.3])
    tr = gait.trajectory(cycles=2, n_per_cycle=8, g0=g0)
    np.testing.assert_array_equal(tr.pose[0], g0)
    sa, sb = gait.subgaits
    za = sa.displacement()
    for k, tau in enumerate(tr.tau[:8]):      # mid-stance samples of each half of cycle 1
        rel = (sa.stance_pose(tau) if tau < np.pi
               else se2.compose(za, sb.stance_pose(tau - np.pi)))
        np.testing.assert_allclose(tr.pose[k], se2.compose(g0, rel), atol=1e-12)
    assert tr.cycle.dtype.kind == "i" and tr.segment.dtype.kind == "i"
    assert np.all(tr.segment == 0)


def test_a_subgait_trajectory_starts_at_its_start_pose():
    sub = gg.Subgait(gg.four_bar().stance(1, 2), alpha_star=(0.5, 0.2), u1=0.3)
    tr = gg.subgait_trajectory(sub, cycles=1, n_per_cycle=8, g0=[1.0, 2.0, 0.5])
    np.testing.assert_array_equal(tr.pose[0], [1.0, 2.0, 0.5])


def test_a_subgaits_stance_pose_repeats_every_cycle():
    sub = _TROT.subgaits[0]
    tau = np.linspace(0.0, 2 * np.pi, 9, endpoint=False)
    np.testing.assert_allclose(sub.stance_pose(tau + 2 * np.pi), sub.stance_pose(tau),
                               atol=1e-12)
    np.testing.assert_allclose(sub.stance_pose(tau + 4 * np.pi), sub.stance_pose(tau),
                               atol=1e-12)


def test_a_subgait_is_in_stance_for_the_first_half_of_every_cycle():
    sub = _TROT.subgaits[0]
    tau = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
    first = tau < np.pi
    for k in range(3):
        np.testing.assert_array_equal(sub.in_stance(tau + 2 * np.pi * k), first)


def test_cycle_displacement_uses_the_system_it_is_given():
    long_hind = gg.sprawled_quadruped(lengths=(1.0, 1.0, 1.5, 1.5), name="long hind legs")
    z = gg.cycle_displacement("trot", 0.7, 0.9, system=long_hind)
    ref = gg.TwoBeatGait("trot", u1=(0.7, 0.9), system=long_hind).net_displacement()
    np.testing.assert_allclose(z, ref, atol=1e-12)
    assert np.abs(z - gg.cycle_displacement("trot", 0.7, 0.9)).max() > 1e-3


def test_subgait_displacement_matches_subgait_objects(rng):
    s13 = stance_13_24()[0]
    u1, u2 = rng.uniform(-1, 1, 5), rng.uniform(-1, 1, 5)
    z = gg.subgait_displacement(s13, [0.0, 0.0], u1, u2)
    assert z.shape == (5, 3)
    for k in range(5):
        sg = gg.Subgait(s13, u1=u1[k], u2=u2[k])
        np.testing.assert_allclose(z[k], sg.displacement(), atol=1e-12)


def test_stance_ends_are_the_flows_of_eq_13_from_the_reference(rng):
    # independent route: one ODE flow per end from alpha* (eq. 13 with the slide unit)
    s13 = stance_13_24()[0]
    u1, u2 = rng.uniform(-1, 1, (2, 3)), rng.uniform(-1, 1, (2, 3))
    a0, api = gg.stance_ends(s13, [0.0, 0.0], u1, u2, t0=0.7, tpi=0.9, sigma=0.3)
    assert a0.shape == api.shape == (2, 3, 2)
    for k in np.ndindex(2, 3):
        np.testing.assert_allclose(a0[k], s13.flow([0.0, 0.0], 0.7 * u1[k] + 0.3 * u2[k]),
                                   atol=1e-10)
        np.testing.assert_allclose(api[k], s13.flow([0.0, 0.0], -0.9 * u1[k] + 0.3 * u2[k]),
                                   atol=1e-10)


def test_cycle_displacement_broadcasts_like_one_gait_at_a_time(rng):
    u = rng.uniform(-1, 1, (4, 6))
    z = gg.cycle_displacement("trot", u[0], u[1, :, None], u[2], 0.0)
    assert z.shape == (6, 6, 3)
    for i, j in [(0, 0), (2, 5), (5, 1)]:
        one = gg.TwoBeatGait("trot", u1=(u[0, j], u[1, i]), u2=(u[2, j], 0.0))
        np.testing.assert_allclose(z[i, j], one.net_displacement(), atol=1e-12)


def ode_cycle(gait, g0=None):
    """One cycle by integrating both stances on SE(2), the second from where the first ended
    (gg.integrate_stance; no closed form, no se2.compose): ``(z_a, z_b, g_end)``."""
    sa, sb = gait.subgaits
    za = gg.integrate_stance(sa.stance, sa.alpha_0, sa.path_length)[1]
    zb = gg.integrate_stance(sb.stance, sb.alpha_0, sb.path_length)[1]
    g = gg.integrate_stance(sa.stance, sa.alpha_0, sa.path_length, g0=g0)[1]
    return za, zb, gg.integrate_stance(sb.stance, sb.alpha_0, sb.path_length, g0=g)[1]


# --------------------------------------------------------------------------- group composition
def test_net_displacement_is_the_motion_of_both_stances_in_sequence(rng):
    for u in random_inputs(rng, 3):
        gait = gg.TwoBeatGait("trot", u1=u[:2], u2=u[2:])
        _, _, z = ode_cycle(gait)
        np.testing.assert_allclose(gait.net_displacement(), z, atol=1e-9)


@pytest.mark.parametrize("cycles", [1, 2, 5])
def test_n_cycle_displacement_equals_trajectory_end_pose(cycles):
    gait = gg.TwoBeatGait("trot", u1=(1.0, 0.6), u2=(-1.0, 1.0))  # a steering gait
    tr = gait.trajectory(cycles, n_per_cycle=40)
    end = tr.pose[-1].copy()
    end[2] = se2.wrap(end[2])
    np.testing.assert_allclose(end, gait.net_displacement(cycles=cycles), atol=1e-12)
    # and it is the repeated group product
    z, acc = gait.net_displacement(), np.zeros(3)
    for _ in range(cycles):
        acc = se2.compose(acc, z)
    np.testing.assert_allclose(gait.net_displacement(cycles=cycles), acc, atol=1e-12)


def test_sum_approximation_is_exact_without_rotation_only():
    fwd = gg.TwoBeatGait("trot", u1=(0.5, 0.5))
    np.testing.assert_allclose(fwd.sum_approximation(), ode_cycle(fwd)[2], atol=1e-9)
    steer = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(-1.0, 1.0))  # labelled gait 6
    za, zb, z = ode_cycle(steer)
    assert abs(za[2]) > 1e-3
    # paper eq. 11 adds the two subgaits' displacements, each in its own starting frame
    np.testing.assert_allclose(steer.sum_approximation(), za + zb, atol=1e-9)
    assert np.abs(steer.sum_approximation()[:2] - z[:2]).max() > 1e-2
    # rotations add either way
    assert steer.sum_approximation()[2] == pytest.approx(z[2], abs=1e-9)


# --------------------------------------------------------------------------- trajectories
@pytest.fixture(scope="module")
def steer_traj():
    gait = gg.TwoBeatGait("trot", u1=(0.8, 1.0), u2=(0.5, -0.5))
    return gait, gait.trajectory(cycles=3, n_per_cycle=120)


def test_contact_state_follows_the_phase(steer_traj):
    _, tr = steer_traj
    phase = np.mod(tr.tau, 2 * np.pi)
    first = phase < np.pi
    np.testing.assert_array_equal(tr.contact[:, 0], first)  # leg 1 (S13)
    np.testing.assert_array_equal(tr.contact[:, 2], first)  # leg 3
    np.testing.assert_array_equal(tr.contact[:, 1], ~first)  # leg 2 (S24)
    np.testing.assert_array_equal(tr.contact[:, 3], ~first)


def test_pinned_feet_stay_fixed_in_the_world_during_each_stance(steer_traj):
    _, tr = steer_traj
    quad = gg.rigid_quadruped()
    feet = se2.act(tr.pose[:, None, :], quad.foot_positions(tr.alpha))  # independent of tr.feet
    np.testing.assert_allclose(feet, tr.feet, atol=1e-12)
    half = np.floor(tr.tau / np.pi + 1e-12).astype(int)  # which half-cycle each sample is in
    checked = 0
    for h in np.unique(half[:-1]):
        legs = (0, 2) if h % 2 == 0 else (1, 3)
        # the stance of this half runs from the first sample of the half to the first of the next
        idx = np.nonzero((half == h) | (half == h + 1))[0]
        idx = idx[: np.count_nonzero(half == h) + 1]
        for leg in legs:
            p = feet[idx, leg]
            assert np.abs(p - p[0]).max() < 1e-9
            checked += 1
    assert checked == 2 * 6


def test_swing_pair_retraces_its_stance_path(steer_traj):
    gait, _ = steer_traj
    tau = np.linspace(0, np.pi, 17)
    for sg in gait.subgaits:
        np.testing.assert_allclose(sg.shape(tau), sg.shape(2 * np.pi - tau), atol=1e-12)
        np.testing.assert_allclose(sg.shape(0.0), sg.alpha_0, atol=1e-12)
        np.testing.assert_allclose(sg.shape(np.pi), sg.alpha_pi, atol=1e-12)


def test_shapes_repeat_each_cycle(steer_traj):
    _, tr = steer_traj
    n = 120
    np.testing.assert_allclose(tr.alpha[0], tr.alpha[-1], atol=1e-12)
    np.testing.assert_allclose(tr.alpha[:n], tr.alpha[n:2 * n], atol=1e-12)


def test_body_follows_the_standing_pair_in_each_half(steer_traj):
    gait, tr = steer_traj
    za, zb = gait.subgait_displacements()
    n = 120
    half = n // 2
    # the pose at tau = pi is the start composed with S13's displacement, and it then moves
    # with S24 only; the pose during [0, pi) does not depend on S24 at all.
    np.testing.assert_allclose(tr.pose[half], za, atol=1e-12)
    other = gg.TwoBeatGait("trot", u1=(gait.u1[0], -0.3), u2=(gait.u2[0], 0.9)).trajectory(1, n)
    np.testing.assert_allclose(other.pose[: half + 1], tr.pose[: half + 1], atol=1e-12)
    np.testing.assert_allclose(tr.pose[n], se2.compose(za, zb), atol=1e-12)


def test_stance_pose_matches_ode_integration_mid_stance():
    sg = gg.TwoBeatGait("trot", u1=(0.9, 1.0), u2=(0.4, -0.6)).subgaits[0]
    a, g = gg.integrate_stance(sg.stance, sg.alpha_0, 0.5 * sg.path_length)
    np.testing.assert_allclose(sg.stance_pose(np.pi / 2), g, atol=1e-9)
    np.testing.assert_allclose(sg.shape(np.pi / 2), a, atol=1e-9)


def test_composite_continues_from_the_last_pose():
    g1 = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(-1.0, 1.0))
    g2 = gg.TwoBeatGait("trot", u1=(-1.0, 1.0), u2=(0.5, 0.5))
    g0 = np.array([0.3, -0.2, 0.4])
    tr = gg.composite([(g1, 2), (g2, 3)], n_per_cycle=30, g0=g0)
    expect = se2.compose(se2.compose(g0, g1.net_displacement(2)), g2.net_displacement(3))
    end = tr.pose[-1].copy()
    end[2] = se2.wrap(end[2])
    np.testing.assert_allclose(end, expect, atol=1e-12)
    assert set(tr.segment.tolist()) == {0, 1}
    assert np.all(np.diff(tr.tau) > 0)
    assert np.abs(np.diff(tr.pose[:, 2])).max() < 0.2  # theta is continuous across the join


# --------------------------------------------------------------------------- turning radius
def test_turning_radius_of_a_constant_twist_is_speed_over_rate():
    for v, w in [(1.0, 0.5), (0.3, -0.2), (2.0, 1e-3)]:
        z = se2.exp(np.array([v, 0.0, w]))
        assert float(gg.turning_radius(z)) == pytest.approx(v / w, rel=1e-9)


def test_turning_radius_is_infinite_without_rotation(trot):
    assert trot.turning_radius() == np.inf
    assert gg.TwoBeatGait("trot", u1=(-1.0, 1.0)).turning_radius() == np.inf


def _fit_circle(p):
    """Least-squares circle ``x^2 + y^2 + D x + E y + F = 0`` through points ``p (n, 2)``."""
    M = np.c_[p, np.ones(len(p))]
    D, E, F = np.linalg.lstsq(M, -(p ** 2).sum(1), rcond=None)[0]
    centre = -np.array([D, E]) / 2
    return centre, np.sqrt(centre @ centre - F)


@pytest.mark.parametrize("u1,u2", [((1.0, 1.0), (-1.0, 1.0)), ((-1.0, 1.0), (0.5, 0.5)),
                                   ((0.6, 0.9), (0.3, -0.8))])
def test_per_cycle_positions_lie_on_circle_of_turning_radius(u1, u2):
    gait = gg.TwoBeatGait("trot", u1=u1, u2=u2)
    r = gait.turning_radius()
    assert np.isfinite(r)
    n = 20
    tr = gait.trajectory(cycles=6, n_per_cycle=n)
    p = tr.pose[::n, :2]  # body position after each cycle (7 points)
    centre, radius = _fit_circle(p)
    assert radius == pytest.approx(abs(r), rel=1e-9)
    np.testing.assert_allclose(np.linalg.norm(p - centre, axis=1), abs(r), rtol=1e-9)
    # the sign: each cycle turns the positions about the centre by z_theta (anticlockwise for r > 0)
    th = gait.net_displacement()[2]
    assert np.sign(th) == np.sign(r)
    np.testing.assert_allclose((se2.rot(th) @ (p[:-1] - centre).T).T, p[1:] - centre, atol=1e-9)


# --------------------------------------------------------------------------- bound and pace
@pytest.mark.parametrize("k, pair", [(0, (1, 2)), (1, (3, 4))])
def test_bound_reference_is_found_and_does_not_depend_on_the_start(k, pair):
    """The search starts off the theta-panel's zero set and lands on one shape from anywhere
    near it: starts spread along the chosen level curve and starts off that level."""
    s = gg.rigid_quadruped().stance(*pair)
    kind, start, level_of = gg.gaits.REFERENCE_NEAR["bound"][k]
    assert kind == "zero_theta" and abs(s.panel(np.asarray(start))[2]) > 0.1  # off the zero set
    ref = gg.gaits.default_reference("bound", [s, s])[k]
    F0 = float(s.F(np.asarray(level_of)))
    # what a reference shape is: on the level, theta-panel zero, inside the window; and the
    # swap symmetry of a bound pair puts it on the diagonal alpha_1 = alpha_2
    assert abs(s.F(ref) - F0) < 1e-10 and abs(s.panel(ref)[2]) < 1e-12 and s.in_window(ref)
    assert abs(ref[0] - ref[1]) < 1e-12 and np.linalg.norm(ref - start) > 0.3
    side = np.sign(ref[0])
    curve = s.level_set(ref)
    on_level = curve(np.linspace(-0.7, 0.7, 8))  # the part of the curve around ref
    off_level = side * np.array([[0.9, 0.1], [0.2, 0.7], [0.4, 0.45], [0.75, 0.35]])
    starts = [a for a in np.r_[on_level, off_level] if abs(s.panel(a)[2]) > 1e-3]
    assert len(starts) >= 10
    for a in starts:
        np.testing.assert_allclose(s.reference_point(F_level=F0, near=a), ref, atol=1e-12)


def test_bound_forward_has_no_rotation_and_no_lateral_motion():
    za, zb = gg.TwoBeatGait("bound").subgait_displacements()
    z = gg.TwoBeatGait("bound").net_displacement()
    assert abs(z[0]) < TOL and abs(z[2]) < TOL and z[1] > 0
    assert abs(za[2]) < TOL and abs(zb[2]) < TOL


def test_bound_subgaits_do_not_rotate_without_slide(rng):
    # F and the direction between the front (or hind) feet are symmetric under swapping the
    # two leg angles, and the reference shapes lie on that swap's fixed line alpha_i = alpha_j
    u = rng.uniform(-1, 1, 20)
    za, zb = subgait_pair("bound", u, u[::-1], 0.0, 0.0)
    assert np.abs(za[:, 2]).max() < TOL and np.abs(zb[:, 2]).max() < TOL


def test_bound_hind_subgait_is_fore_aft_mirror_of_front_with_reversed_inputs(rng):
    # the y-mirror maps legs 1 <-> 4, 2 <-> 3 and alpha -> -alpha: S12 onto S34, reversing the
    # flow direction (the map is orientation reversing), so u -> -u
    u = rng.uniform(-1, 1, size=(30, 2))
    za, zb = subgait_pair("bound", -u[:, 0], u[:, 0], -u[:, 1], u[:, 1])
    np.testing.assert_allclose(zb, za * Y_MIRROR, atol=1e-11)


def test_bound_x_mirror_maps_gait_to_reversed_inputs_about_mirrored_references(rng):
    # the x-mirror maps legs 1 <-> 2, 3 <-> 4 and alpha -> -alpha: each bound pair onto itself
    # with (alpha_i, alpha_j) -> (-alpha_j, -alpha_i), orientation reversing
    refs = [sg.alpha_star for sg in gg.TwoBeatGait("bound").subgaits]
    mirrored = [-r[::-1] for r in refs]
    for u in rng.uniform(-1, 1, size=(5, 4)):
        z = gg.cycle_displacement("bound", *u)
        zm = gg.cycle_displacement("bound", *(-u), alpha_star=mirrored)
        np.testing.assert_allclose(zm, z * X_MIRROR, atol=1e-11)


def test_pace_reference_is_the_origin_on_the_parallelogram_diagonal():
    """The theta-panel of S23/S14 vanishes on alpha_i = alpha_j; the finder returns the origin."""
    for sg in gg.TwoBeatGait("pace").subgaits:
        np.testing.assert_allclose(sg.alpha_star, 0.0, atol=1e-12)
        assert not sg.curve.closed


def test_pace_subgaits_never_rotate_and_translate_along_y(rng):
    """Parallel equal legs form a parallelogram: the body translates, whatever the inputs."""
    u = rng.uniform(-1, 1, size=(20, 4))
    za, zb = subgait_pair("pace", u[:, 0], u[:, 1], u[:, 2], u[:, 3])
    assert np.max(np.abs(za[:, 2])) < TOL and np.max(np.abs(zb[:, 2])) < TOL
    back = gg.TwoBeatGait("pace", u1=(1.0, 1.0)).net_displacement()
    assert back[1] < -1.0 and abs(back[0]) < TOL and abs(back[2]) < TOL


def test_pace_s14_subgait_is_x_mirror_of_s23_for_same_inputs(rng):
    # x-mirror: leg 2 -> 1, 3 -> 4, alpha -> -alpha maps S23 onto S14 preserving orientation,
    # and the default references are mirror images, so the same inputs give mirrored motion
    u = rng.uniform(-1, 1, size=(30, 2))
    za, zb = subgait_pair("pace", u[:, 0], u[:, 0], u[:, 1], u[:, 1])
    np.testing.assert_allclose(zb, za * X_MIRROR, atol=1e-12)


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kw,value", [({"u1": (2.0, 1.0)}, "2"), ({"u2": (0.0, -1.5)}, "-1.5")])
def test_out_of_range_input_names_value_and_range(kw, value):
    with pytest.raises(gg.InputRangeError) as e:
        gg.TwoBeatGait("trot", **kw)
    msg = str(e.value)
    assert value in msg and "[-1, 1]" in msg


def test_out_of_range_allowed_on_request():
    z = gg.TwoBeatGait("trot", u1=(1.2, 1.2), allow_out_of_range=True).net_displacement()
    assert z[1] > gg.TwoBeatGait("trot").net_displacement()[1]
    z2 = gg.cycle_displacement("trot", 1.2, 1.2, allow_out_of_range=True)
    np.testing.assert_allclose(z, z2, atol=1e-12)
    with pytest.raises(gg.InputRangeError):
        gg.cycle_displacement("trot", 1.2, 1.2)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_control_inputs_raise_shape_input_error_wherever_they_enter(bad):
    s13 = stance_13_24()[0]
    calls = [
        lambda: gg.TwoBeatGait("trot", u1=(bad, 1.0)),
        lambda: gg.TwoBeatGait("trot", u2=(0.0, bad)),
        lambda: gg.TwoBeatGait("trot", u1=(bad, 1.0), allow_out_of_range=True),
        lambda: gg.cycle_displacement("trot", 1.0, 1.0, 0.0, bad),
        lambda: gg.cycle_displacement("trot", [0.5, bad], 1.0),
        lambda: gg.Subgait(s13, u1=bad),
        lambda: gg.subgait_displacement(s13, [0.0, 0.0], [0.5, bad], 0.0),
        lambda: gg.stance_ends(s13, [0.0, 0.0], 0.5, bad),
    ]
    for call in calls:
        with pytest.raises(gg.ShapeInputError, match="finite"):
            call()


@pytest.mark.parametrize("name", ["t0", "tpi", "sigma"])
def test_non_finite_path_lengths_raise_shape_input_error(name):
    s13 = stance_13_24()[0]
    bad = {name: np.nan}
    for call in (lambda: gg.TwoBeatGait("trot", **bad), lambda: gg.Subgait(s13, **bad),
                 lambda: gg.cycle_displacement("trot", 0.5, 0.5, **bad),
                 lambda: gg.subgait_displacement(s13, [0.0, 0.0], 0.5, 0.0, **bad)):
        with pytest.raises(gg.ShapeInputError, match=name):
            call()


@pytest.mark.parametrize("g0", [[0.0, np.nan, 0.0], [np.inf, 0.0, 0.0]])
def test_non_finite_start_pose_raises_shape_input_error(trot, g0):
    with pytest.raises(gg.ShapeInputError, match="g0"):
        trot.trajectory(1, 8, g0=g0)
    with pytest.raises(gg.ShapeInputError, match="g0"):
        gg.composite([(trot, 1)], 8, g0=g0)


def test_inputs_that_are_not_a_pair_per_subgait_raise_shape_input_error():
    with pytest.raises(gg.ShapeInputError, match="pair"):
        gg.TwoBeatGait("trot", u1=(1.0, 1.0, 1.0))
    with pytest.raises(gg.ShapeInputError, match="broadcast"):
        gg.cycle_displacement("trot", [0.1, 0.2], [0.1, 0.2, 0.3])


@pytest.mark.parametrize("t", [2.0, 3.0])
def test_too_long_stance_raises_swing_limit_error(t):
    with pytest.raises(gg.SwingLimitError):
        gg.TwoBeatGait("trot", t0=t, tpi=t)
    with pytest.raises(gg.SwingLimitError):
        gg.cycle_displacement("trot", 1.0, 1.0, t0=t, tpi=t)


def test_slide_beyond_the_window_raises_swing_limit_error():
    s13 = stance_13_24()[0]
    with pytest.raises(gg.SwingLimitError):
        gg.Subgait(s13, u1=1.0, u2=1.0, sigma=1.5)


def test_reference_on_a_singular_shape_raises():
    s13 = stance_13_24()[0]
    with pytest.raises(gg.SingularShapeError):
        gg.Subgait(s13, alpha_star=(np.pi / 4, np.pi / 4))


def test_unknown_gait_name_raises_unknown_name_error_listing_the_gaits():
    for call in (lambda: gg.TwoBeatGait("gallop"), lambda: gg.cycle_displacement("gallop"),
                 lambda: gg.gaits.control.scaling_field("gallop", grid=3),
                 lambda: gg.gaits.default_reference("gallop", stance_13_24())):
        with pytest.raises(gg.UnknownNameError) as e:
            call()
        assert not isinstance(e.value, gg.UnknownLegError)  # a gait is not a leg
        assert "'gallop'" in str(e.value)
        assert all(name in str(e.value) for name in ("trot", "bound", "pace"))


def test_unknown_method_raises_unknown_name_error(trot):
    with pytest.raises(gg.UnknownNameError, match="closed_form"):
        trot.net_displacement(method="exact")
    with pytest.raises(gg.UnknownNameError, match="ode"):
        trot.subgaits[0].displacement("rk4")


def test_errors_share_the_geogait_base_class():
    for cls in (gg.InputRangeError, gg.SwingLimitError, gg.SingularShapeError,
                gg.UnknownLegError, gg.UnknownNameError, gg.ShapeInputError):
        assert issubclass(cls, gg.GeogaitError)


def test_trajectory_rejects_zero_cycles_and_non_integer_counts(trot):
    with pytest.raises(gg.InputRangeError):
        trot.trajectory(cycles=0)
    with pytest.raises(gg.ShapeInputError):
        trot.trajectory(cycles=1.5)


# --- two-beat panel and stance velocity -------------------------------------------------


def test_two_beat_panel_is_evaluated_where_the_legs_actually_are():
    """eq. 15's second term sits at the swing position of the second pair's legs."""
    g = gg.TwoBeatGait("trot")
    tr = g.trajectory(1, 40)
    m = tr.tau < np.pi
    _, _, _, aa, ab = g.two_beat_panel(tr.tau[m])
    np.testing.assert_allclose(aa, tr.alpha[m][:, [0, 2]], atol=1e-12)
    np.testing.assert_allclose(ab, tr.alpha[m][:, [1, 3]], atol=1e-12)


def test_two_beat_panel_of_the_forward_trot_has_no_lateral_component():
    """Mirror symmetry of S13 and S24: the x-subpanels cancel along the symmetric trot."""
    g = gg.TwoBeatGait("trot")
    dza, dzb, dz, _, _ = g.two_beat_panel(np.linspace(0, np.pi, 51))
    assert np.max(np.abs(dza[:, 0])) > 0.1
    assert np.max(np.abs(dz[:, 0])) < 1e-10


def test_stance_velocity_integrates_to_the_subgait_rotation():
    """Rotations commute, so the theta rate integrates exactly to the subgait's rotation."""
    sg = gg.TwoBeatGait("trot", u1=(1, 1), u2=(0.7, -0.3)).subgaits[0]
    x, w = np.polynomial.legendre.leggauss(40)
    tau = (x + 1) * np.pi / 2
    theta = float((sg.stance_velocity(tau)[:, 2] * w).sum() * np.pi / 2)
    assert abs(sg.displacement()[2]) > 0.05
    assert theta == pytest.approx(sg.displacement()[2], abs=1e-10)


# --- panel integral (eq. 15 integrated over the half cycle) -------------------------------


def test_rotated_panel_integral_reproduces_forward_trot_net_translation(trot):
    z = trot.net_displacement()
    rotated = gg.gaits.panel_integral(trot, 48, rotate=True)
    np.testing.assert_allclose(rotated[:2], z[:2], rtol=0, atol=1e-10)


def test_rotated_panel_integral_reproduces_a_steering_gaits_net_translation():
    # no mirror symmetry here to cancel a wrong term between the two stances
    g = gg.TwoBeatGait("trot", u1=(0.7, 0.9), u2=(0.6, -0.3))
    z = g.net_displacement()
    assert abs(z[2]) > 0.05 and abs(z[0]) > 0.05
    rotated = gg.gaits.panel_integral(g, 48, rotate=True)
    np.testing.assert_allclose(rotated[:2], z[:2], rtol=0, atol=1e-9)


def test_panel_integral_theta_row_is_net_rotation_of_a_steering_gait():
    g = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(1.0, -1.0))
    z = g.net_displacement()
    assert abs(z[2]) > 0.05  # the slides do turn the body
    for rotate in (False, True):
        assert abs(gg.gaits.panel_integral(g, 48, rotate=rotate)[2] - z[2]) < 1e-10


def test_per_subgait_panel_integrals_are_the_subgaits_rotations_and_sum_to_the_total():
    g = gg.TwoBeatGait("trot", u1=(0.5, 1.0), u2=(0.5, -0.25))
    parts = gg.gaits.panel_integral(g, 40, per_subgait=True)
    np.testing.assert_allclose(parts[:, 2], g.subgait_displacements()[:, 2], atol=1e-10)
    np.testing.assert_allclose(parts.sum(0), gg.gaits.panel_integral(g, 40), atol=1e-14)


def test_gauss_legendre_phase_integrates_polynomials_over_the_stance_exactly():
    tau, w = gg.gaits.gauss_legendre_phase(4)  # exact up to degree 7
    assert np.all((tau > 0) & (tau < np.pi))
    assert abs((w * tau ** 7).sum() - np.pi ** 8 / 8) < 1e-9


# --------------------------------------------------------------------------- messages
_S13 = gg.rigid_quadruped().stance(1, 3)
_TROT = gg.TwoBeatGait("trot")
MESSAGES = [
    (lambda: gg.TwoBeatGait("trot", u1=(np.nan, 1.0)), gg.ShapeInputError, r"^u1 must be finite"),
    (lambda: gg.TwoBeatGait("trot", u2=(0.0, 1.5)), gg.InputRangeError,
     r"^u2 = 1.5 is outside the allowed range \[-1, 1\]; choose a value inside it \(or pass "
     r"allow_out_of_range=True"),
    (lambda: gg.TwoBeatGait("trot", u1=(1.0, -1.25)), gg.InputRangeError, r"^u1 = -1.25 is"),
    (lambda: gg.TwoBeatGait("trot", u1="ab"), gg.ShapeInputError, r"^u1 must be a number"),
    (lambda: gg.TwoBeatGait("trot", u1=(1.0, 1.0, 1.0)), gg.ShapeInputError,
     r"^u1 and u2 must each be a pair"),
    (lambda: gg.TwoBeatGait("trot", t0=np.nan), gg.ShapeInputError, r"^t0 must be finite"),
    (lambda: gg.TwoBeatGait("trot", tpi=(1, 2)), gg.ShapeInputError, r"^tpi must be one number"),
    (lambda: gg.TwoBeatGait("trot", sigma="x"), gg.ShapeInputError, r"^sigma must be"),
    (lambda: gg.TwoBeatGait("gallop"), gg.UnknownNameError,
     r"^unknown gait 'gallop'; choose one of bound, pace, trot$"),
    (lambda: gg.TwoBeatGait(3), gg.UnknownNameError, r"^unknown gait 3"),
    (lambda: gg.TwoBeatGait("trot", system=gg.four_bar()), gg.InputRangeError,
     r"^a trot needs a quadruped \(legs 1-4\); four-bar has 2 legs$"),
    (lambda: gg.TwoBeatGait("bound", system="q"), gg.ShapeInputError, r"^system must be a geogait"),
    (lambda: gg.TwoBeatGait("trot", alpha_star=[0.0, 0.0]), gg.ShapeInputError,
     r"^alpha_star must be two reference shapes, one per stance pair, shape \(2, 2\); got "
     r"shape \(2,\)$"),
    (lambda: gg.Subgait(_S13, u1=(1.0, 1.0)), gg.ShapeInputError, r"^a subgait has one scaling"),
    (lambda: gg.Subgait("S13"), gg.ShapeInputError, r"^stance must be a StancePair"),
    (lambda: gg.Subgait(_S13, alpha_star=[1.0]), gg.ShapeInputError, r"^alpha_star must be"),
    (lambda: gg.turning_radius([1.0, 2.0]), gg.ShapeInputError, r"^z must be an array shaped"),
    (lambda: _TROT.net_displacement(cycles=2.5), gg.ShapeInputError,
     r"^cycles must be a whole number \(an int\); got 2.5 \(float\)$"),
    (lambda: _TROT.net_displacement(cycles=-1), gg.InputRangeError, r"^cycles must be at least 0"),
    (lambda: _TROT.trajectory(cycles=0), gg.InputRangeError, r"^cycles must be at least 1; got 0"),
    (lambda: _TROT.trajectory(1, 1), gg.InputRangeError, r"^n_per_cycle must be at least 2; got 1"),
    (lambda: _TROT.trajectory(1, 8, g0=[0.0, 0.0]), gg.ShapeInputError, r"^g0 must be"),
    (lambda: _TROT.trajectory(1, 8, g0=[[0.0, 0.0, 0.0]] * 2), gg.ShapeInputError,
     r"^g0 must be one pose \(x, y, theta\), shape \(3,\); got \(2, 3\)$"),
    (lambda: gg.composite([(_TROT, 1)], 8, g0=[[0.0, 0.0, 0.0]] * 2), gg.ShapeInputError,
     r"^g0 must be one pose"),
    (lambda: gg.composite(3), gg.ShapeInputError, r"^steps must be a list of \(TwoBeatGait, "),
    (lambda: gg.composite([(_TROT,)]), gg.ShapeInputError, r"^each step must be a \(TwoBeatGait, "),
    (lambda: gg.composite([("trot", 1)]), gg.ShapeInputError, r"^each step must be"),
    (lambda: gg.composite([]), gg.InputRangeError, r"^composite needs at least one"),
    (lambda: gg.subgait_trajectory(_TROT), gg.ShapeInputError, r"^subgait must be a Subgait"),
    (lambda: gg.stance_ends(_S13, [0.0, 0.0], [0.1, 0.2], [0.1, 0.2, 0.3]), gg.ShapeInputError,
     r"^the input arrays do not broadcast to one shape \(\[\(2,\), \(3,\)\]\)"),
    (lambda: gg.subgait_displacement(None, [0.0, 0.0], 1.0, 0.0), gg.ShapeInputError,
     r"^stance must be a StancePair \(e.g. system.stance\(1, 3\)\); got NoneType$"),
    (lambda: gg.gaits.default_reference("trot", [_S13]), gg.ShapeInputError,
     r"^a trot has two stance pairs; got 1 stances$"),
    (lambda: gg.gaits.default_reference("trot", [_S13, 1]), gg.ShapeInputError, r"^stance must"),
    (lambda: gg.gaits.gauss_legendre_phase(0), gg.InputRangeError, r"^n must be between 1 and"),
    (lambda: gg.gaits.panel_integral("trot"), gg.ShapeInputError,
     r"^gait must be a TwoBeatGait; got str$"),
    (lambda: _TROT.subgaits[0].displacement(["ode"]), gg.UnknownNameError,
     r"^unknown method \['ode'\]; choose one of closed_form, ode$"),
    (lambda: _TROT.subgaits[0].shape("x"), gg.ShapeInputError, r"^tau must"),
    (lambda: _TROT.two_beat_panel([np.nan]), gg.ShapeInputError, r"^tau must be finite"),
    (lambda: _TROT.subgaits[0].stance_pose([np.inf]), gg.ShapeInputError, r"^tau must be finite"),
    (lambda: _TROT.subgaits[0].stance_velocity("x"), gg.ShapeInputError, r"^tau must"),
    (lambda: _TROT.subgaits[0].in_stance(np.nan), gg.ShapeInputError, r"^tau must be finite"),
    # each input of the fast evaluators and of a subgait named as the caller wrote it
    (lambda: gg.cycle_displacement("trot", np.nan, 1.0), gg.ShapeInputError, r"^u1 must be"),
    (lambda: gg.cycle_displacement("trot", 1.0, np.nan), gg.ShapeInputError, r"^u1 must be"),
    (lambda: gg.cycle_displacement("trot", 1.0, 1.0, np.nan), gg.ShapeInputError,
     r"^u2 must be"),
    (lambda: gg.stance_ends(_S13, [0.0, 0.0], 1.0, 0.0, tpi=np.nan), gg.ShapeInputError,
     r"^tpi must be"),
    (lambda: gg.stance_ends(_S13, [0.0, 0.0], 1.0, 0.0, t0=np.nan), gg.ShapeInputError,
     r"^t0 must be"),
    (lambda: gg.Subgait(_S13, u2=np.nan), gg.ShapeInputError, r"^u2 must be"),
]


@pytest.mark.parametrize("k", range(len(MESSAGES)))
def test_each_bad_argument_gets_its_named_error_and_message(k):
    call, cls, pattern = MESSAGES[k]
    with pytest.raises(cls, match=pattern):
        call()


def test_sample_limit_is_checked_before_any_work(monkeypatch):
    monkeypatch.setattr(gg.gaits.trajectory, "MAX_SAMPLES", 41)
    tr = _TROT.trajectory(2, 20)  # 2 * 20 + 1 = 41 samples: exactly at the limit
    assert len(tr) == 41
    with pytest.raises(gg.InputRangeError, match=r"^2 cycles of 21 samples \(43 samples in all\) "
                                                 r"exceed the limit of 41 samples"):
        _TROT.trajectory(2, 21)
    # a composite counts every step's samples together
    assert len(gg.composite([(_TROT, 1), (_TROT, 1)], 20)) == 41
    with pytest.raises(gg.InputRangeError, match="limit of 41"):
        gg.composite([(_TROT, 1), (_TROT, 1)], 21)


def test_quadrature_limit(monkeypatch):
    monkeypatch.setattr(gg.gaits.twobeat, "MAX_QUADRATURE", 5)
    assert gg.gaits.gauss_legendre_phase(5)[0].shape == (5,)
    with pytest.raises(gg.InputRangeError, match="between 1 and 5"):
        gg.gaits.gauss_legendre_phase(6)


def test_in_range_inputs_at_the_ends_are_accepted():
    for u in ((1.0, -1.0), (-1.0, 1.0)):
        gg.gaits.check_inputs("u1", u)
    np.testing.assert_array_equal(gg.gaits.check_inputs("u", [3.0], lo=-5, hi=5), [3.0])
    with pytest.raises(gg.InputRangeError, match=r"\[-5, 5\]"):
        gg.gaits.check_inputs("u", [6.0], lo=-5, hi=5)
    np.testing.assert_array_equal(gg.gaits.check_inputs("u", [6.0], allow=True), [6.0])


# ------------------------------------------------------------------ mutation survivors
# Tests written against the survivors of the mutation session (nox -s mutation -- gaits).

def test_trajectory_defaults_one_cycle_with_boolean_contacts():
    tr = gg.TwoBeatGait("trot").trajectory(n_per_cycle=8)
    assert len(tr) == 9 and tr.cycle.tolist() == [0] * 9  # the end sample closes cycle 0
    assert tr.contact.dtype == bool and tr.contact.sum(axis=1).tolist() == [2] * 9


def test_a_composite_run_counts_its_cycles_from_zero():
    trot = gg.TwoBeatGait("trot")
    tr = gg.composite([(trot, 1), (gg.TwoBeatGait("trot", u1=(-1, 1)), 2)], n_per_cycle=4)
    assert tr.cycle.tolist() == [0] * 4 + [1] * 4 + [2] * 5
    assert tr.segment.tolist() == [0] * 4 + [1] * 9
    assert tr.contact.dtype == bool


def test_a_subgaits_stance_arc_uses_its_own_slide_unit():
    """``s0 = u1 t0 + sigma u2`` and ``spi = -u1 tpi + sigma u2`` (paper eqs. 13-14) with the
    subgait's sigma, not the default 0.4."""
    st = gg.rigid_quadruped().stance(1, 3)
    sg = gg.Subgait(st, u1=0.5, u2=0.5, t0=0.7, tpi=0.6, sigma=0.2)
    assert sg.s0 == pytest.approx(0.5 * 0.7 + 0.2 * 0.5, abs=1e-15)
    assert sg.spi == pytest.approx(-0.5 * 0.6 + 0.2 * 0.5, abs=1e-15)
    assert np.allclose(sg.alpha_0, st.level_set(sg.alpha_star)(sg.s0), atol=1e-12)


def test_stance_ends_name_the_bad_input():
    st = gg.rigid_quadruped().stance(1, 3)
    with pytest.raises(gg.ShapeInputError, match=r"^u1 must be finite"):
        gg.stance_ends(st, [0.0, 0.0], [np.nan], [0.0])
    with pytest.raises(gg.ShapeInputError, match=r"^u2 must be finite"):
        gg.stance_ends(st, [0.0, 0.0], [0.0], [np.inf])


# ---------------------------------------------------------------------------- issue 17: one home
def test_cycle_evaluator_is_the_fast_evaluator_bit_for_bit(rng):
    """CycleEvaluator, cycle_displacement, GaitModel.displacement and the product of the
    two subgait_displacement calls are one evaluator: the same bits."""
    from geogait.gaits import CycleEvaluator, GaitModel, resolve_gait

    u = rng.uniform(-1, 1, size=(50, 4))
    for gait in ("trot", "bound", "pace"):
        ev = CycleEvaluator(gait)
        z = ev.cycle(*u.T)
        parts = resolve_gait(gait)
        za, zb = (gg.subgait_displacement(st, a, u[:, k], u[:, k + 2])
                  for k, (st, a) in enumerate(zip(parts.stances, parts.alpha_star)))
        assert np.array_equal(z, se2.compose(za, zb))
        assert np.array_equal(z, gg.cycle_displacement(gait, *u.T))
    assert np.array_equal(GaitModel("trot").displacement(u), CycleEvaluator("trot").cycle(*u.T))


@pytest.mark.parametrize("call", [
    lambda: gg.gaits.check_gait("gallop"),
    lambda: gg.gaits.resolve_gait("gallop"),
    lambda: gg.TwoBeatGait("gallop"),
    lambda: gg.cycle_displacement("gallop"),
    lambda: gg.gaits.GaitModel("gallop"),
    lambda: gg.gaits.scaling_field("gallop", grid=3),
])
def test_every_gait_check_gives_the_one_message(call):
    with pytest.raises(gg.UnknownNameError) as e:
        call()
    assert str(e.value) == "unknown gait 'gallop'; choose one of bound, pace, trot"


def test_the_wraps_keep_their_conventions(rng):
    from geogait.mechanics.se2 import unwind, wrap_mod

    x = rng.uniform(-20, 20, 2000)
    assert np.array_equal(unwind(x), x - 2 * np.pi * np.round(x / (2 * np.pi)))
    assert [unwind(float(v)) for v in x] == unwind(x).tolist()  # floats and arrays agree
    assert np.array_equal(wrap_mod(x), (x + np.pi) % (2 * np.pi) - np.pi)
    assert np.all((wrap_mod(x) >= -np.pi) & (wrap_mod(x) < np.pi))
    assert np.abs(se2.wrap(x) - unwind(x)).max() < 1e-13
