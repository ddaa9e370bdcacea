"""Flows, level curves and stance motion (geogait.mechanics.flows): three independent routes must agree.

1. :func:`geogait.mechanics.flows.integrate_stance` integrates ``xi = -A alpha_dot`` on SE(2);
2. :meth:`StancePair.stance_displacement` is the closed-form holonomy of the pinned feet;
3. the pinned feet themselves: after a stance both feet must sit where they started in the
   world, ``act(g_end, p_k(alpha_end)) == act(g_0, p_k(alpha_0))``.

A fourth, the tolerance cross-check, re-derives the stance ODE inside this file (its own
foot geometry, its own grad F, its own pinned-feet solve for the body velocity) and solves it
with ``solve_ivp`` at ``rtol = 1e-10``.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import geogait as gg
from geogait.mechanics import contours, levelcurve, se2
from geogait.mechanics.flows import integrate_stance
from geogait.mechanics.levelcurve import LevelCurve

PI = np.pi
QUAD = gg.rigid_quadruped()
FB12 = gg.four_bar().stance(1, 2)
LONG_HIND = gg.sprawled_quadruped(lengths=(1.0, 1.0, 1.5, 1.5), name="long hind legs")
SKEWED = gg.sprawled_quadruped(
    hips=((0.8, 1.2, 0.2), (-1.1, 0.9, PI - 0.3), (-0.9, -1.3, PI + 0.1), (1.2, -0.8, -0.25)),
    lengths=(1.0, 1.2, 1.5, 0.9), name="skewed hips")

# (stance, start shapes); arc lengths are chosen inside each level curve's window
CASES = {
    "four-bar S12": (FB12, [(0.5, 0.2), (0.9, -0.3)]),
    "quadruped S13": (QUAD.stance(1, 3), [(0.0, 0.0), (0.3, -0.5)]),
    "quadruped S24": (QUAD.stance(2, 4), [(0.0, 0.0), (0.6, 0.2)]),
    "quadruped S12": (QUAD.stance(1, 2), [(-0.4, 0.6)]),
    "quadruped S34": (QUAD.stance(3, 4), [(-0.4, 0.6)]),
    "quadruped S23": (QUAD.stance(2, 3), [(0.3, -0.4), (-0.5, 0.5)]),
    "quadruped S14": (QUAD.stance(1, 4), [(0.3, -0.4)]),
    "long hind S13": (LONG_HIND.stance(1, 3), [(0.4, -0.3)]),
    "long hind S24": (LONG_HIND.stance(2, 4), [(0.2, 0.1)]),
    "skewed S13": (SKEWED.stance(1, 3), [(0.1, -0.2)]),
    "skewed S23": (SKEWED.stance(2, 3), [(0.3, -0.4)]),
}


def arc_lengths(stance, a0):
    """Signed arc lengths inside the window of the level curve through ``a0``."""
    lo, hi = stance.level_set(a0).window
    lo, hi = max(lo, -1.6), min(hi, 1.6)
    return [0.95 * lo, 0.45, 0.95 * hi]


def pinned_feet_world(stance, g, alpha):
    """World positions ``(2, 2)`` of the pinned feet for body pose ``g`` and shape ``alpha``."""
    return se2.act(g, stance.foot_positions(alpha))


# ---------------------------------------------------------------- integrated vs closed form
@pytest.mark.parametrize("name", CASES)
def test_integrated_stance_matches_closed_form_and_keeps_feet_pinned(name):
    s, starts = CASES[name]
    worst = 0.0
    for a0 in starts:
        a0 = np.array(a0)
        for t in arc_lengths(s, a0):
            a1, z = integrate_stance(s, a0, t)
            assert abs(s.F(a1) - s.F(a0)) < 1e-10
            zc = s.stance_displacement(a0, a1)
            err = np.r_[z[:2] - zc[:2], se2.wrap(z[2] - zc[2])]
            worst = max(worst, np.max(np.abs(err)))
            # third route: the feet did not move in the world (identity start pose)
            np.testing.assert_allclose(pinned_feet_world(s, z, a1), s.foot_positions(a0),
                                       atol=1e-9)
    assert worst < 1e-9, worst


@pytest.mark.parametrize("name", ["four-bar S12", "quadruped S13", "quadruped S23",
                                  "long hind S13", "skewed S23"])
def test_body_pose_along_the_path_matches_closed_form(name):
    s, starts = CASES[name]
    a0 = np.array(starts[-1])
    g0 = np.array([0.7, -1.2, 2.5])
    t = arc_lengths(s, a0)[0]
    a1, g1, (sv, alpha, g) = integrate_stance(s, a0, t, g0=g0, n_eval=25)
    assert sv.shape == (25,) and alpha.shape == (25, 2) and g.shape == (25, 3)
    np.testing.assert_allclose(sv, np.linspace(0, t, 25), atol=1e-12)
    np.testing.assert_allclose(alpha, s.flow(a0, sv), atol=1e-9)
    closed = se2.compose(g0, s.stance_displacement(a0, alpha, check=False))
    np.testing.assert_allclose(g[:, :2], closed[:, :2], atol=1e-9)
    assert np.max(np.abs(se2.wrap(g[:, 2] - closed[:, 2]))) < 1e-9
    # world feet stay put at every sample
    for gk, ak in zip(g, alpha):
        np.testing.assert_allclose(pinned_feet_world(s, gk, ak), pinned_feet_world(s, g0, a0),
                                   atol=1e-9)
    np.testing.assert_allclose(g1[:2], g[-1, :2], atol=1e-12)


# ---------------------------------------------------------------- tolerance cross-check
def _independent_rhs(stance, sign):
    """Stance ODE from first principles: unit level-set flow and the pinned-feet body velocity."""
    (li, lj) = stance.legs

    def foot(leg, a):
        psi = leg.hip[2] + a
        return (np.array(leg.hip[:2]) + leg.length * np.array([np.cos(psi), np.sin(psi)]),
                leg.length * np.array([-np.sin(psi), np.cos(psi)]))

    def rhs(_s, y):
        (pi, dpi), (pj, dpj) = foot(li, y[0]), foot(lj, y[1])
        d = pi - pj
        grad = 2 * np.array([d @ dpi, -(d @ dpj)])
        ad = sign * np.array([grad[1], -grad[0]]) / np.linalg.norm(grad)
        # each pinned foot: v + omega * (-p_y, p_x) + dp/dalpha * alpha_dot = 0 (body frame)
        M = np.array([[1, 0, -pi[1]], [0, 1, pi[0]], [1, 0, -pj[1]], [0, 1, pj[0]]])
        b = -np.r_[dpi * ad[0], dpj * ad[1]]
        xi = np.linalg.lstsq(M, b, rcond=None)[0]
        c, sn = np.cos(y[4]), np.sin(y[4])
        return np.r_[ad, c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]]

    return rhs


@pytest.mark.parametrize("name, a0, t", [("quadruped S13", (0.0, 0.0), -1.6),
                                         ("four-bar S12", (0.5, 0.2), 2.5),
                                         ("long hind S13", (0.4, -0.3), 0.9)])
def test_library_integration_agrees_with_independent_solve_ivp(name, a0, t):
    s = CASES[name][0]
    a1, z = integrate_stance(s, a0, t)
    sol = solve_ivp(_independent_rhs(s, np.sign(t)), (0, abs(t)), np.r_[a0, 0, 0, 0],
                    method="DOP853", rtol=1e-10, atol=1e-10)
    y = sol.y[:, -1]
    assert np.max(np.abs(a1 - y[:2])) < 1e-8
    assert np.max(np.abs(z[:2] - y[2:4])) < 1e-8
    assert abs(se2.wrap(z[2] - y[4])) < 1e-8


# ---------------------------------------------------------------- closed loops (holonomy)
@pytest.mark.parametrize("name, a0, check", [("four-bar S12", (0.5, 0.5), True),
                                             ("four-bar S12", (-0.2, 0.9), True),
                                             ("quadruped S13", (0.0, 0.0), False),
                                             ("long hind S24", (0.2, 0.1), False)])
def test_closed_loop_on_a_level_set_gives_zero_net_motion(name, a0, check):
    s = CASES[name][0]
    a0 = np.array(a0)
    curve = s.level_set(a0)
    if check:
        assert curve.window == (-np.inf, np.inf)  # the whole level curve is in the window
    a1, z = integrate_stance(s, a0, curve.period, check_window=check)
    np.testing.assert_allclose(a1, a0, atol=1e-9)
    assert np.max(np.abs(z)) < 1e-9
    np.testing.assert_allclose(curve(curve.period), a0, atol=1e-10)
    np.testing.assert_allclose(curve(-curve.period), a0, atol=1e-10)
    # curve(period) is alpha0 by construction; flow() knows nothing of the period
    np.testing.assert_allclose(s.flow(a0, curve.period), a0, atol=1e-10)


def test_level_curve_period_is_its_polyline_length():
    curve = FB12.level_set([0.5, 0.5])
    pts = curve.points(4000)
    assert pts.shape == (4001, 2)
    length = np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=-1))
    assert length == pytest.approx(curve.period, rel=1e-6)


# ---------------------------------------------------------------- flows and level curves
@pytest.mark.parametrize("name, a0", [("four-bar S12", (0.5, 0.5)), ("quadruped S13", (0.3, -0.5)),
                                      ("quadruped S23", (-0.5, 0.5))])
def test_level_curve_equals_flow(name, a0):
    s = CASES[name][0]
    curve = s.level_set(a0)
    t = np.array([-1.7 * curve.period, -2.1, -0.4, 0.0, 0.3, 1.9, 0.999 * curve.period,
                  2.3 * curve.period])
    np.testing.assert_allclose(curve(t), s.flow(a0, t), atol=1e-10)
    np.testing.assert_allclose(s.F(curve(t)), s.F(a0), atol=1e-12)


@pytest.mark.parametrize("name, a0", [("four-bar S12", (0.5, 0.2)), ("quadruped S24", (0.6, 0.2)),
                                      ("skewed S13", (0.1, -0.2))])
def test_flow_is_a_one_parameter_group(name, a0):
    s = CASES[name][0]
    for t1, t2 in [(0.7, 0.5), (-0.4, 1.3), (1.1, -2.0)]:
        np.testing.assert_allclose(s.flow(s.flow(a0, t1), t2), s.flow(a0, t1 + t2), atol=1e-10)
        np.testing.assert_allclose(s.flow(s.flow(a0, t1), -t1), a0, atol=1e-10)


def test_flow_has_unit_speed_along_the_field():
    s, a0, h = QUAD.stance(1, 3), np.array([0.2, 0.1]), 1e-4
    v = (s.flow(a0, h) - s.flow(a0, -h)) / (2 * h)
    np.testing.assert_allclose(v, s.flow_field(a0), atol=1e-7)


# ---------------------------------------------------------------- reference points
@pytest.mark.parametrize("pair", [(1, 3), (2, 4)])
def test_trot_reference_point_is_origin_on_zero_theta_contour(pair):
    s = QUAD.stance(*pair)
    a = s.reference_point()
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    assert abs(s.panel(a)[2]) < 1e-12


@pytest.mark.parametrize("pair, F_level, near", [((1, 3), 18.5, (0.0, 0.0)),
                                                 ((2, 4), 21.0, (0.0, 0.0)),
                                                 ((1, 3), 22.0, (0.3, 0.6)),
                                                 ((1, 2), 14.0, (0.3, 0.3))])
def test_reference_point_on_another_level(pair, F_level, near):
    s = QUAD.stance(*pair)
    a = s.reference_point(F_level=F_level, near=near)
    assert abs(s.F(a) - F_level) < 1e-10
    assert abs(s.panel(a)[2]) < 1e-10
    assert s.in_window(a)


def _level_branch(s, F_level, n=400):
    """Shapes of the level F = F_level inside the window, by root finding in alpha_j for each
    alpha_i (scipy's brentq on F itself: no flow, no level curve of the library)."""
    from scipy.optimize import brentq

    lim = s.limits()
    pts = []
    for ai in np.linspace(lim[0, 0], lim[0, 1], n):
        aj = np.linspace(lim[1, 0], lim[1, 1], 200)
        f = s.F(np.stack([np.full_like(aj, ai), aj], -1)) - F_level
        for k in np.nonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0)[0]:
            r = brentq(lambda x: float(s.F([ai, x])) - F_level, aj[k], aj[k + 1], xtol=1e-14)
            pts.append([ai, r])
    return np.array(pts)


def test_reference_point_on_a_level_whose_theta_zero_is_outside_the_window_raises():
    """S23 at F = 6: the theta-panel keeps one sign on the whole level set inside the window
    (checked on points found by root finding), so there is no reference shape there."""
    s = QUAD.stance(2, 3)
    pts = _level_branch(s, 6.0)
    assert len(pts) > 100
    th = s.panel(pts)[:, 2]
    assert np.all(th > 1e-3) or np.all(th < -1e-3)
    with pytest.raises(gg.LevelSetError, match="outside the swing window"):
        s.reference_point(F_level=6.0)


def test_reference_point_on_a_level_with_a_theta_zero_inside_is_that_zero():
    """S13 at F = 18.5: the root-found level set changes the theta-panel's sign inside the
    window, and the finder returns a shape there with theta-panel 0."""
    s = QUAD.stance(1, 3)
    pts = _level_branch(s, 18.5)
    th = s.panel(pts)[:, 2]
    assert th.min() < 0 < th.max()
    a = s.reference_point(F_level=18.5)
    assert s.in_window(a) and abs(s.F(a) - 18.5) < 1e-10 and abs(s.panel(a)[2]) < 1e-10
    # it is one of the sign changes of the root-found branch
    k = np.nonzero(np.sign(th[:-1]) != np.sign(th[1:]))[0]
    assert np.min(np.linalg.norm(pts[k] - a, axis=-1)) < 0.05


# ---------------------------------------------------------------- errors
def test_flow_from_a_singular_shape_raises():
    with pytest.raises(gg.SingularShapeError, match="singular"):
        FB12.flow([0.0, 0.0], 0.5)
    with pytest.raises(gg.SingularShapeError):
        FB12.level_set([0.0, 0.0])


@pytest.mark.parametrize("t", [3.0, -3.0])
def test_flow_on_a_separatrix_runs_into_a_saddle(t):
    """S23's level through (0.3, 0.3) is F = 4: the diagonal alpha_2 = alpha_3, which ends in the
    saddles at (pi/2, pi/2) and (-pi/2, -pi/2), 1.80 and 2.65 away along it."""
    s = QUAD.stance(2, 3)
    assert s.F([0.3, 0.3]) == pytest.approx(4.0, abs=1e-14)
    with pytest.raises(gg.SingularShapeError, match="0.3"):
        s.flow([0.3, 0.3], t)
    with pytest.raises(gg.SingularShapeError):
        integrate_stance(s, [0.3, 0.3], t, check_window=False)


def test_level_curve_on_a_separatrix_is_an_open_arc_between_the_saddles():
    """S23's level F = 4 through (0.3, 0.3) is the diagonal alpha_2 = alpha_3 (parallel legs),
    which runs into the saddles at (-pi/2, -pi/2) and (pi/2, pi/2): an open arc whose ends are
    those saddles, at arc lengths -+(pi/2 + 0.3) * sqrt(2) from the start (derived by hand).
    The flow stops where |grad F| = 1e-6, about 2.5e-7 short of each saddle."""
    s = QUAD.stance(2, 3)
    c = LevelCurve(s, [0.3, 0.3])
    assert not c.closed and c.period == np.inf
    lo, hi = c.ends
    assert lo == pytest.approx(-(PI / 2 + 0.3) * np.sqrt(2), abs=1e-6)
    assert hi == pytest.approx((PI / 2 - 0.3) * np.sqrt(2), abs=1e-6)
    sv = np.linspace(lo + 1e-3, hi - 1e-3, 11)
    pts = c(sv)
    np.testing.assert_allclose(pts[:, 0], pts[:, 1], atol=1e-12)  # stays on the diagonal
    np.testing.assert_allclose(pts, s.flow([0.3, 0.3], sv), atol=1e-10)
    with pytest.raises(gg.SingularShapeError, match="singular end"):
        c(hi + 0.1)
    with pytest.raises(gg.SingularShapeError):  # the flow itself stops at the saddle
        s.flow([0.3, 0.3], hi + 0.1)
    with pytest.raises(gg.SingularShapeError):
        integrate_stance(s, [0.3, 0.3], hi + 0.1, check_window=False)


def test_long_stance_leaving_the_swing_limits_raises():
    s = QUAD.stance(1, 3)
    lo, hi = s.level_set([0.0, 0.0]).window
    with pytest.raises(gg.SwingLimitError, match="arc length"):
        integrate_stance(s, [0.0, 0.0], 1.2 * hi)
    with pytest.raises(gg.SwingLimitError, match="-2.5"):
        integrate_stance(s, [0.0, 0.0], -2.5)


def test_stance_from_outside_the_window_raises():
    with pytest.raises(gg.SwingLimitError, match="1.7"):
        integrate_stance(QUAD.stance(1, 3), [1.7, 0.0], 0.3)


@pytest.mark.parametrize("bad", [[np.nan, 0.0], [0.0, np.inf], [0.1, 0.2, 0.3], [[0.1]]])
def test_flows_reject_bad_shapes(bad):
    s = QUAD.stance(1, 3)
    with pytest.raises(gg.ShapeInputError):
        s.flow(bad, 0.5)
    with pytest.raises(gg.ShapeInputError):
        integrate_stance(s, bad, 0.5)
    with pytest.raises(gg.ShapeInputError):
        s.level_set(bad)


def test_level_curve_needs_one_start_shape():
    with pytest.raises(gg.ShapeInputError, match=r"\(2, 2\)"):
        gg.LevelCurve(QUAD.stance(1, 3), [[0.1, 0.2], [0.3, 0.1]])


@pytest.mark.parametrize("t", [np.nan, np.inf])
def test_flows_reject_non_finite_arc_length(t):
    s = QUAD.stance(1, 3)
    with pytest.raises(gg.ShapeInputError):
        s.flow([0.0, 0.0], t)
    with pytest.raises(gg.ShapeInputError):
        integrate_stance(s, [0.0, 0.0], t)
    with pytest.raises(gg.ShapeInputError):
        s.level_set([0.2, 0.1])(np.array([0.0, t]))


def test_reference_point_unreachable_level_raises():
    with pytest.raises(gg.LevelSetError, match="30"):
        QUAD.stance(1, 3).reference_point(F_level=30.0)


def test_reference_point_on_an_open_arc_is_found_along_the_arc():
    """On S23's diagonal arc the whole arc is the theta-panel's zero set; from (0.3, 0.3) the
    finder returns a point of the diagonal with theta-panel 0."""
    s = QUAD.stance(2, 3)
    a = s.reference_point(near=(0.3, 0.3))
    assert abs(a[0] - a[1]) < 1e-10 and abs(s.panel(a)[2]) < 1e-10


# ---------------------------------------------------------------- messages name what to change
_S13 = QUAD.stance(1, 3)
_CURVE = _S13.level_set([0.2, 0.1])
FLOW_MESSAGES = [
    (lambda: _S13.flow([0.0, 0.0], 401.0), gg.InputRangeError,
     r"^a flow time of 401 is beyond the limit of 400 \(arc length\); for a closed level curve"),
    (lambda: _S13.flow([0.0, 0.0], [1.0, -500.0]), gg.InputRangeError, r"^a flow time of 500 "),
    (lambda: _S13.flow([0.0, 0.0], [1.0, -400.0, 420.0]), gg.InputRangeError,
     r"^a flow time of 420 "),
    (lambda: integrate_stance(_S13, [0.0, 0.0], -400.5, check_window=False), gg.InputRangeError,
     r"^a flow time of 400.5 is beyond"),
    (lambda: gg.flow("S13", [0.0, 0.0], 0.1), gg.ShapeInputError,
     r"^stance must be a StancePair \(e.g. system.stance\(1, 3\)\); got str$"),
    (lambda: gg.LevelCurve(None, [0.0, 0.0]), gg.ShapeInputError, r"^stance must be a StancePair"),
    (lambda: integrate_stance(1, [0.0, 0.0], 0.1), gg.ShapeInputError, r"^stance must be"),
    (lambda: gg.reference_point([], near=(0.0, 0.0)), gg.ShapeInputError, r"^stance must be"),
    (lambda: gg.mechanics.contours.level_contours("S13"), gg.ShapeInputError, r"^stance must be"),
    (lambda: gg.LevelCurve(_S13, [[0.1, 0.2], [0.3, 0.1]]), gg.ShapeInputError,
     r"^LevelCurve needs one start shape, shaped \(2,\); got \(2, 2\)$"),
    (lambda: _CURVE.check_arc([0.0, 0.1], [0.1, 0.2, 0.3]), gg.ShapeInputError,
     r"^the arc ends s_a and s_b must broadcast to one shape; got shapes \(2,\) and \(3,\)$"),
    (lambda: _CURVE.check_arc([np.nan], 0.1), gg.ShapeInputError, r"^s_a must be finite"),
    (lambda: _CURVE.check_arc(0.0, "x"), gg.ShapeInputError, r"^s_b must"),
    (lambda: _CURVE.check_arc(0.0, 1e3), gg.SwingLimitError,
     r"^the stance path of S13 over arc lengths \[0, 1000\] from \[0.2 0.1\] leaves the swing "
     r"limits"),
    (lambda: _CURVE.check_arc(0.0, -1e3, what="swing"), gg.SwingLimitError, r"^the swing path"),
    (lambda: _CURVE.points(0), gg.InputRangeError, r"^n must be between 1 and 100000"),
    (lambda: _CURVE(np.array([0.0, np.inf])), gg.ShapeInputError, r"^s must be finite"),
    (lambda: integrate_stance(_S13, [[0.0, 0.0]], 0.1), gg.ShapeInputError,
     r"^integrate_stance needs one start shape \(2,\) and one pose \(3,\); got shapes \(1, 2\), "
     r"\(3,\)$"),
    (lambda: integrate_stance(_S13, [0.0, 0.0], 0.1, g0=[[0.0, 0.0, 0.0]]), gg.ShapeInputError,
     r"^integrate_stance needs one start shape"),
    (lambda: integrate_stance(_S13, [0.0, 0.0], [0.1, 0.2]), gg.ShapeInputError,
     r"^t must be one number"),
    (lambda: integrate_stance(_S13, [0.0, 0.0], 0.1, n_eval=1), gg.InputRangeError,
     r"^n_eval must be between 2 and 100000"),
    (lambda: _S13.reference_point(near=[[0.0, 0.0]]), gg.ShapeInputError,
     r"^near must be one shape, shaped \(2,\); got \(1, 2\)$"),
    (lambda: _S13.reference_point(near=[np.pi / 4, np.pi / 4]), gg.SingularShapeError,
     r"^near = \[0.785398 0.785398\] is \(next to\) a singular shape of S13"),
    (lambda: _S13.reference_point(F_level=[1.0, 2.0]), gg.ShapeInputError,
     r"^F_level must be one number"),
    (lambda: _S13.reference_point(F_level=30.0), gg.LevelSetError,
     r"^S13: no shape near \[0. 0.\] reaches the level F = 30; choose a level between"),
    (lambda: gg.mechanics.levelcurve.project_to_level(_S13, [0.1], 20.0), gg.ShapeInputError, r"^alpha must"),
    (lambda: gg.mechanics.levelcurve.project_to_level(_S13, [0.1, 0.2], "x"), gg.ShapeInputError, r"^F0 must"),
]


@pytest.mark.parametrize("k", range(len(FLOW_MESSAGES)))
def test_each_bad_argument_of_the_flows_gets_its_named_error_and_message(k):
    call, cls, pattern = FLOW_MESSAGES[k]
    with pytest.raises(cls, match=pattern):
        call()


def test_flow_time_limit_is_inclusive(monkeypatch):
    assert gg.mechanics.flows.MAX_FLOW == 400.0  # the number on the API page (book/api.md)
    monkeypatch.setattr(gg.mechanics.flows, "MAX_FLOW", 2.5)
    np.testing.assert_allclose(_S13.flow([0.2, 0.1], [2.5, -2.5]), _CURVE([2.5, -2.5]),
                               atol=1e-10)
    integrate_stance(_S13, [0.2, 0.1], -2.5, check_window=False)
    with pytest.raises(gg.InputRangeError, match="limit of 2.5"):
        _S13.flow([0.2, 0.1], 2.5 + 1e-9)
    with pytest.raises(gg.InputRangeError, match="limit of 2.5"):
        integrate_stance(_S13, [0.2, 0.1], -2.5 - 1e-9, check_window=False)


def test_flows_of_no_start_shapes_are_empty():
    assert _S13.flow(np.zeros((0, 2)), [0.1, 0.2]).shape == (0, 2, 2)
    assert _S13.flow(np.zeros((3, 0, 2)), 0.1).shape == (3, 0, 2)


def test_a_huge_arc_length_on_a_closed_curve_stays_on_it():
    pts = _CURVE(np.array([1e9, -1e12]))
    np.testing.assert_allclose(_S13.F(pts), _S13.F([0.2, 0.1]), atol=1e-9)


# ------------------------------------------------------------------ mutation survivors
# Tests written against the survivors of the mutation session (nox -s mutation -- flows).

def test_reference_point_returns_the_zero_of_the_theta_panel_nearest_to_near():
    """Two zeros of the theta-panel on one level of the bound pair S12: the diagonal shapes
    (a, a) and (-a, -a) on that level (found here by bisection along the diagonal); from a
    ``near`` beside either one, that one is returned."""
    from scipy.optimize import brentq


    st = gg.rigid_quadruped().stance(1, 2)
    level = float(st.F(np.array([0.028, 1.081])))
    a = brentq(lambda t: float(st.F(np.array([t, t]))) - level, 0.0, PI / 2, xtol=1e-14)
    for root in (np.array([a, a]), np.array([-a, -a])):
        assert abs(st.panel(root)[2]) < 1e-9 and st.in_window(root)
        for off in ([0.05, -0.05], [-0.04, 0.06]):
            got = contours.reference_point(st, F_level=level, near=root + off)
            assert np.allclose(got, root, atol=1e-9)
            assert abs(st.F(got) - level) < 1e-9


def _window_grid(st, grid):
    """The ``grid x grid`` sample of the swing window that level_contours uses, ``(g, g, 2)``."""
    lim = st.limits()
    g1, g2 = np.linspace(*lim[0], grid), np.linspace(*lim[1], grid)
    return np.stack(np.meshgrid(g1, g2, indexing="ij"), -1)


def _F_range_on_grid(st, grid):
    """Smallest and largest F on that sample (the span level_contours spaces its levels in)."""
    F = st.F(_window_grid(st, grid))
    return float(F.min()), float(F.max())


def _grid_crossings(st, level, grid):
    """Points where F - level changes sign along the grid's edges (linear interpolation)."""
    A = _window_grid(st, grid)
    D = st.F(A) - level
    out = []
    for ax in (0, 1):
        d0 = D[:-1] if ax == 0 else D[:, :-1]
        d1 = D[1:] if ax == 0 else D[:, 1:]
        a0 = A[:-1] if ax == 0 else A[:, :-1]
        a1 = A[1:] if ax == 0 else A[:, 1:]
        m = np.sign(d0) * np.sign(d1) < 0
        t = (d0 / (d0 - d1))[m][:, None]
        out.append(a0[m] + t * (a1[m] - a0[m]))
    return np.concatenate(out)


@pytest.mark.parametrize("pair", [(1, 3), (1, 2)])
def test_level_contours_trace_every_piece_of_each_level_once(pair):

    st = gg.rigid_quadruped().stance(*pair)
    n_levels, grid = 5, 15
    c = contours.level_contours(st, n_levels=n_levels, n_points=300, grid=grid)
    lim = st.limits()
    assert c.name == st.name and np.array_equal(c.limits, lim)
    # the levels: evenly spaced inside the range of F on the grid x grid sample
    want = np.linspace(*_F_range_on_grid(st, grid), n_levels + 2)[1:-1]
    assert set(np.round(c.levels, 9)) <= set(np.round(want, 9)) and len(set(c.levels)) >= 3
    h = float(np.max((lim[:, 1] - lim[:, 0]) / (grid - 1)))
    for level in sorted(set(c.levels)):
        lines = [ln for ln, lv in zip(c.lines, c.levels) if lv == level]
        pts = np.concatenate(lines)
        assert np.abs(st.F(pts) - level).max() < 1e-9
        assert np.all(pts >= lim[:, 0] - 1e-12) and np.all(pts <= lim[:, 1] + 1e-12)
        # every grid crossing of the level lies next to a traced line (but for a piece that
        # only clips a corner of the window, shorter than the traced points' spacing) ...
        x = _grid_crossings(st, level, grid)
        corners = np.array([[a, b] for a in lim[0] for b in lim[1]])
        x = x[np.min(np.linalg.norm(x[:, None] - corners[None], axis=-1), axis=1) > 2 * h]
        d = np.min(np.linalg.norm(x[:, None] - pts[None], axis=-1), axis=1)
        assert d.max() < h
        # ... and no piece is traced twice: two lines of one level share at most the point
        # where a closed curve's trace starts and ends (the seam of its clipped runs)
        for i in range(len(lines)):
            for j in range(i + 1, len(lines)):
                dij = np.linalg.norm(lines[i][:, None] - lines[j][None], axis=-1)
                assert np.count_nonzero(dij.min(axis=1) < 1e-9) <= 1
    crit = [cp.alpha for cp in st.critical_points() if cp.in_window]
    assert np.allclose(np.sort(c.singular, axis=0), np.sort(np.reshape(crit, (-1, 2)), axis=0))


def test_flow_of_many_start_shapes_is_each_start_flowed():
    """A (k, 2) batch of starts and m times give (k, m, 2): start by start, the single flow."""
    s = QUAD.stance(1, 3)
    starts = np.array([[0.1, -0.2], [0.3, 0.2], [-0.25, 0.05]])
    t = np.array([0.0, 0.4, -0.7])
    out = s.flow(starts, t)
    assert out.shape == (3, 3, 2)
    for k, a in enumerate(starts):
        np.testing.assert_allclose(out[k], s.flow(a, t), atol=1e-12)
    assert s.flow(np.zeros((0, 2)), t).shape == (0, 3, 2)


@pytest.mark.parametrize("kw, name", [({"n_levels": 0}, "n_levels"), ({"n_points": 1}, "n_points"),
                                      ({"grid": 1}, "grid")])
def test_contour_counts_below_their_minimum_are_refused_by_name(kw, name):

    with pytest.raises(gg.InputRangeError, match=rf"^{name} must be between \d+ and"):
        contours.check_contour_counts(**{"n_levels": 4, "n_points": 50, "grid": 21, **kw})


def test_reference_point_on_an_open_separatrix_arc():
    """S13's level F = 8 runs through the saddles of F (a separatrix, an open arc). From a
    start off the theta-panel's zero set, the finder walks the arc between its ends and
    returns the zero in the window: the diagonal shape (a, a) with F = 8, found here by
    bisection along the diagonal."""
    from scipy.optimize import brentq


    st = QUAD.stance(1, 3)
    saddle = [c for c in st.critical_points() if c.kind == "saddle"][0]
    assert saddle.F == pytest.approx(8.0, abs=1e-9)
    start = levelcurve.project_to_level(st, np.array([0.3, -0.4]), 8.0, steps=30)
    assert not LevelCurve(st, start).closed and abs(st.panel(start)[2]) > 0.1
    a = brentq(lambda t: float(st.F(np.array([t, t]))) - 8.0, -PI / 2, 0.0, xtol=1e-15)
    got = contours.reference_point(st, F_level=8.0, near=[0.3, -0.4])
    assert np.allclose(got, [a, a], atol=1e-9)
    assert abs(st.panel(got)[2]) < 1e-10


# ------------------------------------------------- the swing-window search (mutation survivors)


def _line(direction):
    d = np.asarray(direction, float)
    return lambda s: np.atleast_1d(s)[:, None] * d


def test_arc_window_of_an_open_arc_ends_at_the_swing_limits():
    st = QUAD.stance(1, 3)
    lim = st.limits()
    lo, hi = gg.mechanics.levelcurve.arc_window(_line((1.0, 0.0)), st, np.zeros(2), ends=(-5.0, 5.0))
    assert lo == pytest.approx(lim[0, 0], abs=1e-12)
    assert hi == pytest.approx(lim[0, 1], abs=1e-12)
    # an arc that stays inside is bounded by its own ends
    assert gg.mechanics.levelcurve.arc_window(_line((0.0, 1.0)), st, np.zeros(2), ends=(-0.25, 0.5)) == (
        -0.25, 0.5)
    # a start outside the window has no window
    assert gg.mechanics.levelcurve.arc_window(_line((1.0, 0.0)), st, lim[:, 1] + 0.1, ends=(-1, 1)) == (0, 0)


def test_arc_window_of_a_closed_curve_is_its_first_exits_either_way():
    st = QUAD.stance(1, 3)
    lim = st.limits()

    def circle(r):
        return lambda s: r * np.stack([np.cos(np.atleast_1d(s)), np.sin(np.atleast_1d(s))],
                                      -1) - (r, 0.0)

    small = gg.mechanics.levelcurve.arc_window(circle(0.3), st, np.zeros(2), period=2 * PI)
    assert small == (-np.inf, np.inf)
    r = 2.0                         # leaves the window at alpha_2 = +-lim, back after a period
    lo, hi = gg.mechanics.levelcurve.arc_window(circle(r), st, np.zeros(2), period=2 * PI)
    assert hi == pytest.approx(np.arcsin(lim[1, 1] / r), abs=1e-12)
    assert lo == pytest.approx(np.arcsin(lim[1, 0] / r), abs=1e-12)


def test_contour_counts_accept_their_minimum_of_two_points():
    assert gg.mechanics.contours.check_contour_counts(1, 2, 2) == (1, 2, 2)
    with pytest.raises(gg.InputRangeError, match="n_points"):
        gg.mechanics.contours.check_contour_counts(1, 1, 2)


def test_flow_of_no_start_checks_its_times_by_name():
    with pytest.raises(gg.ShapeInputError, match=r"\bt\b"):
        gg.flow(QUAD.stance(1, 3), np.zeros((0, 2)), np.nan)


def test_a_batch_of_flows_is_each_start_flowed_alone_bit_for_bit():
    st = QUAD.stance(1, 3)
    starts = np.array([[0.0, 0.0], [0.3, -0.5]])
    t = np.array([0.2, -0.4])
    batch = gg.flow(st, starts, t)
    assert np.array_equal(batch, np.stack([gg.flow(st, a, t) for a in starts]))


def test_integrate_stance_names_a_start_outside_the_window():
    st = QUAD.stance(1, 3)
    with pytest.raises(gg.SwingLimitError, match=r"\bstart shape\b"):
        integrate_stance(st, st.limits()[:, 1] + 0.1, 0.5)


def test_a_level_curve_that_never_closes_says_so(monkeypatch):
    monkeypatch.setattr(gg.mechanics.levelcurve, "_PIECE", 0.05)
    monkeypatch.setattr(gg.mechanics.levelcurve, "_MAX_ARC", 0.1)
    with pytest.raises(gg.SingularShapeError, match=r"\bneither closed nor met a singular shape\b"):
        LevelCurve(gg.rigid_quadruped().stance(1, 3), (0.3, -0.5))


def test_contour_levels_near_a_saddle_are_skipped():
    st = QUAD.stance(1, 3)          # saddles at F = 8; over the window F runs from 4 to 23.3
    saddle_F = {round(c.F, 9) for c in st.critical_points_cached() if c.kind == "saddle"}
    assert saddle_F == {8.0}
    fmin, fmax = _F_range_on_grid(st, 41)
    span = fmax - fmin
    for n in (4, 9):                # each has one evenly spaced level within 1 % of F = 8
        assert np.min(np.abs(np.linspace(fmin, fmax, n + 2) - 8.0)) < 0.01 * span
        c = gg.mechanics.contours.level_contours(st, n_levels=n, n_points=50, grid=41)
        assert len(set(c.levels)) == n - 1, (n, set(c.levels))
        assert np.min(np.abs(np.asarray(c.levels) - 8.0)) >= 0.01 * span


def test_integrate_stance_names_a_bad_start_pose():
    with pytest.raises(gg.ShapeInputError, match=r"\bg0\b"):
        integrate_stance(QUAD.stance(1, 3), [0.0, 0.0], 0.3, g0=[np.nan, 0.0, 0.0])


def test_a_level_curve_solved_in_short_pieces_is_the_same_curve(monkeypatch):
    st = QUAD.stance(1, 3)
    whole = LevelCurve(st, (0.3, -0.5))
    monkeypatch.setattr(gg.mechanics.levelcurve, "_PIECE", 0.7)   # many restarts round one period
    pieces = LevelCurve(st, (0.3, -0.5))
    assert pieces.period == pytest.approx(whole.period, rel=0, abs=1e-9)
    s = np.linspace(0.0, whole.period, 97)
    assert np.abs(pieces(s) - whole(s)).max() < 1e-9


def test_points_of_an_open_arc_run_from_end_to_end():
    c = LevelCurve(QUAD.stance(2, 3), [0.3, 0.3])      # the diagonal between two saddles
    pts = c.points(10)
    assert pts.shape == (11, 2)
    np.testing.assert_allclose(pts[[0, -1]], c(np.array(c.ends)), atol=0)


def test_a_level_curve_that_wraps_the_torus_shifts_by_one_turn_per_period():
    # on this body alpha_3 runs once round its level curve: curve(s + P) = curve(s) - (0, 2 pi)
    from geogait.mobility.metrics import Body

    st = Body(0.5, 0.5, -PI / 6).system().stance(1, 3)
    c = LevelCurve(st, (0.0, 0.0))
    assert c.closed
    np.testing.assert_allclose(c._shift, [0.0, -2 * PI], atol=0)
    s = np.linspace(0.0, 1.0, 5)
    np.testing.assert_allclose(c(s + c.period) - c(s), np.broadcast_to(c._shift, (5, 2)),
                               atol=1e-9)


def test_contours_list_their_singular_shapes_as_points():
    c = gg.mechanics.contours.level_contours(QUAD.stance(1, 2), n_levels=2, n_points=20, grid=21)
    assert c.singular.ndim == 2 and c.singular.shape[1] == 2


def test_a_flow_time_beyond_the_limit_says_to_reduce_it_modulo_the_period():
    with pytest.raises(gg.InputRangeError, match=r"\bmodulo its period$"):
        QUAD.stance(1, 3).flow([0.0, 0.0], 2 * gg.mechanics.flows.MAX_FLOW)


def test_a_contour_level_just_beyond_one_percent_of_a_saddle_is_kept():
    st = QUAD.stance(1, 3)          # saddle at F = 8, window F from 4 to 23.31: span 19.31
    fmin, fmax = _F_range_on_grid(st, 41)
    span = fmax - fmin
    c = gg.mechanics.contours.level_contours(st, n_levels=31, n_points=20, grid=41)
    near = np.min(np.abs(np.asarray(c.levels) - 8.0))
    assert 0.0105 * span < near < 0.0135 * span   # 1.16 % of the span away: kept
