r"""Motion in the world plane (Figs. 2g, 4b, 5, 6b, 6f): body paths, robot snapshots, arrows.

:func:`cycle_end_paths` draws the same run computed several ways (the reproduction audit).

Every function draws onto the ``Axes`` it is given and returns what it drew.  Inputs
are a :class:`geogait.gaits.trajectory.Trajectory` (``pose (n, 3)``, ``alpha (n, n_legs)``,
``contact (n, n_legs)``, ``feet (n, n_legs, 2)``, ``cycle`` and ``segment (n,)``) or
per-cycle displacements ``z (3,)``; nothing here computes locomotion.

>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import matplotlib.pyplot as plt
>>> import geogait as gg
>>> fig, ax = plt.subplots()
>>> tr = gg.TwoBeatGait("trot").trajectory(cycles=2, n_per_cycle=20)
>>> len(draw_trajectory(ax, tr, snapshots=[0, 40]))  # the path + 2 x (body + 4 x (leg, foot))
19
>>> plt.close(fig)
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import FancyArrowPatch
from matplotlib.ticker import MaxNLocator

from geogait.mechanics import se2
from geogait.plotting import MIN_FONT_PT, STANCE_COLOR, SWING_COLOR
from geogait.output.geometry import body_outline
from geogait.plotting.robot import draw_system

__all__ = [
    "draw_trajectory",
    "draw_snapshots",
    "mark_cycle_ends",
    "contact_legend",
    "draw_displacement_arrow",
    "body_path",
    "cycle_end_paths",
    "SEGMENT_COLORS",
    "VARIANT_COLORS",
    "FIDUCIAL_COLOR",
    "variant_colors",
    "cycle_starts",
    "variant_paths",
    "displacement_arrows",
    "variant_motion_figure",
    "speed_run",
    "forward_progress",
    "speed_run_figure",
    "composite_figure",
]

#: dark, well-separated colours for gait variants drawn together (all visible on white)
VARIANT_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
#: the colour of the fiducial gait among its variants
FIDUCIAL_COLOR = "k"

#: twelve well-separated colours, one per gait of the steering composite
SEGMENT_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
                  "tab:pink", "tab:gray", "tab:olive", "tab:cyan", "navy", "maroon")


def draw_trajectory(ax, trajectory, snapshots=(), *, color="k", path_color="tab:gray", lw=1.5,
                    label=None, feet_trails=False):
    """Draw a trajectory: the body path and the robot at the sample indices ``snapshots``.

    Parameters
    ----------
    trajectory : Trajectory
    snapshots : sequence of int
        Sample indices at which to draw the robot (stance feet filled red), fading from
        light (first) to dark (last); e.g. :func:`geogait.output.geometry.frame_indices`
        for evenly spread ones.
    feet_trails : bool
        Also draw each stance foot's world position (pinned points) as small dots.

    Returns the list of artists.
    """
    tr = trajectory
    arts = ax.plot(tr.pose[:, 0], tr.pose[:, 1], "-", color=path_color, lw=lw, label=label,
                   zorder=2)
    if feet_trails:
        for k in range(tr.system.n_legs):
            m = tr.contact[:, k]
            # a pinned foot stays put for a whole stance: draw each foothold once
            held = np.unique(np.round(tr.feet[m, k], 9), axis=0) if m.any() else tr.feet[m, k]
            arts += ax.plot(held[:, 0], held[:, 1], ".", color=STANCE_COLOR, ms=3, alpha=0.8,
                            zorder=1)
    for k, i in enumerate(snapshots):
        shade = 0.25 + 0.75 * k / max(len(snapshots) - 1, 1)
        arts += draw_system(ax, tr.system, tr.alpha[i], tr.pose[i], tr.contact[i], color=color,
                            alpha_fill=shade)
    ax.set_aspect("equal")
    ax.set_xlabel("x (length units)")
    ax.set_ylabel("y (length units)")
    return arts


def draw_snapshots(ax, trajectory, indices, colors):
    """The robot at the sample ``indices`` of a trajectory, one colour each; returns the artists.

    Stance feet are filled red dots, swing feet open blue circles (:func:`draw_system`).
    """
    tr = trajectory
    arts = []
    for i, col in zip(indices, colors):
        arts += draw_system(ax, tr.system, tr.alpha[i], tr.pose[i], tr.contact[i], color=col)
    return arts


def mark_cycle_ends(ax, z, cycles, **kw):
    """Crosses at the poses ``z^k``, ``k = 0 .. cycles``, after whole gait cycles.

    ``z (3,)`` is the per-cycle displacement; the powers are group powers in SE(2).
    Returns the line.

    >>> from matplotlib.figure import Figure
    >>> ln = mark_cycle_ends(Figure().subplots(), [0.0, 1.0, 0.0], 3)
    >>> ln.get_ydata().tolist()
    [0.0, 1.0, 2.0, 3.0]
    """
    ends = np.array([se2.power(np.asarray(z, float), k) for k in range(int(cycles) + 1)])
    kw = {"color": "k", "ms": 8, "label": "pose after whole cycles", **kw}
    (line,) = ax.plot(ends[:, 0], ends[:, 1], "+", **kw)
    return line


def contact_legend(ax, path_label="body path", path_color="tab:gray", loc="best", extra=(),
                   **kw):
    """Legend of a trajectory drawing: the body path, pinned feet and lifted feet.

    ``extra`` are further handles (e.g. the line of :func:`mark_cycle_ends`); ``kw`` go to
    ``ax.legend`` (e.g. ``bbox_to_anchor``).  Returns the Legend.
    """
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=path_color, lw=2, label=path_label),
               Line2D([], [], ls="", marker="o", color=STANCE_COLOR, label="pinned foot (stance)"),
               Line2D([], [], ls="", marker="o", mfc="none", mec=SWING_COLOR,
                      label="lifted foot (swing)"), *extra]
    return ax.legend(handles=handles, loc=loc, fontsize=MIN_FONT_PT, **kw)


def draw_displacement_arrow(ax, z, origin=(0.0, 0.0), color="k", heading_len=0.3, lw=1.8,
                            label=None):
    """Arrow from ``origin`` by the per-cycle displacement ``z (3,)``, a heading tick at its tip.

    The tick points along the body's +y axis after the cycle (rotated by ``z_theta``);
    ``heading_len = 0`` draws none.  Returns the list of artists.
    """
    z = np.asarray(z, float)
    o = np.asarray(origin, float)
    tip = o + z[:2]
    arts = [ax.add_patch(FancyArrowPatch(o, tip, arrowstyle="-|>", mutation_scale=14, color=color,
                                         lw=lw, label=label))]
    if heading_len:
        h = se2.rot(z[2]) @ np.array([0.0, heading_len])
        arts += ax.plot([tip[0], tip[0] + h[0]], [tip[1], tip[1] + h[1]], "-", color=color, lw=3)
    return arts


def variant_colors(values, fiducial=None) -> dict:
    """One colour per input value: :data:`FIDUCIAL_COLOR` for ``fiducial``, the others from
    :data:`VARIANT_COLORS` in order.

    >>> variant_colors([0.5, 1.0, -1.0], fiducial=1.0)
    {0.5: 'tab:blue', 1.0: 'k', -1.0: 'tab:orange'}
    """
    others = iter(VARIANT_COLORS)
    return {v: FIDUCIAL_COLOR if v == fiducial else next(others) for v in values}


def cycle_starts(trajectory) -> np.ndarray:
    """Sample indices at the start of every cycle of ``trajectory`` and its last sample.

    >>> import geogait as gg
    >>> cycle_starts(gg.TwoBeatGait("trot").trajectory(cycles=2, n_per_cycle=10)).tolist()
    [0, 10, 20]
    """
    c = np.asarray(trajectory.cycle)
    return np.r_[np.flatnonzero(np.r_[True, np.diff(c) != 0]), len(c) - 1]


def variant_paths(ax, trajectories, colors, labels, *, robots=False):
    """Body paths of gait variants from the origin, with a dot at every cycle end (Fig. 5).

    Parameters
    ----------
    ax : Axes
    trajectories : sequence of Trajectory
        ``pose`` shape (n, 3) each.
    colors, labels : sequences
        One colour and one legend entry per trajectory.
    robots : bool
        Also draw each robot, faintly, at the end of its path.

    Returns
    -------
    list of artists
    """
    arts = []
    for tr, c, text in zip(trajectories, colors, labels):
        arts += ax.plot(tr.pose[:, 0], tr.pose[:, 1], "-", color=c, lw=1.8, label=text)
        ends = tr.pose[cycle_starts(tr)]
        arts += ax.plot(ends[:, 0], ends[:, 1], "o", color=c, ms=3.5)
        if robots:
            arts += draw_system(ax, tr.system, tr.alpha[-1], tr.pose[-1], tr.contact[-1],
                                color=c, alpha_fill=0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ (length units)")
    ax.set_ylabel("world $y$ (length units)")
    return arts


def displacement_arrows(ax, zs, colors, labels=None, *, heading=True, heading_len=0.25):
    """Per-cycle displacements ``zs (k, 3)`` as arrows from the origin (Fig. 5).

    With ``heading`` each arrow carries a tick along the body's +y axis after the cycle
    (:func:`draw_displacement_arrow`); ``labels`` are written at the arrow tips, on the
    side away from the origin.  Returns the list of artists.
    """
    arts = ax.plot(0, 0, "k+", ms=10)
    for k, (z, c) in enumerate(zip(np.asarray(zs, float), colors)):
        arts += draw_displacement_arrow(ax, z, color=c, heading_len=heading_len if heading else 0)
        if labels is not None:  # beside a steep arrow's tip, above a flat one's
            steep, right = abs(z[1]) >= abs(z[0]), z[0] >= 0
            xytext, ha = ((6 if right else -6, 2), "left" if right else "right") if steep else (
                (0, 6), "center")
            arts.append(ax.annotate(labels[k], z[:2], textcoords="offset points", xytext=xytext,
                                    ha=ha, va="bottom", fontsize=10, color=c))
    ax.set_aspect("equal")
    ax.margins(0.2)
    ax.autoscale_view()
    ax.xaxis.set_major_locator(MaxNLocator(nbins=3))
    ax.set_xlabel("$z^x$ (length units)")
    ax.set_ylabel("$z^y$ (length units)")
    return arts


def variant_motion_figure(trajectories, zs, colors, labels, *, robots=False, heading=True,
                          arrow_labels=None, width=7.0, height=4.6):
    """Fig. 5, bottom: body paths of the variants (:func:`variant_paths`, legend) beside their
    per-cycle displacements (:func:`displacement_arrows`).  Returns the Figure.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    ax_path, ax_z, ax_key = fig.subplots(1, 3, gridspec_kw=dict(width_ratios=[1.6, 1.0, 0.8]))
    variant_paths(ax_path, trajectories, colors, labels, robots=robots)
    displacement_arrows(ax_z, zs, colors, arrow_labels, heading=heading)
    ax_path.set_title("body paths")
    ax_z.set_title("displacement per cycle")
    ax_key.set_axis_off()
    ax_key.legend(*ax_path.get_legend_handles_labels(), loc="center", fontsize=10,
                  frameon=False)
    return fig


def speed_run(ax, trajectory, labels, *, colors=SEGMENT_COLORS):
    """A composite run drawn by segment (Fig. 6b): the body path, a dot at the start of
    every cycle, the stance footholds, and the body outline where each segment starts.

    Parameters
    ----------
    ax : Axes
    trajectory : Trajectory
        ``pose`` (n, 3), ``feet`` (n, n_legs, 2), ``contact`` (n, n_legs), ``segment`` (n,).
    labels : sequence of str
        One legend entry per segment.
    colors : sequence of colours

    Returns
    -------
    list of artists
    """
    tr = trajectory
    seg = np.asarray(tr.segment)
    outline = body_outline(tr.system)
    starts = cycle_starts(tr)
    arts = []
    for s, text in enumerate(labels):
        c = colors[s % len(colors)]
        m = seg == s
        idx = np.flatnonzero(m)
        span = np.r_[idx, idx[-1] + 1] if idx[-1] + 1 < len(seg) else idx
        arts += ax.plot(tr.pose[span, 0], tr.pose[span, 1], "-", color=c, lw=2.2, label=text)
        cyc = starts[seg[np.minimum(starts, len(seg) - 1)] == s]
        arts += ax.plot(tr.pose[cyc, 0], tr.pose[cyc, 1], "o", color=c, ms=4)
        feet = tr.feet[m][tr.contact[m]]  # a pinned foot repeats at every stance sample
        feet = np.unique(np.round(feet, 9), axis=0) if len(feet) else feet
        arts.append(ax.scatter(feet[:, 0], feet[:, 1], s=4, color=c, alpha=0.8))
        w = se2.act(np.broadcast_to(tr.pose[idx[0]], (len(outline), 3)), outline)
        arts += ax.plot(w[:, 0], w[:, 1], "-", color=c, lw=1.0, alpha=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ (length units)")
    ax.set_ylabel("world $y$ (length units)")
    return arts


def forward_progress(ax, trajectory, labels, *, colors=SEGMENT_COLORS):
    """Forward position ``y`` of a composite run against the number of cycles (Fig. 6b).

    The slope of each segment is its average speed per cycle.  ``labels``: one legend
    entry per segment.  Returns the list of artists.
    """
    tr = trajectory
    seg = np.asarray(tr.segment)
    cycles = np.asarray(tr.tau, float) / (2 * np.pi)
    arts = []
    for s, text in enumerate(labels):
        c = colors[s % len(colors)]
        idx = np.flatnonzero(seg == s)
        span = np.r_[idx, idx[-1] + 1] if idx[-1] + 1 < len(seg) else idx
        arts += ax.plot(cycles[span], tr.pose[span, 1], "-", color=c, lw=2.2, label=text)
    starts = cycle_starts(tr)
    arts += ax.plot(cycles[starts], tr.pose[starts, 1], "o", color="k", ms=3)
    ax.set_xlabel("gait cycles")
    ax.set_ylabel("world $y$ (length units)")
    ax.grid(alpha=0.3)
    return arts


def speed_run_figure(trajectory, labels, *, width=7.0, height=5.0):
    """Fig. 6b: the speed-control run in the world (:func:`speed_run`) beside its forward
    progress per cycle (:func:`forward_progress`).  Returns the Figure.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    ax_w, ax_p = fig.subplots(1, 2, gridspec_kw=dict(width_ratios=[1.0, 2.2]))
    speed_run(ax_w, trajectory, labels)
    forward_progress(ax_p, trajectory, labels)
    ax_w.set_title("body path")
    ax_p.set_title("forward progress")
    ax_p.legend(loc="upper left", fontsize=10)
    return fig


def body_path(ax, trajectory, *, labels=None, colors=SEGMENT_COLORS, arrow_len=0.6, lw=2.0,
              label_offset=(6, -10), labelled=None):
    """Body path of a composite run coloured by segment, with heading arrows and segment labels.

    The heading is the body's forward axis, body ``+y``, i.e. world ``(-sin theta, cos theta)``
    (Fig. 6f).

    Parameters
    ----------
    ax : Axes
    trajectory : Trajectory
        ``pose`` shape (n, 3) and ``segment`` shape (n,) are used; a heading arrow is
        drawn at the start of each ``cycle``.
    labels : sequence of str, optional
        One label per segment, written at the segment's start.
    colors : sequence of colours
        Segment ``k`` is drawn in ``colors[k % len(colors)]``.
    arrow_len : float
    lw : float
    label_offset : pair of float
        Offset of the labels from the segment starts, in points.
    labelled : sequence of int, optional
        The segments that get a label (all by default).

    Returns
    -------
    dict
        ``"lines"`` (LineCollection), ``"arrows"`` (Quiver), ``"labels"`` (list).

    Examples
    --------
    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> tr = gg.gaits.composite([(gg.TwoBeatGait("trot"), 1),
    ...                          (gg.TwoBeatGait("trot", u1=(-1, 1)), 1)], n_per_cycle=10)
    >>> out = body_path(Figure().subplots(), tr, labels=["4", "10"])
    >>> len(out["labels"])
    2
    """
    pose = np.asarray(trajectory.pose, dtype=float)
    seg = np.asarray(trajectory.segment)
    nseg = int(seg.max()) + 1
    pts = pose[:, :2]

    def col(k):
        return colors[int(k) % len(colors)]

    # one polyline per segment of the run (to the first sample of the next), not one line
    # per sample: the same picture, and an SVG of a few paths instead of thousands
    polys, cols = [], []
    for s in range(nseg):
        idx = np.flatnonzero(seg == s)
        if len(idx):
            polys.append(pts[idx[0]:min(idx[-1] + 2, len(pts))])
            cols.append(col(s))
    lines = LineCollection(polys, colors=cols, linewidths=lw, capstyle="round",
                           joinstyle="round")
    ax.add_collection(lines)
    idx = np.flatnonzero(np.r_[True, np.diff(trajectory.cycle) != 0])
    th = pose[idx, 2]
    arrows = ax.quiver(pose[idx, 0], pose[idx, 1], -np.sin(th) * arrow_len, np.cos(th) * arrow_len,
                       angles="xy", scale_units="xy", scale=1, width=0.004, color="k", alpha=0.7,
                       zorder=4)
    texts = []
    if labels is not None:
        for s in range(nseg) if labelled is None else labelled:
            i = int(np.flatnonzero(seg == s)[0])
            texts.append(ax.annotate(str(labels[s]), pts[i], textcoords="offset points",
                                     xytext=label_offset, fontsize=10, weight="bold", color="k",
                                     bbox=dict(boxstyle="round,pad=0.15", fc="white",
                                               ec=col(s), lw=1.5, alpha=0.85), zorder=6))
            ax.plot(*pts[i], "o", color=col(s), ms=5, mec="k", mew=0.6, zorder=5)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ (length units)")
    ax.set_ylabel("world $y$ (length units)")
    return {"lines": lines, "arrows": arrows, "labels": texts}


#: line styles of :func:`cycle_end_paths`, in the order the paths are given
PATH_STYLES = (dict(color="k", ls="-", marker="o"), dict(color="tab:red", ls="--", marker="s"),
               dict(color="tab:blue", ls=":", marker="^"), dict(color="tab:green", ls="-.",
                                                                marker="v"))


def cycle_end_paths(ax, paths, *, gait_starts=None, gait_labels=None, point=None,
                    point_label=None, styles=PATH_STYLES, ms=3.0, lw=1.6):
    """Body positions at the cycle ends of one run computed several ways, one line each.

    Parameters
    ----------
    ax : Axes
    paths : dict
        Legend label -> positions, array shape (n, 2): the start, then the end of each cycle.
    gait_starts : sequence of int, optional
        Indices (into each path) where each gait of the run starts; with ``gait_labels``
        the first path is annotated there.
    gait_labels : sequence of str, optional
    point : array, shape (2,), optional
        A point to mark with a star (e.g. a published end point), legend ``point_label``.
    styles : sequence of dict
        Line keywords of path ``k`` (``color``, ``ls``, ``marker``).

    Returns
    -------
    dict
        ``"lines"`` (list of Line2D), ``"labels"`` (list of annotations), ``"point"``
        (the star's Line2D or None).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> out = cycle_end_paths(ax, {"a": [[0, 0], [1, 1]], "b": [[0, 0], [1, 1.2]]},
    ...                       gait_starts=[0], gait_labels=["4"], point=[1, 1])
    >>> len(out["lines"]), len(out["labels"]), out["point"] is not None
    (2, 1, True)
    """
    lines, texts = [], []
    for k, (label, xy) in enumerate(paths.items()):
        xy = np.asarray(xy, dtype=float)
        st = dict(styles[k % len(styles)])
        (line,) = ax.plot(xy[:, 0], xy[:, 1], lw=lw, ms=ms, label=label, zorder=3 + k, **st)
        lines.append(line)
        if k == 0 and gait_starts is not None and gait_labels is not None:
            for i, text in zip(gait_starts, gait_labels):
                texts.append(ax.annotate(str(text), xy[i], textcoords="offset points",
                                         xytext=(-16, 5), fontsize=10, color=st["color"],
                                         bbox=dict(boxstyle="round,pad=0.1", fc="white",
                                                   ec="none", alpha=0.8), zorder=8))
    star = None
    if point is not None:
        (star,) = ax.plot(*np.asarray(point, dtype=float), "*", ms=16, mfc="gold", mec="k",
                          mew=0.8, label=point_label, zorder=9)
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ (length units)")
    ax.set_ylabel("world $y$ (length units)")
    ax.legend(loc="best", fontsize=10)
    return {"lines": lines, "labels": texts, "point": star}


def composite_figure(trajectory, labels, zoom_from, *, robots_at=(), width=7.0, height=4.4):
    """Fig. 6f: a composite run (:func:`body_path`) beside an enlarged view of its segments
    from ``zoom_from`` on, with the robot drawn in grey at the samples ``robots_at``.

    Parameters
    ----------
    trajectory : Trajectory
    labels : sequence of str
        One per segment.
    zoom_from : int
        First segment of the enlarged view (e.g. where the lateral gaits start).
    robots_at : sequence of int
        Sample indices where the robot is drawn on the whole run.

    Returns
    -------
    Figure
    """
    from matplotlib.figure import Figure

    tr = trajectory
    fig = Figure(figsize=(width, height), layout="constrained")
    ax, az = fig.subplots(1, 2)
    for i in robots_at:
        draw_system(ax, tr.system, tr.alpha[i], tr.pose[i], tr.contact[i], color="0.6",
                    alpha_fill=0.35)
    body_path(ax, tr, labels=labels, arrow_len=0.9, lw=1.6, labelled=range(zoom_from))
    ax.margins(0.04)
    ax.set_title("the whole run")
    body_path(az, tr, labels=labels, arrow_len=0.35, lw=2.0, label_offset=(-4, 8),
              labelled=range(zoom_from - 1, len(labels)))
    part = tr.pose[np.asarray(tr.segment) >= zoom_from, :2]
    lo, hi = part.min(0) - 0.6, part.max(0) + 0.6
    az.set_xlim(lo[0], hi[0])
    az.set_ylim(lo[1], hi[1])
    az.set_title(f"enlarged: from gait {labels[zoom_from]}")
    ax.indicate_inset_zoom(az, edgecolor="0.3")
    return fig
