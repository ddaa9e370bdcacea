r"""Quantities against the gait phase ``tau`` and along a stance (Figs. 2e, 4b, 4f, Sec. II-E).

>>> import numpy as np
>>> from matplotlib.figure import Figure
>>> tau = np.linspace(0.0, np.pi, 5)
>>> im = draw_phase_panel(Figure().subplots(), tau, {"a": np.sin(tau)}, 2 * np.sin(tau))
>>> im.get_clim()
(-2.0, 2.0)
"""

from __future__ import annotations

import numpy as np

from geogait.plotting import COMPONENTS, MIN_FONT_PT, STANCE_COLOR, SWING_COLOR, UNITS

__all__ = [
    "draw_phase_panel",
    "phase_ticks",
    "draw_shape_cycle",
    "draw_pose_vs_cycles",
    "draw_two_beat_phase",
    "draw_accrued_heading",
    "draw_offset_sweep",
]

_PI_LABELS = {0: "0", 1: r"$\pi/4$", 2: r"$\pi/2$", 3: r"$3\pi/4$", 4: r"$\pi$",
              6: r"$3\pi/2$", 8: r"$2\pi$"}


def draw_phase_panel(ax, tau, curves, total, cmap="RdBu_r", strip_alpha=0.35):
    r"""One component of a two-beat panel against gait phase: lines over a heat strip.

    Parameters
    ----------
    tau : array, shape (n,)
        Gait phase on ``[0, pi]``.
    curves : dict of label -> array shape (n,)
        Lines to draw (e.g. the two subpanels).
    total : array, shape (n,)
        The two-beat panel; drawn as a thick black line and as the background strip, whose
        colour scale is centred at zero and reaches the largest magnitude of all curves.

    Returns the background image (pass it to ``fig.colorbar``).
    """
    tau = np.asarray(tau, float)
    total = np.asarray(total, float)
    v = max(np.max(np.abs(total)), *(np.max(np.abs(c)) for c in curves.values()))
    v = v if v > 0 else 1.0
    lo = min(min(np.min(c) for c in curves.values()), np.min(total))
    hi = max(max(np.max(c) for c in curves.values()), np.max(total))
    pad = 0.1 * max(hi - lo, 1e-3)
    im = ax.imshow(total[None, :], extent=(tau[0], tau[-1], lo - pad, hi + pad), aspect="auto",
                   cmap=cmap, vmin=-v, vmax=v, alpha=strip_alpha, origin="lower",
                   interpolation="bilinear")
    for (lab, c), ls in zip(curves.items(), ("--", ":", "-.")):
        ax.plot(tau, c, ls, lw=1.5, label=lab)
    ax.plot(tau, total, "k-", lw=2.2, label="two-beat panel")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xlim(tau[0], tau[-1])
    ax.set_ylim(lo - pad, hi + pad)
    return im


def phase_ticks(ax, upto=2 * np.pi):
    r"""Ticks at multiples of :math:`\pi/2` (of :math:`\pi/4` up to ``pi``), labelled in pi.

    Sets ``"$\tau$ (rad)"`` as the x label and returns the tick positions.
    """
    step = 1 if upto <= np.pi + 1e-12 else 2
    k = list(range(0, int(round(4 * upto / np.pi)) + 1, step))
    ticks = [np.pi * q / 4 for q in k]
    ax.set_xticks(ticks, [_PI_LABELS.get(q, rf"${q}\pi/4$") for q in k])
    ax.set_xlabel(r"gait phase $\tau$ (rad)")
    return ticks


def draw_shape_cycle(ax, subgait, n=400, names=("1", "2")):
    r"""Both leg angles of a subgait over one gait cycle, stance and swing shaded (Fig. 2e).

    The stance (``tau`` in ``[0, pi]``, feet pinned, :data:`STANCE_COLOR`) follows the level
    set; the swing (``[pi, 2 pi]``, feet lifted, :data:`SWING_COLOR`) retraces it.
    Returns the two lines.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> sg = gg.Subgait(gg.four_bar().stance(1, 2), [0.5, 0.5])
    >>> lines = draw_shape_cycle(Figure().subplots(), sg, n=9)
    >>> [ln.get_label() for ln in lines]
    ['$\\alpha_1(\\tau)$', '$\\alpha_2(\\tau)$']
    """
    tau = np.linspace(0, 2 * np.pi, n)
    shape = subgait.shape(tau)
    ax.axvspan(0, np.pi, color=STANCE_COLOR, alpha=0.1, lw=0, label="stance (feet pinned)")
    ax.axvspan(np.pi, 2 * np.pi, color=SWING_COLOR, alpha=0.1, lw=0, label="swing (feet lifted)")
    lines = [ax.plot(tau, shape[:, k], ls, color="k", lw=1.6, label=rf"$\alpha_{names[k]}(\tau)$")[0]
             for k, ls in enumerate(("-", "--"))]
    ax.set_xlim(0, 2 * np.pi)
    lo, hi = float(shape.min()), float(shape.max())
    ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.5 * (hi - lo))  # room for the legend on top
    phase_ticks(ax)
    ax.set_ylabel("leg angle (rad)")
    ax.legend(fontsize=MIN_FONT_PT, loc="upper center", ncol=2)
    return lines


def draw_pose_vs_cycles(axes, trajectory, pairs=None):
    r"""The body pose ``x``, ``y``, ``theta`` against gait cycles on three axes (Fig. 4b).

    The first half of each cycle (the first pair's stance) is shaded red, the second
    half green; ``pairs`` (e.g. ``((1, 3), (2, 4))``) names them in the first title.
    Returns the three lines.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> tr = gg.TwoBeatGait("trot").trajectory(cycles=2, n_per_cycle=20)
    >>> lines = draw_pose_vs_cycles(Figure().subplots(3, 1), tr, ((1, 3), (2, 4)))
    >>> len(lines), lines[0].axes.get_ylabel()
    (3, '$x$ (length units)')
    """
    tr = trajectory
    cycles = int(tr.cycle.max()) + 1
    ph = tr.tau / (2 * np.pi)
    lines = []
    for r, ax in enumerate(axes):
        for k in range(cycles):
            ax.axvspan(k, k + 0.5, color="tab:red", alpha=0.08, lw=0)
            ax.axvspan(k + 0.5, k + 1, color="tab:green", alpha=0.08, lw=0)
        lines += ax.plot(ph, tr.pose[:, r], color="tab:blue", lw=1.6)
        ax.set_ylabel(f"${COMPONENTS[r]}$ ({UNITS[r]})")
        ax.set_xlim(0, ph[-1])
        if r < len(axes) - 1:
            ax.tick_params(labelbottom=False)
    if pairs is not None:
        (a, b), (c, d) = pairs
        axes[0].set_title(rf"shaded: $S_{{{a}{b}}}$ stance (red), $S_{{{c}{d}}}$ stance (green)",
                          fontsize=MIN_FONT_PT + 1)
    axes[-1].set_xlabel(r"gait cycles $\tau / 2\pi$")
    return lines


def draw_two_beat_phase(axes, tau, dz_a, dz_b, total, names=("13", "24")):
    r"""The two-beat panel unrolled against gait phase, one component per axes (Fig. 4f).

    Each of the three ``axes`` is :func:`draw_phase_panel` of one component of the
    subpanels ``dz_a, dz_b (n, 3)`` and their sum ``total (n, 3)`` with a colour bar;
    the last gets the phase ticks.  Returns the colour bars.

    >>> import geogait as gg
    >>> from matplotlib.figure import Figure
    >>> tau = np.linspace(0, np.pi, 9)
    >>> dza, dzb, dz, _, _ = gg.TwoBeatGait("trot").two_beat_panel(tau)
    >>> cbs = draw_two_beat_phase(Figure().subplots(3, 1), tau, dza, dzb, dz)
    >>> cbs[1].ax.get_ylabel(), cbs[1].ax.figure.axes[1].get_ylabel()
    ('two-beat panel (length units)', '$dz^{y}$ (length units)')
    """
    a, b = names
    cbars = []
    for c, (ax, name) in enumerate(zip(axes, COMPONENTS)):
        im = draw_phase_panel(ax, tau, {rf"$dz_{{{a}}}(\tau)$": dz_a[:, c],
                                        rf"$dz_{{{b}}}(-\tau)$": dz_b[:, c]}, total[:, c])
        cbars.append(ax.figure.colorbar(im, ax=ax, label=f"two-beat panel ({UNITS[c]})"))
        ax.set_ylabel(rf"$dz^{{{name}}}$ ({UNITS[c]})")
        if c < len(axes) - 1:
            ax.tick_params(labelbottom=False)
    axes[0].legend(fontsize=MIN_FONT_PT, loc="upper right", ncol=3)
    phase_ticks(axes[-1], upto=np.pi)
    return cbars


def draw_accrued_heading(ax, curves, star=None, colors=("k", "tab:purple", "tab:green")):
    r"""Heading accrued along stances against the arc length walked (Sec. II-E).

    ``curves`` maps a label to ``(walked (n,), closed (n,), quad)``: the arc length walked
    from the stance start, the accrued heading in closed form (a line) and, unless
    ``quad`` is None, the same by integrating the theta-panel (open circles at every
    tenth sample).  ``star`` is the arc length at which the stance passes ``alpha_*``
    (a dotted line).  Returns the lines.

    >>> from matplotlib.figure import Figure
    >>> s = np.linspace(0, 1.6, 21)
    >>> lines = draw_accrued_heading(Figure().subplots(), {"a": (s, np.sin(s), np.sin(s))},
    ...                              star=0.8)
    >>> [ln.get_label() for ln in lines]
    ['a, closed form', 'a, $\\int dz_\\theta$']
    """
    lines = []
    for (label, (walked, closed, quad)), col in zip(curves.items(), colors):
        lines += ax.plot(walked, closed, "-", color=col, lw=1.6,
                         label=f"{label}, closed form" if quad is not None else label)
        if quad is not None:
            lines += ax.plot(walked[::10], quad[::10], "o", mfc="none", color=col, ms=5,
                             label=rf"{label}, $\int dz_\theta$")
    if star is not None:
        ax.axvline(star, color="0.5", ls=":", lw=1)
        ax.annotate(r"$\alpha_*$", (star, 0.03), xycoords=("data", "axes fraction"),
                    textcoords="offset points", xytext=(4, 0), fontsize=MIN_FONT_PT + 1)
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_xlabel("arc length walked (rad)")
    ax.set_ylabel(r"accrued heading $\theta$ (rad)")
    ax.legend(fontsize=MIN_FONT_PT, loc="best")
    return lines


def draw_offset_sweep(ax, offsets, theta, t0=0.8, color="tab:purple"):
    r"""Net rotation per cycle against the offset ``d`` of the stance window (Sec. II-E).

    The window runs from :math:`t_0 + d` before :math:`\alpha_*` to :math:`t_\pi - d`
    after it (fiducial ``t0 = t_pi``).  Returns the line.

    >>> from matplotlib.figure import Figure
    >>> ln = draw_offset_sweep(Figure().subplots(), [-0.5, 0.0, 0.5], [0.1, 0.0, -0.1])
    >>> ln.axes.get_ylabel()
    'net rotation $z^\\theta$ per cycle (rad)'
    """
    (line,) = ax.plot(offsets, theta, "o-", color=color, ms=4)
    ax.axhline(0, color="0.5", lw=0.6)
    ax.axvline(0, color="0.5", lw=0.6)
    ax.set_xlabel(rf"window offset $d$ (rad): $t_0 = {t0:g} + d$, $t_\pi = {t0:g} - d$")
    ax.set_ylabel(r"net rotation $z^\theta$ per cycle (rad)")
    return line
