"""Matplotlib drawing for the book.  Math modules never import this package.

Each function draws one figure panel onto an ``Axes`` it is given and returns
what it drew; :func:`save_figure` writes a figure as PNG and SVG named after its
paper panel.  Chapter-specific panels live in submodules:

* :mod:`geogait.plotting.fourbar` -- Sec. II figures (Fig. 2);
* :mod:`geogait.plotting.quadruped` -- Sec. III figures (Fig. 3-5);
* :mod:`geogait.plotting.fields` -- Sec. IV figures (Fig. 6);
* :mod:`geogait.plotting.animate` -- browser-only animations of trajectories.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import se2
from .._io import atomic_write

__all__ = ["save_figure", "draw_system", "shape_grid"]

STANCE_COLOR = "tab:red"
SWING_COLOR = "tab:blue"


def save_figure(fig, out_dir, name: str, formats=("png", "svg"), dpi: int = 150) -> list:
    """Write ``fig`` as ``<out_dir>/figures/<name>.<fmt>`` for each format, atomically.

    Returns the list of written paths.  ``name`` follows the paper panel, e.g.
    ``"fig4b_trot_trajectory"``.
    """
    folder = Path(out_dir) / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        paths.append(atomic_write(folder / f"{name}.{fmt}", lambda fh, fmt=fmt: fig.savefig(
            fh, format=fmt, dpi=dpi, bbox_inches="tight")))
    return paths


def shape_grid(limits, n: int, offset: float = 0.0):
    """A ``n x n`` grid over the rectangle ``limits (2, 2)``; returns ``(A1, A2, alpha (n, n, 2))``.

    ``offset`` (a fraction of the spacing) shifts the grid off exact singular shapes
    such as the origin of the four-bar.
    """
    lim = np.asarray(limits, dtype=float)
    h = (lim[:, 1] - lim[:, 0]) / (n - 1)
    g1 = np.linspace(lim[0, 0], lim[0, 1], n) + offset * h[0]
    g2 = np.linspace(lim[1, 0], lim[1, 1], n) + offset * h[1]
    A1, A2 = np.meshgrid(g1, g2, indexing="ij")
    return A1, A2, np.stack([A1, A2], -1)


def draw_system(ax, system, alpha, pose=(0.0, 0.0, 0.0), contact=None, color="k", alpha_fill=1.0,
                label_legs: bool = False):
    """Draw a system's body, hips, legs and feet at full shape ``alpha (n_legs,)`` and world ``pose (3,)``.

    Stance feet (``contact[k]`` True) are filled red dots, swing feet open blue circles.
    Returns the list of artists.
    """
    alpha = np.asarray(alpha, dtype=float)
    pose = np.asarray(pose, dtype=float)
    contact = np.zeros(system.n_legs, bool) if contact is None else np.asarray(contact, bool)
    arts = []
    outline = np.asarray(system.body_outline if system.body_outline is not None else
                         [leg.hip[:2] for leg in system.legs], float)
    if len(outline) > 2:
        outline = np.vstack([outline, outline[:1]])
    w = se2.act(np.broadcast_to(pose, (len(outline), 3)), outline)
    arts += ax.plot(w[:, 0], w[:, 1], "-", color=color, lw=2.5, alpha=alpha_fill)
    feet = se2.act(np.broadcast_to(pose, (system.n_legs, 3)), system.foot_positions(alpha))
    for k, leg in enumerate(system.legs):
        hip = se2.act(pose, np.array(leg.hip[:2]))
        arts += ax.plot([hip[0], feet[k, 0]], [hip[1], feet[k, 1]], "-", color=color, lw=1.5, alpha=alpha_fill)
        if contact[k]:
            arts += ax.plot(*feet[k], "o", color=STANCE_COLOR, ms=6, alpha=alpha_fill)
        else:
            arts += ax.plot(*feet[k], "o", mfc="none", mec=SWING_COLOR, ms=6, alpha=alpha_fill)
        if label_legs:
            arts.append(ax.annotate(str(k + 1), feet[k], textcoords="offset points", xytext=(4, 4)))
    ax.set_aspect("equal")
    return arts
