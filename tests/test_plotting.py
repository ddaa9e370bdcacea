"""Tests of what the figures, animations and recordings draw.

The drawn geometry (geogait.output.geometry, numpy only), the contour lines of F
(geogait.mechanics.contours.level_contours, cached on the stance pair) and the shared drawing
functions, checked against the library's own quantities and the paper's geometry.
"""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

import geogait as gg
from geogait import plotting
from geogait.output import scenarios as scn
from geogait.plotting import shape_space, world
from geogait.output import geometry


@pytest.fixture(scope="module")
def smoke():
    return {name: scn.get(name, smoke=True) for name in ("forward_trot", "speed_control",
                                                         "fourbar_gait")}


# ---------------------------------------------------------------------- contour lines of F


@pytest.mark.parametrize("pair", [(1, 3), (2, 4)])
def test_contours_lie_on_their_level_sets_inside_the_window(pair):
    s = gg.rigid_quadruped().stance(*pair)
    lc = s.level_contours(n_levels=6, n_points=200)
    assert len(lc.lines) >= 6 and len(lc.levels) == len(lc.lines)
    lim = s.limits()
    for c, level in zip(lc.lines, lc.levels):
        assert np.allclose(s.F(c), level, atol=1e-9)
        assert np.all((c >= lim[:, 0] - 1e-12) & (c <= lim[:, 1] + 1e-12))
    # the singular maximum of F inside the window (pi/4, pi/4) for S13, its mirror for S24
    sign = 1 if pair == (1, 3) else -1
    assert np.allclose(lc.singular, [[sign * np.pi / 4, sign * np.pi / 4]], atol=1e-9)


def test_contours_of_the_four_bar_mark_the_origin_singular():
    lc = gg.four_bar().stance(1, 2).level_contours(n_levels=4, n_points=200)
    assert np.allclose(lc.singular, [[0.0, 0.0]], atol=1e-9)
    assert np.all(lc.levels < 16.0)  # F = 16 only at the singular origin (feet 4 apart)


def test_contours_are_cached_on_their_own_stance_pair():
    s13, s24 = gg.rigid_quadruped().stance(1, 3), gg.rigid_quadruped().stance(2, 4)
    a = s13.level_contours(n_levels=4, n_points=100)
    assert s13.level_contours(n_levels=4, n_points=100) is a
    assert s13.level_contours(n_levels=5, n_points=100) is not a
    b = s24.level_contours(n_levels=4, n_points=100)
    assert b.name == "S24" and not np.allclose(b.singular, a.singular)
    # a pair of another system never sees this pair's contours (no id()-keyed cache)
    other = gg.four_bar().stance(1, 2).level_contours(n_levels=4, n_points=100)
    assert other.name == "S12" and other is not a


# ---------------------------------------------------------------------- drawn geometry


def test_body_outline_is_closed_and_centred():
    quad = gg.rigid_quadruped()
    o = geometry.body_outline(quad)
    assert np.array_equal(o[0], o[-1]) and len(o) == len(quad.body_outline) + 1
    assert np.allclose(o[:-1].mean(0), 0.0, atol=1e-12)
    bar = geometry.body_outline(gg.four_bar())  # two hips: one bar, drawn open
    assert bar.shape == (2, 2)


def test_frame_poses_put_foot_frames_at_the_feet():
    quad = gg.rigid_quadruped()
    alpha, pose = np.array([0.3, -0.2, 0.1, 0.4]), np.array([1.0, -2.0, 0.7])
    fp = geometry.frame_poses(quad, alpha, pose)
    feet = gg.se2.act(np.broadcast_to(pose, (4, 3)), quad.foot_positions(alpha))
    for k, leg in enumerate(quad.legs):
        assert np.allclose(fp[f"g_{k + 1}"][:2], feet[k], atol=1e-12)
        # the foot frame points along the leg, from the hip outwards
        hip = fp[f"g_{k + 1}b"][:2]
        d = (feet[k] - hip) / leg.length
        th = fp[f"g_{k + 1}"][2]
        assert np.allclose(d, [np.cos(th), np.sin(th)], atol=1e-12)


def test_world_footholds_stay_fixed_while_pinned(smoke):
    for sc in smoke.values():
        tr = sc.trajectory
        w = geometry.world_geometry(tr)
        for step, leg, pos in zip(w.foothold_step, w.foothold_leg, w.foothold):
            k = leg - 1
            end = step
            while end + 1 < len(tr) and tr.contact[end + 1, k]:
                end += 1
            assert np.allclose(tr.feet[step : end + 1, k], pos, atol=1e-9)


def test_world_body_outline_is_centred_on_the_body_pose(smoke):
    tr = smoke["forward_trot"].trajectory
    w = geometry.world_geometry(tr)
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
        paths = geometry.stance_paths(sc.trajectory, stance)
        assert len(paths) == 3
        for p, (gait, _) in zip(paths, sc.gaits):
            sg = gait.subgaits[k]
            assert np.allclose(p[0], sg.alpha_0, atol=1e-9)
            assert np.allclose(p[-1], sg.alpha_pi, atol=1e-9)
            assert np.ptp(stance.F(p)) < 1e-9


def test_geometry_and_recording_import_no_matplotlib():
    code = ("import sys, geogait.output.geometry, geogait.output.recording; "
            "print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# ---------------------------------------------------------------------- drawing functions


def test_diverging_heatmap_is_centred_and_contours_the_zero_set():
    x, y, _ = plotting.shape_grid([[-1, 1], [-1, 1]], 41)
    z = x - 0.25  # zero on the vertical line x = 0.25
    out = plotting.diverging_heatmap(Figure().subplots(), x, y, z)
    assert out["mesh"].get_clim() == (-1.25, 1.25)
    (seg,) = [s for s in out["contour"].allsegs[0] if len(s)]
    assert np.allclose(seg[:, 0], 0.25, atol=1e-12)
    flat = plotting.diverging_heatmap(Figure().subplots(), x, y, 1e-12 * z, colorbar=False)
    assert flat["contour"] is None and flat["colorbar"] is None


def test_draw_panel_shows_the_stance_panel_on_its_window():
    s = gg.rigid_quadruped().stance(1, 3)
    ax = Figure().subplots()
    out = shape_space.draw_panel(ax, s, 1, n=21)
    A1, A2, alpha = plotting.shape_grid(s.limits(), 21, offset=1e-3)
    peak = np.max(np.abs(s.panel(alpha)[..., 1]))
    assert out["mesh"].get_clim() == pytest.approx((-peak, peak), rel=1e-12)
    assert ax.get_xlim() == tuple(s.limits()[0])


def test_singular_marks_are_the_window_critical_points():
    s = gg.four_bar().stance(1, 2)
    ax = Figure().subplots()
    arts = shape_space.mark_singular(ax, s)
    inside = [c for c in s.critical_points() if c.in_window]
    marks = [a for a in arts if hasattr(a, "get_xydata")]
    assert len(marks) == len(inside) == 1
    assert np.allclose(marks[0].get_xydata()[0], inside[0].alpha, atol=1e-12)


def test_stance_path_runs_from_alpha_0_to_alpha_pi():
    sg = gg.TwoBeatGait("trot").subgaits[0]
    ax = Figure().subplots()
    line = shape_space.draw_stance_path(ax, sg, n=50)[0]
    xy = line.get_xydata()
    assert np.allclose(xy[0], sg.alpha_0, atol=1e-9) and np.allclose(xy[-1], sg.alpha_pi, atol=1e-9)


def test_trajectory_snapshots_fade_in_order():
    tr = gg.TwoBeatGait("trot").trajectory(cycles=1, n_per_cycle=20)
    ax = Figure().subplots()
    snaps = geometry.frame_indices(len(tr), 3)
    world.draw_trajectory(ax, tr, snaps)
    bodies = ax.lines[1::9]  # the path, then per snapshot: body + 4 x (leg, foot)
    assert [b.get_alpha() for b in bodies] == [0.25, 0.625, 1.0]
    outline = gg.se2.act(np.broadcast_to(tr.pose[snaps[-1]], (5, 3)),
                         geometry.body_outline(tr.system))
    assert np.allclose(bodies[-1].get_xydata(), outline, atol=1e-12)


# ---------------------------------------------------------------------- audit figures


def test_cycle_end_paths_draw_the_given_positions_and_the_point():
    from geogait import audit

    runs = {b: audit.gait_sequence([5, 11], b) for b in ("exact", "emulated")}
    ax = Figure().subplots()
    out = world.cycle_end_paths(ax, {b: r.poses[:, :2] for b, r in runs.items()},
                                gait_starts=[0, 3], gait_labels=["5", "11"], point=[1.0, 2.0],
                                point_label="published")
    for line, r in zip(out["lines"], runs.values()):
        np.testing.assert_array_equal(np.c_[line.get_xdata(), line.get_ydata()], r.poses[:, :2])
    assert [t.get_text() for t in out["labels"]] == ["5", "11"]
    np.testing.assert_array_equal(out["labels"][1].xy, runs["exact"].poses[3, :2])
    assert out["point"].get_xdata()[0] == 1.0 and out["point"].get_ydata()[0] == 2.0
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["exact", "emulated", "published"]
    assert "(length units)" in ax.get_xlabel() and "(length units)" in ax.get_ylabel()


def test_input_curves_draw_each_component_with_its_unit():
    from geogait.plotting import curves

    u = np.linspace(-1.0, 1.0, 7)
    z = {"a": np.c_[u, 2 * u, 3 * u], "b": np.c_[-u, u ** 2, 0 * u]}
    axes = Figure().subplots(1, 3)
    out = curves.input_curves(axes, u, z, readings={2: (np.array([0.5]), np.array([0.1]))})
    assert len(out["lines"]) == 6 and len(out["readings"]) == 1
    for k, ax in enumerate(axes):
        for j, name in enumerate(z):
            np.testing.assert_array_equal(ax.get_lines()[j].get_ydata(), z[name][:, k])
        assert ax.get_xlabel() == "$u_2$ (dimensionless)"
    assert axes[0].get_ylabel() == "$x$ (length units)" and axes[2].get_ylabel() == r"$\theta$ (rad)"
    assert axes[2].get_lines()[-1].get_xdata()[0] == 0.5


# ---------------------------------------------------------------------- book figures (issue 10)
# The figures of chapters 01-04 at the sizes the chapters use: legible at the book's column
# (at most MAX_WIDTH_IN wide, no text below MIN_FONT_PT), every axis with its unit, and
# colours that stay visible on white.

import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

from geogait.plotting import phase, robot  # noqa: E402

UNIT = r"\((length units|rad)\)"


def _luminance(color) -> float:
    """Relative luminance (0 black, 1 white) of a matplotlib colour."""
    r, g, b, _ = to_rgba(color)
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in (r, g, b)]
    return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]


# ------------------------------------------------- the figures of chapters 05-07 (issue 10)
#
# Each figure is laid out for the book's 7.0 in column with text of 10 pt or more; labels and
# tick labels must not overlap, and lines must stay visible on white.

from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from geogait.plotting import fields  # noqa: E402

COLUMN_IN, SMALLEST_PT = plotting.MAX_WIDTH_IN, plotting.MIN_FONT_PT


def _laid_out(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.draw_without_rendering()
    return fig.canvas.get_renderer()


def _texts(fig):
    return [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()
            and (t.axes is None or t.axes.get_visible())]


def _assert_legible(fig):
    renderer = _laid_out(fig)
    box = fig.get_tightbbox(renderer)
    assert box.width <= COLUMN_IN + 1e-6, f"figure {box.width:.2f} in wide"
    small = [(t.get_text(), t.get_fontsize()) for t in _texts(fig)
             if t.get_fontsize() < SMALLEST_PT]
    assert not small, f"text below {SMALLEST_PT} pt: {small}"


def _overlaps(boxes):
    return [(i, j) for i in range(len(boxes)) for j in range(i + 1, len(boxes))
            if boxes[i].overlaps(boxes[j])]


def _assert_tick_labels_apart(fig):
    renderer = _laid_out(fig)
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            boxes = [t.get_window_extent(renderer) for t in axis.get_ticklabels()
                     if t.get_visible() and t.get_text()]
            assert not _overlaps(boxes), f"tick labels overlap on {ax.get_title()!r}"


@pytest.fixture(scope="module")
def trot():
    return gg.TwoBeatGait("trot")


@pytest.fixture(scope="module")
def fourbar_subgait():
    s = gg.four_bar().stance(1, 2)
    return gg.Subgait(s, alpha_star=s.reference_point(near=(0.5, 0.5)))


def _fig2b(trot, sg):
    s = sg.stance
    A1, A2, al = plotting.shape_grid(s.limits(), 9)
    fig, axes = plt.subplots(2, 2, figsize=(7.0, 7.2), layout="constrained")
    path = sg.curve(np.linspace(sg.s0, sg.spi, 50))
    shape_space.draw_connection_fields(axes.flat[:3], A1, A2, s.connection(al), path=path,
                                       legend_ax=axes.flat[3])
    return fig


def _fig2e(trot, sg):
    fig, (ax, axt) = plt.subplots(1, 2, figsize=(7.0, 3.9), width_ratios=[1, 1.15],
                                  layout="constrained")
    shape_space.draw_F_contours(ax, sg.stance, n=21, colors="0.75")
    shape_space.annotate_subgait(ax, sg, legend=True, level=True)
    shape_space.shape_axes(ax, diagonals=True)
    phase.draw_shape_cycle(axt, sg)
    return fig


def _fig2f(trot, sg):
    fig, axes = plt.subplots(2, 2, figsize=(7.0, 6.9), layout="constrained")
    shape_space.draw_panels(axes.flat[:3], sg.stance, n=12, path=sg.curve(np.linspace(
        sg.s0, sg.spi, 50)), mark="\u2212", legend_ax=axes.flat[3])
    return fig


def _fig4cd(trot, sg):
    fig, axs = plt.subplots(3, 2, figsize=(7.0, 9.6), layout="constrained")
    shape_space.draw_subpanels(axs, trot.subgaits, n=12)
    return fig


def _fig4e(trot, sg):
    tau = np.linspace(0, np.pi, 21)
    dza, _, dz, _, _ = trot.two_beat_panel(tau)
    fig, axs = plt.subplots(2, 2, figsize=(7.0, 7.2), layout="constrained")
    shape_space.draw_two_beat_ribbons(axs.flat[:3], trot, tau, dz, dza, legend_ax=axs.flat[3])
    return fig


def _fig4f(trot, sg):
    tau = np.linspace(0, np.pi, 21)
    dza, dzb, dz, _, _ = trot.two_beat_panel(tau)
    fig, axs = plt.subplots(3, 1, figsize=(7.0, 7.0), sharex=True, layout="constrained")
    phase.draw_two_beat_phase(axs, tau, dza, dzb, dz)
    return fig


def _fig4b_pose(trot, sg):
    fig, axs = plt.subplots(3, 1, figsize=(7.0, 5.4), sharex=True, layout="constrained")
    phase.draw_pose_vs_cycles(axs, trot.trajectory(2, 20), trot.pairs)
    return fig


def _fig3(trot, sg):
    fig, (a, b) = plt.subplots(1, 2, figsize=(7.0, 3.8), layout="constrained")
    robot.draw_module_anatomy(a, gg.rigid_quadruped(), [0.5, -0.4, 0.3, -0.2])
    robot.draw_swing_ranges(b, gg.rigid_quadruped())
    return fig


BOOK_FIGURES = [_fig2b, _fig2e, _fig2f, _fig4cd, _fig4e, _fig4f, _fig4b_pose, _fig3]


@pytest.mark.parametrize("make", BOOK_FIGURES, ids=lambda f: f.__name__[1:])
def test_book_figures_are_legible_at_the_column_width(make, trot, fourbar_subgait):
    matplotlib.use("Agg")
    fig = make(trot, fourbar_subgait)
    try:
        r = plotting.legibility(fig)
        assert r["width_in"] <= plotting.MAX_WIDTH_IN, r
        assert r["min_font_pt"] >= plotting.MIN_FONT_PT, r
        for ax in fig.axes:  # every labelled axis names its unit, one way
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                if label and not ax.get_label() == "<colorbar>":
                    assert re.search(UNIT, label) or "cycles" in label, label
    finally:
        plt.close(fig)


def test_legibility_reports_small_text_and_wide_figures():
    fig = Figure(figsize=(10, 3))
    ax = fig.subplots()
    ax.set_title("small", fontsize=6)
    r = plotting.legibility(fig)
    assert r["min_font_pt"] == 6 and r["width_in"] > plotting.MAX_WIDTH_IN


def test_connection_field_arrows_are_dark_and_drawn_to_one_scale():
    s = gg.four_bar().stance(1, 2)
    A1, A2, al = plotting.shape_grid(s.limits(), 7, offset=0.1)
    V = s.connection(al)[..., 1, :]
    ax = Figure().subplots()
    q, key = shape_space.draw_connection_field(ax, A1, A2, V, "y", fill=0.9)
    assert _luminance(q.get_facecolor()[0]) < 0.1  # visible on white, whatever the length
    # drawn length in data units = |V| / scale; the longest is 0.9 grid spacings
    h = A1[1, 0] - A1[0, 0]
    longest = np.max(np.hypot(V[..., 0], V[..., 1])) / q.scale
    assert longest == pytest.approx(0.9 * h, rel=1e-9)
    assert key.U <= 1.5 * np.max(np.hypot(V[..., 0], V[..., 1]))


def test_colour_by_length_arrows_stay_visible_on_white():
    """The magnitude colour map of quiver_field never reaches near-white (viridis' yellow)."""
    x, y, _ = plotting.shape_grid([[-1, 1], [-1, 1]], 5)
    V = np.stack([x, y], -1)
    q = shape_space.quiver_field(Figure().subplots(), x, y, V)
    lightest = max(_luminance(q.cmap(v)) for v in np.linspace(0, 1, 11))
    assert lightest < 0.7
    assert _luminance(matplotlib.colormaps["viridis"](1.0)) > 0.7  # the old map would fail


def test_subpanels_share_one_colour_scale_per_row(trot):
    axs = Figure().subplots(3, 2)
    shape_space.draw_subpanels(axs, trot.subgaits, n=12)
    for r in range(3):
        clims = [ax.collections[0].get_clim() for ax in axs[r]]
        assert clims[0] == clims[1] and clims[0][0] == -clims[0][1]
        # the scale is the larger magnitude of the two pairs' panels on that grid
        peak = 0.0
        for sg in trot.subgaits:
            _, _, al = plotting.shape_grid(sg.stance.limits(), 12, offset=1e-3)
            peak = max(peak, np.nanmax(np.abs(sg.stance.panel(al)[..., r])))
        assert clims[0][1] == pytest.approx(peak, rel=1e-12)


def test_two_beat_ribbon_joins_the_shapes_at_tau_and_minus_tau(trot):
    tau = np.linspace(0, np.pi, 7)
    sa, sb = trot.subgaits
    lc = shape_space.draw_two_beat_ribbon(Figure().subplots(), trot, tau, np.zeros(7), 1.0)
    seg = np.array(lc.get_segments())
    # legs 1-3 at their phase tau, legs 2-4 where the trajectory has them at gait phase tau
    tr = trot.trajectory(1, 12)
    k = np.arange(0, 7)  # samples at tau = 0, pi/6, ..., pi on the 12-per-cycle grid
    assert np.allclose(seg[:, 0], sa.shape(tau), atol=1e-12)
    assert np.allclose(seg[:, 1], tr.alpha[k][:, [1, 3]], atol=1e-9)
    assert np.allclose(seg[:, 1], sb.shape(np.pi - tau), atol=1e-12)


def test_cycle_ends_are_where_the_sampled_trajectory_starts_each_cycle(trot):
    tr = trot.trajectory(3, 16)
    line = world.mark_cycle_ends(Figure().subplots(), trot.net_displacement(), 3)
    starts = np.r_[np.flatnonzero(np.diff(tr.cycle)) + 1]
    expect = np.vstack([tr.pose[0, :2], tr.pose[starts, :2], tr.pose[-1, :2]])
    assert np.allclose(line.get_xydata(), expect, atol=1e-9)


def test_pose_vs_cycles_draws_the_trajectory_pose(trot):
    tr = trot.trajectory(2, 20)
    lines = phase.draw_pose_vs_cycles(Figure().subplots(3, 1), tr)
    for r, ln in enumerate(lines):
        assert np.allclose(ln.get_xdata(), tr.tau / (2 * np.pi))
        assert np.allclose(ln.get_ydata(), tr.pose[:, r])


def test_shape_cycle_shades_stance_then_swing(fourbar_subgait):
    ax = Figure().subplots()
    lines = phase.draw_shape_cycle(ax, fourbar_subgait, n=9)
    tau = np.linspace(0, 2 * np.pi, 9)
    assert np.allclose(lines[1].get_ydata(), fourbar_subgait.shape(tau)[:, 1])
    spans = [p.get_x() for p in ax.patches]  # x of the two shaded spans: 0 and pi
    assert spans == pytest.approx([0.0, np.pi])


def test_swing_range_wedges_span_each_legs_limits():
    quad = gg.rigid_quadruped()
    arts = robot.draw_swing_ranges(Figure().subplots(), quad)
    wedges = [a for a in arts if a.__class__.__name__ == "Wedge"]
    lim = quad.limits()
    for leg, w, (lo, hi) in zip(quad.legs, wedges, lim):
        assert (w.theta1, w.theta2) == pytest.approx(np.degrees([leg.hip[2] + lo, leg.hip[2] + hi]))
        assert w.r == leg.length and tuple(w.center) == tuple(leg.hip[:2])


@pytest.fixture(scope="module")
def steering_records():
    return gg.gaits.control.labelled_gaits(range(4, 16))


@pytest.fixture(scope="module")
def speed_run():
    return gg.gaits.control.labelled_run(range(1, 4), n_per_cycle=12)


def test_cycle_starts_are_the_group_powers_of_the_cycle_displacement():
    g = gg.TwoBeatGait("trot", u1=(1.0, 1.0), u2=(0.5, -0.5))
    tr = g.trajectory(cycles=3, n_per_cycle=10)
    idx = world.cycle_starts(tr)
    want = np.array([gg.se2.power(g.net_displacement(), k) for k in range(4)])
    assert idx.tolist() == [0, 10, 20, 30]
    assert np.allclose(tr.pose[idx, :2], want[:, :2], atol=1e-9)


def test_field_figure_labels_every_gait_inside_its_panel(steering_records):
    f = gg.gaits.control.sliding_field("trot", u1=(1.0, 1.0), grid=9)
    points, labels = fields.group_marks([r for r in steering_records if r["u1"] == [1.0, 1.0]])
    assert sorted(labels) == ["4, 9", "5", "6", "7", "8"]  # 4 and 9 share the origin
    fig = fields.field_figure(f, points, labels)
    _assert_legible(fig)
    renderer = _laid_out(fig)
    for ax in fig.axes[:3]:
        marks = [t for t in ax.texts if t.get_text() in labels]
        assert sorted(t.get_text() for t in marks) == sorted(labels)
        boxes = [t.get_window_extent(renderer) for t in marks]
        inside = ax.get_window_extent(renderer)
        for t, b in zip(marks, boxes):
            assert inside.x0 <= b.x0 and b.x1 <= inside.x1, t.get_text()
            assert inside.y0 <= b.y0 and b.y1 <= inside.y1, t.get_text()
        assert not _overlaps(boxes)


def test_field_figure_marks_nothing_on_a_component_that_is_zero_everywhere():
    f = gg.gaits.control.scaling_field("trot", grid=9)
    fig = fields.field_figure(f, [[0.1, 0.1], [0.4, 0.4]], ["1", "2"], radii=(0.1, 0.4),
                              label_panels=(0,))
    x_ax, y_ax, theta_ax = fig.axes[:3]
    assert ["1", "2"] == [t.get_text() for t in x_ax.texts if t.get_text() in "12"]
    assert len(y_ax.collections) > len(theta_ax.collections)  # dots on y, none on theta
    _assert_legible(fig)


def test_course_figure_ticks_apart_and_lines_visible_on_white():
    courses = {a: gg.gaits.control.anisotropy("trot", a=a, n=32)["z"] for a in (0.1, 0.4, 0.7)}
    trs = [gg.TwoBeatGait("trot", u1=0.7 * np.array([np.cos(d), np.sin(d)]))
           .trajectory(5, 8) for d in np.arange(8) * np.pi / 4]  # as in chapter 06
    fig = fields.course_figure(courses, {a: (4, "mark") for a in courses}, trs,
                               [str(k) for k in range(8)])
    _assert_legible(fig)
    _assert_tick_labels_apart(fig)
    axes = fig.axes + [c for ax in fig.axes for c in ax.child_axes]  # with the inset
    data = [ln for ax in axes for ln in ax.lines if not ln.get_label().startswith("_")]
    assert len(data) == 3 + 3 + 8  # three courses (and their true-scale copies), eight paths
    pale = [ln.get_color() for ln in data if _luminance(ln.get_color()) > 0.45]
    assert not pale, f"pale lines on white: {pale}"


def test_variant_motion_figure_is_legible_and_its_labels_apart():
    u1 = (0.25, 0.5, 1.0, -0.5, -1.0)
    variants = [gg.TwoBeatGait("trot", u1=(u, 1.0)) for u in u1]
    colors = list(world.variant_colors(u1, fiducial=1.0).values())
    assert len(set(colors)) == len(colors) and colors[2] == world.FIDUCIAL_COLOR
    trs = [g.trajectory(2, 8) for g in variants]
    zs = [g.net_displacement() for g in variants]
    fig = world.variant_motion_figure(trs, zs, colors, [f"v{k}" for k in range(5)],
                                      heading=False, arrow_labels=[f"a{k}" for k in range(5)])
    _assert_legible(fig)
    renderer = _laid_out(fig)
    ax_z = fig.axes[1]
    tips = [t for t in ax_z.texts if t.get_text().startswith("a")]
    assert not _overlaps([t.get_window_extent(renderer) for t in tips])
    assert not ax_z.lines[1:], "no heading marks for gaits that do not turn"
    pale = [c for c in world.VARIANT_COLORS if _luminance(c) > 0.45]
    assert not pale, f"variant colours that fade on white: {pale}"


def test_speed_run_is_one_path_whose_speed_steps_up_every_five_cycles(speed_run):
    run, recs = speed_run
    fig = world.speed_run_figure(run, [str(r["label"]) for r in recs])
    _assert_legible(fig)
    ax_world, ax_progress = fig.axes[:2]
    paths = [ln.get_xydata() for ln in ax_world.lines if ln.get_label() in "123"]
    assert len(paths) == 3
    for a, b in zip(paths, paths[1:]):  # each gait starts where the last one stopped
        assert np.allclose(a[-1], b[0], atol=1e-12)
    assert np.max(np.abs(np.vstack(paths)[:, 0])) < 0.2  # one straight course, not shifted
    progress = [ln.get_xydata() for ln in ax_progress.lines if ln.get_label() in "123"]
    slopes = []
    for k, (p, r) in enumerate(zip(progress, recs)):
        assert p[0, 0] == pytest.approx(5 * k) and p[-1, 0] == pytest.approx(5 * (k + 1))
        slopes.append((p[-1, 1] - p[0, 1]) / 5)
        z = gg.TwoBeatGait("trot", u1=r["u1"]).net_displacement()
        assert slopes[-1] == pytest.approx(z[1], rel=1e-9)
    assert slopes[0] < slopes[1] < slopes[2]


def test_variant_paths_figure_puts_the_key_in_the_free_cell():
    fid = gg.TwoBeatGait("trot")
    v = {u: gg.TwoBeatGait("trot", u1=(u, 1.0)) for u in (0.5, 1.0)}
    fig = shape_space.variant_paths_figure(v, {0.5: "tab:blue", 1.0: "k"}, "u = {:g}", fid,
                                           n=9, ncols=3)
    axes = fig.axes
    assert len(axes) == 3 and not axes[2].axison
    assert [t.get_text() for t in axes[2].get_legend().get_texts()][-1] == "singular shape"
    _assert_legible(fig)


def test_composite_figure_zooms_onto_the_lateral_gaits():
    tr, recs = gg.gaits.control.labelled_run(range(8, 12), n_per_cycle=8)
    labels = [r["label"] for r in recs]
    fig = world.composite_figure(tr, labels, labels.index(10))
    _assert_legible(fig)
    ax, az = fig.axes[:2]
    part = tr.pose[tr.segment >= labels.index(10), :2]
    (x0, x1), (y0, y1) = az.get_xlim(), az.get_ylim()
    assert x0 < part[:, 0].min() and part[:, 0].max() < x1
    assert y0 < part[:, 1].min() and part[:, 1].max() < y1
    # gaits 10 and 11 are labelled in the enlarged view only, 8 and 9 on the whole run
    assert sorted(t.get_text() for t in ax.texts) == ["8", "9"]
    assert {"10", "11"} <= {t.get_text() for t in az.texts}


def test_anisotropy_and_profile_figures_are_legible():
    a = np.geomspace(0.05, 1.0, 5)
    sw = [gg.gaits.control.anisotropy("trot", a=v, n=24) for v in a]
    fig = fields.anisotropy_figure(a, [s["max_abs_y"] for s in sw], [s["max_abs_x"] for s in sw],
                                   (0.1,), [sw[1]["ratio"]], square_ratio=3.5)
    _assert_legible(fig)
    f = gg.gaits.control.sliding_field("trot", grid=9)
    prof = (*gg.gaits.control.diagonal_profile(f, 1), *gg.gaits.control.diagonal_profile(f, -1))
    fig = fields.profiles_figure([prof, prof], ["a", "b"])
    _assert_legible(fig)
    _assert_tick_labels_apart(fig)
    assert isinstance(fig.axes[0].lines[0], Line2D)


def test_a_field_of_one_sign_is_coloured_over_its_own_range():
    """The forward trot's y over the slides is positive everywhere (about 1.42 to 1.74): on a
    map centred on zero it would be one flat red."""
    f = gg.gaits.control.sliding_field("trot", u1=(1.0, 1.0), grid=9)
    out = fields.field_panels(Figure(figsize=(7.0, 3)).subplots(1, 3), f)
    y = f.z[..., 1]
    assert y.min() > 1.0
    assert out[1]["mesh"].get_clim() == pytest.approx((y.min(), y.max()))
    x = f.z[..., 0]  # x changes sign: centred on zero, with its zero contour
    assert out[0]["mesh"].get_clim() == pytest.approx((-np.abs(x).max(), np.abs(x).max()))
    assert out[0]["contour"] is not None and not any(o["flat"] for o in out)
