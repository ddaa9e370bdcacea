r"""Figure panels of Sec. II of the paper (Fig. 2): the four-bar mechanism.

Every function draws onto a Matplotlib ``Axes`` it is given and returns what it
drew; nothing here computes mechanics beyond composing poses for drawing.  The
chapters ``book/01_four_bar_connection``, ``02_f_contours`` and ``03_panels`` use
them.

Shape-space conventions: ``alpha = (alpha_1, alpha_2)`` in radians, grids shaped
``(n, n)`` as returned by :func:`geogait.plotting.shape_grid` (first index
``alpha_1``), vector fields shaped ``(n, n, 2)``.

>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import matplotlib.pyplot as plt
>>> import geogait as gg
>>> fig, ax = plt.subplots()
>>> arts = draw_frames(ax, gg.four_bar(), [0.4, -0.3])
>>> len(frame_poses(gg.four_bar(), [0.4, -0.3]))
5
>>> plt.close(fig)
"""

from __future__ import annotations

import numpy as np

from .. import se2
from . import STANCE_COLOR, draw_system

__all__ = [
    "frame_poses",
    "draw_frame",
    "draw_frames",
    "shape_axes",
    "quiver_field",
    "contour_F",
    "mark_singular",
    "draw_shape_path",
    "annotate_subgait",
    "panel_heatmap",
    "draw_snapshots",
]

FRAME_X_COLOR = "tab:red"
FRAME_Y_COLOR = "tab:green"
PATH_COLOR = "k"


def frame_poses(system, alpha, pose=(0.0, 0.0, 0.0)) -> dict:
    """World SE(2) poses of the body, hip and foot frames of ``system`` (Fig. 2a).

    Parameters
    ----------
    system : System
    alpha : array, shape (n_legs,)
        Full shape (radians).
    pose : array, shape (3,)
        World body pose ``(x, y, theta)``.

    Returns
    -------
    dict
        ``{"g_b": (3,), "g_1b": (3,), "g_1": (3,), ...}``; hip frames ``g_kb`` are
        the hip poses, foot frames ``g_k`` sit at the feet with orientation
        ``phi_k + alpha_k`` (CONVENTIONS section 2).

    >>> import geogait as gg
    >>> fp = frame_poses(gg.four_bar(), [0.0, 0.0])
    >>> fp["g_2"].round(12) + 0.0
    array([-2.        ,  0.        ,  3.14159265])
    """
    alpha = np.asarray(alpha, dtype=float)
    pose = np.asarray(pose, dtype=float)
    out = {"g_b": pose.copy()}
    feet = system.foot_positions(alpha)
    for k, leg in enumerate(system.legs):
        out[f"g_{k + 1}b"] = se2.compose(pose, np.asarray(leg.hip, float))
        foot = np.array([feet[k, 0], feet[k, 1], leg.hip[2] + alpha[k]])
        out[f"g_{k + 1}"] = se2.compose(pose, foot)
    return out


def draw_frame(ax, pose, size: float = 0.35, label: str | None = None, lw: float = 1.5):
    """Draw an SE(2) frame ``pose (3,)`` as two arrows (x red, y green); returns the artists.

    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> len(draw_frame(ax, [0.0, 0.0, 0.5], label="g"))
    3
    >>> plt.close(fig)
    """
    x, y, th = np.asarray(pose, dtype=float)
    arts = []
    for ang, col in ((th, FRAME_X_COLOR), (th + np.pi / 2, FRAME_Y_COLOR)):
        arts.append(ax.annotate("", xy=(x + size * np.cos(ang), y + size * np.sin(ang)), xytext=(x, y),
                                arrowprops=dict(arrowstyle="-|>", color=col, lw=lw, shrinkA=0, shrinkB=0)))
    if label:
        arts.append(ax.annotate(label, (x, y), textcoords="offset points", xytext=(-14, -14), fontsize=10))
    return arts


def draw_frames(ax, system, alpha, pose=(0.0, 0.0, 0.0), size: float = 0.35, contact=None):
    """Draw ``system`` at shape ``alpha (n_legs,)`` with its body, hip and foot frames (Fig. 2a).

    Returns the list of artists (system drawing first, then the frames).
    """
    contact = np.ones(system.n_legs, bool) if contact is None else contact
    arts = draw_system(ax, system, alpha, pose, contact=contact)
    labels = {"g_b": "$g_b$"}
    for k in range(system.n_legs):
        labels[f"g_{k + 1}b"] = f"$g_{{{k + 1}b}}$"
        labels[f"g_{k + 1}"] = f"$g_{{{k + 1}}}$"
    for name, g in frame_poses(system, alpha, pose).items():
        arts += draw_frame(ax, g, size, labels[name])
    ax.set_aspect("equal")
    return arts


def shape_axes(ax, limits=((-np.pi / 2, np.pi / 2), (-np.pi / 2, np.pi / 2)), title: str | None = None,
               diagonals: bool = False, names=("1", "2")):
    """Label ``ax`` as a shape space: ``alpha_i`` axes in radians, equal aspect, ``limits (2, 2)``.

    With ``diagonals`` also draw the lines ``alpha_1 = alpha_2`` and ``alpha_1 = -alpha_2``.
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
    arts = []
    if diagonals:
        r = np.array([-np.pi, np.pi])
        arts += ax.plot(r, r, ":", color="0.4", lw=0.8)
        arts += ax.plot(r, -r, ":", color="0.4", lw=0.8)
    return arts


def quiver_field(ax, A1, A2, V, stride: int = 1, color=None, normalise: bool = False, **kw):
    """Quiver of a 2-vector field ``V (n, n, 2)`` on the grid ``A1, A2 (n, n)``; returns the Quiver.

    Without ``color`` the arrows are coloured by the field's magnitude.  With
    ``normalise`` every arrow has unit length (directions only).
    """
    sl = (slice(None, None, stride), slice(None, None, stride))
    U, W = V[..., 0][sl], V[..., 1][sl]
    mag = np.hypot(U, W)
    if normalise:
        with np.errstate(invalid="ignore", divide="ignore"):
            U, W = U / mag, W / mag
    kw.setdefault("pivot", "mid")
    kw.setdefault("angles", "xy")
    if color is None:
        return ax.quiver(A1[sl], A2[sl], U, W, mag, cmap=kw.pop("cmap", "viridis"), **kw)
    return ax.quiver(A1[sl], A2[sl], U, W, color=color, **kw)


def contour_F(ax, A1, A2, F, levels=12, labels: bool = True, cmap="Greys", **kw):
    """Isocontours of ``F (n, n)`` on the grid ``A1, A2 (n, n)`` (Fig. 2c); returns the ContourSet."""
    cs = ax.contour(A1, A2, F, levels=levels, cmap=cmap, **kw)
    if labels:
        ax.clabel(cs, fontsize=7, fmt="%.1f")
    return cs


def mark_singular(ax, points, annotate: bool = True, **kw):
    """Mark critical points of ``F`` (``CriticalPoint`` list) lying in the current view; returns artists."""
    kw.setdefault("marker", "*")
    kw.setdefault("s", 160)
    kw.setdefault("color", "tab:orange")
    kw.setdefault("edgecolor", "k")
    kw.setdefault("zorder", 5)
    arts = []
    for c in points:
        arts.append(ax.scatter(*c.alpha, **kw))
        if annotate:
            arts.append(ax.annotate(f"{c.kind}\nF = {c.F:.3g}", c.alpha, textcoords="offset points",
                                    xytext=(8, -22), fontsize=8))
    return arts


def draw_shape_path(ax, path, color=PATH_COLOR, arrows: int = 2, lw: float = 2.0, label=None,
                    ends: bool = True, **kw):
    """Draw a shape path ``path (m, 2)`` with arrowheads giving its direction; returns the artists.

    With ``ends`` the start is a filled circle and the end a square.
    """
    path = np.asarray(path, float)
    arts = ax.plot(path[:, 0], path[:, 1], "-", color=color, lw=lw, label=label, **kw)
    m = len(path)
    for k in range(1, arrows + 1):
        i = int(k * (m - 1) / (arrows + 1))
        arts.append(ax.annotate("", xy=path[i + 1], xytext=path[i],
                                arrowprops=dict(arrowstyle="-|>", color=color, lw=lw, mutation_scale=16)))
    if ends:
        arts += ax.plot(*path[0], "o", color=color, ms=6)
        arts += ax.plot(*path[-1], "s", color=color, ms=6)
    return arts


def annotate_subgait(ax, subgait, n: int = 200, fontsize: int = 9):
    """Show a subgait's flow parameters on a shape-space ``ax`` (Fig. 2c/e); returns the artists.

    Draws the arc from ``alpha*`` to ``alpha_0`` (length ``|s0|``, blue) and from
    ``alpha*`` to ``alpha_pi`` (length ``|spi|``, red), the stance path between them with
    its direction, and labels the three shapes and the level ``F``.
    """
    sg = subgait
    arts = []
    for s_end, col, name in ((sg.s0, "tab:blue", "t_0"), (sg.spi, "tab:red", r"t_\pi")):
        arc = sg.curve(np.linspace(0.0, s_end, n))
        arts += ax.plot(arc[:, 0], arc[:, 1], "-", color=col, lw=5, alpha=0.45,
                        label=rf"${name} = {abs(s_end):.2f}$")
    stance = sg.curve(np.linspace(sg.s0, sg.spi, n))
    arts += draw_shape_path(ax, stance, color="k", arrows=2, lw=1.5, label="stance path")
    for a, txt in ((sg.alpha_star, r"$\alpha_*$"), (sg.alpha_0, r"$\alpha_0$"), (sg.alpha_pi, r"$\alpha_\pi$")):
        arts += ax.plot(*a, "o", mfc="w", mec="k", ms=7, zorder=6)
        arts.append(ax.annotate(txt, a, textcoords="offset points", xytext=(6, 6), fontsize=fontsize + 2))
    arts.append(ax.annotate(f"F = {sg.curve.F0:.3f}", sg.curve(np.array([sg.curve.period / 2]))[0],
                            textcoords="offset points", xytext=(4, -12), fontsize=fontsize))
    return arts


def panel_heatmap(ax, A1, A2, Z, cmap="RdBu_r", vmax=None, title=None, colorbar: bool = True,
                  label=None):
    """Heatmap of one stratified panel ``Z (n, n)`` on ``A1, A2 (n, n)``, centred at 0 (Fig. 2f).

    The diverging colour map runs over ``[-vmax, vmax]`` (default ``max |Z|``), so white
    is zero.  Returns ``(mesh, colorbar or None)``.
    """
    vmax = float(np.nanmax(np.abs(Z))) if vmax is None else float(vmax)
    mesh = ax.pcolormesh(A1, A2, Z, cmap=cmap, vmin=-vmax, vmax=vmax, shading="nearest",
                         rasterized=True)
    ax.contour(A1, A2, Z, levels=[0.0], colors="0.3", linewidths=0.8, linestyles="--")
    shape_axes(ax, title=title)
    cb = ax.figure.colorbar(mesh, ax=ax, shrink=0.8, label=label) if colorbar else None
    return mesh, cb


def draw_snapshots(ax, trajectory, n_snapshots: int = 8, color="k", path_color=STANCE_COLOR):
    """Draw a trajectory (Fig. 2g): the body path and the system at ``n_snapshots`` instants.

    ``trajectory`` is a :class:`geogait.gaits.Trajectory`; snapshots fade from light
    (start) to dark (end), stance feet are filled red dots.  Returns the artists.
    """
    tr = trajectory
    arts = ax.plot(tr.pose[:, 0], tr.pose[:, 1], "-", color=path_color, lw=1.5, label="body path")
    idx = np.linspace(0, len(tr) - 1, n_snapshots).round().astype(int)
    for k, i in enumerate(idx):
        shade = 0.25 + 0.75 * k / max(n_snapshots - 1, 1)
        arts += draw_system(ax, tr.system, tr.alpha[i], tr.pose[i], tr.contact[i], color=color,
                            alpha_fill=shade)
    ax.set_aspect("equal")
    ax.set_xlabel("x (length units)")
    ax.set_ylabel("y (length units)")
    return arts
