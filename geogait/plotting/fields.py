"""Sec. IV figures (Fig. 6): displacement fields over input subspaces, courses and steering paths.

Every function draws onto the ``Axes`` it is given and returns what it drew. Inputs are
plain arrays (a :class:`geogait.control.Field`'s ``a``, ``b`` and ``z``; a
:class:`geogait.gaits.Trajectory`), so nothing here computes locomotion.

>>> from matplotlib.figure import Figure
>>> import geogait as gg
>>> f = gg.control.scaling_field(grid=5)
>>> fig = Figure(figsize=(9, 3))
>>> arts = field_panels(fig.subplots(1, 3), f)
>>> [a["contour"] is None for a in arts]  # theta is zero on the scaling subspace: no contour
[False, False, True]
"""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize

__all__ = [
    "COMPONENTS",
    "field_panel",
    "field_panels",
    "mark_inputs",
    "gain_circles",
    "diagonals",
    "course_contours",
    "straight_paths",
    "body_path",
    "sliding_panels",
]

#: (symbol, unit) of the three displacement components, in order (x, y, theta)
COMPONENTS = (("x", "length units"), ("y", "length units"), (r"\theta", "rad"))
#: axis labels of the two input subspaces, (first subgait, second subgait) of a trot
SUBSPACE_LABELS = {
    "scaling": (r"$u_1^{13}$", r"$u_1^{24}$"),
    "sliding": (r"$u_2^{13}$", r"$u_2^{24}$"),
}


def field_panel(ax, a, b, z, *, title="", labels=("", ""), cmap="RdBu_r", vlim=None,
                zero_tol=1e-9, cbar_label="", contour_color="k"):
    """Heatmap of one displacement component over a square of inputs, with its zero contour.

    The colour scale is symmetric about zero (diverging map: red positive, blue negative).
    A component that is numerically zero everywhere (``max |z| < zero_tol``) is drawn on the
    scale ``vlim`` (or +-1) with no contour, and the panel says so.

    Parameters
    ----------
    ax : Axes
    a, b : array, shape (n, m)
        Input grids (``indexing="ij"``; ``a`` on the horizontal axis).
    z : array, shape (n, m)
        The component's values.
    title : str
    labels : pair of str
        Horizontal and vertical axis labels.
    cmap : str
    vlim : float, optional
        Half-range of the colour scale; ``max |z|`` by default.
    zero_tol : float
    cbar_label : str
    contour_color : str

    Returns
    -------
    dict
        ``"mesh"`` (QuadMesh), ``"contour"`` (ContourSet or None), ``"colorbar"``.
    """
    a, b, z = (np.asarray(v, dtype=float) for v in (a, b, z))
    peak = float(np.nanmax(np.abs(z)))
    flat = peak < zero_tol
    half = vlim if vlim is not None else (1.0 if flat else peak)
    mesh = ax.pcolormesh(a, b, z, cmap=cmap, norm=Normalize(-half, half), shading="nearest",
                         rasterized=True)
    contour = None
    if not flat:
        contour = ax.contour(a, b, z, levels=[0.0], colors=contour_color, linewidths=1.2)
    else:
        ax.text(0.5, 0.5, f"zero everywhere\n(max |value| = {peak:.1e})", transform=ax.transAxes,
                ha="center", va="center", fontsize=8,
                bbox=dict(boxstyle="round", fc="white", alpha=0.8))
    cbar = ax.figure.colorbar(mesh, ax=ax, shrink=0.8, label=cbar_label)
    ax.set_title(title)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_aspect("equal")
    return {"mesh": mesh, "contour": contour, "colorbar": cbar}


def field_panels(axes, field, *, panel="", vlims=(None, None, None), zero_tol=1e-9):
    """The x, y and theta panels of a :class:`~geogait.control.Field` on three axes.

    Parameters
    ----------
    axes : sequence of 3 Axes
    field : Field
        ``field.a``, ``field.b`` shape (n, n); ``field.z`` shape (n, n, 3).
    panel : str
        Panel id put in front of each title, e.g. ``"6a"``.
    vlims : 3 floats or None
        Colour half-ranges per component (see :func:`field_panel`).
    zero_tol : float

    Returns
    -------
    list of 3 dict
        What :func:`field_panel` returned for each component.
    """
    labels = SUBSPACE_LABELS.get(field.subspace, ("input a", "input b"))
    out = []
    for k, ax in enumerate(axes):
        sym, unit = COMPONENTS[k]
        head = f"({panel}) " if panel else ""
        out.append(field_panel(ax, field.a, field.b, field.z[..., k], labels=labels,
                               title=f"{head}net ${sym}$ per cycle", vlim=vlims[k],
                               cbar_label=f"${sym}$ [{unit}]", zero_tol=zero_tol))
    return out


def mark_inputs(ax, points, labels=None, *, color="k", marker="o", offset=(5, 4), fontsize=8):
    """Mark input pairs ``points (k, 2)`` (e.g. labelled gaits) and write ``labels`` beside them.

    Returns the list of artists (one scatter plus one annotation per label).

    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> len(mark_inputs(ax, [[0.1, 0.1], [0.4, 0.4]], ["1", "2"]))
    3
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    arts = [ax.scatter(p[:, 0], p[:, 1], s=28, c=color, marker=marker, edgecolors="white",
                       linewidths=0.8, zorder=5)]
    for xy, text in zip(p, labels or []):
        arts.append(ax.annotate(str(text), xy, textcoords="offset points", xytext=offset,
                                fontsize=fontsize, color=color, zorder=6))
    return arts


def gain_circles(ax, radii, *, color="0.25", n=241, label=True):
    """Dashed circles ``a (cos delta, sin delta)`` of eq. 15 for each radius in ``radii (k,)``.

    Returns the list of Line2D (plus text labels when ``label``).
    """
    d = np.linspace(0.0, 2 * np.pi, n)
    arts = []
    for r in np.atleast_1d(radii):
        arts += ax.plot(r * np.cos(d), r * np.sin(d), "--", color=color, lw=0.9)
        if label:
            arts.append(ax.annotate(f"a={r:g}", (r * np.cos(-0.6), r * np.sin(-0.6)), fontsize=7,
                                    color=color, ha="left", va="top"))
    return arts


def diagonals(ax, *, lim=1.0, color="0.4"):
    """Dotted guide lines along ``u_a = u_b`` and ``u_a = -u_b`` over ``[-lim, lim]``."""
    t = np.array([-lim, lim])
    return (ax.plot(t, t, ":", color=color, lw=0.9)
            + ax.plot(t, -t, ":", color=color, lw=0.9))


def course_contours(ax, courses, *, cmap="viridis", marks=None):
    """Closed courses of the per-cycle displacement ``(x, y)`` as delta goes round a gain circle.

    Parameters
    ----------
    ax : Axes
    courses : dict
        ``{a: z}`` with ``z`` shape (n, 3), the displacements at ``delta = 2 pi k / n``.
    cmap : str
        One colour per radius.
    marks : dict, optional
        ``{a: (k, label)}``: mark sample ``k`` of course ``a`` with a labelled dot.

    Returns
    -------
    list of artists
    """
    cm = mpl.colormaps[cmap]
    keys = sorted(courses)
    arts = []
    for i, a in enumerate(keys):
        z = np.asarray(courses[a], dtype=float)
        c = cm(0.15 + 0.7 * i / max(len(keys) - 1, 1))
        closed = np.vstack([z[:, :2], z[:1, :2]])
        arts += ax.plot(closed[:, 0], closed[:, 1], "-", color=c, lw=1.8, label=f"a = {a:g}")
        # arrow showing the sense of increasing delta
        j = len(z) // 16
        arts.append(ax.annotate("", z[j + 1, :2], z[j, :2],
                                arrowprops=dict(arrowstyle="->", color=c, lw=1.5)))
        if marks and a in marks:
            k, text = marks[a]
            arts.append(ax.scatter(*z[k, :2], s=25, color=c, edgecolors="k", zorder=5))
            arts.append(ax.annotate(text, z[k, :2], textcoords="offset points", xytext=(5, 3),
                                    fontsize=8))
    ax.set_xlabel("net $x$ per cycle [length units]")
    ax.set_ylabel("net $y$ per cycle [length units]")
    ax.set_aspect("equal")
    return arts


def straight_paths(ax, trajectories, *, offsets, labels=None, colors=None):
    """Body paths of several gaits side by side, each shifted sideways by ``offsets[k]``.

    The path of the body origin is a line with a dot at the start of every cycle; stance
    footholds are small dots, and the body outline is drawn at the start and at the end.

    Parameters
    ----------
    ax : Axes
    trajectories : list of Trajectory
        ``pose`` shape (n, 3), ``feet`` shape (n, n_legs, 2), ``contact`` shape (n, n_legs).
    offsets : sequence of float
        Lateral (x) shift of each path, for clarity.
    labels, colors : sequences, optional

    Returns
    -------
    list of artists
    """
    arts = []
    for k, tr in enumerate(trajectories):
        dx = float(offsets[k])
        c = colors[k] if colors is not None else f"C{k}"
        arts += ax.plot(tr.pose[:, 0] + dx, tr.pose[:, 1], "-", color=c, lw=2,
                        label=None if labels is None else labels[k])
        starts = np.r_[np.flatnonzero(np.r_[True, np.diff(tr.cycle) != 0]), len(tr.pose) - 1]
        arts += ax.plot(tr.pose[starts, 0] + dx, tr.pose[starts, 1], "o", color=c, ms=4)
        feet = tr.feet[tr.contact]
        arts.append(ax.scatter(feet[:, 0] + dx, feet[:, 1], s=5, color=c, alpha=0.5))
        outline = np.asarray(tr.system.body_outline, dtype=float)
        outline = np.vstack([outline, outline[:1]])
        for i, style in ((0, ":"), (len(tr.pose) - 1, "-")):
            x, y, th = tr.pose[i]
            R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
            w = outline @ R.T + [x + dx, y]
            arts += ax.plot(w[:, 0], w[:, 1], style, color=c, lw=1.0, alpha=0.8)
        if labels is not None:
            arts.append(ax.annotate(labels[k], (dx, tr.pose[-1, 1] + 1.0),
                                    textcoords="offset points", xytext=(0, 6), ha="center",
                                    fontsize=9, color=c))
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ [length units] (paths shifted sideways)")
    ax.set_ylabel("world $y$ [length units]")
    return arts


#: twelve well-separated colours, one per gait of the steering composite
SEGMENT_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
                  "tab:pink", "tab:gray", "tab:olive", "tab:cyan", "navy", "maroon")


def body_path(ax, trajectory, *, labels=None, colors=SEGMENT_COLORS, arrow_every=None,
              arrow_len=0.6, lw=2.0, label_offset=(6, -10)):
    """Body path of a composite run coloured by segment, with heading arrows and segment labels.

    The heading is the body's forward axis, body ``+y``, i.e. world ``(-sin theta, cos theta)``.

    Parameters
    ----------
    ax : Axes
    trajectory : Trajectory
        ``pose`` shape (n, 3) and ``segment`` shape (n,) are used; ``cycle`` places arrows.
    labels : sequence of str, optional
        One label per segment, written at the segment's start.
    colors : sequence of colours
        Segment ``k`` is drawn in ``colors[k % len(colors)]``.
    arrow_every : int, optional
        Put a heading arrow every this many samples; by default at each cycle start.
    arrow_len : float
    lw : float
    label_offset : pair of float
        Offset of the labels from the segment starts, in points.

    Returns
    -------
    dict
        ``"lines"`` (LineCollection), ``"arrows"`` (Quiver), ``"labels"`` (list).

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> tr = gg.gaits.composite([(gg.TwoBeatGait("trot"), 1), (gg.TwoBeatGait("trot", u1=(-1, 1)), 1)],
    ...                         n_per_cycle=10)
    >>> out = body_path(Figure().subplots(), tr, labels=["4", "10"])
    >>> len(out["labels"])
    2
    """
    pose = np.asarray(trajectory.pose, dtype=float)
    seg = np.asarray(trajectory.segment)
    nseg = int(seg.max()) + 1
    pts = pose[:, :2]
    segs = np.stack([pts[:-1], pts[1:]], 1)

    def col(k):
        return colors[int(k) % len(colors)]

    lines = LineCollection(segs, colors=[col(k) for k in seg[:-1]], linewidths=lw)
    ax.add_collection(lines)
    if arrow_every is None:
        idx = np.flatnonzero(np.r_[True, np.diff(trajectory.cycle) != 0])
    else:
        idx = np.arange(0, len(pose), int(arrow_every))
    th = pose[idx, 2]
    arrows = ax.quiver(pose[idx, 0], pose[idx, 1], -np.sin(th) * arrow_len, np.cos(th) * arrow_len,
                       angles="xy", scale_units="xy", scale=1, width=0.004, color="k", alpha=0.7,
                       zorder=4)
    texts = []
    if labels is not None:
        for s in range(nseg):
            i = int(np.flatnonzero(seg == s)[0])
            texts.append(ax.annotate(str(labels[s]), pts[i], textcoords="offset points",
                                     xytext=label_offset, fontsize=9, weight="bold", color="k",
                                     bbox=dict(boxstyle="round,pad=0.15", fc="white",
                                               ec=col(s), lw=1.5, alpha=0.85), zorder=6))
            ax.plot(*pts[i], "o", color=col(s), ms=5, mec="k", mew=0.6, zorder=5)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ [length units]")
    ax.set_ylabel("world $y$ [length units]")
    return {"lines": lines, "arrows": arrows, "labels": texts}


def sliding_panels(axes, field, profiles, marks=(), *, panel=""):
    """A sliding field's x, y and theta panels plus its rotation along the two diagonals.

    Parameters
    ----------
    axes : sequence of 4 Axes
        The first three get :func:`field_panels` (with :func:`diagonals` and the marked
        gaits), the fourth the theta profiles.
    field : Field
        A sliding field, ``field.z`` shape (n, n, 3).
    profiles : tuple of 4 arrays, shape (m,)
        ``(u_diag, theta_diag, u_anti, theta_anti)``: :func:`geogait.control.diagonal_profile`
        of ``field`` with sign +1 and -1.
    marks : sequence of dict
        Gait records (``"label"``, ``"u2"``) to mark; gaits with equal slides share one dot.
    panel : str
        Panel id for the titles, e.g. ``"6d"``.

    Returns
    -------
    dict
        ``"fields"`` (what :func:`field_panels` returned) and ``"profiles"`` (two Line2D).

    >>> from matplotlib.figure import Figure
    >>> import geogait as gg
    >>> f = gg.control.sliding_field(grid=5)
    >>> prof = (*gg.control.diagonal_profile(f, 1), *gg.control.diagonal_profile(f, -1))
    >>> arts = sliding_panels(Figure(figsize=(12, 3)).subplots(1, 4), f, prof,
    ...                       [{"label": 4, "u2": [0.5, -0.5]}, {"label": 5, "u2": [0.5, -0.5]}])
    >>> len(arts["fields"]), len(arts["profiles"])
    (3, 2)
    """
    out = field_panels(axes[:3], field, panel=panel)
    groups = {}
    for r in marks:  # gaits with equal slides share one dot
        groups.setdefault(tuple(r["u2"]), []).append(str(r["label"]))
    for ax in axes[:3]:
        diagonals(ax)
        if groups:
            mark_inputs(ax, np.array(list(groups)), [", ".join(v) for v in groups.values()])
    s_d, th_d, s_a, th_a = profiles
    ax = axes[3]
    lines = (ax.plot(s_d, th_d, "-", lw=2, label=r"along $u_2^{13} = u_2^{24}$")
             + ax.plot(s_a, th_a, "--", lw=2, label=r"along $u_2^{13} = -u_2^{24}$"))
    ax.axhline(0, color="0.7", lw=0.6)
    ax.set_xlabel(r"$u_2^{13}$ on the diagonal")
    ax.set_ylabel(r"net $\theta$ per cycle [rad]")
    ax.set_title(f"({panel}) rotation on the diagonals")
    ax.legend(fontsize=8)
    return {"fields": out, "profiles": lines}
