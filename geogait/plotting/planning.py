r"""Gain schedules, the reachable set, inverse design and path following (chapter 10).

Every function draws onto the ``Axes`` it is given (one, or a short sequence for a row of
panels) and returns what it drew; the numbers come from :mod:`geogait.design.schedule` and
:mod:`geogait.design.inverse` and :mod:`geogait.design.following`, nothing here computes locomotion.

>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from matplotlib.figure import Figure
>>> from geogait.design.schedule import Schedule
>>> axes = Figure().subplots(1, 3)
>>> len(subgait_tables(axes, Schedule.build("trot", resolution=5), 0))
3
"""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import ListedColormap

from geogait.plotting import COMPONENTS, UNITS, diverging_heatmap
from geogait.plotting.robot import draw_system

__all__ = [
    "subgait_tables",
    "schedule_errors",
    "reachable_slices",
    "reachable_projections",
    "solution_family",
    "inverse_accuracy",
    "following_path",
    "loop_paths",
    "tracking_errors",
    "LOOP_COLORS",
]

#: Colours of the two ways of running a plan.
LOOP_COLORS = {"closed": "tab:green", "open": "tab:red"}
REFERENCE_COLOR = "tab:blue"
#: "Purples" without its near-white end, so that a cell with one sample shows
_PURPLES = ListedColormap(colormaps["Purples"](np.linspace(0.45, 1.0, 128)))
_INPUTS = (r"$u_1^{13}$", r"$u_1^{24}$", r"$u_2^{13}$", r"$u_2^{24}$")


def _label(k: int) -> str:
    return f"${COMPONENTS[k]}$ ({UNITS[k]})"


def subgait_tables(axes, schedule, k: int = 0, *, pair: str = "S13"):
    """Subgait ``k``'s stored table: ``x``, ``y`` and ``theta`` over ``(u1, u2)``, one per axes.

    The table values (float32 as stored) on the schedule's grid, on a diverging colour
    scale centred on zero, with the grid nodes as dots.  Returns the three
    :func:`~geogait.plotting.diverging_heatmap` results.
    """
    g = schedule.grid
    U1, U2 = np.meshgrid(g, g, indexing="ij")
    tab = np.asarray(schedule.tables[k], float)
    out = []
    for c, ax in enumerate(axes):
        out.append(diverging_heatmap(ax, U1, U2, tab[..., c], label=_label(c)))
        ax.plot(U1.ravel(), U2.ravel(), ".", color="0.2", ms=1.5)
        ax.set_xlabel(f"$u_1^{{{pair[1:]}}}$")
        ax.set_ylabel(f"$u_2^{{{pair[1:]}}}$")
        ax.set_title(f"{pair}: ${COMPONENTS[c]}$", fontsize=10)
        ax.set_aspect("equal")
    return out


def schedule_errors(ax, rows, *, target: float = 1e-4, default=(17, 3, "float32")):
    """Largest per-cycle lookup error against the table resolution, one line per variant.

    ``rows`` are dicts with ``resolution``, ``degree``, ``dtype`` and ``max``
    (:meth:`geogait.design.schedule.Schedule.error`).  The target is a dashed line and the
    default schedule a ring.  Returns the lines.
    """
    arts = []
    styles = {(3, "float64"): ("tab:blue", "-", "o"), (3, "float32"): ("tab:blue", ":", "x"),
              (5, "float64"): ("tab:orange", "-", "s"), (5, "float32"): ("tab:orange", ":", "+")}
    for (deg, dtype), (color, ls, mk) in styles.items():
        sel = sorted((r["resolution"], r["max"]) for r in rows
                     if r["degree"] == deg and r["dtype"] == dtype)
        if sel:
            n, e = np.array(sel).T
            kind = "bicubic" if deg == 3 else "quintic"
            arts += ax.loglog(n, e, ls, marker=mk, color=color, label=f"{kind}, {dtype}")
    arts.append(ax.axhline(target, color="k", ls="--", lw=1,
                           label=f"target {target:.0e} per cycle"))
    hit = [r for r in rows if (r["resolution"], r["degree"], r["dtype"]) == tuple(default)]
    if hit:
        arts += ax.loglog([hit[0]["resolution"]], [hit[0]["max"]], "o", ms=13, mfc="none",
                          mec="k", mew=1.5, label="default")
    ax.set_xlabel("grid points per input axis")
    ax.set_ylabel("max error per cycle")
    ns = sorted({r["resolution"] for r in rows})
    ax.set_xticks(ns, [str(n) for n in ns])
    ax.minorticks_off()
    ax.legend(fontsize=10)
    ax.grid(True, which="major", alpha=0.3)
    return arts


def reachable_slices(axes, reachable, thetas, tol: float = 0.01, *, extent=None,
                     cell: float = 0.025):
    """Slices of the reachable set: the positions ``(x, y)`` reached with ``theta`` near each value.

    One axes per ``theta`` in ``thetas``: the exact samples of ``reachable`` (a
    :class:`~geogait.design.reach.ReachableSet`) whose rotation is within ``tol`` of it, counted
    in square cells of side ``cell`` (log colour scale; white: no sample), on shared limits.
    ``extent`` (from :func:`geogait.design.reach.reachable_extent`) adds the bounding box of the
    whole set as a dashed rectangle.  Returns the histogram images.
    """
    b = reachable.bounds()
    xe = np.linspace(1.1 * b[0, 0], 1.1 * b[0, 1], int(round(2.2 * b[0, 1] / cell)) + 1)
    ye = np.linspace(1.05 * b[1, 0], 1.05 * b[1, 1], int(round(2.1 * b[1, 1] / cell)) + 1)
    arts = []
    for ax, th in zip(axes, thetas):
        xy = reachable.slice(th, tol)
        arts.append(ax.hist2d(xy[:, 0], xy[:, 1], bins=(xe, ye), cmin=1, cmap=_PURPLES,
                              norm="log", rasterized=True)[3])
        if extent is not None:
            x1, y1 = extent["right"]["any"]["value"], extent["forward"]["any"]["value"]
            x0, y0 = extent["left"]["any"]["value"], extent["backward"]["any"]["value"]
            ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], "--", color="0.5", lw=0.8)
        ax.set_xlim(1.1 * b[0, 0], 1.1 * b[0, 1])
        ax.set_ylim(1.05 * b[1, 0], 1.05 * b[1, 1])
        ax.set_aspect("equal")
        ax.set_title(rf"$\theta = {th:g}$ rad", fontsize=10)
        ax.set_xlabel(_label(0))
    axes[0].set_ylabel(_label(1))
    return arts


def reachable_projections(axes, reachable, extent=None, *, bins: int = 120):
    """The reachable set's three projections, ``(x, y)``, ``(x, theta)``, ``(y, theta)``.

    Each axes shows a 2-D histogram of the exact samples (log colour scale: how many
    inputs reach each cell); ``extent`` marks the extremes per cycle (stars: over all
    inputs; open circles: pure motions, the other two components zero).  Returns the
    histogram images.
    """
    z = reachable.z
    out = []
    for ax, (i, j) in zip(axes, ((0, 1), (0, 2), (1, 2))):
        h = ax.hist2d(z[:, i], z[:, j], bins=bins, cmin=1, cmap="Greys", norm="log",
                      rasterized=True)
        out.append(h[3])
        if extent is not None:
            for name, e in extent.items():
                for kind, mk in (("any", "*"), ("pure", "o")):
                    p = np.asarray(e[kind]["z"])
                    ax.plot(p[i], p[j], mk, ms=9 if mk == "*" else 7,
                            mfc="tab:orange" if mk == "*" else "none", mec="tab:orange")
        for lim, k in ((ax.set_xlim, i), (ax.set_ylim, j)):
            lo, hi = z[:, k].min(), z[:, k].max()
            lim(lo - 0.08 * (hi - lo), hi + 0.08 * (hi - lo))
        ax.set_xlabel(_label(i))
        ax.set_ylabel(_label(j))
    return out


def solution_family(ax_u, ax_e, s, u, *, chosen: int | None = None):
    """The one-parameter family of inputs that give one displacement, and their effort.

    ``ax_u``: the four inputs against the arc length ``s`` along the family
    (:func:`geogait.design.inverse.solution_family`); ``ax_e``: the effort ``|u|^2``.  The design
    (index ``chosen``, by default ``s = 0``) is marked on both.  Returns the lines.
    """
    s, u = np.asarray(s, float), np.asarray(u, float)
    i = int(np.argmin(np.abs(s))) if chosen is None else int(chosen)
    arts = []
    for k in range(4):
        arts += ax_u.plot(s, u[:, k], lw=1.8, label=_INPUTS[k])
    ax_u.axvline(s[i], color="k", lw=0.8, ls="--")
    ax_u.set_ylim(-1.05, 1.05)
    ax_u.set_ylabel("input")
    ax_u.legend(ncol=4, fontsize=10, loc="lower center")
    e = (u * u).sum(1)
    arts += ax_e.plot(s, e, color="k", lw=1.8)
    arts += ax_e.plot(s[i], e[i], "o", color="tab:red", ms=8, label="least effort (the design)")
    ax_e.axvline(s[i], color="k", lw=0.8, ls="--")
    ax_e.set_xlabel("arc length along the family (input units)")
    ax_e.set_ylabel(r"effort $|u|^2$")
    ax_e.legend(fontsize=10)
    return arts


def inverse_accuracy(ax_res, ax_eff, residuals, effort, effort_given, *, tol: float = 1e-10):
    """Residuals of many inverse designs (histogram, log scale) and their effort.

    ``residuals``: max ``|z(u) - z*|`` of each design, by an independent evaluator;
    ``effort`` against ``effort_given``, the effort of the inputs each target was made
    from (which lie on its family), with the diagonal.  Returns the histogram patches and
    the scatter.
    """
    r = np.maximum(np.asarray(residuals, float), 1e-17)
    edges = np.logspace(-17, -9, 33)
    hist = ax_res.hist(r, bins=edges, color="tab:blue")[2]
    ax_res.set_xscale("log")
    ax_res.axvline(tol, color="k", ls="--", lw=1, label=f"required {tol:g}")
    ax_res.set_xlabel(r"residual max $|z(u) - z^*|$")
    ax_res.set_ylabel("targets")
    ax_res.legend(fontsize=10)
    e, g = np.asarray(effort, float), np.asarray(effort_given, float)
    top = max(e.max(), g.max()) * 1.05
    ax_eff.plot([0, top], [0, top], ":", color="0.4", lw=1)
    worse = e > g + 1e-12
    sc = ax_eff.scatter(g[~worse], e[~worse], s=9, color="tab:blue", label="design")
    if worse.any():
        ax_eff.scatter(g[worse], e[worse], s=30, marker="x", color="tab:red",
                       label="more effort than the given inputs")
    ax_eff.set_xlim(0, top)
    ax_eff.set_ylim(0, top)
    ax_eff.set_aspect("equal")
    ax_eff.set_xlabel(r"effort of the given inputs $|u_0|^2$")
    ax_eff.set_ylabel(r"effort of the design $|u|^2$")
    ax_eff.legend(fontsize=10, loc="upper left")
    return hist, sc


def following_path(ax, run, *, color=LOOP_COLORS["closed"], robots=(), label=None,
                   reference=True):
    """One path-following run: the reference path, the executed cycle ends and path.

    ``run`` is a :class:`~geogait.design.following.FollowResult`; ``robots`` are cycle indices at
    which to draw the robot at its executed pose (a neutral shape, stance feet of the
    first subgait).  Returns the artists.
    """
    arts = []
    ref = run.path
    if reference:
        arts += ax.plot(ref.dense[:, 0], ref.dense[:, 1], "-", color=REFERENCE_COLOR, lw=5,
                        alpha=0.3, solid_capstyle="round", label="reference path")
        arts += ax.plot(ref.poses[:, 0], ref.poses[:, 1], "o", color=REFERENCE_COLOR, ms=5,
                        mfc="none", alpha=0.6)
    p = run.poses
    arts += ax.plot(p[:, 0], p[:, 1], "-o", color=color, lw=1.4, ms=2.5, label=label)
    from geogait.mechanics.systems import rigid_quadruped

    quad = rigid_quadruped()
    for k in robots:
        arts += draw_system(ax, quad, np.zeros(quad.n_legs), p[k], [True, False, True, False],
                            color="0.3", alpha_fill=0.35)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(_label(0))
    ax.set_ylabel(_label(1))
    return arts


def loop_paths(ax, runs, *, robots=()):
    """Closed and open loop on one reference path: ``runs = {"closed": ..., "open": ...}``.

    Returns the artists; the legend names the loop and its largest cross-track error.
    """
    arts = []
    for k, (name, run) in enumerate(runs.items()):
        ct = float(np.abs(run.cross_track).max())
        arts += following_path(ax, run, color=LOOP_COLORS.get(name, "k"), robots=robots,
                               reference=k == 0,
                               label=f"{name} loop (max cross-track {ct:.2f})")
    ax.legend(fontsize=10, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)
    return arts


def tracking_errors(ax_ct, ax_hd, runs):
    """Cross-track and heading error at every cycle end, one line per run of ``runs``.

    ``runs`` maps a name (``"closed"``, ``"open"``) to a :class:`~geogait.design.following.FollowResult`.
    Returns the lines.
    """
    arts = []
    for name, run in runs.items():
        c = np.arange(len(run.cross_track))
        color = LOOP_COLORS.get(name, "k")
        arts += ax_ct.plot(c, run.cross_track, "-o", ms=2.5, color=color, label=f"{name} loop")
        arts += ax_hd.plot(c, run.heading_error, "-o", ms=2.5, color=color,
                           label=f"{name} loop")
    for ax in (ax_ct, ax_hd):
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.legend(fontsize=10)
        ax.grid(True, alpha=0.3)
    ax_ct.set_ylabel("cross-track error\n(length units)")
    ax_hd.set_ylabel("heading error (rad)")
    ax_hd.set_xlabel("cycle")
    return arts
