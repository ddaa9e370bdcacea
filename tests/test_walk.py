"""The sweep's fast level-curve walk (geogait.mechanics.walk) against the library's curves.

The walk runs in the kernel's walk arithmetic (geogait.mechanics.kernel); every value here is
checked against the library's LevelCurve, reference_point, flow or holonomy, never against
the walk itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import geogait as gg
from geogait.gaits import REFERENCE_NEAR
from geogait.mechanics import walk as fc
from geogait.mobility import metrics as mb

BODIES = [mb.Body(1.0, 1.5, 0.0), mb.Body(0.7, 0.6, 0.3), mb.Body(1.8, 2.0, -0.4),
          mb.Body(0.5, 0.5, 0.5)]


@pytest.mark.parametrize("body, gait", [(BODIES[0], "trot"), (BODIES[2], "trot"),
                                        (BODIES[1], "bound"), (BODIES[3], "bound"),
                                        (mb.Body(0.5, 2.0, math.pi / 6), "bound")])
def test_fast_curve_and_finder_match_the_library(body, gait):
    q = body.system()
    for (kind, start, level_of), pair in zip(REFERENCE_NEAR[gait], gg.GAIT_PAIRS[gait]):
        near = start if level_of is None else level_of  # as mobility.GaitEvaluator does
        st = q.stance(*pair)
        try:
            a_lib = st.reference_point(near=near)
        except gg.LevelSetError as e:
            with pytest.raises(gg.LevelSetError) as fast:
                fc.reference_and_curve(st, near)
            assert str(fast.value) == str(e)                  # the same failure, same words
            continue
        a, c = fc.reference_and_curve(st, near)          # whole closed curve
        lib = st.level_set(a_lib)
        assert np.allclose(a, a_lib, atol=1e-10)
        assert c.period == pytest.approx(lib.period, abs=1e-9)
        assert np.allclose(c.window, lib.window, atol=1e-9, equal_nan=True)
        s = np.linspace(-2.0, 2.0, 81)
        assert np.abs(c(s) - lib(s)).max() < 1e-10
        # the closed-form displacement of the fast curve, against the library's holonomy
        z = c.displacement(s[:40], s[40:80])
        assert np.abs(z - st.stance_displacement(lib(s[:40]), lib(s[40:80]), check=False)).max() \
            < 1e-10


def test_reach_limited_walk_matches_the_whole_curve():
    st = mb.Body(1.0, 1.5, 0.0).system().stance(1, 3)
    whole = fc.FastLevelCurve(st, (0.0, 0.0))
    arc = fc.FastLevelCurve(st, (0.0, 0.0), reach=1.6)
    assert not arc.closed and whole.closed
    s = np.linspace(-1.6, 1.6, 65)
    assert np.abs(arc(s) - whole(s)).max() < 1e-11
    assert np.isnan(arc(np.array([2.5]))).all()            # beyond the walked arc


def test_tight_loop_round_a_maximum_of_F_is_walked_fast():
    # the trot's reference shape lies 0.02 from the maximum of F: a level loop 0.108 long
    st = mb.Body(1.681792830507429, 0.5946035575013605, math.pi / 6).system().stance(1, 3)
    c = fc.FastLevelCurve(st, (0.0, 0.0), reach=1.6)
    s = np.array([-1.6, -0.05, 0.03, 0.7, 1.6])
    assert np.abs(c(s) - gg.flow(st, [0.0, 0.0], s)).max() < 1e-9     # the library's ODE flow
    whole = fc.FastLevelCurve(st, (0.0, 0.0))
    assert whole.period < 0.2
    assert np.allclose(c(s + whole.period), c(s), atol=1e-10)


def test_reach_limited_window_is_the_librarys():
    st = mb.Body(hind_ratio=1.3, swing=0.5).system().stance(1, 3)
    arc = fc.FastLevelCurve(st, (0.0, 0.0), reach=1.6)
    assert not arc.closed
    assert np.allclose(arc.window, st.level_set([0.0, 0.0]).window, atol=1e-10)


def test_window_of_a_level_curve_that_wraps_the_torus():
    # alpha_3 runs once round: curve(s + period) = curve(s) + (0, -2 pi).  The library's
    # window searched the lower edge as the last exit before one period and ran past its
    # samples (IndexError) on such curves; both windows must end where the path leaves.
    st = mb.Body(0.5, 0.5, -math.pi / 6).system().stance(1, 3)
    lib, fast = st.level_set([0.0, 0.0]), fc.FastLevelCurve(st, (0.0, 0.0))
    assert np.allclose(lib._shift, [0.0, -2 * np.pi]) and np.allclose(fast._shift, lib._shift)
    lo, hi = lib.window
    assert -np.pi < lo < 0 < hi < np.pi
    assert np.allclose(fast.window, lib.window, atol=1e-10)
    for edge, sign in ((lo, -1), (hi, 1)):
        assert st.in_window(lib(np.array([edge - sign * 1e-9]))).all()
        assert not st.in_window(lib(np.array([edge + sign * 1e-6]))).any()


# ---------------------------------------------------------------- the kernel (both arithmetics)
KERNEL_PAIRS = [(gg.rigid_quadruped(), p) for p in [(1, 3), (2, 4), (1, 2), (2, 3)]] + [
    (mb.Body(0.7, 0.6, 0.3).system(), (1, 3)), (mb.Body(1.8, 2.0, -0.4).system(), (1, 2))]


def _shapes(st, n=200, seed=3):
    a = np.random.default_rng(seed).uniform(-1.2, 1.2, (n, 2))
    return a[np.linalg.norm(st.grad_F(a), axis=-1) > 1e-3]


@pytest.mark.parametrize("system, pair", KERNEL_PAIRS)
def test_kernel_fields_are_the_library_flow_field(system, pair):
    st = system.stance(*pair)
    k, a = st.kernel, _shapes(st)
    lib = st.flow_field(a)
    one = np.array([k.field1(*x) for x in a])
    walk = np.array([k.walk_field(*x) for x in a])
    frame = np.array([k.frame1(*x) for x in a])
    assert np.abs(one - lib).max() < 1e-14 and np.abs(walk - lib).max() < 1e-14
    tang = np.array([k.walk_scalar(*x)[:2] for x in a])
    assert np.abs(tang - walk).max() < 1e-15
    assert k.field1(*st.critical_points_cached()[0].alpha) is None
    # the frame's rates against central differences along the flow
    h = 1e-5
    for x, f in zip(a[:5], frame[:5]):
        fw, bw = st.flow(x, h), st.flow(x, -h)
        (m1, p1), (m0, p0) = k.frames(fw), k.frames(bw)
        rate = np.r_[(m1 - m0) / (2 * h), gg.se2.wrap(p1 - p0) / (2 * h)]
        assert np.allclose(f[3:], rate, atol=1e-7)
        m, psi = k.frames(x)
        assert np.allclose(f[:3], np.r_[m, psi], rtol=0, atol=1e-15)


@pytest.mark.parametrize("system, pair", KERNEL_PAIRS)
def test_kernel_panels_projections_and_holonomies_agree(system, pair):
    st = system.stance(*pair)
    k, a = st.kernel, _shapes(st)
    assert np.abs(k.theta_panel(a) - st.panel(a)[:, 2]).max() < 1e-13
    d, di, dj = k.d_and_partials(a)
    assert np.allclose(np.einsum("nk,nk->n", d, d), st.F(a), rtol=1e-14, atol=1e-14)
    F0 = float(st.F(a[0]))
    near = a[:1] + 1e-7
    assert np.allclose(k.project(near, F0, steps=3), gg.mechanics.levelcurve.project_to_level(
        st, near, F0), atol=1e-14)
    b = st.flow(a[0], np.array([-0.3, 0.4]))
    z = st.stance_displacement(b[0], b[1], check=False)
    feet = k.project_feet(b, F0)
    zf = gg.mechanics.kernel.feet_displacement(tuple(f[0] for f in feet), tuple(f[1] for f in feet))
    z1, _ = gg.mechanics.kernel.holonomy1(k.frame1(*b[0]), k.frame1(*b[1]), 1.0, 1.0, 1.0)
    zu = gg.mechanics.kernel.holonomy(*k.frames(b[0]), *k.frames(b[1]), wrap=gg.se2.unwind)
    for other in (zf, z1, zu):
        assert np.abs(np.asarray(other) - z).max() < 1e-13
    assert np.abs(z - gg.integrate_stance(st, b[0], 0.7, check_window=False)[1]).max() < 1e-9


def test_holonomy1_jacobian_is_the_derivative_of_the_subgait():
    """``holonomy1``'s ``(u1, u2)`` Jacobian against central differences of the holonomy."""
    st = gg.rigid_quadruped().stance(1, 3)
    a_star, t0, tpi, sg = np.zeros(2), 0.8, 0.6, 1.0
    k, c = st.kernel, st.level_set(a_star)

    def z(u1, u2):
        s0, spi = u1 * t0 + sg * u2, -u1 * tpi + sg * u2
        return gg.mechanics.kernel.holonomy1(k.frame1(*c(s0)), k.frame1(*c(spi)), t0, tpi, sg)

    (_, jac), h = z(0.5, 0.1), 1e-6
    fd = [(np.array(z(0.5 + h, 0.1)[0]) - z(0.5 - h, 0.1)[0]) / (2 * h),
          (np.array(z(0.5, 0.1 + h)[0]) - z(0.5, 0.1 - h)[0]) / (2 * h)]
    assert np.allclose(np.array(jac), np.stack(fd, -1), atol=1e-7)
