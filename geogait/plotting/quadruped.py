"""Sec. III figures (Fig. 3-5): quadruped drawings, F contours, stance paths, panels, trajectories.

Every function draws onto the ``Axes`` it is given and returns the artists it made
(or a mappable for a colourbar).  No math beyond evaluating the public API of
:mod:`geogait` on grids and paths.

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
from matplotlib.patches import Arc, FancyArrowPatch

from .. import se2
from . import STANCE_COLOR, draw_system, shape_grid

__all__ = [
    "draw_hip_frames",
    "draw_body_axes",
    "draw_swing_annotations",
    "draw_F_contours",
    "mark_singular_shapes",
    "draw_stance_path",
    "draw_panel_heatmap",
    "draw_colored_path",
    "draw_ribbon",
    "draw_trajectory",
    "draw_displacement_arrow",
    "label_shape_axes",
    "draw_phase_panel",
    "draw_variant_paths",
    "draw_variant_motion",
]

PANEL_NAMES = ("x", "y", r"\theta")


def label_shape_axes(ax, pair, title=None):
    r"""Label ``ax`` as the reduced shape space ``B_ij`` (``alpha_i`` across, ``alpha_j`` up), radians."""
    i, j = pair
    ax.set_xlabel(rf"$\alpha_{i}$ (rad)")
    ax.set_ylabel(rf"$\alpha_{j}$ (rad)")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)


def draw_body_axes(ax, pose=(0.0, 0.0, 0.0), length=0.8, color="k", labels=("+x", "+y")):
    """Draw the body frame's x (right) and y (forward) axes at world ``pose (3,)``; returns artists."""
    pose = np.asarray(pose, float)
    o = pose[:2]
    arts = []
    for k, lab in enumerate(labels):
        d = se2.rot(pose[2]) @ np.eye(2)[k] * length
        arts.append(ax.add_patch(FancyArrowPatch(o, o + d, arrowstyle="-|>", mutation_scale=12,
                                                 color=color, lw=1.6, zorder=5)))
        side = se2.rot(pose[2]) @ (np.array([0.0, -0.18]) if k == 0 else np.array([0.12, 0.0]))
        arts.append(ax.annotate(lab, o + d + side, ha="center" if k == 0 else "left", va="center",
                                color=color, fontsize=9))
    return arts


def draw_hip_frames(ax, system, length=0.45, color="tab:green", label=True):
    r"""Draw each hip frame ``(h_x, h_y, phi_k)`` of ``system`` as a small x/y triad.

    The triad's x axis (solid arrow) is the direction ``alpha_k = 0``; labels ``g_{kb}``.
    Returns the list of artists.
    """
    arts = []
    for k, leg in enumerate(system.legs):
        hx, hy, phi = leg.hip
        o = np.array([hx, hy])
        R = se2.rot(phi)
        for n, ls in ((0, "-"), (1, ":")):
            d = R @ np.eye(2)[n] * length
            arts.append(ax.add_patch(FancyArrowPatch(o, o + d, arrowstyle="-|>", mutation_scale=9,
                                                     color=color, lw=1.2, ls=ls, zorder=4)))
        if label:
            # just inside the body, diagonally from the hip towards the body's centre
            off = np.array([-0.42 * np.sign(hx or 1.0), -0.22 * np.sign(hy or 1.0)])
            arts.append(ax.annotate(rf"$g_{{{k + 1}b}}$", o + off, ha="center", va="center",
                                    color=color, fontsize=8))
    return arts


def draw_swing_annotations(ax, system, alpha, radius=0.55, color="tab:purple", lengths=True):
    r"""Annotate swing angles ``alpha_k`` (arcs from the hip x axis) and leg lengths ``L_k``.

    Parameters
    ----------
    system : System
    alpha : array, shape (n_legs,)
        The drawn shape (body at the identity pose).

    Returns the list of artists.
    """
    alpha = np.asarray(alpha, float)
    arts = []
    feet = system.foot_positions(alpha)
    for k, leg in enumerate(system.legs):
        hx, hy, phi = leg.hip
        a = alpha[k]
        t1, t2 = sorted((np.degrees(phi), np.degrees(phi + a)))
        arts.append(ax.add_patch(Arc((hx, hy), 2 * radius, 2 * radius, theta1=t1, theta2=t2,
                                     color=color, lw=1.2)))
        mid = phi + a / 2
        arts.append(ax.annotate(rf"$\alpha_{k + 1}$", (hx + 1.45 * radius * np.cos(mid),
                                                      hy + 1.45 * radius * np.sin(mid)),
                                ha="center", va="center", color=color, fontsize=8))
        if lengths:  # on the side of the leg away from the angle arc
            m = (np.array([hx, hy]) + feet[k]) / 2
            nrm = se2.rot(phi + a) @ np.array([0.0, 0.22 * (1.0 if a >= 0 else -1.0)])
            arts.append(ax.annotate(rf"$l_{k + 1}$", m + nrm, ha="center", va="center", fontsize=8))
    return arts


def draw_F_contours(ax, stance, n=101, levels=14, cmap="Greys", filled=False, limits=None):
    """Contours of ``F`` of ``stance`` over its swing window on an ``n x n`` grid; returns the ContourSet."""
    lim = stance.limits() if limits is None else np.asarray(limits, float)
    A1, A2, alpha = shape_grid(lim, n)
    F = stance.F(alpha)
    fn = ax.contourf if filled else ax.contour
    cs = fn(A1, A2, F, levels=levels, cmap=cmap, linewidths=None if filled else 0.8)
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    return cs


def mark_singular_shapes(ax, stance, color="k", only_in_window=True, label=True, annotate=True):
    """Mark the critical points of ``F`` (singular shapes) with crosses; returns the artists.

    ``annotate`` writes the kind (and ``F`` at a maximum) beside each cross.
    """
    arts = []
    for c in stance.critical_points():
        if only_in_window and not c.in_window:
            continue
        arts += ax.plot(*c.alpha, "X", color=color, ms=9, mec="w", mew=0.8, zorder=6,
                        label="singular shape" if label else None)
        label = False
        if annotate:
            arts.append(ax.annotate(f"F max\n{c.F:.2f}" if c.kind == "maximum" else c.kind, c.alpha,
                                    textcoords="offset points", xytext=(6, 6), fontsize=7))
    return arts


def draw_stance_path(ax, subgait, color=STANCE_COLOR, n=120, arrows=2, lw=2.2, ls="-",
                     ends=True, star=True, label=None, end_labels=False):
    r"""Draw a subgait's stance path in its ``B_ij`` from ``alpha_0`` to ``alpha_pi``.

    Arrows show the stance direction; ``alpha_0`` is a circle, ``alpha_pi`` a square and the
    reference point ``alpha_*`` a star.  Returns the list of artists.
    """
    tau = np.linspace(0.0, np.pi, n)
    p = subgait.shape(tau)
    arts = ax.plot(p[:, 0], p[:, 1], ls, color=color, lw=lw, label=label, zorder=3)
    for f in np.linspace(0, 1, arrows + 2)[1:-1]:
        k = int(f * (n - 1))
        arts.append(ax.annotate("", p[k + 1], p[k - 1], arrowprops=dict(arrowstyle="-|>", color=color,
                                                                        lw=lw, mutation_scale=14)))
    if ends:
        arts += ax.plot(*subgait.alpha_0, "o", color=color, ms=6, mec="k", zorder=5)
        arts += ax.plot(*subgait.alpha_pi, "s", color=color, ms=6, mec="k", zorder=5)
        if end_labels:
            arts.append(ax.annotate(r"$\alpha_0$", subgait.alpha_0, textcoords="offset points",
                                    xytext=(5, -10), fontsize=9))
            arts.append(ax.annotate(r"$\alpha_\pi$", subgait.alpha_pi, textcoords="offset points",
                                    xytext=(5, 4), fontsize=9))
    if star:
        arts += ax.plot(*subgait.alpha_star, "*", color="gold", ms=12, mec="k", zorder=6)
        if end_labels:
            arts.append(ax.annotate(r"$\alpha_*$", subgait.alpha_star, textcoords="offset points",
                                    xytext=(-14, 6), fontsize=9))
    return arts


def draw_panel_heatmap(ax, stance, component, n=101, cmap="RdBu_r", vlim=None):
    """Heatmap of one stratified-panel component (0: x, 1: y, 2: theta) over the swing window.

    The colour scale is symmetric about zero (``vlim`` or the largest magnitude); singular
    shapes are masked.  Returns the QuadMesh (pass it to ``fig.colorbar``).
    """
    lim = stance.limits()
    A1, A2, alpha = shape_grid(lim, n, offset=1e-3)
    dz = stance.panel(alpha, on_singular="nan")[..., component]
    v = float(np.nanmax(np.abs(dz))) if vlim is None else vlim
    qm = ax.pcolormesh(A1, A2, dz, cmap=cmap, vmin=-v, vmax=v, shading="auto", rasterized=True)
    ax.contour(A1, A2, dz, levels=[0.0], colors="k", linewidths=0.6, linestyles="--")
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    return qm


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
    """Segments joining ``points_a[k]`` to ``points_b[k]`` (both ``(n, 2)``), coloured by ``values (n,)``.

    Draws the "warped surface" between two paths whose points are paired by gait phase.
    Returns the LineCollection.
    """
    a, b = np.asarray(points_a, float)[::every], np.asarray(points_b, float)[::every]
    lc = LineCollection(np.stack([a, b], 1), cmap=cmap, norm=norm, lw=lw, alpha=0.85, zorder=2)
    lc.set_array(np.asarray(values, float)[::every])
    ax.add_collection(lc)
    return lc


def draw_trajectory(ax, traj, snapshots=(), color="k", path_color="tab:gray", lw=1.5, label=None,
                    feet_trails=False, snapshot_alpha=0.9):
    """Draw a :class:`~geogait.gaits.Trajectory`: the body path and robot snapshots.

    Parameters
    ----------
    traj : Trajectory
        ``pose (n, 3)``, ``alpha (n, n_legs)``, ``contact (n, n_legs)``.
    snapshots : sequence of int
        Sample indices at which to draw the robot (stance feet filled red).
    feet_trails : bool
        Also draw each stance foot's world position (pinned points) as small dots.

    Returns the list of artists.
    """
    arts = ax.plot(traj.pose[:, 0], traj.pose[:, 1], "-", color=path_color, lw=lw, label=label, zorder=2)
    if feet_trails:
        for k in range(traj.system.n_legs):
            m = traj.contact[:, k]
            arts += ax.plot(traj.feet[m, k, 0], traj.feet[m, k, 1], ".", color=STANCE_COLOR, ms=2,
                            alpha=0.5, zorder=1)
    for idx in snapshots:
        arts += draw_system(ax, traj.system, traj.alpha[idx], traj.pose[idx], traj.contact[idx],
                            color=color, alpha_fill=snapshot_alpha)
    ax.set_aspect("equal")
    return arts


def draw_displacement_arrow(ax, z, origin=(0.0, 0.0), color="k", heading_len=0.3, lw=1.8, label=None):
    """Arrow from ``origin`` by the per-cycle displacement ``z (3,)`` with a heading tick at its tip.

    The tick points along the body's +y axis after the cycle (rotated by ``z_theta``).
    Returns the list of artists.
    """
    z = np.asarray(z, float)
    o = np.asarray(origin, float)
    tip = o + z[:2]
    arts = [ax.add_patch(FancyArrowPatch(o, tip, arrowstyle="-|>", mutation_scale=14, color=color,
                                         lw=lw, label=label))]
    h = se2.rot(z[2]) @ np.array([0.0, heading_len])
    arts += ax.plot([tip[0], tip[0] + h[0]], [tip[1], tip[1] + h[1]], "-", color=color, lw=3)
    return arts


def draw_phase_panel(ax, tau, curves, total, cmap="RdBu_r", vlim=None, strip_alpha=0.35):
    r"""One component of a two-beat panel against gait phase: lines over a heat strip.

    Parameters
    ----------
    tau : array, shape (n,)
        Gait phase on ``[0, pi]``.
    curves : dict of label -> array shape (n,)
        Lines to draw (e.g. the two subpanels).
    total : array, shape (n,)
        The two-beat panel; drawn as a thick black line and as the background strip.
    vlim : float, optional
        Half-range of the colour scale; by default the largest magnitude of all curves.

    Returns the background image (pass it to ``fig.colorbar``).
    """
    tau = np.asarray(tau, float)
    total = np.asarray(total, float)
    v = max(np.max(np.abs(total)), *(np.max(np.abs(c)) for c in curves.values())) if vlim is None else vlim
    v = v if v > 0 else 1.0
    lo = min(min(np.min(c) for c in curves.values()), np.min(total))
    hi = max(max(np.max(c) for c in curves.values()), np.max(total))
    pad = 0.1 * max(hi - lo, 1e-3)
    im = ax.imshow(total[None, :], extent=(tau[0], tau[-1], lo - pad, hi + pad), aspect="auto",
                   cmap=cmap, vmin=-v, vmax=v, alpha=strip_alpha, origin="lower", interpolation="bilinear")
    for (lab, c), ls in zip(curves.items(), ("--", ":", "-.")):
        ax.plot(tau, c, ls, lw=1.5, label=lab)
    ax.plot(tau, total, "k-", lw=2.2, label="two-beat panel")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xlim(tau[0], tau[-1])
    ax.set_ylim(lo - pad, hi + pad)
    return im


def draw_variant_paths(axes, variants, colors, label, reference, n=101):
    """One ``B_13`` panel per gait variant: its first stance path against a reference path.

    Each panel shows the contours of the first pair's F (grey), its singular shapes, the
    reference gait's stance path as a wide grey band and the variant's path on top, with
    ``alpha_0``, ``alpha_pi`` and ``alpha_*`` labelled (Fig. 5a/5b, top row).

    Parameters
    ----------
    axes : sequence of Axes, one per variant
    variants : dict
        Input value -> :class:`~geogait.gaits.TwoBeatGait`, drawn in order.
    colors : dict
        Input value -> matplotlib colour.
    label : str
        Title template, formatted with the input value, e.g. ``"$u_1^{{13}} = {:g}$"``.
    reference : TwoBeatGait
        The gait drawn underneath (the fiducial trot).
    n : int
        Grid points per axis of the F contours.

    Returns
    -------
    list of Axes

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
        mark_singular_shapes(ax, sg.stance, label=False, annotate=False)
        draw_stance_path(ax, reference.subgaits[0], color="0.7", lw=5, arrows=0, ends=False, star=False)
        draw_stance_path(ax, sg, color=colors[key], lw=2.2, arrows=1, end_labels=True)
        label_shape_axes(ax, sg.stance.pair, title=label.format(key))
        if k:
            ax.set_ylabel("")
    return list(axes)


def draw_variant_motion(ax_path, ax_z, variants, colors, label, cycles=5, n_per_cycle=200,
                        robots=True):
    """Body paths and per-cycle displacements of gait variants (Fig. 5a/5b, bottom row).

    ``ax_path`` gets each variant's body path over ``cycles`` cycles in the world frame,
    with dots at the cycle ends (the powers ``z^k``) and, with ``robots``, the robot at
    the end; ``ax_z`` gets each per-cycle displacement ``z`` as an arrow with a heading
    tick (:func:`draw_displacement_arrow`).

    Parameters
    ----------
    ax_path, ax_z : Axes
    variants : dict
        Input value -> :class:`~geogait.gaits.TwoBeatGait`.
    colors : dict
        Input value -> matplotlib colour.
    label : str
        Legend template, formatted with the input value.
    cycles, n_per_cycle : int
        Passed to :meth:`~geogait.gaits.TwoBeatGait.trajectory`.
    robots : bool

    Returns
    -------
    list of Trajectory
        The sampled trajectories, in the order of ``variants``.

    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> import geogait as gg
    >>> fig, (a, b) = plt.subplots(1, 2)
    >>> trs = draw_variant_motion(a, b, {1.0: gg.TwoBeatGait("trot")}, {1.0: "k"}, "u = {:g}",
    ...                           cycles=2, n_per_cycle=20)
    >>> trs[0].pose.shape  # cycles * n_per_cycle samples plus the final pose
    (41, 3)
    >>> plt.close(fig)
    """
    trajectories = []
    for key, g in variants.items():
        tr = g.trajectory(cycles, n_per_cycle)
        trajectories.append(tr)
        ax_path.plot(tr.pose[:, 0], tr.pose[:, 1], "-", color=colors[key], lw=1.8,
                     label=label.format(key))
        ends = np.array([se2.power(g.net_displacement(), k) for k in range(cycles + 1)])
        ax_path.plot(ends[:, 0], ends[:, 1], "o", color=colors[key], ms=3)
        if robots:
            draw_system(ax_path, g.system, tr.alpha[-1], tr.pose[-1], tr.contact[-1],
                        color=colors[key], alpha_fill=0.35)
        draw_displacement_arrow(ax_z, g.net_displacement(), color=colors[key], heading_len=0.25)
    ax_path.set_aspect("equal")
    ax_path.set_xlabel("world $x$ (length units)")
    ax_path.set_ylabel("world $y$ (length units)")
    ax_path.legend(fontsize=8, loc="best")
    ax_z.plot(0, 0, "k+", ms=10)
    ax_z.set_aspect("equal")
    ax_z.autoscale_view()
    ax_z.margins(0.15)
    ax_z.set_xlabel("$z^x$ per cycle")
    ax_z.set_ylabel("$z^y$ per cycle")
    return trajectories
