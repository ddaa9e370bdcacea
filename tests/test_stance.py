"""One stance pair (geogait.mechanics.stance): F, the connection, the unit flow field, singular shapes, panels.

Expected values are derived independently of the library:

* critical points of ``F = |c + u_i - u_j|^2`` (``c`` the hip offset, ``u_k`` the leg vectors)
  with ``d != 0`` need ``u_i`` and ``u_j`` both parallel to ``d``, hence to ``c``; so the leg
  angles are ``arg c`` or ``arg c + pi`` (four points: a maximum, a minimum, two saddles);
* the panel is checked against the derivative of the closed-form holonomy along the flow;
* symmetries are measured on a grid in ``[-pi/2, pi/2]^2`` off the singular shapes.
"""

from __future__ import annotations

import numpy as np
import pytest

import geogait as gg

RNG = np.random.default_rng(7)
PI = np.pi
QUAD_PAIRS = [(1, 3), (2, 4), (1, 2), (3, 4), (2, 3), (1, 4)]
STANCES = {"four-bar S12": gg.four_bar().stance(1, 2)}
STANCES.update({f"quadruped S{i}{j}": gg.rigid_quadruped().stance(i, j) for i, j in QUAD_PAIRS})
FLIP = np.array([[0.0, 1.0], [-1.0, 0.0]])  # rotates a vector clockwise by 90 degrees


def regular_shapes(s, n=40, margin=1e-2, lo=-PI / 2, hi=PI / 2):
    """``n`` random shapes in the window with ``|grad F| > margin`` (off the singular shapes)."""
    a = RNG.uniform(lo, hi, (4 * n, 2))
    return a[np.linalg.norm(s.grad_F(a), axis=-1) > margin][:n]


def grid(n=41):
    g = np.linspace(-PI / 2, PI / 2, n)
    return np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)


def wrapped(a):
    return np.mod(np.asarray(a) + PI, 2 * PI) - PI


def analytic_critical_points(s):
    """The four critical points with feet apart, from the parallel-legs argument (module doc)."""
    (li, lj) = s.legs
    c = np.array(li.hip[:2]) - np.array(lj.hip[:2])
    ang = np.arctan2(c[1], c[0])
    out = {}
    for si in (1, -1):
        for sj in (1, -1):
            psi_i = ang + (0.0 if si > 0 else PI)
            psi_j = ang + (0.0 if sj > 0 else PI)
            alpha = wrapped(np.array([psi_i - li.hip[2], psi_j - lj.hip[2]]))
            # d = c + (si L_i - sj L_j) c_hat; the max has si = +1, sj = -1, the min the reverse
            kind = {(1, -1): "maximum", (-1, 1): "minimum"}.get((si, sj), "saddle")
            F = (np.linalg.norm(c) + si * li.length - sj * lj.length) ** 2
            out.setdefault(kind, []).append((alpha, F))
    return out


# ---------------------------------------------------------------- F and its derivatives
@pytest.mark.parametrize("name", STANCES)
def test_F_is_squared_distance_of_the_pinned_feet(name):
    s = STANCES[name]
    a = RNG.uniform(-PI, PI, (20, 2))
    full = np.zeros((20, s.system.n_legs))
    full[:, s.pair[0] - 1], full[:, s.pair[1] - 1] = a[:, 0], a[:, 1]
    feet = s.system.foot_positions(full)
    d = feet[:, s.pair[0] - 1] - feet[:, s.pair[1] - 1]
    np.testing.assert_allclose(s.F(a), np.sum(d * d, -1), rtol=1e-14, atol=1e-13)


@pytest.mark.parametrize("name", STANCES)
def test_grad_F_matches_central_differences(name):
    s, h = STANCES[name], 1e-6
    a = RNG.uniform(-PI, PI, (20, 2))
    fd = np.stack([(s.F(a + h * e) - s.F(a - h * e)) / (2 * h) for e in np.eye(2)], -1)
    np.testing.assert_allclose(s.grad_F(a), fd, rtol=0, atol=1e-7)


@pytest.mark.parametrize("name", STANCES)
def test_hess_F_matches_second_differences_of_F(name):
    s, h = STANCES[name], 1e-3
    a = RNG.uniform(-PI, PI, (20, 2))
    e = np.eye(2) * h
    H = np.empty((20, 2, 2))
    for m in range(2):
        for n in range(2):
            H[:, m, n] = (s.F(a + e[m] + e[n]) - s.F(a + e[m] - e[n]) - s.F(a - e[m] + e[n])
                          + s.F(a - e[m] - e[n])) / (4 * h * h)
    np.testing.assert_allclose(s.hess_F(a), H, rtol=0, atol=2e-5)


def test_four_bar_F_at_origin_is_16_by_hand():
    # feet at (2, 0) and (-2, 0): distance 4, F = 16
    assert gg.four_bar().stance(1, 2).F([0.0, 0.0]) == pytest.approx(16.0, abs=1e-14)


# ---------------------------------------------------------------- Pfaffian and connection
@pytest.mark.parametrize("name", STANCES)
def test_connection_satisfies_pfaffian_along_the_flow_field(name):
    s = STANCES[name]
    a = regular_shapes(s)
    ad = s.flow_field(a)
    xi = -np.einsum("nij,nj->ni", s.connection(a), ad)
    res = np.einsum("nij,nj->ni", s.pfaffian(a), np.concatenate([xi, ad], -1))
    assert s.connection(a).shape == (len(a), 3, 2)
    assert s.pfaffian(a).shape == (len(a), 4, 5)
    assert np.max(np.abs(res)) < 1e-12


@pytest.mark.parametrize("name", STANCES)
def test_pfaffian_cannot_be_met_off_the_level_set(name):
    """Moving along grad F changes the foot distance, so no body velocity keeps both feet pinned."""
    s = STANCES[name]
    a = regular_shapes(s, n=10)
    ad = s.grad_F(a) / np.linalg.norm(s.grad_F(a), axis=-1, keepdims=True)
    xi = -np.einsum("nij,nj->ni", s.connection(a), ad)
    res = np.einsum("nij,nj->ni", s.pfaffian(a), np.concatenate([xi, ad], -1))
    assert np.min(np.linalg.norm(res, axis=-1)) > 1e-3


def test_pfaffian_rows_are_translational_rows_of_the_jacobians():
    s = gg.rigid_quadruped().stance(2, 4)
    a = np.array([0.3, -0.8])
    J = s.jacobians(a)
    np.testing.assert_array_equal(s.pfaffian(a), np.r_[J[0, :2], J[1, :2]])


# ---------------------------------------------------------------- unit flow field
@pytest.mark.parametrize("name", STANCES)
def test_flow_field_is_unit_tangent_and_grad_rotated_clockwise(name):
    s = STANCES[name]
    a = regular_shapes(s)
    u, g = s.flow_field(a), s.grad_F(a)
    np.testing.assert_allclose(np.linalg.norm(u, axis=-1), 1.0, atol=1e-14)
    assert np.max(np.abs(np.sum(u * g, -1))) < 1e-12 * np.max(np.abs(g))
    expected = (FLIP @ g[..., None])[..., 0] / np.linalg.norm(g, axis=-1, keepdims=True)
    np.testing.assert_allclose(u, expected, atol=1e-14)
    # clockwise by 90 degrees: the 2-D cross product grad x u is negative
    assert np.all(g[:, 0] * u[:, 1] - g[:, 1] * u[:, 0] < 0)


@pytest.mark.parametrize("name, center", [("four-bar S12", (0.0, 0.0)),
                                          ("quadruped S13", (PI / 4, PI / 4))])
def test_flow_field_circulates_anticlockwise_around_the_maximum(name, center):
    s = STANCES[name]
    center = np.array(center)
    for r in (1e-3, 0.1, 0.3):
        ang = np.linspace(0, 2 * PI, 24, endpoint=False)
        rel = r * np.stack([np.cos(ang), np.sin(ang)], -1)
        u = s.flow_field(center + rel)
        assert np.all(rel[:, 0] * u[:, 1] - rel[:, 1] * u[:, 0] > 0)


# ---------------------------------------------------------------- critical points
@pytest.mark.parametrize("name", STANCES)
def test_nondegenerate_critical_points_match_analytic_locations(name):
    s = STANCES[name]
    expected = analytic_critical_points(s)
    cps = s.critical_points()
    found = {}
    for c in cps:
        H = s.hess_F(c.alpha)
        if np.min(np.abs(np.linalg.eigvalsh(H))) < 1e-6:
            continue  # degenerate minimum (feet coincide); see the test below
        assert np.linalg.norm(s.grad_F(c.alpha)) < 1e-10
        found.setdefault(c.kind, []).append(c)
    for kind, pts in expected.items():
        for alpha, F in pts:
            if kind == "minimum" and F < 1e-20:
                continue  # the d = 0 case is degenerate
            match = [c for c in found.get(kind, []) if np.max(np.abs(wrapped(c.alpha - alpha))) < 1e-10]
            assert len(match) == 1, (kind, alpha, [c.alpha for c in cps])
            assert match[0].F == pytest.approx(F, abs=1e-10)


@pytest.mark.parametrize("name", STANCES)
def test_critical_point_kind_agrees_with_hessian_and_with_F_on_a_ring(name):
    s = STANCES[name]
    ang = np.linspace(0, 2 * PI, 32, endpoint=False)
    ring = 1e-3 * np.stack([np.cos(ang), np.sin(ang)], -1)
    for c in s.critical_points():
        dF = s.F(c.alpha + ring) - s.F(c.alpha)
        by_ring = "minimum" if np.all(dF > 0) else "maximum" if np.all(dF < 0) else "saddle"
        assert c.kind == by_ring, (c, dF)
        ev = np.linalg.eigvalsh(s.hess_F(c.alpha))
        if np.min(np.abs(ev)) > 1e-6:
            by_hess = "maximum" if np.all(ev < 0) else "minimum" if np.all(ev > 0) else "saddle"
            assert c.kind == by_hess
        assert c.F == pytest.approx(float(s.F(c.alpha)), abs=1e-12)
        assert c.in_window == bool(s.in_window(c.alpha))


def test_four_bar_only_in_window_singular_shape_is_the_maximum_at_origin():
    cps = [c for c in gg.four_bar().stance(1, 2).critical_points() if c.in_window]
    assert len(cps) == 1
    (c,) = cps
    assert c.kind == "maximum"
    np.testing.assert_allclose(c.alpha, 0.0, atol=1e-10)
    assert c.F == pytest.approx(16.0, abs=1e-10)  # feet at (2, 0) and (-2, 0)


def test_s13_maximum_at_quarter_pi_with_analytic_value():
    """Hips (1, 1) and (-1, -1) are 2 sqrt 2 apart; both legs along (1, 1)/sqrt 2 (alpha = pi/4)
    add 1 each, so the feet are 2 sqrt 2 + 2 apart and F = (2 sqrt 2 + 2)^2 = 12 + 8 sqrt 2."""
    s = gg.rigid_quadruped().stance(1, 3)
    (c,) = [c for c in s.critical_points() if c.kind == "maximum"]
    np.testing.assert_allclose(c.alpha, [PI / 4, PI / 4], atol=1e-10)
    assert c.F == pytest.approx(12 + 8 * np.sqrt(2), abs=1e-10)
    assert c.in_window


def test_critical_points_survive_independent_newton_refinement():
    s = gg.rigid_quadruped().stance(1, 3)
    for c in s.critical_points():
        p = c.alpha.copy()
        for _ in range(5):
            p = p - np.linalg.solve(s.hess_F(p), s.grad_F(p))
        assert np.max(np.abs(p - c.alpha)) < 1e-10


@pytest.mark.parametrize("pair, corner", [((2, 3), (PI / 2, -PI / 2)), ((1, 4), (-PI / 2, PI / 2))])
def test_degenerate_minimum_at_window_corner_is_located_and_in_window(pair, corner):
    s = gg.rigid_quadruped().stance(*pair)
    (c,) = [c for c in s.critical_points() if c.kind == "minimum"]
    assert np.max(np.abs(c.alpha - corner)) < 1e-10
    assert np.linalg.norm(s.grad_F(c.alpha)) < 1e-10
    assert c.in_window


# ---------------------------------------------------------------- the panel
@pytest.mark.parametrize("name", ["four-bar S12", "quadruped S13", "quadruped S24",
                                  "quadruped S23"])
def test_panel_is_derivative_of_closed_form_holonomy_along_the_flow(name):
    s, h = STANCES[name], 1e-5
    for a in regular_shapes(s, n=4, margin=0.5):
        fd = (s.stance_displacement(a, s.flow(a, h), check=False)
              - s.stance_displacement(a, s.flow(a, -h), check=False)) / (2 * h)
        np.testing.assert_allclose(s.panel(a), fd, atol=1e-6)


def test_panel_at_singular_shape_raises_unless_nan_requested():
    s = gg.four_bar().stance(1, 2)
    with pytest.raises(gg.SingularShapeError, match=r"\[0\. 0\.\]"):
        s.panel([0.0, 0.0])
    with pytest.raises(gg.SingularShapeError):
        s.flow_field(np.array([[0.3, 0.2], [0.0, 0.0]]))
    out = s.panel(np.array([[0.3, 0.2], [0.0, 0.0]]), on_singular="nan")
    assert np.all(np.isfinite(out[0])) and np.all(np.isnan(out[1]))
    with pytest.raises(gg.UnknownNameError, match="raise, nan"):
        s.flow_field([0.0, 0.0], on_singular="ignore")


def _symmetry_errors(s, transform):
    """Max of ``|P(a) - P(T a)|`` and ``|P(a) + P(T a)|`` per row, on a regular grid."""
    a = grid()
    ok = (np.linalg.norm(s.grad_F(a), axis=-1) > 1e-3) & (
        np.linalg.norm(s.grad_F(transform(a)), axis=-1) > 1e-3)
    a = a[ok]
    p, q = s.panel(a), s.panel(transform(a))
    return np.max(np.abs(p - q), 0), np.max(np.abs(p + q), 0)


def swap(a):
    return a[..., ::-1]


def anti_swap(a):
    return -a[..., ::-1]


def test_four_bar_panels_about_the_diagonal_as_the_paper_says():
    """Sec. II-C: x and y panels symmetric, theta panel skew-symmetric about alpha_1 = alpha_2.

    All three hold (measured to ~1e-15)."""
    even, odd = _symmetry_errors(STANCES["four-bar S12"], swap)
    assert even[0] < 1e-12 and even[1] < 1e-12  # x and y: P(a2, a1) = P(a1, a2)
    assert odd[2] < 1e-12  # theta: P(a2, a1) = -P(a1, a2)


def test_four_bar_panels_about_the_antidiagonal():
    """Sec. II-C: x and y panels symmetric about alpha_1 = -alpha_2.

    Only the x claim holds.  The y panel is *skew*-symmetric there,
    ``y(-a2, -a1) = -y(a1, a2)``: the paper's claim is violated by up to 1.41 (twice the
    panel's largest value), so it holds only for ``|y|``.  The theta panel (no claim in the
    paper) is symmetric about this axis."""
    even, odd = _symmetry_errors(STANCES["four-bar S12"], anti_swap)
    assert even[0] < 1e-12  # x: symmetric, as claimed
    assert odd[1] < 1e-12 and even[1] > 1.0  # y: odd, not even as claimed
    assert even[2] < 1e-12  # theta: symmetric


@pytest.mark.parametrize("name", ["quadruped S13", "quadruped S24"])
def test_trot_pair_panels_about_the_diagonal(name):
    """S13 and S24 keep the four-bar's diagonal symmetries: x and y even, theta odd
    under ``alpha_i <-> alpha_j``; about the antidiagonal none of the three rows is even or odd
    (measured violations >= 0.25)."""
    s = STANCES[name]
    even, odd = _symmetry_errors(s, swap)
    assert even[0] < 1e-12 and even[1] < 1e-12 and odd[2] < 1e-12
    even, odd = _symmetry_errors(s, anti_swap)
    assert np.all(np.minimum(even, odd) > 0.2)


def test_panel_docstring_symmetry_claims():
    """The StancePair.panel docstring says: four-bar swap -> x even, y odd, theta odd; anti-swap
    -> x odd, y even, theta odd.  Measured: swap -> x even, y EVEN, theta odd; anti-swap ->
    x EVEN, y ODD, theta EVEN.  This test pins the measured facts (the docstring is wrong on
    four of its six claims; reported)."""
    s = STANCES["four-bar S12"]
    even, odd = _symmetry_errors(s, swap)
    assert np.all(np.where([True, True, False], even, odd) < 1e-12)
    even, odd = _symmetry_errors(s, anti_swap)
    assert np.all(np.where([True, False, True], even, odd) < 1e-12)


def test_s24_panel_is_mirror_image_of_s13_panel():
    """Reflecting about the body's y axis, ``(x, y) -> (-x, y)``, maps leg 1 to leg 2 and
    leg 3 to leg 4 with ``alpha -> -alpha`` (foot angle psi -> pi - psi, hip offsets 0 <-> pi).
    The shape map ``(a1, a3) -> (a2, a4) = (-a1, -a3)`` is a rotation by pi of the shape plane,
    so it preserves F and carries DeltaAlpha_F of S13 to DeltaAlpha_F of S24; the body motion
    is reflected, ``(x, y, theta) -> (-x, y, -theta)``.  Hence
    ``panel_24(-a) = diag(-1, 1, -1) panel_13(a)``."""
    q = gg.rigid_quadruped()
    s13, s24 = q.stance(1, 3), q.stance(2, 4)
    a = regular_shapes(s13, n=200, margin=1e-3)
    np.testing.assert_allclose(s24.F(-a), s13.F(a), atol=1e-13)
    np.testing.assert_allclose(s24.flow_field(-a), -s13.flow_field(a), atol=1e-13)
    np.testing.assert_allclose(s24.panel(-a), s13.panel(a) * [-1, 1, -1], atol=1e-12)


# ---------------------------------------------------------------- closed-form stance errors
def test_window_check_admits_shapes_on_the_limits_but_not_beyond():
    s = gg.rigid_quadruped().stance(1, 3)
    h = np.pi / 2
    on = np.array([[h, -h], [-h, h], [np.nextafter(h, 2.0), 0.0]])  # on a limit, or 1 ulp past
    assert np.all(s.in_window(on))
    s.check_window(on)
    past = np.array([[h + 1e-9, 0.0], [0.0, -h - 1e-9]])
    assert not np.any(s.in_window(past))
    with pytest.raises(gg.SwingLimitError, match="alpha_3 in"):
        s.check_window(past)


def test_stance_displacement_rejects_shapes_outside_the_window():
    s = gg.rigid_quadruped().stance(1, 3)
    with pytest.raises(gg.SwingLimitError, match="1.8"):
        s.stance_displacement([1.8, 0.0], [0.0, 0.0])
    with pytest.raises(gg.SwingLimitError, match="end shape"):
        s.stance_displacement([0.0, 0.0], [0.0, -1.9])


def test_stance_displacement_rejects_shapes_on_different_level_sets():
    s = gg.rigid_quadruped().stance(1, 3)
    with pytest.raises(gg.LevelSetError, match="F = 20"):
        s.stance_displacement([0.0, 0.0], [0.3, 0.0])


def _off_level(s, alpha, rel):
    """A shape beside ``alpha`` whose F is ``F(alpha) (1 + rel)``, moved along grad F (Newton on
    the test's own finite-difference slope, so the offset does not come from the library)."""
    a, target = np.array(alpha, float), float(s.F(alpha)) * (1 + rel)
    e = np.array([1.0, 0.0])
    for _ in range(30):
        h = 1e-7
        slope = (s.F(a + h * e) - s.F(a - h * e)) / (2 * h)
        a = a - (s.F(a) - target) / slope * e
    assert abs(s.F(a) / target - 1) < 1e-13
    return a


@pytest.mark.parametrize("rel", [1e-7, 1e-5, 1e-3, 9.5e-3])
def test_level_check_rejects_a_shape_off_the_level_by_more_than_the_stated_tolerance(rel):
    """book/api.md and tolerances.LEVEL_TOL state 1e-8 (relative, F >= 1): ends off the start's
    level by more are not on one no-slip stance (F = 20.19 vs F = 20 was once accepted)."""
    s = gg.rigid_quadruped().stance(1, 3)
    a0 = np.array([0.1, 0.0])
    bad = _off_level(s, s.flow(a0, -0.6), rel)
    with pytest.raises(gg.LevelSetError, match="different level sets"):
        s.stance_displacement(a0, bad)
    with pytest.raises(gg.LevelSetError):
        s.check_same_level(a0, bad)


def test_level_check_rejects_f_20_19_on_the_f_20_level():
    s = gg.rigid_quadruped().stance(1, 3)
    end = _off_level(s, s.flow([0.0, 0.0], -0.5), 0.19 / 20)
    assert float(s.F(end)) == pytest.approx(20.19, abs=1e-9)
    with pytest.raises(gg.LevelSetError, match="20.19"):
        s.stance_displacement([0.0, 0.0], end)


@pytest.mark.parametrize("rel", [1e-12, 1e-9, 5e-9])
def test_level_check_admits_ends_within_the_stated_tolerance(rel):
    """An end shape rounded, or from an ODE accurate to 1e-9, still counts as on the level."""
    s = gg.rigid_quadruped().stance(1, 3)
    a0 = np.array([0.1, 0.0])
    end = _off_level(s, s.flow(a0, -0.6), rel)
    z = s.stance_displacement(a0, end)
    np.testing.assert_allclose(z, s.stance_displacement(a0, s.flow(a0, -0.6)), atol=1e-6)


def test_the_stated_level_tolerance():
    assert gg.tolerances.LEVEL_TOL == 1e-8  # the API page (book/api.md) and tolerances.py say so


@pytest.mark.parametrize("bad", [[np.nan, 0.0], [0.0, -np.inf], [0.0, 0.0, 0.0], 0.5])
def test_stance_methods_reject_bad_shape_arrays(bad):
    s = gg.rigid_quadruped().stance(1, 3)
    for fn in (s.F, s.grad_F, s.hess_F, s.connection, s.panel, s.flow_field):
        with pytest.raises(gg.ShapeInputError):
            fn(bad)
    with pytest.raises(gg.ShapeInputError):
        s.stance_displacement([0.0, 0.0], bad)


# ---------------------------------------------------------------- messages name what to change
_S = gg.rigid_quadruped().stance(1, 3)
STANCE_MESSAGES = [
    (lambda: gg.StancePair("quad", 1, 3), gg.ShapeInputError,
     r"^system must be a geogait System \(e.g. rigid_quadruped\(\)\); got str$"),
    (lambda: gg.StancePair(gg.rigid_quadruped(), 2, 2), gg.InputRangeError,
     r"^a stance pair needs two different legs; got \(2, 2\). Pick i != j.$"),
    (lambda: _S.check_window([2.0, 0.0]), gg.SwingLimitError,
     r"^shape \[2. 0.\] of S13 is outside the swing limits alpha_1 in \[-1.5708, 1.5708\], "
     r"alpha_3 in \[-1.5708, 1.5708\]; choose a shape"),
    (lambda: _S.check_window([[0.0, 0.0], [0.0, -1.7]], "end shape"), gg.SwingLimitError,
     r"^end shape \[ 0.  -1.7\] of S13"),
    (lambda: _S.flow_field([np.pi / 4, np.pi / 4]), gg.SingularShapeError,
     r"^shape \[0.785398 0.785398\] of S13 is a singular shape \(\|grad F\| = .* < 1e-09\): "
     r"every limb motion slips there"),
    (lambda: _S.flow_field([0.0, 0.0], on_singular="skip"), gg.UnknownNameError,
     r"^unknown on_singular 'skip'; choose one of raise, nan$"),
    (lambda: _S.flow_field([0.0, 0.0], on_singular=None), gg.UnknownNameError, r"^unknown"),
    (lambda: _S.critical_points(seeds=0), gg.InputRangeError, r"^seeds must be between 1 and 200"),
    (lambda: _S.critical_points(seeds=2.0), gg.ShapeInputError, r"^seeds must be a whole number"),
    (lambda: _S.critical_points(tol=0.0), gg.InputRangeError, r"^tol must be positive; got 0$"),
    (lambda: _S.critical_points(tol=[1e-12]), gg.ShapeInputError, r"^tol must be one number"),
    (lambda: _S.stance_displacement([0.0, 0.0], [0.3, 0.0]), gg.LevelSetError,
     r"^S13: the shapes lie on different level sets of F \(F = 20 vs 20\.914\d+\); a no-slip stance "
     r"keeps F constant"),
    (lambda: _S.stance_displacement("ab", [0.0, 0.0]), gg.ShapeInputError, r"^alpha_start must"),
    (lambda: _S.stance_displacement([0.0, 0.0], [1.0]), gg.ShapeInputError, r"^alpha_end must"),
    (lambda: _S.level_set([[0.1, 0.2], [0.3, 0.4]]), gg.ShapeInputError,
     r"^a level set needs one start shape, shaped \(2,\); got \(2, 2\)$"),
    (lambda: _S.level_set([np.nan, 0.0]), gg.ShapeInputError, r"^alpha0 contains a non-finite"),
    (lambda: _S.F("x"), gg.ShapeInputError, r"^alpha must"),
    (lambda: _S.level_contours(0), gg.InputRangeError, r"^n_levels must be between 1 and 100"),
    (lambda: _S.level_contours(4, 1), gg.InputRangeError, r"^n_points must be between 2 and"),
    (lambda: _S.level_contours(4, 50, 1), gg.InputRangeError, r"^grid must be between 2 and 1001"),
]


@pytest.mark.parametrize("k", range(len(STANCE_MESSAGES)))
def test_each_bad_argument_of_a_stance_pair_gets_its_named_error_and_message(k):
    call, cls, pattern = STANCE_MESSAGES[k]
    with pytest.raises(cls, match=pattern):
        call()


def test_the_seed_limit_is_inclusive(monkeypatch):
    import geogait.mechanics.critical as critical_mod
    monkeypatch.setattr(critical_mod, "MAX_SEEDS", 8)
    assert _S.critical_points(seeds=8)  # at the limit
    with pytest.raises(gg.InputRangeError, match="between 1 and 8"):
        _S.critical_points(seeds=9)


def test_level_sets_are_cached_by_start_shape():
    a = _S.level_set([0.2, 0.1])
    assert _S.level_set(np.array([0.2, 0.1])) is a
    assert _S.level_set([0.2 + 1e-17, 0.1]) is a  # rounding does not make a new curve
    assert _S.level_set([0.2, 0.1 + 1e-6]) is not a
    assert _S.level_contours(4, 60, 21) is _S.level_contours(4, 60, 21)


# ------------------------------------------------------------------ mutation survivors
# Tests written against the survivors of the mutation session (nox -s mutation -- stance).

@pytest.mark.parametrize("length, hips", [(1.5, ((1.0, 0.0, 0.0), (-1.0, 0.0, PI))),
                                          (1.0, ((0.5, 0.0, 0.0), (-0.5, 0.0, PI))),  # d = 1
                                          (1.0, ((0.3, 0.2, 0.4), (-0.5, 0.9, 2.0))),
                                          (2.0, ((1.0, 1.0, 0.0), (-1.0, -0.5, -1.0)))])
def test_coincident_feet_are_the_two_circle_intersections(length, hips):
    """Where the two feet's circles cross, ``p_i = p_j`` at exactly two shapes, and there
    F = 0 (a minimum); computed here from the circles, not from the library's formula."""
    legs = tuple(gg.Leg(h, length, (-PI, PI)) for h in hips)
    st = gg.System(legs, "two legs").stance(1, 2)
    got = gg.mechanics.critical.coincident_feet(st)
    assert len(got) == 2 and np.linalg.norm(wrapped(got[0] - got[1])) > 1e-3
    for a in got:
        p = st.foot_positions(a)
        assert np.abs(p[0] - p[1]).max() < 1e-12
        assert st.F(a) < 1e-24
    # the independent count: foot j's circle sampled finely meets foot i's circle twice
    hi, hj = (np.array(h[:2]) for h in hips)
    t = np.linspace(-PI, PI, 200001)
    on_j = hj + length * np.stack([np.cos(t), np.sin(t)], -1)
    r = np.linalg.norm(on_j - hi, axis=-1) - length
    assert np.count_nonzero(np.sign(r[1:]) != np.sign(r[:-1])) == 2
    # and the library's critical points list both as minima with F = 0
    zero = [c for c in st.critical_points() if c.F < 1e-20]
    assert len(zero) == 2 and all(c.kind == "minimum" for c in zero)


def test_coincident_feet_of_circles_that_miss_are_none():
    legs = (gg.Leg((2.0, 0.0, 0.0), 0.5), gg.Leg((-2.0, 0.0, PI), 0.5))
    assert gg.mechanics.critical.coincident_feet(gg.System(legs, "apart").stance(1, 2)) == []


@pytest.mark.parametrize("method", ["F", "grad_F", "hess_F", "foot_positions", "in_window",
                                    "check_window", "flow_field"])
def test_a_malformed_shape_is_named_alpha_in_the_message(method):
    st = gg.rigid_quadruped().stance(1, 3)
    with pytest.raises(gg.ShapeInputError, match=r"^alpha\b"):
        getattr(st, method)([0.1, 0.2, 0.3])


def test_critical_points_need_at_least_one_seed():
    st = gg.four_bar().stance(1, 2)
    with pytest.raises(gg.InputRangeError, match=r"^seeds must be between 1 and"):
        st.critical_points(seeds=0)
    one = st.critical_points(seeds=1)  # one Newton start, plus the coincident-feet shape
    assert one and all(isinstance(c, gg.mechanics.critical.CriticalPoint) for c in one)


def test_level_contours_are_computed_once_and_returned():
    # a new system, so that no cache filled by an earlier test (or by mutmut's clean run,
    # whose state its forked mutant runs inherit) answers the first call
    st = gg.System(gg.rigid_quadruped().legs, "fresh quadruped").stance(2, 4)
    a = st.level_contours(n_levels=4, n_points=50, grid=21)
    assert isinstance(a, gg.mechanics.contours.LevelContours) and len(a.lines) > 0
    assert st.level_contours(n_levels=4, n_points=50, grid=21) is a


def test_a_huge_start_shape_raises_no_float_warning():
    import warnings

    st = gg.rigid_quadruped().stance(1, 3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            st.level_set([1e308, 0.0])
        except gg.GeogaitError:
            pass


# ------------------------------------------- legs with different swing limits (mutation survivors)
UNEVEN = gg.sprawled_quadruped(limits=((-1.0, 1.2), (-0.9, 0.8), (-1.4, 0.6), (-0.7, 1.1)),
                               name="uneven limits")


def test_a_pairs_limits_are_its_two_legs_in_order():
    st = UNEVEN.stance(1, 3)
    np.testing.assert_array_equal(st.limits(), [[-1.0, 1.2], [-1.4, 0.6]])
    np.testing.assert_array_equal(UNEVEN.stance(2, 4).limits(), [[-0.9, 0.8], [-0.7, 1.1]])


def test_the_window_message_gives_each_legs_own_limits():
    st = UNEVEN.stance(1, 3)
    with pytest.raises(gg.SwingLimitError) as e:
        st.check_window([1.5, 0.0], "end shape")
    msg = str(e.value)
    assert "end shape" in msg
    assert "alpha_1 in [-1, 1.2]" in msg and "alpha_3 in [-1.4, 0.6]" in msg, msg


def test_stance_displacement_names_a_start_outside_the_window():
    st = gg.rigid_quadruped().stance(1, 3)
    with pytest.raises(gg.SwingLimitError, match=r"\bstart shape\b"):
        st.stance_displacement([2.0, 0.0], [0.0, 0.0])


def test_a_new_level_set_runs_through_its_start_shape():
    # a fresh system, nothing cached yet (rigid_quadruped() is one shared, cached system)
    st = gg.sprawled_quadruped(name="fresh").stance(1, 3)
    curve = st.level_set([0.3, -0.5])
    np.testing.assert_allclose(curve(0.0), [0.3, -0.5], atol=1e-12)
    assert st.level_set([0.3, -0.5]) is curve

