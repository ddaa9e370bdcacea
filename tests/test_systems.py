"""Leg modules and systems (geogait.mechanics.systems): foot geometry, Jacobians, validation.

The Jacobians are checked two ways: against the paper's eq. 1 (``J_1`` of the four-bar) and
against a finite-difference derivation that never touches the library's Jacobian code: the
foot frame's world pose is ``g_body * hip * R(alpha) * translate(L)``; perturbing the body by
``exp(h xi)`` or the swing angle by ``h`` and taking ``log(g_f^-1 g_f(h)) / h`` (centred) gives
the foot-frame velocity in the foot frame.
"""

from __future__ import annotations

import numpy as np
import pytest

import geogait as gg
from geogait.mechanics import se2

RNG = np.random.default_rng(20240402)


def paper_J1(a):
    """Eq. 1 of the paper: the four-bar's leg-1 Jacobian on (xi, alpha_dot_1, alpha_dot_2)."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, s, s, 0, 0], [-s, c, c + 1, 1, 0], [0, 0, 1, 1, 0]])


def foot_frame_pose(leg, g_body, alpha):
    """World pose of the foot frame, built by composing the module's rigid motions."""
    g = se2.compose(g_body, leg.hip)
    g = se2.compose(g, [0.0, 0.0, alpha])
    return se2.compose(g, [leg.length, 0.0, 0.0])


def fd_jacobian(leg, g_body, alpha, h=1e-6):
    """Columns (xi_x, xi_y, xi_theta, alpha_dot) of the foot-frame velocity, central differences."""
    g0 = foot_frame_pose(leg, g_body, alpha)
    cols = []
    for k in range(4):
        pm = []
        for sgn in (1.0, -1.0):
            if k < 3:
                e = np.zeros(3)
                e[k] = sgn * h
                gf = foot_frame_pose(leg, se2.compose(g_body, se2.exp(e)), alpha)
            else:
                gf = foot_frame_pose(leg, g_body, alpha + sgn * h)
            pm.append(se2.log(se2.relative(g0, gf)))
        cols.append((pm[0] - pm[1]) / (2 * h))
    return np.stack(cols, -1)


# ---------------------------------------------------------------- geometry
def test_four_bar_feet_at_zero_shape_are_two_units_out():
    np.testing.assert_allclose(gg.four_bar().foot_positions([0.0, 0.0]), [[2, 0], [-2, 0]],
                               atol=1e-15)


def test_rigid_quadruped_legs_point_laterally_outward_at_zero():
    q = gg.rigid_quadruped()
    np.testing.assert_allclose(q.foot_positions(np.zeros(4)),
                               [[2, 1], [-2, 1], [-2, -1], [2, -1]], atol=1e-15)
    # alpha = pi/2 turns each foot anticlockwise about its hip: legs 1 and 4 forward (+y),
    # legs 2 and 3 (hips rotated by pi) backward
    np.testing.assert_allclose(q.foot_positions(np.full(4, np.pi / 2)),
                               [[1, 2], [-1, 0], [-1, -2], [1, 0]], atol=1e-15)


def test_foot_positions_follow_the_module_formula_and_broadcast():
    q = gg.sprawled_quadruped(hips=((1.2, 0.8, 0.1), (-1.0, 1.1, 3.0), (-0.9, -1.0, 3.3),
                                    (1.1, -0.7, -0.2)), lengths=(1.0, 0.8, 1.5, 1.5))
    alpha = RNG.uniform(-1.5, 1.5, (5, 7, 4))
    got = q.foot_positions(alpha)
    assert got.shape == (5, 7, 4, 2)
    for k, leg in enumerate(q.legs):
        hx, hy, phi = leg.hip
        psi = phi + alpha[..., k]
        np.testing.assert_allclose(got[..., k, 0], hx + leg.length * np.cos(psi), atol=1e-14)
        np.testing.assert_allclose(got[..., k, 1], hy + leg.length * np.sin(psi), atol=1e-14)


def test_foot_is_the_translation_of_the_foot_frame_pose():
    leg = gg.Leg((0.3, -0.4, 2.0), 1.7)
    for a in RNG.uniform(-1.5, 1.5, 5):
        np.testing.assert_allclose(leg.foot(a), foot_frame_pose(leg, np.zeros(3), a)[:2],
                                   atol=1e-14)


# ---------------------------------------------------------------- Jacobians
@pytest.mark.parametrize("a", [0.0, np.pi / 2, -np.pi / 2, *RNG.uniform(-np.pi, np.pi, 8)])
def test_four_bar_leg1_jacobian_is_paper_eq1(a):
    J = gg.four_bar().stance(1, 2).jacobians([a, RNG.uniform(-1, 1)])
    np.testing.assert_allclose(J[..., 0, :, :], paper_J1(a), atol=1e-14)


def test_stance_jacobians_vectorise_and_put_swing_column_per_leg():
    s = gg.four_bar().stance(1, 2)
    alpha = RNG.uniform(-1.5, 1.5, (6, 2))
    J = s.jacobians(alpha)
    assert J.shape == (6, 2, 3, 5)
    np.testing.assert_allclose(J[:, 0], np.stack([paper_J1(a) for a in alpha[:, 0]]), atol=1e-14)
    # each foot moves only with its own swing angle
    np.testing.assert_array_equal(J[:, 0, :, 4], 0.0)
    np.testing.assert_array_equal(J[:, 1, :, 3], 0.0)


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_quadruped_jacobians_match_finite_differences_of_foot_poses(k):
    leg = gg.rigid_quadruped().leg(k)
    for a in RNG.uniform(-np.pi / 2, np.pi / 2, 6):
        g_body = np.r_[RNG.uniform(-3, 3, 2), RNG.uniform(-np.pi, np.pi)]
        np.testing.assert_allclose(leg.jacobian(a), fd_jacobian(leg, g_body, a), atol=1e-8)


@pytest.mark.parametrize("pair", [(1, 3), (2, 4), (1, 2), (3, 4), (2, 3), (1, 4)])
def test_quadruped_stance_jacobians_match_finite_differences(pair):
    q = gg.rigid_quadruped()
    s = q.stance(*pair)
    alpha = RNG.uniform(-np.pi / 2, np.pi / 2, 2)
    J = s.jacobians(alpha)
    for n, k in enumerate(pair):
        fd = fd_jacobian(q.leg(k), np.zeros(3), alpha[n])
        np.testing.assert_allclose(J[n, :, :3], fd[:, :3], atol=1e-8)
        np.testing.assert_allclose(J[n, :, 3 + n], fd[:, 3], atol=1e-8)
        np.testing.assert_array_equal(J[n, :, 4 - n], 0.0)


def test_custom_leg_jacobian_matches_finite_differences():
    leg = gg.Leg((-0.6, 1.4, 0.7), 1.5, (-1.0, 2.0))
    for a in RNG.uniform(-1.0, 2.0, 5):
        np.testing.assert_allclose(leg.jacobian(a), fd_jacobian(leg, np.zeros(3), a), atol=1e-8)


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize("length", [-1.0, 0.0])
def test_leg_rejects_non_positive_length_with_input_range_error(length):
    with pytest.raises(gg.InputRangeError, match="positive"):
        gg.Leg((1.0, 0.0, 0.0), length)


@pytest.mark.parametrize("kw", [{"length": np.nan}, {"length": np.inf},
                                {"limits": (np.nan, 1.0)}, {"hip": (1.0, np.nan, 0.0)}])
def test_leg_rejects_non_finite_numbers_with_shape_input_error(kw):
    args = {"hip": (1.0, 0.0, 0.0), **kw}
    with pytest.raises(gg.ShapeInputError, match="finite"):
        gg.Leg(**args)


def test_leg_length_error_names_the_value():
    with pytest.raises(gg.InputRangeError, match="-1.0"):
        gg.Leg((1.0, 0.0, 0.0), -1.0)


@pytest.mark.parametrize("limits", [(0.5, 0.5), (1.0, -1.0)])
def test_leg_rejects_limits_with_lo_not_below_hi(limits):
    with pytest.raises(gg.InputRangeError, match="lo < hi"):
        gg.Leg((1.0, 0.0, 0.0), 1.0, limits)


def test_leg_rejects_hip_of_wrong_size():
    with pytest.raises(gg.ShapeInputError):
        gg.Leg((1.0, 0.0))


def test_sprawled_quadruped_rejects_wrong_hips_lengths_and_limits():
    with pytest.raises(gg.ShapeInputError):
        gg.sprawled_quadruped(hips=((1.0, 1.0, 0.0),) * 3)
    with pytest.raises(gg.ShapeInputError):
        gg.sprawled_quadruped(limits=((-1.0, 1.0),) * 3)
    with pytest.raises(gg.ShapeInputError, match="lengths"):
        gg.sprawled_quadruped(lengths=(1.0, 1.0, 1.5))
    with pytest.raises(gg.InputRangeError):
        gg.sprawled_quadruped(lengths=(1.0, 1.0, -1.5, 1.5))
    assert gg.sprawled_quadruped(lengths=1.5).leg(3).length == 1.5


@pytest.mark.parametrize("k", [0, 5, -1, 1.0, "1"])
def test_unknown_leg_raises_unknown_leg_error_naming_it(k):
    q = gg.rigid_quadruped()
    with pytest.raises(gg.UnknownLegError, match=repr(k).replace(".", r"\.")):
        q.leg(k)


@pytest.mark.parametrize("pair", [(1, 5), (0, 2)])
def test_stance_pair_with_a_missing_leg_raises_unknown_leg_error(pair):
    with pytest.raises(gg.UnknownLegError, match=str(pair[1] if pair != (0, 2) else 0)):
        gg.rigid_quadruped().stance(*pair)
    with pytest.raises(gg.UnknownLegError):
        gg.four_bar().stance(1, 3)


@pytest.mark.parametrize("k", [1, 2])
def test_stance_pair_with_one_leg_twice_raises_input_range_error(k):
    with pytest.raises(gg.InputRangeError, match=rf"\({k}, {k}\)") as e:
        gg.four_bar().stance(k, k)
    assert not isinstance(e.value, gg.UnknownLegError)  # the leg exists


@pytest.mark.parametrize("bad", [[0.0, np.nan, 0.0, 0.0], [np.inf, 0.0, 0.0, 0.0]])
def test_non_finite_shape_raises_shape_input_error(bad):
    with pytest.raises(gg.ShapeInputError, match="non-finite"):
        gg.rigid_quadruped().foot_positions(bad)


def test_wrong_shape_length_raises_shape_input_error():
    with pytest.raises(gg.ShapeInputError, match=r"\(3,\)"):
        gg.rigid_quadruped().foot_positions([0.0, 0.0, 0.0])


def test_errors_share_the_geogait_base_class():
    for cls in (gg.ShapeInputError, gg.UnknownLegError, gg.UnknownNameError, gg.SwingLimitError,
                gg.SingularShapeError, gg.LevelSetError, gg.InputRangeError, gg.RecordingError,
                gg.DataFileError):
        assert issubclass(cls, gg.GeogaitError)


def test_error_classes_have_single_meanings():
    # an unknown name is not an unknown leg, and neither is a value error (both KeyError-like)
    assert not issubclass(gg.UnknownNameError, gg.UnknownLegError)
    assert not issubclass(gg.UnknownLegError, gg.UnknownNameError)
    for cls in (gg.UnknownNameError, gg.UnknownLegError):
        assert issubclass(cls, KeyError) and not issubclass(cls, ValueError)
        assert str(cls("unknown thing 'x'")) == "unknown thing 'x'"  # not quoted like KeyError
    assert not issubclass(gg.ShapeInputError, gg.InputRangeError)
    assert not issubclass(gg.InputRangeError, gg.ShapeInputError)


def test_stance_pairs_are_cached_per_system():
    q = gg.rigid_quadruped()
    assert q.stance(1, 3) is q.stance(1, 3)
    assert q.stance(1, 3).legs == (q.leg(1), q.leg(3))
    assert gg.GAIT_PAIRS == {"trot": ((1, 3), (2, 4)), "bound": ((1, 2), (3, 4)),
                             "pace": ((2, 3), (1, 4))}
    assert gg.gaits.pairs.GAIT_PAIRS is gg.GAIT_PAIRS
