r"""Shape-space panels (Figs. 2b-f, 4a, 4c-e, 5): axes, ``F``, singular shapes, paths, fields.

Every function draws onto the ``Axes`` it is given and returns what it drew; nothing
here computes mechanics beyond evaluating the public API of :mod:`geogait` on grids
and paths.  Shape-space conventions: ``alpha = (alpha_i, alpha_j)`` in radians, grids
shaped ``(n, n)`` as returned by :func:`geogait.plotting.shape_grid` (first index
``alpha_i``), vector fields shaped ``(n, n, 2)``.

>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import matplotlib.pyplot as plt
>>> import geogait as gg
>>> fig, ax = plt.subplots()
>>> cs = draw_F_contours(ax, gg.rigid_quadruped().stance(1, 3), n=21)
>>> len(cs.levels) > 3
True
>>> plt.close(fig)
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection

from geogait.plotting import COMPONENTS, MIN_FONT_PT, STANCE_COLOR, diverging_heatmap, legend_panel, shape_grid
from geogait.plotting import diagonals as _diagonals

__all__ = [
    "shape_axes",
    "draw_F_contours",
    "mark_singular",
    "quiver_field",
    "draw_connection_field",
    "draw_connection_fields",
    "draw_panel",
    "draw_panels",
    "draw_subgait_contours",
    "draw_stance_windows",
    "draw_subpanels",
    "draw_path",
    "draw_stance_path",
    "annotate_subgait",
    "draw_colored_path",
    "draw_ribbon",
    "draw_two_beat_ribbon",
    "draw_two_beat_ribbons",
    "draw_variant_paths",
    "variant_key",
    "variant_paths_figure",
]

WINDOW = ((-np.pi / 2, np.pi / 2), (-np.pi / 2, np.pi / 2))


def shape_axes(ax, limits=WINDOW, title: str | None = None, diagonals: bool = False,
               names=("1", "2")):
    r"""Label ``ax`` as a reduced shape space: ``alpha_i`` across, ``alpha_j`` up, radians.

    Sets the view to ``limits (2, 2)`` (the swing window by default) and an equal aspect.
    ``names`` are the leg numbers ``(i, j)`` of the axes, e.g. a stance pair's ``pair``.
    With ``diagonals`` also draw the lines ``alpha_i = alpha_j`` and ``alpha_i = -alpha_j``.
    Returns the list of artists added (the diagonals).
    """
    lim = np.asarray(limits, float)
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    ax.set_xlabel(rf"$\alpha_{names[0]}$ (rad)")
    ax.set_ylabel(rf"$\alpha_{names[1]}$ (rad)")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return _diagonals(ax, lim=np.pi, lw=0.8) if diagonals else []


def draw_F_contours(ax, stance, n=101, levels=14, cmap="Greys", labels=False, linewidths=0.8,
                    colors=None):
    """Contours of ``F`` (paper eq. 3) of ``stance`` over its swing window on an ``n x n`` grid.

    ``labels`` writes the level on the lines; ``linewidths=None`` takes matplotlib's
    default; ``colors`` (one colour for all lines) replaces ``cmap``.  Returns the
    ContourSet.
    """
    lim = stance.limits()
    A1, A2, alpha = shape_grid(lim, n)
    F = stance.F(alpha)
    style = {"colors": colors} if colors is not None else {"cmap": cmap}
    cs = ax.contour(A1, A2, F, levels=levels, linewidths=linewidths, **style)
    if labels:
        ax.clabel(cs, fontsize=MIN_FONT_PT, fmt="%g")
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    return cs


def mark_singular(ax, stance, color="k", label=True, annotate=True):
    """Mark the singular shapes (critical points of ``F``) in the swing window with crosses.

    ``annotate`` writes the kind (and ``F`` at a maximum) beside each cross; ``label``
    gives the first cross a legend entry.  Returns the artists.
    """
    arts = []
    for c in stance.critical_points_cached():
        if not c.in_window:
            continue
        arts += ax.plot(*c.alpha, "X", color=color, ms=9, mec="w", mew=0.8, zorder=6,
                        label="singular shape" if label else None)
        label = False
        if annotate:
            text = f"F max\n{c.F:.2f}" if c.kind == "maximum" else c.kind
            arts.append(ax.annotate(text, c.alpha, textcoords="offset points", xytext=(6, 6),
                                    fontsize=MIN_FONT_PT))
    return arts


def quiver_field(ax, A1, A2, V, color=None, **kw):
    """Quiver of a 2-vector field ``V (n, n, 2)`` on the grid ``A1, A2 (n, n)``; returns the Quiver.

    Without ``color`` the arrows are coloured by the field's magnitude on a map whose
    light end stays visible on white (``cmap``, default ``"magma_r"`` from its
    lightest quarter up).
    """
    U, W = V[..., 0], V[..., 1]
    kw.setdefault("pivot", "mid")
    kw.setdefault("angles", "xy")
    if color is None:
        from matplotlib.colors import ListedColormap, to_rgba_array
        import matplotlib

        base = matplotlib.colormaps[kw.pop("cmap", "magma_r")]
        cmap = ListedColormap(to_rgba_array(base(np.linspace(0.25, 1.0, 192))))
        return ax.quiver(A1, A2, U, W, np.hypot(U, W), cmap=cmap, **kw)
    return ax.quiver(A1, A2, U, W, color=color, **kw)


def draw_connection_field(ax, A1, A2, V, name: str, color="0.1", fill: float = 0.9):
    r"""One connection vector field (a row of ``A``, paper Fig. 2b) as dark arrows to scale.

    Every arrow has the field's length at its grid node, on one scale per panel: the
    longest is ``fill`` grid spacings long.  A key above the panel gives a reference
    length (a round number near the largest magnitude).  ``name`` is the component's TeX
    symbol (``"x"``, ``"y"``, ``"\theta"``).

    Parameters
    ----------
    ax : Axes
    A1, A2 : array, shape (n, n)
        The shape grid (:func:`geogait.plotting.shape_grid`).
    V : array, shape (n, n, 2)
        The field ``A[..., k, :]`` at the grid nodes.

    Returns
    -------
    Quiver, QuiverKey

    Examples
    --------
    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> s = gg.four_bar().stance(1, 2)
    >>> A1, A2, al = shape_grid(s.limits(), 5, offset=0.1)
    >>> q, key = draw_connection_field(Figure().subplots(), A1, A2, s.connection(al)[..., 0, :], "x")
    >>> bool(q.scale > 0), key.U > 0
    (True, True)
    """
    V = np.asarray(V, float)
    mag = np.hypot(V[..., 0], V[..., 1])
    h = float(np.hypot(A1[1, 0] - A1[0, 0], A2[0, 1] - A2[0, 0]) / np.sqrt(2))
    peak = float(np.nanmax(mag)) or 1.0
    q = ax.quiver(A1, A2, V[..., 0], V[..., 1], color=color, pivot="mid", angles="xy",
                  scale_units="xy", scale=peak / (fill * h), width=0.006, headwidth=3.5)
    ref = float(f"{peak:.0e}") if peak < 1 else round(peak)
    key = ax.quiverkey(q, 0.70, 1.035, ref, rf"$|\vec A^{{{name}}}| = {ref:g}$",
                       labelpos="E", coordinates="axes", fontproperties={"size": MIN_FONT_PT})
    return q, key


def draw_connection_fields(axes, A1, A2, A, path=None, legend_ax=None):
    r"""The three connection vector fields ``A^x, A^y, A^theta`` on three axes (paper Fig. 2b).

    Each panel is :func:`draw_connection_field` of one row of ``A (n, n, 3, 2)`` with the
    diagonals dotted and, if given, a stance ``path (m, 2)`` drawn on top in red (circle to
    square, arrows giving its direction).  ``legend_ax`` (a spare axes) gets a legend.
    Returns the list of Quivers.
    """
    quivers = []
    for k, (ax, name) in enumerate(zip(axes, COMPONENTS)):
        q, _ = draw_connection_field(ax, A1, A2, np.asarray(A)[..., k, :], name)
        quivers.append(q)
        if path is not None:
            draw_path(ax, path, color=STANCE_COLOR, arrows=1, lw=1.8)
        shape_axes(ax, title=rf"$\vec A^{{{name}}}$", diagonals=True)
    if legend_ax is not None:
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], color=STANCE_COLOR, lw=1.8, marker="o", mec="k",
                          label="stance of the example gait"),
                   Line2D([], [], color="0.4", ls=":", label=r"diagonals $\alpha_1 = \pm\alpha_2$")]
        legend_panel(legend_ax, handles)
    return quivers


def draw_panel(ax, stance, component, n=101, **heatmap):
    """Heatmap of one stratified-panel component (0: x, 1: y, 2: theta) over the swing window.

    :func:`~geogait.plotting.diverging_heatmap` of ``stance.panel`` on an ``n x n`` grid
    shifted off the grid nodes by 1e-3 of a spacing (singular shapes are masked), with
    a thin dashed zero contour and no colour bar unless ``heatmap`` says otherwise.
    Returns what ``diverging_heatmap`` returned.
    """
    lim = stance.limits()
    A1, A2, alpha = shape_grid(lim, n, offset=1e-3)
    dz = stance.panel(alpha, on_singular="nan")[..., component]
    out = diverging_heatmap(ax, A1, A2, dz, **{"colorbar": False, "zero_lw": 0.6,
                                                "zero_ls": "--", **heatmap})
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    return out


def draw_panels(axes, stance, n=101, path=None, mark=None, legend_ax=None):
    r"""The x-, y- and theta-panels of ``stance`` on three axes, each with a colour bar (Fig. 2f).

    Each panel is :func:`draw_panel` (diverging map centred on zero, dashed zero
    contour) with the diagonals dotted.  A stance ``path (m, 2)`` is drawn on top in black,
    and ``mark`` (e.g. ``"+"`` or ``"−"``, its orientation relative to
    ``DeltaAlpha_F``) is written beside its midpoint.  ``legend_ax`` gets a legend.

    Returns
    -------
    list of dict
        What :func:`draw_panel` returned, per panel.

    Examples
    --------
    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> axes = Figure().subplots(1, 3)
    >>> out = draw_panels(axes, gg.four_bar().stance(1, 2), n=12)
    >>> [o["colorbar"].ax.get_ylabel() for o in out]
    ['$dz_{x}$ (length units)', '$dz_{y}$ (length units)', '$dz_{\\theta}$ (rad)']
    """
    from geogait.plotting import UNITS

    out = []
    for k, (ax, name) in enumerate(zip(axes, COMPONENTS)):
        out.append(draw_panel(ax, stance, k, n=n, colorbar=True, zero_lw=0.8, zero_color="0.3",
                              label=rf"$dz_{{{name}}}$ ({UNITS[k]})"))
        shape_axes(ax, stance.limits(), title=rf"${name}$-panel", diagonals=True,
                   names=stance.pair)
        if path is not None:
            draw_path(ax, path, color="k", arrows=2, lw=1.8)
            if mark:
                ax.annotate(mark, np.asarray(path)[len(path) // 2], textcoords="offset points",
                            xytext=(-4, 8), fontsize=16, fontweight="bold")
    if legend_ax is not None:
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], color="k", lw=1.8, marker="o", label="stance path"),
                   Line2D([], [], color="0.3", ls="--", label="zero contour"),
                   Line2D([], [], color="0.4", ls=":", label=r"diagonals $\alpha_1 = \pm\alpha_2$")]
        legend_panel(legend_ax, handles)
    return out


def draw_stance_windows(ax, stance, subgaits, n=101, component=2):
    r"""Stance windows of subgaits on one panel component (the theta-panel by default).

    ``subgaits`` maps a legend label to a :class:`~geogait.gaits.subgaits.Subgait`; the first is
    drawn as a thin black path with its direction, the others as wide translucent bands
    under it; the first one's ``alpha_*`` is a gold star.  The panel has a colour bar.
    Returns the artists.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> s = gg.four_bar().stance(1, 2)
    >>> a = {"centred": gg.Subgait(s, [0.5, 0.5]),
    ...      "off": gg.Subgait(s, [0.5, 0.5], t0=1.0, tpi=0.6)}
    >>> ax = Figure().subplots()
    >>> _ = draw_stance_windows(ax, s, a, n=12)
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['off', 'centred', '$\\alpha_*$']
    """
    from geogait.plotting import UNITS

    name = COMPONENTS[component]
    arts = [draw_panel(ax, stance, component, n=n, colorbar=True,
                       label=rf"$dz_{{{name}}}$ ({UNITS[component]})")["mesh"]]
    items = list(subgaits.items())
    for (label, sg), col in zip(items[1:], ("tab:purple", "tab:green", "tab:orange")):
        path = sg.curve(np.linspace(sg.s0, sg.spi, 200))
        arts += draw_path(ax, path, color=col, arrows=0, lw=6, alpha=0.5, ends=False,
                          label=label)
    label, first = items[0]
    arts += draw_path(ax, first.curve(np.linspace(first.s0, first.spi, 200)), color="k",
                      arrows=1, lw=1.8, label=label)
    arts += ax.plot(*first.alpha_star, "*", color="gold", mec="k", ms=14, label=r"$\alpha_*$",
                    zorder=6)
    shape_axes(ax, stance.limits(), diagonals=True, names=stance.pair)
    arts.append(ax.legend(loc="lower left", fontsize=MIN_FONT_PT))
    return arts


def draw_subgait_contours(ax, subgait, n=101, levels=8, legend=True):
    r"""A subgait in its reduced shape space ``B_ij`` on the contours of ``F_ij`` (Fig. 4a).

    Labelled grey contours of ``F``, the whole level set through ``alpha_*`` (dotted
    red), the singular shapes in the window (crosses) and the stance path from
    ``alpha_0`` (circle) to ``alpha_pi`` (square) with ``alpha_*`` (star), all named.
    Returns the list of artists.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> arts = draw_subgait_contours(ax, gg.TwoBeatGait("trot").subgaits[0], n=21)
    >>> ax.get_xlabel(), ax.get_ylabel()
    ('$\\alpha_1$ (rad)', '$\\alpha_3$ (rad)')
    """
    st = subgait.stance
    cs = draw_F_contours(ax, st, n=n, levels=levels, labels=True, linewidths=0.7, colors="0.55")
    lvl = subgait.curve.points(400)
    arts = [cs] + ax.plot(lvl[:, 0], lvl[:, 1], ":", color=STANCE_COLOR, lw=1.2,
                          label=r"level set through $\alpha_*$")
    arts += mark_singular(ax, st, annotate=False)
    arts += draw_stance_path(ax, subgait, end_labels=True, label="stance path")
    shape_axes(ax, st.limits(), names=st.pair)
    if legend:
        arts.append(ax.legend(loc="lower left", fontsize=MIN_FONT_PT))
    return arts


def draw_path(ax, path, color="k", arrows: int = 2, lw: float = 2.0, label=None,
              ends: bool = True, **kw):
    """Draw a shape path ``path (m, 2)`` with arrowheads giving its direction; returns the artists.

    With ``ends`` the start is a circle and the end a square (black edges).
    """
    path = np.asarray(path, float)
    arts = ax.plot(path[:, 0], path[:, 1], "-", color=color, lw=lw, label=label, zorder=3, **kw)
    for f in np.linspace(0, 1, arrows + 2)[1:-1]:
        i = int(f * (len(path) - 1))
        arts.append(ax.annotate("", xy=path[i + 1], xytext=path[i - 1], arrowprops=dict(
            arrowstyle="-|>", color=color, lw=lw, mutation_scale=14)))
    if ends:
        arts += ax.plot(*path[0], "o", color=color, ms=6, mec="k", zorder=5)
        arts += ax.plot(*path[-1], "s", color=color, ms=6, mec="k", zorder=5)
    return arts


def draw_stance_path(ax, subgait, color=STANCE_COLOR, n=120, arrows=2, lw=2.2, ends=True,
                     star=True, label=None, end_labels=False):
    r"""Draw a subgait's stance path in its ``B_ij`` from ``alpha_0`` to ``alpha_pi``.

    :func:`draw_path` of the stance sampled at ``n`` phases; with ``star`` the reference
    point ``alpha_*`` is a gold star, and ``end_labels`` names the three shapes.
    Returns the list of artists.
    """
    arts = draw_path(ax, subgait.shape(np.linspace(0.0, np.pi, n)), color=color, arrows=arrows,
                     lw=lw, label=label, ends=ends)
    named = []
    if ends:
        named += [(r"$\alpha_0$", subgait.alpha_0, (5, -10)),
                  (r"$\alpha_\pi$", subgait.alpha_pi, (5, 4))]
    if star:
        arts += ax.plot(*subgait.alpha_star, "*", color="gold", ms=12, mec="k", zorder=6)
        named.append((r"$\alpha_*$", subgait.alpha_star, (-14, 6)))
    for text, a, offset in named if end_labels else []:
        arts.append(ax.annotate(text, a, textcoords="offset points", xytext=offset,
                                fontsize=MIN_FONT_PT + 1))
    return arts


def annotate_subgait(ax, subgait, n: int = 200, fontsize: float = MIN_FONT_PT,
                     legend: bool = False, level: bool = False):
    """Show a subgait's flow parameters on a shape-space ``ax`` (Fig. 2c/e); returns the artists.

    Draws the arc from ``alpha*`` to ``alpha_0`` (length ``|s0|``, blue) and from
    ``alpha*`` to ``alpha_pi`` (length ``|spi|``, red), the stance path between them with
    its direction, and labels the three shapes and the level ``F``; ``level`` also draws
    the whole level set (dotted purple), ``legend`` adds a legend, lower left.
    """
    sg = subgait
    arts = []
    if level:
        pts = sg.curve.points(400)
        arts += ax.plot(pts[:, 0], pts[:, 1], ":", color="tab:purple", lw=1.2,
                        label=f"level set F = {sg.curve.F0:.3f}")
    for s_end, col, name in ((sg.s0, "tab:blue", "t_0"), (sg.spi, "tab:red", r"t_\pi")):
        arc = sg.curve(np.linspace(0.0, s_end, n))
        arts += ax.plot(arc[:, 0], arc[:, 1], "-", color=col, lw=5, alpha=0.45,
                        label=rf"${name} = {abs(s_end):.2f}$")
    stance = sg.curve(np.linspace(sg.s0, sg.spi, n))
    arts += draw_path(ax, stance, color="k", arrows=2, lw=1.5, label="stance path")
    for a, txt in ((sg.alpha_star, r"$\alpha_*$"), (sg.alpha_0, r"$\alpha_0$"),
                   (sg.alpha_pi, r"$\alpha_\pi$")):
        arts += ax.plot(*a, "o", mfc="w", mec="k", ms=7, zorder=6)
        arts.append(ax.annotate(txt, a, textcoords="offset points", xytext=(6, 6),
                                fontsize=fontsize + 2))
    if not level:
        arts.append(ax.annotate(f"F = {sg.curve.F0:.3f}",
                                sg.curve(np.array([sg.curve.period / 2]))[0],
                                textcoords="offset points", xytext=(4, -12), fontsize=fontsize))
    if legend:
        arts.append(ax.legend(loc="lower left", fontsize=fontsize))
    return arts


def draw_colored_path(ax, points, values, cmap="RdBu_r", norm=None, lw=5.0):
    """A polyline ``points (n, 2)`` coloured by ``values (n,)``; returns the LineCollection."""
    pts = np.asarray(points, float)
    seg = np.stack([pts[:-1], pts[1:]], 1)
    vals = np.asarray(values, float)
    lc = LineCollection(seg, cmap=cmap, norm=norm, lw=lw, capstyle="round", zorder=3)
    lc.set_array((vals[:-1] + vals[1:]) / 2)
    ax.add_collection(lc)
    return lc


def draw_ribbon(ax, points_a, points_b, values, cmap="RdBu_r", norm=None, lw=1.2, every=1):
    """Segments joining ``points_a[k]`` to ``points_b[k]`` (both ``(n, 2)``), coloured by value.

    Draws the "warped surface" between two paths whose points are paired by gait phase
    (Fig. 4e); ``values`` has shape ``(n,)``.  Returns the LineCollection.
    """
    a, b = np.asarray(points_a, float)[::every], np.asarray(points_b, float)[::every]
    lc = LineCollection(np.stack([a, b], 1), cmap=cmap, norm=norm, lw=lw, alpha=0.85, zorder=2)
    lc.set_array(np.asarray(values, float)[::every])
    ax.add_collection(lc)
    return lc


def draw_subpanels(axes, subgaits, n=101):
    r"""The x, y and theta subpanels of two subgaits: rows are components, columns subgaits.

    ``axes`` has shape ``(3, 2)`` (paper Fig. 4c in the first column, 4d in the second for
    the trot).  Each panel is the stance pair's stratified panel on a diverging map
    centred on zero, on one colour scale per row (the larger magnitude of the two), with
    grey ``F`` contours, the singular shape and the stance path in black.  One colour bar
    per row, on the right.  Returns the colour bars.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> axes = Figure().subplots(3, 2)
    >>> cbs = draw_subpanels(axes, gg.TwoBeatGait("trot").subgaits, n=12)
    >>> [cb.ax.get_ylabel() for cb in cbs][2]
    '$dz^{\\theta}$ (rad)'
    """
    from geogait.plotting import UNITS

    axes = np.asarray(axes)
    cbars = []
    for r, name in enumerate(COMPONENTS):
        vlim = 0.0
        for sg in subgaits:  # one scale per row, as the subgaits' panels are compared
            lim = sg.stance.limits()
            _, _, al = shape_grid(lim, n, offset=1e-3)
            vlim = max(vlim, float(np.nanmax(np.abs(sg.stance.panel(al, on_singular="nan")[..., r]))))
        for c, sg in enumerate(subgaits):
            ax, st = axes[r, c], sg.stance
            mesh = draw_panel(ax, st, r, n=n, vlim=vlim)["mesh"]
            draw_F_contours(ax, st, n=n, levels=10, cmap="Greys", linewidths=0.5)
            mark_singular(ax, st, label=False, annotate=False)
            draw_stance_path(ax, sg, color="k", lw=2)
            i, j = st.pair
            shape_axes(ax, st.limits(), names=st.pair, title=rf"${name}$-panel of $S_{{{i}{j}}}$")
        cbars.append(ax.figure.colorbar(mesh, ax=list(axes[r]), shrink=0.9,
                                        label=rf"$dz^{{{name}}}$ ({UNITS[r]})"))
    return cbars


def draw_two_beat_ribbon(ax, gait, tau, values, vlim, name="x", every=1):
    r"""One component of the two-beat panel as a ribbon between the two stance paths (Fig. 4e).

    ``B_ij`` and ``B_kl`` are overlaid on common axes ``(alpha_i, alpha_j)``.  At each
    phase ``tau`` in ``[0, pi]`` a thin segment joins the first pair's shape at ``tau`` to
    the second pair's at ``pi - tau`` (the paper's ":math:`-\tau`"); it and both stance
    paths are coloured by ``values (n,)``, on a diverging scale ``[-vlim, vlim]``.
    Returns the LineCollection of the ribbon (for a colour bar).

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> g = gg.TwoBeatGait("trot")
    >>> tau = np.linspace(0, np.pi, 9)
    >>> dz = g.two_beat_panel(tau)[2]
    >>> lc = draw_two_beat_ribbon(Figure().subplots(), g, tau, dz[:, 1], 1.0, "y")
    >>> len(lc.get_segments())
    9
    """
    from matplotlib.colors import Normalize

    sa, sb = gait.subgaits
    tau = np.asarray(tau, float)
    a, b = sa.shape(tau), sb.shape(np.pi - tau)
    norm = Normalize(-vlim, vlim)
    lc = draw_ribbon(ax, a, b, values, norm=norm, every=every)
    draw_colored_path(ax, a, values, norm=norm, lw=6)
    draw_colored_path(ax, b, values, norm=norm, lw=6)
    for sg in gait.subgaits:
        i, j = sg.stance.pair
        draw_stance_path(ax, sg, color="k", lw=0.8, arrows=1, star=False)
        ax.annotate(rf"$B_{{{i}{j}}}$", sg.shape(np.pi / 5), textcoords="offset points",
                    xytext=(8, 8), fontsize=MIN_FONT_PT + 1)
    for p in (a[0], b[0]):
        ax.annotate(r"$\tau = 0$", p, textcoords="offset points", xytext=(4, -14),
                    fontsize=MIN_FONT_PT)
    ax.set_xlim(-1.0, 1.0)
    ax.set_ylim(-1.0, 1.0)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$\alpha_i$ (rad)")
    ax.set_ylabel(r"$\alpha_j$ (rad)")
    ax.set_title(rf"${name}$ component")
    return lc


def draw_two_beat_ribbons(axes, gait, tau, total, sub, legend_ax=None, every=None):
    r"""The three components of a two-beat panel as ribbons, each with a colour bar (Fig. 4e).

    ``axes`` holds three axes (x, y, theta); each is :func:`draw_two_beat_ribbon` of one
    column of ``total (n, 3)``, on a scale that also covers the first subpanel ``sub (n, 3)``.
    ``every`` thins the ribbon's segments (default: about 60 of them).  ``legend_ax`` gets
    a legend.  Returns the colour bars.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> g = gg.TwoBeatGait("trot")
    >>> tau = np.linspace(0, np.pi, 9)
    >>> dza, dzb, dz, _, _ = g.two_beat_panel(tau)
    >>> cbs = draw_two_beat_ribbons(Figure().subplots(1, 3), g, tau, dz, dza)
    >>> cbs[2].ax.get_ylabel()
    '$dz^{\\theta}_{13 \\leftrightarrow 24}$ (rad)'
    """
    from geogait.plotting import UNITS

    (i, j), (k, m) = (sg.stance.pair for sg in gait.subgaits)
    every = max(1, len(tau) // 60) if every is None else every
    cbars = []
    for c, (ax, name) in enumerate(zip(axes, COMPONENTS)):
        vlim = float(max(np.max(np.abs(total[:, c])), np.max(np.abs(sub[:, c])))) or 1.0
        lc = draw_two_beat_ribbon(ax, gait, tau, total[:, c], vlim, name, every=every)
        label = rf"$dz^{{{name}}}_{{{i}{j} \leftrightarrow {k}{m}}}$ ({UNITS[c]})"
        cbars.append(ax.figure.colorbar(lc, ax=ax, shrink=0.7, label=label))
    if legend_ax is not None:
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], color="0.3", lw=6, alpha=0.6,
                          label="stance paths, coloured by the panel"),
                   Line2D([], [], color="0.3", lw=1.2, label=r"pairs of shapes at $\tau$, $-\tau$"),
                   Line2D([], [], color="k", lw=0.8, label="direction of each stance")]
        legend_panel(legend_ax, handles, title=rf"axes: $(\alpha_{i}, \alpha_{j})$ in $B_{{{i}{j}}}$, "
                                               rf"$(\alpha_{k}, \alpha_{m})$ in $B_{{{k}{m}}}$")
    return cbars


def draw_variant_paths(axes, variants, colors, label, reference, n=101, limits=None):
    """One ``B_13`` panel per gait variant: its first stance path against a reference path.

    Each panel shows the contours of the first pair's F (grey), its singular shapes, the
    reference gait's stance path as a wide grey band and the variant's path on top, from
    ``alpha_0`` (circle) to ``alpha_pi`` (square), with ``alpha_*`` as a star (Fig. 5,
    top row; :func:`variant_key` explains the markers).

    Parameters
    ----------
    axes : sequence of Axes, one per variant
    variants : dict
        Input value -> :class:`~geogait.gaits.twobeat.TwoBeatGait`, drawn in order.
    colors : dict
        Input value -> matplotlib colour.
    label : str
        Title template, formatted with the input value, e.g. ``"$u_1^{{13}} = {:g}$"``.
    reference : TwoBeatGait
        The gait drawn underneath (the fiducial trot).
    n : int
        Grid points per axis of the F contours.
    limits : array, shape (2, 2), optional
        The view (the pair's swing window by default; the contours cover the window).

    Returns
    -------
    list of Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> import geogait as gg
    >>> fid = gg.TwoBeatGait("trot")
    >>> fig, axs = plt.subplots(1, 2)
    >>> v = {0.5: gg.TwoBeatGait("trot", u1=(0.5, 1)), -0.5: gg.TwoBeatGait("trot", u1=(-0.5, 1))}
    >>> len(draw_variant_paths(axs, v, {0.5: "C0", -0.5: "C1"}, "u = {:g}", fid, n=11))
    2
    >>> plt.close(fig)
    """
    for k, (ax, (key, g)) in enumerate(zip(axes, variants.items())):
        sg = g.subgaits[0]
        draw_F_contours(ax, sg.stance, n=n, levels=10, cmap="Greys")
        mark_singular(ax, sg.stance, label=False, annotate=False)
        draw_stance_path(ax, reference.subgaits[0], color="0.7", lw=5, arrows=0, ends=False,
                         star=False)
        draw_stance_path(ax, sg, color=colors[key], lw=2.2, arrows=1)
        shape_axes(ax, sg.stance.limits() if limits is None else limits,
                   title=label.format(key), names=sg.stance.pair)
    return list(axes)


def _variant_handles(reference_label):
    from matplotlib.lines import Line2D

    return [Line2D([], [], color="0.7", lw=5, label=reference_label),
               Line2D([], [], marker="o", ls="", color="0.5", mec="k", label=r"$\alpha_0$"),
               Line2D([], [], marker="s", ls="", color="0.5", mec="k", label=r"$\alpha_\pi$"),
               Line2D([], [], marker="*", ls="", color="gold", mec="k", ms=12,
                      label=r"$\alpha_*$"),
               Line2D([], [], marker="X", ls="", color="k", mec="w", ms=9,
                      label="singular shape")]


def variant_key(ax, reference_label="fiducial path"):
    """A legend on an empty ``ax`` for :func:`draw_variant_paths`' markers; returns it."""
    ax.set_axis_off()
    return ax.legend(handles=_variant_handles(reference_label), loc="center", fontsize=10,
                     frameon=False)


def variant_paths_figure(variants, colors, label, reference, *, n=101, ncols=3, limits=None,
                         width=7.0):
    """Fig. 5, top: :func:`draw_variant_paths` on a grid of ``ncols`` columns, the marker key
    (:func:`variant_key`) in the first free cell or under the grid.  Returns the Figure.
    """
    from matplotlib.figure import Figure

    nrows = -(-len(variants) // ncols)
    free = nrows * ncols > len(variants)
    fig = Figure(figsize=(width, width / ncols * nrows * 1.05 + (0 if free else 0.5)),
                 layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=True, sharey=True).ravel()
    draw_variant_paths(axes[:len(variants)], variants, colors, label, reference, n=n,
                       limits=limits)
    for k, ax in enumerate(axes):
        if k % ncols:
            ax.set_ylabel("")
        if k + ncols < len(variants):  # another panel below shows the x axis
            ax.set_xlabel("")
        else:
            ax.tick_params(labelbottom=True)
    if free:
        variant_key(axes[len(variants)])
        for ax in axes[len(variants) + 1:]:
            ax.set_axis_off()
    else:
        fig.legend(handles=_variant_handles("fiducial path"), loc="outside lower center",
                   ncols=5, fontsize=10, frameon=False)
    return fig
