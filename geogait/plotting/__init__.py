"""Matplotlib drawing for the book, organised by what it draws.  Math modules never import this.

Each drawing function draws onto an ``Axes`` it is given and returns what it drew.
This package module holds the pieces every panel shares (:func:`save_figure`,
:func:`shape_grid`, :func:`diverging_heatmap`, :func:`diagonals`, the colours and the
component symbols) and imports no matplotlib itself; the drawings live in submodules:

* :mod:`geogait.output.geometry` -- the drawn geometry as arrays (numpy only; the
  recordings use it too);
* :mod:`geogait.plotting.robot` -- a system's body, legs, feet and frames;
* :mod:`geogait.plotting.shape_space` -- shape-space panels: axes, contours of ``F``,
  singular shapes, stance paths, vector fields, stratified panels;
* :mod:`geogait.plotting.world` -- motion in the world: body paths with robot
  snapshots, displacement arrows;
* :mod:`geogait.plotting.phase` -- quantities against the gait phase;
* :mod:`geogait.plotting.fields` -- displacement fields over input spaces and courses;
* ``geogait.plotting.curves`` -- a subgait's displacement against one input;
* :mod:`geogait.plotting.animate` -- browser-only animations of trajectories.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from geogait._io import atomic_write

__all__ = [
    "save_figure",
    "shape_grid",
    "diverging_heatmap",
    "diagonals",
    "legend_panel",
    "inset_grid",
    "two_over_one",
    "legibility",
    "smallest_text_pt",
    "COMPONENTS",
    "UNITS",
    "STANCE_COLOR",
    "SWING_COLOR",
    "MAX_WIDTH_IN",
    "MIN_FONT_PT",
]

STANCE_COLOR = "tab:red"
SWING_COLOR = "tab:blue"
#: TeX symbols of the three displacement (and panel) components, in order (x, y, theta)
COMPONENTS = ("x", "y", r"\theta")
#: their units
UNITS = ("length units", "length units", "rad")
#: the widest a book figure may be (inches): the theme's 672 px text column (at 1280 px)
#: at the book's 96 dpi, so that a figure is shown pixel for pixel and 9 pt text is 12 px
MAX_WIDTH_IN = 7.0
#: the smallest text (points) a book figure may carry at that width: 13 px on screen, and
#: a mathtext sub- or superscript of it (0.7 of its size) 7 pt, 9.3 px
MIN_FONT_PT = 10.0


def save_figure(fig, out_dir, name: str, formats=("png", "svg"), dpi: int = 150) -> list:
    """Write ``fig`` as ``<out_dir>/figures/<name>.<fmt>`` for each format, atomically.

    Returns the list of written paths.  ``name`` follows the paper panel, e.g.
    ``"fig4b_trot_trajectory"``.  A PNG carries two text chunks, ``geogait:dpi`` and
    ``geogait:min_font_pt`` (the smallest text, sub- and superscripts included,
    :func:`smallest_text_pt`): with the width it is shown at, they give the size of that
    text on the reader's screen (the book's browser test checks it).
    """
    folder = Path(out_dir) / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    small = smallest_text_pt(fig)
    meta = {"png": {"geogait:dpi": f"{dpi:g}", "geogait:min_font_pt": f"{small:.3g}"}}
    paths = []
    for fmt in formats:
        paths.append(atomic_write(folder / f"{name}.{fmt}", lambda fh, fmt=fmt: fig.savefig(
            fh, format=fmt, dpi=dpi, bbox_inches="tight", metadata=meta.get(fmt))))
    return paths


def shape_grid(limits, n: int, offset: float = 0.0):
    """A ``n x n`` grid over the rectangle ``limits (2, 2)``; returns ``(A1, A2, alpha (n, n, 2))``.

    ``offset`` (a fraction of the spacing) shifts the grid off exact singular shapes
    such as the origin of the four-bar.

    >>> A1, A2, alpha = shape_grid([[-1, 1], [0, 2]], 3)
    >>> alpha.shape, A1[:, 0].tolist(), A2[0].tolist()
    ((3, 3, 2), [-1.0, 0.0, 1.0], [0.0, 1.0, 2.0])
    """
    lim = np.asarray(limits, dtype=float)
    h = (lim[:, 1] - lim[:, 0]) / (n - 1)
    g1 = np.linspace(lim[0, 0], lim[0, 1], n) + offset * h[0]
    g2 = np.linspace(lim[1, 0], lim[1, 1], n) + offset * h[1]
    A1, A2 = np.meshgrid(g1, g2, indexing="ij")
    return A1, A2, np.stack([A1, A2], -1)


def diverging_heatmap(ax, x, y, z, *, vlim=None, cmap="RdBu_r", zero_tol=1e-9, colorbar=True,
                      label="", zero_color="k", zero_lw=1.2, zero_ls="solid"):
    """Heatmap of ``z (n, m)`` on the grid ``x, y (n, m)``, centred at zero, with its zero contour.

    The diverging colour map runs over ``[-vlim, vlim]`` (default ``max |z|``), so white
    is zero (red positive, blue negative with the default map).  A ``z`` that is
    numerically zero everywhere (``max |z| < zero_tol``) is drawn on the scale ``vlim``
    (or +-1) with no contour, and the panel says so.  Used for the stratified panels
    (Fig. 2f, 4c-d) and the displacement fields (Fig. 6a, 6d-e).

    Parameters
    ----------
    ax : Axes
    x, y : array, shape (n, m)
        Grid (``indexing="ij"``; ``x`` on the horizontal axis).
    z : array, shape (n, m)
        Values (NaN where undefined, e.g. at singular shapes).
    vlim : float, optional
    cmap : str
    zero_tol : float
    colorbar : bool
        Add a colour bar (with ``label``).
    label : str
    zero_color, zero_lw, zero_ls
        Colour, width and line style of the zero contour.

    Returns
    -------
    dict
        ``"mesh"`` (QuadMesh), ``"contour"`` (ContourSet or None), ``"colorbar"`` (or None).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> x, y, _ = shape_grid([[-1, 1], [-1, 1]], 5)
    >>> out = diverging_heatmap(ax, x, y, 0.0 * x)
    >>> out["contour"] is None, out["mesh"].get_clim()
    (True, (-1.0, 1.0))
    """
    x, y, z = (np.asarray(v, dtype=float) for v in (x, y, z))
    peak = float(np.nanmax(np.abs(z)))
    flat = peak < zero_tol
    half = float(vlim) if vlim is not None else (1.0 if flat else peak)
    mesh = ax.pcolormesh(x, y, z, cmap=cmap, vmin=-half, vmax=half, shading="nearest",
                         rasterized=True)
    contour = None
    if not flat:
        contour = ax.contour(x, y, z, levels=[0.0], colors=zero_color, linewidths=zero_lw,
                             linestyles=zero_ls)
    else:
        ax.text(0.5, 0.5, f"zero everywhere\n(max |value| = {peak:.2g})", transform=ax.transAxes,
                ha="center", va="center", fontsize=MIN_FONT_PT,
                bbox=dict(boxstyle="round", fc="white", alpha=0.8))
    cbar = ax.figure.colorbar(mesh, ax=ax, shrink=0.8, label=label) if colorbar else None
    return {"mesh": mesh, "contour": contour, "colorbar": cbar}


def diagonals(ax, *, lim=1.0, color="0.4", lw=0.9):
    """Dotted guide lines along ``a = b`` and ``a = -b`` over ``[-lim, lim]``; returns the lines."""
    t = np.array([-lim, lim])
    return (ax.plot(t, t, ":", color=color, lw=lw)
            + ax.plot(t, -t, ":", color=color, lw=lw))


def legend_panel(ax, handles, labels=None, *, title=None, fontsize=MIN_FONT_PT, **kw):
    """Use ``ax`` (a spare cell of a panel grid) for a legend only; returns the Legend.

    ``handles`` are artists (proxy lines are fine); ``labels`` default to theirs.

    >>> from matplotlib.figure import Figure
    >>> from matplotlib.lines import Line2D
    >>> ax = Figure().subplots()
    >>> leg = legend_panel(ax, [Line2D([], [], color="k")], ["a path"])
    >>> [t.get_text() for t in leg.get_texts()], ax.axison
    (['a path'], False)
    """
    ax.set_axis_off()
    labels = [h.get_label() for h in handles] if labels is None else labels
    kw.setdefault("loc", "center")
    return ax.legend(handles, labels, title=title, fontsize=fontsize,
                     title_fontsize=fontsize, frameon=False, **kw)


def inset_grid(fig, n=4, ratio=2.3):
    """A large square panel on the left of ``fig`` and ``n`` small ones in two columns beside it.

    Used for a shape-space plot with the robot drawn at a few of its shapes (Fig. 2c).
    ``ratio`` is the width of the large panel relative to a small one.  Returns the
    large axes followed by the small ones, row by row.

    >>> from matplotlib.figure import Figure
    >>> axes = inset_grid(Figure(), 4)
    >>> len(axes)
    5
    """
    rows = (n + 1) // 2
    gs = fig.add_gridspec(rows, 3, width_ratios=[ratio, 1, 1])
    big = fig.add_subplot(gs[:, 0])
    return [big] + [fig.add_subplot(gs[k // 2, 1 + k % 2]) for k in range(n)]


def two_over_one(fig, height_ratios=(1.25, 1.0)):
    """Two panels side by side over one panel spanning the width of ``fig``.

    Returns ``((top_left, top_right), bottom)``.

    >>> from matplotlib.figure import Figure
    >>> (a, b), c = two_over_one(Figure())
    >>> c.get_subplotspec().colspan
    range(0, 2)
    """
    gs = fig.add_gridspec(2, 2, height_ratios=height_ratios)
    return (fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])), fig.add_subplot(gs[1, :])


def smallest_text_pt(fig) -> float:
    """The smallest text ``fig`` draws, in points, sub- and superscripts included.

    Each visible, non-empty text counts with its font size; a text with mathtext
    (``$...$``) with the smallest glyph matplotlib's mathtext lays out for it, so a
    subscript counts at 0.7 of its label's size (``mathtext.SHRINK_FACTOR``), a
    subscript's subscript at 0.49.

    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> _ = ax.set_xlabel("$u_1^{13}$", fontsize=10)
    >>> _ = ax.tick_params(labelsize=12)
    >>> round(smallest_text_pt(ax.figure), 2)
    7.0
    """
    from matplotlib.cbook import is_math_text
    from matplotlib.mathtext import MathTextParser
    from matplotlib.text import Text

    fig.draw_without_rendering()
    parser, sizes = MathTextParser("path"), []
    for t in fig.findobj(Text):
        text = t.get_text()
        if not (t.get_visible() and text.strip() and t.figure is not None
                and (t.axes is None or t.axes.get_visible())):
            continue
        size = t.get_fontsize()
        if is_math_text(text) and not t.get_usetex():
            glyphs = parser.parse(text, dpi=72, prop=t.get_fontproperties()).glyphs
            size = min((g[1] for g in glyphs), default=size)
        sizes.append(float(size))
    return min(sizes, default=float("inf"))


def legibility(fig) -> dict:
    """How a figure will read in the book: its saved width and its smallest text.

    Lays the figure out (as :func:`save_figure` does, ``bbox_inches="tight"``) and
    returns ``{"width_in": ..., "height_in": ..., "min_font_pt": ...}``: the size of the
    saved image in inches and the smallest font size of any visible, non-empty text
    (titles, axis and tick labels, legends, annotations, colour-bar labels).  A book
    figure keeps ``width_in <= MAX_WIDTH_IN`` and ``min_font_pt >= MIN_FONT_PT``.

    >>> from matplotlib.figure import Figure
    >>> fig = Figure(figsize=(4, 3))
    >>> ax = fig.subplots()
    >>> _ = ax.set_title("t", fontsize=8)
    >>> r = legibility(fig)
    >>> r["min_font_pt"], r["width_in"] < 4.0
    (8.0, True)
    """
    from matplotlib.text import Text

    fig.draw_without_rendering()
    box = fig.get_tightbbox()
    sizes = [t.get_fontsize() for t in fig.findobj(Text)
             if t.get_visible() and t.get_text().strip() and t.figure is not None
             and (t.axes is None or t.axes.get_visible())]
    return {"width_in": float(box.width), "height_in": float(box.height),
            "min_font_pt": float(min(sizes)) if sizes else float("inf")}
