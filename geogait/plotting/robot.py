r"""The robot drawn in the plane: body, legs and feet, and its SE(2) frames (Fig. 2a, 3a-b).

Every function draws onto the ``Axes`` it is given and returns the artists it made;
the geometry comes from :mod:`geogait.output.geometry`.

>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import matplotlib.pyplot as plt
>>> import geogait as gg
>>> fig, ax = plt.subplots()
>>> len(draw_frames(ax, gg.four_bar(), [0.4, -0.3])) > 5
True
>>> plt.close(fig)
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Arc, FancyArrowPatch

from geogait.mechanics import se2
from geogait.plotting import MIN_FONT_PT, STANCE_COLOR, SWING_COLOR
from geogait.output.geometry import body_outline, frame_poses

__all__ = [
    "draw_system",
    "draw_frame",
    "draw_frames",
    "draw_body_axes",
    "draw_hip_frames",
    "draw_swing_annotations",
    "plane_axes",
    "frame_legend",
    "draw_critical_shape",
    "draw_module_anatomy",
    "draw_swing_ranges",
]

FRAME_X_COLOR = "tab:red"
FRAME_Y_COLOR = "tab:green"


def draw_system(ax, system, alpha, pose=(0.0, 0.0, 0.0), contact=None, color="k",
                alpha_fill=1.0):
    """Draw a system's body, legs and feet at full shape ``alpha (n_legs,)`` and ``pose (3,)``.

    Stance feet (``contact[k]`` True) are filled red dots, swing feet open blue circles.
    Returns the list of artists.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> len(draw_system(Figure().subplots(), gg.rigid_quadruped(), [0.1, 0.2, 0.3, 0.4]))
    9
    """
    alpha = np.asarray(alpha, dtype=float)
    pose = np.asarray(pose, dtype=float)
    contact = np.zeros(system.n_legs, bool) if contact is None else np.asarray(contact, bool)
    outline = body_outline(system)
    w = se2.act(np.broadcast_to(pose, (len(outline), 3)), outline)
    arts = ax.plot(w[:, 0], w[:, 1], "-", color=color, lw=2.5, alpha=alpha_fill)
    feet = se2.act(np.broadcast_to(pose, (system.n_legs, 3)), system.foot_positions(alpha))
    for k, leg in enumerate(system.legs):
        hip = se2.act(pose, np.array(leg.hip[:2]))
        arts += ax.plot([hip[0], feet[k, 0]], [hip[1], feet[k, 1]], "-", color=color, lw=1.5,
                        alpha=alpha_fill)
        if contact[k]:
            arts += ax.plot(*feet[k], "o", color=STANCE_COLOR, ms=6, alpha=alpha_fill)
        else:
            arts += ax.plot(*feet[k], "o", mfc="none", mec=SWING_COLOR, ms=6, alpha=alpha_fill)
    ax.set_aspect("equal")
    return arts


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
        tip = (x + size * np.cos(ang), y + size * np.sin(ang))
        arts.append(ax.annotate("", xy=tip, xytext=(x, y), arrowprops=dict(
            arrowstyle="-|>", color=col, lw=lw, shrinkA=0, shrinkB=0)))
    if label:
        arts.append(ax.annotate(label, (x, y), textcoords="offset points", xytext=(-14, -14),
                                fontsize=10))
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


def _axis_arrows(ax, pose, length, color, styles, mutation_scale, lw, zorder) -> list:
    """The x and y axes of the frame ``pose (3,)`` as arrows with line styles ``styles``."""
    o = np.asarray(pose[:2], float)
    R = se2.rot(pose[2])
    return [ax.add_patch(FancyArrowPatch(o, o + R @ np.eye(2)[k] * length, arrowstyle="-|>",
                                         mutation_scale=mutation_scale, color=color, lw=lw,
                                         ls=ls, zorder=zorder))
            for k, ls in enumerate(styles)]


def draw_body_axes(ax, pose=(0.0, 0.0, 0.0), length=0.8, color="k", labels=("+x", "+y")):
    """Draw the body frame's x (right) and y (forward) axes at ``pose (3,)``; returns the artists."""
    pose = np.asarray(pose, float)
    arts = _axis_arrows(ax, pose, length, color, ("-", "-"), 12, 1.6, 5)
    for k, lab in enumerate(labels):
        tip = pose[:2] + se2.rot(pose[2]) @ np.eye(2)[k] * length
        side = se2.rot(pose[2]) @ (np.array([0.0, -0.18]) if k == 0 else np.array([0.12, 0.0]))
        arts.append(ax.annotate(lab, tip + side, ha="center" if k == 0 else "left",
                                va="center", color=color, fontsize=MIN_FONT_PT))
    return arts


def draw_hip_frames(ax, system, length=0.45, color="tab:green", label=True):
    r"""Draw each hip frame ``(h_x, h_y, phi_k)`` of ``system`` as a small x/y triad.

    The triad's x axis (solid arrow) is the direction ``alpha_k = 0``; labels ``g_{kb}``.
    Returns the list of artists.
    """
    arts = []
    for k, leg in enumerate(system.legs):
        hx, hy, _ = leg.hip
        arts += _axis_arrows(ax, np.asarray(leg.hip, float), length, color, ("-", ":"), 9, 1.2, 4)
        if label:
            # just inside the body, diagonally from the hip towards the body's centre
            off = np.array([-0.42 * np.sign(hx or 1.0), -0.22 * np.sign(hy or 1.0)])
            arts.append(ax.annotate(rf"$g_{{{k + 1}b}}$", np.array([hx, hy]) + off, ha="center",
                                    va="center", color=color, fontsize=MIN_FONT_PT))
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
                                ha="center", va="center", color=color, fontsize=MIN_FONT_PT))
        if lengths:  # on the side of the leg away from the angle arc
            m = (np.array([hx, hy]) + feet[k]) / 2
            nrm = se2.rot(phi + a) @ np.array([0.0, 0.22 * (1.0 if a >= 0 else -1.0)])
            arts.append(ax.annotate(rf"$l_{k + 1}$", m + nrm, ha="center", va="center",
                                    fontsize=MIN_FONT_PT))
    return arts


def plane_axes(ax, xlim, ylim, frame: str = "body"):
    """Limits, equal aspect and ``"<frame> x (length units)"`` labels of a plane drawing.

    ``frame`` is ``"body"`` (coordinates in the body frame) or ``"world"``; ``""`` writes
    the bare coordinate names.  Returns ``ax``.
    """
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    pre = f"{frame} " if frame else ""
    ax.set_xlabel(f"{pre}$x$ (length units)")
    ax.set_ylabel(f"{pre}$y$ (length units)")
    return ax


def frame_legend(ax, loc="lower right"):
    """Legend of the frame arrows of :func:`draw_frames` (x axis red, y axis green)."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=FRAME_X_COLOR, label="frame $x$ axis"),
               Line2D([], [], color=FRAME_Y_COLOR, label="frame $y$ axis")]
    return ax.legend(handles=handles, loc=loc, fontsize=MIN_FONT_PT)


def draw_critical_shape(ax, system, critical_point, xlim=(-2.3, 2.3), ylim=(-1.5, 1.5)):
    """A two-legged system drawn at a critical point of ``F`` (an inset of paper Fig. 2c).

    Both feet are pinned (red); the title names the kind, ``F`` and whether the shape is
    in the swing window.  No ticks.  Returns the artists.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> fb = gg.four_bar()
    >>> c = fb.stance(1, 2).critical_points()[0]
    >>> ax = Figure().subplots()
    >>> _ = draw_critical_shape(ax, fb, c)
    >>> ax.get_title().startswith(c.kind)
    True
    """
    arts = draw_system(ax, system, critical_point.alpha, contact=[True, True])
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xticks([])
    ax.set_yticks([])
    where = "in window" if critical_point.in_window else "outside window"
    ax.set_title(f"{critical_point.kind}, F = {critical_point.F:.0f}\n({where})",
                 fontsize=MIN_FONT_PT)
    return arts


def draw_module_anatomy(ax, system, alpha, margin=0.6):
    r"""A sprawled quadruped as four leg modules (paper Fig. 3a) at shape ``alpha (n_legs,)``.

    The body and legs, each hip frame ``g_{kb}`` (:func:`draw_hip_frames`), the swing
    angles and leg lengths (:func:`draw_swing_annotations`), the feet ``g_k`` named
    beyond their tips and the body axes; the view fits the drawing with ``margin``.
    Returns the artists.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> arts = draw_module_anatomy(ax, gg.rigid_quadruped(), [0.3, -0.3, 0.2, -0.2])
    >>> ax.get_xlabel()
    'body $x$ (length units)'
    """
    alpha = np.asarray(alpha, float)
    arts = draw_system(ax, system, alpha)
    arts += draw_hip_frames(ax, system)
    arts += draw_swing_annotations(ax, system, alpha)
    arts += draw_body_axes(ax, labels=("$+x$", "$+y$"))
    feet = system.foot_positions(alpha)
    for k, (p, leg) in enumerate(zip(feet, system.legs)):
        u = (p - np.asarray(leg.hip[:2])) / leg.length
        arts.append(ax.annotate(f"$g_{k + 1}$", p + 0.3 * u, ha="center", va="center",
                                fontsize=MIN_FONT_PT + 1))
    lo, hi = feet.min(0) - margin, feet.max(0) + margin
    plane_axes(ax, (lo[0], hi[0]), (lo[1], hi[1]))
    return arts


def draw_swing_ranges(ax, system, alpha=None, color="tab:orange", margin=0.6):
    """A quadruped with its legs' swing ranges as wedges and the legs numbered (paper Fig. 3b).

    Draws the robot at ``alpha`` (default zero), its hip frames and body axes, one wedge
    per leg over its swing limits, and ``leg k`` beside each foot.  Returns the artists.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().subplots()
    >>> arts = draw_swing_ranges(ax, gg.rigid_quadruped())
    >>> sum(a.get_text().startswith("leg") for a in arts if hasattr(a, "get_text"))
    4
    """
    from matplotlib.patches import Wedge

    alpha = np.zeros(system.n_legs) if alpha is None else np.asarray(alpha, float)
    lim = system.limits()
    feet = system.foot_positions(alpha)
    arts = []
    for k, leg in enumerate(system.legs):
        hx, hy, phi = leg.hip
        arts.append(ax.add_patch(Wedge((hx, hy), leg.length, np.degrees(phi + lim[k, 0]),
                                       np.degrees(phi + lim[k, 1]), color=color, alpha=0.15)))
        arts.append(ax.annotate(f"leg {k + 1}", feet[k] + np.array([0.0, 0.3 * np.sign(hy)]),
                                ha="center", va="center", fontsize=MIN_FONT_PT + 1,
                                weight="bold"))
    arts += draw_system(ax, system, alpha)
    arts += draw_hip_frames(ax, system)
    arts += draw_body_axes(ax, labels=("$+x$ (right)", "$+y$ (forward)"), length=0.6)
    reach = max(leg.length for leg in system.legs)  # the wedges' radius
    ext = np.abs([leg.hip[:2] for leg in system.legs]).max(0) + reach + margin
    plane_axes(ax, (-ext[0], ext[0]), (-ext[1], ext[1]))
    return arts
