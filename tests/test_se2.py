"""Group laws of SE(2) (geogait.mechanics.se2) as property tests.

Poses are ``(x, y, theta)``; angles are compared modulo 2 pi.  The angle strategy mixes
uniform angles with the hard cases: near 0 (the series branch of exp/log, |theta| ~ 1e-5,
1e-8, and either side of the branch switch at 1e-4) and near +-pi (pi - 1e-9, -pi + 1e-9,
pi itself).  ``exp`` is also checked against the matrix exponential of the hat matrix, an
independent derivation.
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

import geogait as gg
from geogait.mechanics import se2

# GEOGAIT_HYPOTHESIS_EXAMPLES lowers the count where the same tests run hundreds of times
# (the nox session ``mutation``)
settings.register_profile("geogait-core", deadline=None,
                          max_examples=int(os.environ.get("GEOGAIT_HYPOTHESIS_EXAMPLES", "50")))
settings.load_profile("geogait-core")

PI = np.pi
SPECIAL_ANGLES = [
    0.0, 1e-5, -1e-5, 1e-8, -1e-8, 1e-4 * (1 - 1e-9), 1e-4 * (1 + 1e-9), -1e-4,
    PI - 1e-9, -PI + 1e-9, PI, PI / 2, -PI / 2,
]
ATOL = 1e-9

coord = st.floats(-5.0, 5.0, allow_nan=False)
angle = st.one_of(st.sampled_from(SPECIAL_ANGLES), st.floats(-PI, PI, allow_nan=False))
# twist angles for log(exp(xi)) == xi must satisfy |xi_theta| < pi
open_angle = st.one_of(
    st.sampled_from([a for a in SPECIAL_ANGLES if abs(a) < PI]),
    st.floats(-PI + 1e-9, PI - 1e-9, allow_nan=False),
)
pose = st.tuples(coord, coord, angle).map(np.array)
twist = st.tuples(coord, coord, open_angle).map(np.array)


def angle_diff(a, b):
    """Difference of angles modulo 2 pi, in ``[-pi, pi]``."""
    d = np.mod(np.asarray(a) - np.asarray(b) + PI, 2 * PI) - PI
    return np.abs(d)


def assert_pose_close(g, h, atol=ATOL):
    g, h = np.asarray(g), np.asarray(h)
    np.testing.assert_allclose(g[..., :2], h[..., :2], rtol=0, atol=atol)
    assert np.all(angle_diff(g[..., 2], h[..., 2]) < atol), (g, h)


def hat(xi):
    """3x3 Lie-algebra matrix of a body twist ``(v_x, v_y, omega)``."""
    vx, vy, w = xi
    return np.array([[0.0, -w, vx], [w, 0.0, vy], [0.0, 0.0, 0.0]])


def matrix(g):
    """Homogeneous 3x3 matrix of a pose."""
    c, s = np.cos(g[2]), np.sin(g[2])
    return np.array([[c, -s, g[0]], [s, c, g[1]], [0.0, 0.0, 1.0]])


def from_matrix(m):
    return np.array([m[0, 2], m[1, 2], np.arctan2(m[1, 0], m[0, 0])])


# ---------------------------------------------------------------- basic group laws
@given(pose, pose, pose)
def test_compose_is_associative(g, h, k):
    assert_pose_close(se2.compose(se2.compose(g, h), k), se2.compose(g, se2.compose(h, k)))


@given(pose, pose)
def test_compose_matches_homogeneous_matrix_product(g, h):
    assert_pose_close(se2.compose(g, h), from_matrix(matrix(g) @ matrix(h)))


@given(pose)
def test_identity_is_neutral_on_both_sides(g):
    e = se2.identity()
    assert_pose_close(se2.compose(e, g), g)
    assert_pose_close(se2.compose(g, e), g)


@given(pose)
def test_inverse_gives_identity_on_both_sides(g):
    assert_pose_close(se2.compose(g, se2.inverse(g)), np.zeros(3))
    assert_pose_close(se2.compose(se2.inverse(g), g), np.zeros(3))


@given(pose, pose)
def test_relative_of_compose_recovers_h(g, h):
    assert_pose_close(se2.relative(g, se2.compose(g, h)), h)


@given(pose, pose, st.tuples(coord, coord).map(np.array))
def test_act_is_a_left_action(g, h, p):
    np.testing.assert_allclose(
        se2.act(se2.compose(g, h), p), se2.act(g, se2.act(h, p)), rtol=0, atol=ATOL
    )


@given(pose)
def test_angles_are_wrapped_to_half_open_interval(g):
    out = se2.compose(g, g)
    assert -PI < out[2] <= PI
    assert -PI < se2.inverse(g)[2] <= PI


def test_wrap_sends_minus_pi_to_plus_pi():
    assert se2.wrap(-PI) == PI
    assert se2.wrap(PI) == PI
    assert abs(se2.wrap(3 * PI / 2) + PI / 2) < 1e-15


@given(st.floats(-40.0, 40.0, allow_nan=False))
def test_the_three_wraps_agree_up_to_their_conventions(x):
    """unwind and wrap_mod are wrap in their own conventions; floats stay floats, and the
    scalar path gives the bits of the array path (the callers' inline copies)."""
    u, m, w = se2.unwind(x), se2.wrap_mod(x), float(se2.wrap(x))
    assert type(u) is float and type(m) is float
    assert -PI <= u <= PI and -PI <= m < PI
    for v in (u, m):
        assert abs(se2.wrap(v - w)) < 1e-12
    assert se2.unwind(np.array([x]))[0] == u and se2.wrap_mod(np.array([x]))[0] == m
    assert u == x - 2 * PI * round(x / (2 * PI))
    assert m == (x + PI) % (2 * PI) - PI


def test_the_wraps_at_the_branch_ends():
    assert se2.wrap_mod(PI) == -PI and se2.wrap_mod(-PI) == -PI
    assert se2.unwind(PI) == PI and se2.unwind(-PI) == -PI      # round half to even
    assert se2.unwind(3 * PI) == -PI
    assert se2.unwind(np.array([[0.1, 7.0]])).shape == (1, 2)


# ---------------------------------------------------------------- exp and log
@given(pose)
def test_exp_of_log_is_identity_map(g):
    assert_pose_close(se2.exp(se2.log(g)), g)


@given(twist)
def test_log_of_exp_recovers_twist_inside_pi(xi):
    np.testing.assert_allclose(se2.log(se2.exp(xi)), xi, rtol=0, atol=ATOL)


@given(st.tuples(coord, coord, angle).map(np.array))
def test_exp_matches_matrix_exponential_of_hat(xi):
    assert_pose_close(se2.exp(xi), from_matrix(expm(hat(xi))), atol=1e-9)


@given(pose)
def test_log_theta_is_within_pi(g):
    assert abs(se2.log(g)[2]) <= PI


def test_exp_log_continuous_across_series_branch():
    """The series branch (|theta| < 1e-4) and the closed form agree where they meet.

    The closed form ``(1 - cos t) / t`` just above the switch loses about 3e-13 to
    cancellation (measured), so the bound here is 1e-12, far inside the 1e-9 budget.
    """
    v = np.array([1.3, -0.7])
    for w in (1e-4 * (1 - 1e-12), 1e-4 * (1 + 1e-12), -1e-4 * (1 + 1e-12)):
        xi = np.r_[v, w]
        assert_pose_close(se2.exp(xi), from_matrix(expm(hat(xi))), atol=1e-12)
        np.testing.assert_allclose(se2.log(se2.exp(xi)), xi, rtol=0, atol=1e-12)


# ---------------------------------------------------------------- adjoint
@given(pose, pose)
def test_adjoint_is_a_homomorphism(g, h):
    np.testing.assert_allclose(
        se2.adjoint(se2.compose(g, h)), se2.adjoint(g) @ se2.adjoint(h), rtol=0, atol=ATOL
    )


@given(pose, twist)
def test_conjugation_of_exp_is_exp_of_adjoint(g, xi):
    lhs = se2.compose(se2.compose(g, se2.exp(xi)), se2.inverse(g))
    rhs = se2.exp(se2.adjoint(g) @ xi)
    assert_pose_close(lhs, rhs, atol=1e-8)


@given(pose, twist)
def test_adjoint_matches_matrix_conjugation_of_hat(g, xi):
    m = matrix(g)
    conj = m @ hat(xi) @ np.linalg.inv(m)
    expected = np.array([conj[0, 2], conj[1, 2], conj[1, 0]])
    np.testing.assert_allclose(se2.adjoint(g) @ xi, expected, rtol=0, atol=1e-9)


# ---------------------------------------------------------------- power and integrate
@given(pose, st.integers(-7, 7))
def test_power_equals_repeated_compose(g, n):
    expected = np.zeros(3)
    step = g if n >= 0 else se2.inverse(g)
    for _ in range(abs(n)):
        expected = se2.compose(expected, step)
    assert_pose_close(se2.power(g, n), expected, atol=1e-8)


@given(twist, st.floats(0.05, 3.0), st.integers(1, 40))
def test_integrate_constant_twist_equals_exp(xi, T, n):
    g = se2.integrate(np.tile(xi, (n, 1)), T / n)
    assert g.shape == (n + 1, 3)
    assert_pose_close(g[0], np.zeros(3))
    assert_pose_close(g[-1], se2.exp(xi * T), atol=1e-8)


@given(pose, twist)
def test_integrate_starts_at_g0_and_composes_on_the_right(g0, xi):
    g = se2.integrate(np.tile(xi, (3, 1)), 0.5, g0=g0)
    assert_pose_close(g[0], g0)
    assert_pose_close(g[-1], se2.compose(g0, se2.exp(1.5 * xi)), atol=1e-8)


def test_integrate_half_turns_close_a_loop():
    """Two half turns of unit forward speed and unit turn rate pi return to the start."""
    g = se2.integrate([[1.0, 0.0, PI]] * 2, 1.0)
    assert_pose_close(g[-1], np.zeros(3), atol=1e-12)
    # first half: a semicircle of radius 1/pi, ending at (0, 2/pi) facing backwards
    assert_pose_close(g[1], [0.0, 2 / PI, PI], atol=1e-12)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("fn", [se2.exp, se2.log, se2.inverse, se2.adjoint])
@pytest.mark.parametrize("bad", [[np.nan, 0.0, 0.0], [0.0, np.inf, 0.0], [1.0, 2.0]])
def test_bad_pose_raises_shape_input_error(fn, bad):
    with pytest.raises(gg.ShapeInputError):
        fn(bad)


def test_compose_rejects_wrong_last_axis_with_shape_in_message():
    with pytest.raises(gg.ShapeInputError, match=r"\(4,\)"):
        se2.compose([0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0])


def test_integrate_wrong_rank_raises_shape_input_error():
    with pytest.raises(gg.ShapeInputError):
        se2.integrate([1.0, 0.0, 0.0], 1.0)


# ---------------------------------------------------------------- every entry broadcasts
FNS1 = {"inverse": se2.inverse, "exp": se2.exp, "log": se2.log, "adjoint": se2.adjoint}


@pytest.mark.parametrize("name", FNS1)
def test_one_argument_functions_broadcast_over_leading_axes(name):
    fn = FNS1[name]
    rng = np.random.default_rng(5)
    g = np.c_[rng.uniform(-2, 2, (12, 2)), rng.uniform(-3, 3, 12)].reshape(3, 4, 3)
    out = fn(g)
    assert out.shape[:2] == (3, 4)
    for i, j in np.ndindex(3, 4):
        np.testing.assert_allclose(out[i, j], fn(g[i, j]), atol=1e-15)


def test_two_argument_functions_and_rot_broadcast():
    rng = np.random.default_rng(6)
    g = np.c_[rng.uniform(-2, 2, (6, 2)), rng.uniform(-3, 3, 6)]
    h = g[::-1]
    p = rng.uniform(-1, 1, (6, 2))
    for fn, a, b in ((se2.compose, g, h), (se2.relative, g, h), (se2.act, g, p)):
        out = fn(a, b)
        for k in range(6):
            np.testing.assert_allclose(out[k], fn(a[k], b[k]), atol=1e-15)
    R = se2.rot(g[:, 2])
    assert R.shape == (6, 2, 2)
    for k in range(6):
        c, s = np.cos(g[k, 2]), np.sin(g[k, 2])
        np.testing.assert_allclose(R[k], [[c, -s], [s, c]], atol=1e-15)
    np.testing.assert_allclose(se2.power(g, 3)[4], se2.power(g[4], 3), atol=1e-12)


# ---------------------------------------------------------------- series branches
@pytest.mark.parametrize("t", [9.999e-5, -9.999e-5, 5e-5, 1e-5, -3e-6])
def test_series_branches_agree_with_the_closed_forms_to_rounding(t):
    """Below |theta| = 1e-4 exp and log use series; sin(t)/t, 2 sin^2(t/2)/t and
    (t/2) cot(t/2) are evaluated here without cancellation, so both must agree to a few ulp
    (``abs=0``: pytest.approx would otherwise also accept any difference below 1e-12)."""
    x = se2.exp([1.0, 0.0, t])
    assert x[0] == pytest.approx(np.sin(t) / t, rel=5e-16, abs=0)
    assert x[1] == pytest.approx(2 * np.sin(t / 2) ** 2 / t, rel=5e-16, abs=0)
    v = se2.log([1.0, 0.0, t])
    assert v[0] == pytest.approx((t / 2) / np.tan(t / 2), rel=5e-16, abs=0)
    assert v[1] == pytest.approx(-t / 2, rel=5e-16, abs=0)


def test_exp_and_log_raise_no_floating_point_warning_at_zero_or_huge_angles():
    with warnings.catch_warnings(), np.errstate(divide="raise", over="raise", invalid="raise"):
        warnings.simplefilter("error")
        for th in (0.0, -0.0, 1e-300, 3.0, 1e200):
            se2.exp([[1.0, 2.0, th], [0.5, 0.0, 0.0]])
            se2.log([[1.0, 2.0, th], [0.5, 0.0, 0.0]])


# ---------------------------------------------------------------- identity, integrate, power
def test_identity_shapes():
    assert se2.identity().shape == (3,)
    assert se2.identity(4).shape == (4, 3)
    assert se2.identity(np.int64(2)).shape == (2, 3)
    assert se2.identity((2, 5)).shape == (2, 5, 3)
    assert se2.identity(0).shape == (0, 3)
    assert not np.any(se2.identity((2, 2)))


@pytest.mark.parametrize("shape", [-1, (2, -3)])
def test_identity_rejects_negative_sizes(shape):
    with pytest.raises(gg.InputRangeError, match=r"^shape must be at least 0"):
        se2.identity(shape)


@pytest.mark.parametrize("shape", ["ab", 2.5, (2, 1.5), None])
def test_identity_rejects_non_integer_shapes(shape):
    with pytest.raises(gg.ShapeInputError, match=r"^shape must be"):
        se2.identity(shape)


def test_identity_size_limit(monkeypatch):
    monkeypatch.setattr(se2, "MAX_POSES", 6)
    assert se2.identity((2, 3)).shape == (2, 3, 3)  # exactly at the limit
    with pytest.raises(gg.InputRangeError, match="limit of 6 poses"):
        se2.identity(7)


def test_integrate_takes_one_duration_per_step():
    xi = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    g = se2.integrate(xi, [1.0, 2.0, 0.5])
    np.testing.assert_allclose(g[2], [1.0, 2.0, 0.0], atol=1e-15)
    assert g[3][2] == pytest.approx(0.5)
    with pytest.raises(gg.ShapeInputError, match=r"^dt must be one step duration .*\(3,\)"):
        se2.integrate(xi, [1.0, 2.0])


def test_integrate_overflow_is_a_named_error_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(gg.ShapeInputError, match="overflows"):
            se2.integrate([[10.0, 0.0, 0.0]], 1e308)
        with pytest.raises(gg.ShapeInputError, match="overflows"):
            se2.integrate([[1e300, 0.0, 0.0]], 1e300)


def test_power_zero_and_negative():
    g = np.array([0.4, -0.3, 1.1])
    np.testing.assert_allclose(se2.power(g, 0), 0.0, atol=0)
    np.testing.assert_allclose(se2.power(g, -1), se2.inverse(g), atol=1e-15)
    np.testing.assert_allclose(se2.power(g, -2), se2.inverse(se2.compose(g, g)), atol=1e-14)


# ---------------------------------------------------------------- messages name the argument
BAD_CALLS = [
    (lambda b: se2.compose(b, [0, 0, 0]), "g"), (lambda b: se2.compose([0, 0, 0], b), "h"),
    (lambda b: se2.inverse(b), "g"), (lambda b: se2.exp(b), "xi"), (lambda b: se2.log(b), "g"),
    (lambda b: se2.adjoint(b), "g"), (lambda b: se2.act(b, [0, 0]), "g"),
    (lambda b: se2.power(b, 2), "g"), (lambda b: se2.integrate(b, 1.0), "xi"),
    (lambda b: se2.integrate([[0, 0, 0]], 1.0, g0=b), "g0"),
]


@pytest.mark.parametrize("k", range(len(BAD_CALLS)))
@pytest.mark.parametrize("bad", [[1.0, 2.0], [0.0, np.nan, 0.0], "ab"])
def test_error_messages_start_with_the_arguments_name(k, bad):
    call, name = BAD_CALLS[k]
    with pytest.raises(gg.ShapeInputError, match=rf"^{name} (must|contains)"):
        call(bad)


@pytest.mark.parametrize("call, name", [(lambda b: se2.act([0, 0, 0], b), "p"),
                                        (lambda b: se2.rot(b), "theta"),
                                        (lambda b: se2.wrap(b), "theta"),
                                        (lambda b: se2.integrate([[0, 0, 0]], b), "dt"),
                                        (lambda b: se2.power([0, 0, 0], b), "n")])
def test_other_arguments_are_named_too(call, name):
    with pytest.raises(gg.ShapeInputError, match=rf"^{name} (must|contains)"):
        call("ab" if name != "p" else [np.inf, 0.0])
