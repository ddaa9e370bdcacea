"""Input spaces (Fig. 6a, 6c-e): displacement fields over the inputs, gains and courses.

Every drawing function draws onto the ``Axes`` it is given and returns what it drew;
the ``*_figure`` functions lay out a chapter's multi-panel figure (sized for the book's
7.0 in column, text at 10 pt or more) from those drawings and return the ``Figure``.
Inputs are plain arrays (a :class:`geogait.gaits.fields.Field`'s ``a``, ``b`` and ``z``), so
nothing here computes locomotion; the body paths of Fig. 6b and 6f are in
:mod:`geogait.plotting.world`.

>>> from matplotlib.figure import Figure
>>> import geogait as gg
>>> f = gg.gaits.control.scaling_field(grid=5)
>>> fig = Figure(figsize=(9, 3))
>>> arts = field_panels(fig.subplots(1, 3), f)
>>> [a["contour"] is None for a in arts]  # theta is zero on the scaling subspace: no contour
[False, False, True]
"""

from __future__ import annotations

import matplotlib as mpl
import numpy as np

from geogait.plotting import COMPONENTS, UNITS, diagonals, diverging_heatmap

__all__ = [
    "field_panels",
    "one_signed_heatmap",
    "mark_inputs",
    "gain_circles",
    "course_contours",
    "course_paths",
    "theta_profiles",
    "anisotropy_curves",
    "anisotropy_ratio",
    "group_marks",
    "field_figure",
    "profiles_figure",
    "course_figure",
    "anisotropy_figure",
    "RADIUS_COLORS",
    "COLUMN_WIDTH",
]

#: axis labels of the two input subspaces, (first subgait, second subgait) of a trot
SUBSPACE_LABELS = {
    "scaling": (r"$u_1^{13}$", r"$u_1^{24}$"),
    "sliding": (r"$u_2^{13}$", r"$u_2^{24}$"),
}
#: one dark colour per circle of gains (a = 0.1, 0.4, 0.7), distinct on white
RADIUS_COLORS = ("tab:blue", "tab:orange", "tab:purple")
#: the book's text column, in inches (672 px at the book's 96 dpi)
COLUMN_WIDTH = 7.0
#: smallest text drawn, in points (its sub- and superscripts: 7 pt, 9.3 px on screen)
SMALL = 10


def field_panels(axes, field, *, vlims=(None, None, None), zero_tol=1e-9, ylabel_all=False,
                 cbar_location="top"):
    """The x, y and theta panels of a :class:`~geogait.gaits.fields.Field` on three axes.

    Each is a :func:`~geogait.plotting.diverging_heatmap` of one component with its zero
    contour, and a colour bar (on top by default) labelled with the component and its
    unit; a component that is zero everywhere is drawn flat and says so, and one that
    keeps one sign everywhere is a :func:`one_signed_heatmap` over its own range.

    Parameters
    ----------
    axes : sequence of 3 Axes
    field : Field
        ``field.a``, ``field.b`` shape (n, n); ``field.z`` shape (n, n, 3).
    vlims : 3 floats or None
        Colour half-ranges per component (``max |z|`` by default).
    zero_tol : float
    ylabel_all : bool
        Label the vertical axis of every panel (default: the first only).
    cbar_location : {"top", "right", "bottom", "left"}

    Returns
    -------
    list of 3 dict
        What :func:`~geogait.plotting.diverging_heatmap` (or :func:`one_signed_heatmap`)
        returned for each component, with its ``"colorbar"`` and ``"flat"`` (zero
        everywhere).
    """
    labels = SUBSPACE_LABELS.get(field.subspace, ("input a", "input b"))
    out = []
    for k, (ax, sym, unit) in enumerate(zip(axes, COMPONENTS, UNITS)):
        zk = field.z[..., k]
        if vlims[k] is None and (zk.min() > zero_tol or zk.max() < -zero_tol):
            arts = one_signed_heatmap(ax, field.a, field.b, zk)
        else:
            arts = diverging_heatmap(ax, field.a, field.b, zk, vlim=vlims[k],
                                     zero_tol=zero_tol, colorbar=False)
        cbar = ax.figure.colorbar(arts["mesh"], ax=ax, location=cbar_location, shrink=0.9,
                                  label=f"net ${sym}$ per cycle ({unit})")
        cbar.ax.locator_params(nbins=4)
        out.append({**arts, "colorbar": cbar, "flat": bool(np.abs(zk).max() < zero_tol)})
        ax.set_xlabel(labels[0])
        if k == 0 or ylabel_all:
            ax.set_ylabel(labels[1])
        ax.set_xticks([-1, 0, 1])
        ax.set_yticks([-1, 0, 1])
        ax.set_aspect("equal")
    return out


def one_signed_heatmap(ax, x, y, z):
    """Heatmap of a field ``z (n, m)`` that keeps one sign, on a sequential map over its range.

    Reds from ``min z`` to ``max z`` for a positive field, blues for a negative one (darker
    is larger in magnitude), so that its variation shows; a diverging map centred on zero
    would paint it one flat colour.  Returns ``{"mesh": ..., "contour": None}``.

    >>> from matplotlib.figure import Figure
    >>> from geogait.plotting import shape_grid
    >>> x, y, _ = shape_grid([[-1, 1], [-1, 1]], 5)
    >>> one_signed_heatmap(Figure().subplots(), x, y, 2 + x)["mesh"].get_clim()
    (1.0, 3.0)
    """
    z = np.asarray(z, dtype=float)
    lo, hi = float(np.nanmin(z)), float(np.nanmax(z))
    cmap = "Reds" if lo > 0 else "Blues_r"
    mesh = ax.pcolormesh(x, y, z, cmap=cmap, vmin=lo, vmax=hi, shading="nearest",
                         rasterized=True)
    return {"mesh": mesh, "contour": None}


def _inward(xy, lim=1.0):
    """Label offset (points) and alignment that keep a label at ``xy`` inside ``[-lim, lim]^2``."""
    x, y = xy
    right = x > 0.5 * lim
    top = y > 0.5 * lim
    return ((-6 if right else 6), (-6 if top else 6)), ("right" if right else "left"), (
        "top" if top else "bottom")


def mark_inputs(ax, points, labels=None, *, color="k", marker="o", fontsize=SMALL, lim=1.0,
                offset=None):
    """Mark input pairs ``points (k, 2)`` (e.g. labelled gaits) and write ``labels`` beside them.

    Each label sits in a white box on the side of its dot that faces the middle of the
    input square ``[-lim, lim]^2``, so labels at the edges stay inside the panel (or at
    ``offset``, points, left-aligned, when given).  Returns the list of artists (one
    scatter plus one annotation per label).

    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> arts = mark_inputs(ax, [[0.1, 0.1], [1.0, -1.0]], ["1", "8"])
    >>> len(arts), arts[2].get_horizontalalignment()  # the label at (1, -1) sits to its left
    (3, 'right')
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    arts = [ax.scatter(p[:, 0], p[:, 1], s=30, c=color, marker=marker, edgecolors="white",
                       linewidths=0.8, zorder=5, clip_on=False)]
    for xy, text in zip(p, labels or []):
        xytext, ha, va = _inward(xy, lim) if offset is None else (offset, "left", "top")
        arts.append(ax.annotate(str(text), xy, textcoords="offset points", xytext=xytext,
                                ha=ha, va=va, fontsize=fontsize, color=color, zorder=6,
                                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none",
                                          alpha=0.85)))
    return arts


def gain_circles(ax, radii, *, color="0.2", n=241, label=True, label_angle=-1.3):
    """Dashed circles ``a (cos delta, sin delta)`` (paper eq. 15), one per radius in ``radii (k,)``.

    With ``label`` each circle's radius is written at the angle ``label_angle`` (rad).
    Returns the list of Line2D (plus the labels).
    """
    d = np.linspace(0.0, 2 * np.pi, n)
    arts = []
    for r in np.atleast_1d(radii):
        arts += ax.plot(r * np.cos(d), r * np.sin(d), "--", color=color, lw=0.9)
        if label:
            xy = (r * np.cos(label_angle), r * np.sin(label_angle))
            arts.append(ax.annotate(f"{r:g}", xy,
                                    fontsize=SMALL, color=color, ha="left", va="top"))
    return arts


def course_contours(ax, courses, *, colors=RADIUS_COLORS, marks=None, arrow_at=1 / 16):
    """Closed courses of the per-cycle displacement ``(x, y)`` as delta goes round a gain circle.

    Parameters
    ----------
    ax : Axes
    courses : dict
        ``{a: z}`` with ``z`` shape (n, 3), the displacements at ``delta = 2 pi k / n``.
    colors : sequence of colours
        One per radius, in increasing order of ``a``.
    marks : dict, optional
        ``{a: (k, label)}``: mark sample ``k`` of course ``a`` with a labelled dot.
    arrow_at : float or None
        Where (fraction of the way round) the arrow of increasing ``delta`` sits; None
        draws no arrow.

    Returns
    -------
    list of artists
    """
    arts = []
    for i, a in enumerate(sorted(courses)):
        z = np.asarray(courses[a], dtype=float)
        c = colors[i % len(colors)]
        closed = np.vstack([z[:, :2], z[:1, :2]])
        arts += ax.plot(closed[:, 0], closed[:, 1], "-", color=c, lw=1.8, label=f"a = {a:g}")
        if arrow_at is not None:  # arrow showing the sense of increasing delta
            j = int(len(z) * arrow_at)
            arts.append(ax.annotate("", z[j + 1, :2], z[j, :2],
                                    arrowprops=dict(arrowstyle="-|>", color=c, lw=1.5,
                                                    mutation_scale=14)))
        if marks and a in marks:
            k, text = marks[a]
            arts.append(ax.scatter(*z[k, :2], s=28, color=c, edgecolors="k", zorder=5))
            arts.append(ax.annotate(text, z[k, :2], textcoords="offset points", xytext=(6, 3),
                                    fontsize=SMALL))
    ax.set_xlabel("net $x$ per cycle (length units)")
    ax.set_ylabel("net $y$ per cycle (length units)")
    return arts


def course_paths(ax, trajectories, labels, *, colors=None):
    """Body paths from the origin, one per gait (Fig. 6c's courses driven for a few cycles).

    Parameters
    ----------
    ax : Axes
    trajectories : sequence of Trajectory
        ``pose`` shape (n, 3) each.
    labels : sequence of str
        Legend entries.
    colors : sequence of colours, optional
        ``C0, C1, ...`` by default.

    Returns
    -------
    list of artists
    """
    arts = []
    for j, (tr, text) in enumerate(zip(trajectories, labels)):
        c = colors[j] if colors is not None else f"C{j}"
        arts += ax.plot(tr.pose[:, 0], tr.pose[:, 1], "-", color=c, lw=1.6, label=text)
        arts += ax.plot(*tr.pose[-1, :2], "o", color=c, ms=4)
    arts += ax.plot(0, 0, "k+", ms=10)
    ax.set_aspect("equal")
    ax.set_xlabel("world $x$ (length units)")
    ax.set_ylabel("world $y$ (length units)")
    return arts


def theta_profiles(ax, profiles):
    """Net rotation per cycle along the two diagonals of a sliding field.

    ``profiles = (u_diag, theta_diag, u_anti, theta_anti)`` as returned by
    :func:`geogait.gaits.fields.diagonal_profile` with sign +1 and -1, each shape ``(m,)``.
    Returns the two Line2D.
    """
    s_d, th_d, s_a, th_a = profiles
    lines = (ax.plot(s_d, th_d, "-", color="tab:blue", lw=2, label=r"$u_2^{13} = u_2^{24}$")
             + ax.plot(s_a, th_a, "--", color="tab:red", lw=2, label=r"$u_2^{13} = -u_2^{24}$"))
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel(r"$u_2^{13}$ along the diagonal")
    ax.set_ylabel(r"net $\theta$ per cycle (rad)")
    ax.set_title("rotation on the diagonals")
    ax.set_xticks([-1, 0, 1])
    ax.legend(fontsize=SMALL, loc="best")
    return lines


def anisotropy_curves(ax, a, max_y, max_x, radii=()):
    """Largest fore-aft and sideways displacement per cycle against the gain radius (log-log).

    ``a``, ``max_y``, ``max_x`` shape ``(m,)``; dotted guides of slope 1 and 3 through the
    first point; grey lines at ``radii``.  Returns the list of Line2D.
    """
    a, my, mx = (np.asarray(v, dtype=float) for v in (a, max_y, max_x))
    arts = (ax.loglog(a, my, "o-", color="tab:blue", ms=3, label=r"max $|y|$ (fore-aft)")
            + ax.loglog(a, mx, "s-", color="tab:red", ms=3, label=r"max $|x|$ (sideways)")
            + ax.loglog(a, my[0] * (a / a[0]), ":", color="tab:blue", label="slope 1")
            + ax.loglog(a, mx[0] * (a / a[0]) ** 3, ":", color="tab:red", label="slope 3"))
    for r in radii:
        arts.append(ax.axvline(r, color="0.8", lw=0.8, zorder=0))
    ax.set_xlabel("gain radius $a$")
    ax.set_ylabel("displacement per cycle (length units)")
    ax.set_title("largest displacement on the circle")
    ax.legend(fontsize=SMALL, loc="lower right")
    return arts


def anisotropy_ratio(ax, a, ratio, radii=(), radii_ratio=(), square_ratio=None):
    """The anisotropy ratio ``max |y| / max |x|`` against the gain radius (semi-log).

    ``a``, ``ratio`` shape ``(m,)``; the marked ``radii`` with their ``radii_ratio``; a
    dashed line at ``square_ratio`` (the ratio over the whole scaling square).
    Returns the list of artists.
    """
    arts = ax.semilogy(a, ratio, "k-", lw=1.5, label="on the circle")
    if len(radii):
        arts += ax.semilogy(radii, radii_ratio, "o", color="tab:red",
                            label=", ".join(f"{r:g}" for r in radii))
    if square_ratio is not None:
        arts.append(ax.axhline(square_ratio, color="tab:green", ls="--", label="whole square"))
    ax.set_xlabel("gain radius $a$")
    ax.set_ylabel(r"max $|y|$ / max $|x|$")
    ax.set_title("translational anisotropy")
    ax.legend(fontsize=SMALL, loc="upper right")
    return arts


def _figure(width, height):
    """A constrained-layout Figure outside pyplot: a notebook shows it only when published."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def group_marks(records, key="u2"):
    """Gait records (``"label"`` and ``key``) grouped by their inputs, for :func:`mark_inputs`.

    Returns ``points (k, 2)`` and one label per point; gaits with equal inputs share one
    point, labelled ``"4, 9"``.

    >>> group_marks([{"label": 4, "u2": [0, 0]}, {"label": 5, "u2": [1, -1]},
    ...              {"label": 9, "u2": [0, 0]}])
    (array([[ 0.,  0.],
           [ 1., -1.]]), ['4, 9', '5'])
    """
    groups = {}
    for r in records:
        groups.setdefault(tuple(float(v) for v in r[key]), []).append(str(r["label"]))
    return np.array(list(groups), dtype=float).reshape(-1, 2), [", ".join(v) for v in
                                                              groups.values()]


def field_figure(field, points=(), labels=(), *, radii=(), label_panels=(0, 1, 2), offset=None,
                 title=None, width=COLUMN_WIDTH):
    """Fig. 6a/6d/6e: a field's x, y and theta panels in a row, with diagonals and marks.

    :func:`field_panels` (colour bars on top), each with
    :func:`~geogait.plotting.diagonals`, the :func:`gain_circles` of ``radii`` (labelled
    on the middle panel) and the input pairs ``points (k, 2)`` (:func:`mark_inputs`,
    written with ``labels`` on the panels ``label_panels``).  A panel whose component is
    zero everywhere gets no marks.  Returns the Figure.

    >>> import geogait as gg
    >>> f = gg.gaits.control.sliding_field(grid=5)
    >>> pts, labs = group_marks([{"label": 4, "u2": [0.5, -0.5]}, {"label": 5, "u2": [0.5, -0.5]}])
    >>> fig = field_figure(f, pts, labs, label_panels=(2,))
    >>> [t.get_text() for t in fig.axes[2].texts]
    ['4, 5']
    """
    fig = _figure(width, 0.44 * width)
    axes = fig.subplots(1, 3)
    arts = field_panels(axes, field)
    for k, ax in enumerate(axes):
        diagonals(ax)
        gain_circles(ax, radii, label=k == 1)
        if len(points) and not arts[k]["flat"]:
            mark_inputs(ax, points, list(labels) if k in label_panels else None, offset=offset)
    if title:
        fig.suptitle(title)
    return fig


def profiles_figure(profiles, titles, *, width=COLUMN_WIDTH):
    """The rotation on the two diagonals (:func:`theta_profiles`) of several sliding fields,
    side by side with a shared vertical axis.  Returns the Figure.
    """
    fig = _figure(width, 0.4 * width)
    axes = fig.subplots(1, len(profiles), sharey=True, squeeze=False)[0]
    for k, (ax, prof, title) in enumerate(zip(axes, profiles, titles)):
        theta_profiles(ax, prof)
        ax.set_title(title)
        if k:
            ax.set_ylabel("")
    return fig


def course_figure(courses, marks, trajectories, labels, *, width=COLUMN_WIDTH):
    """Fig. 6c: the closed courses per cycle (x stretched, with a true-scale inset) beside
    body paths at true scale.

    Parameters
    ----------
    courses, marks
        As in :func:`course_contours`.
    trajectories, labels
        As in :func:`course_paths` (e.g. five cycles for eight directions of the gains).

    Returns
    -------
    Figure
    """
    fig = _figure(width, 0.62 * width)
    ax, ap = fig.subplots(1, 2, gridspec_kw=dict(width_ratios=[3.0, 1.0]))
    course_contours(ax, courses, marks=marks)
    ax.axhline(0, color="0.8", lw=0.6, zorder=0)
    ax.axvline(0, color="0.8", lw=0.6, zorder=0)
    ax.set_xlabel("net $x$ per cycle (length units; axis stretched)")
    ax.set_title("course per cycle round the circles of gains")
    ax.legend(loc="lower right", title="gain radius", fontsize=SMALL, title_fontsize=SMALL)
    ax.xaxis.set_major_locator(mpl.ticker.MaxNLocator(5, symmetric=True))
    inset = ax.inset_axes([0.62, 0.27, 0.2, 0.46])  # in the gap between a = 0.4 and 0.7
    course_contours(inset, courses, arrow_at=None)
    inset.set_aspect("equal")
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_xlabel("")
    inset.set_ylabel("")
    inset.set_title("true scale", fontsize=SMALL)
    course_paths(ap, trajectories, labels)
    lim = max(1.2, float(max(np.abs(t.pose[:, 0]).max() for t in trajectories)) * 1.1)
    ap.set_xlim(-lim, lim)
    ap.set_xticks([-1, 0, 1])
    ap.set_title("five cycles")
    fig.legend(*ap.get_legend_handles_labels(), loc="outside right center", fontsize=SMALL,
               title=r"$\delta$", title_fontsize=SMALL, frameon=False)
    return fig


def anisotropy_figure(a, max_y, max_x, radii=(), radii_ratio=(), square_ratio=None, *,
                      width=COLUMN_WIDTH):
    """Translational anisotropy: :func:`anisotropy_curves` beside :func:`anisotropy_ratio`.

    ``a``, ``max_y``, ``max_x`` shape ``(m,)``.  Returns the Figure.
    """
    fig = _figure(width, 0.45 * width)
    ax1, ax2 = fig.subplots(1, 2)
    anisotropy_curves(ax1, a, max_y, max_x, radii)
    anisotropy_ratio(ax2, a, np.asarray(max_y) / np.asarray(max_x), radii, radii_ratio,
                     square_ratio)
    return fig
