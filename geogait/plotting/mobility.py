"""Panels of chapter 09: other gaits' stance pairs, and maps of the mobility sweep.

Each function draws onto the Axes it is given and returns what it drew.
"""

from __future__ import annotations

import numpy as np

from geogait.gaits import GAIT_PAIRS
from geogait.plotting import diverging_heatmap
from geogait.plotting.shape_space import draw_F_contours, draw_stance_path, mark_singular, shape_axes

__all__ = ["stance_pair_panels", "input_labels", "metric_map", "claim_scatter"]


def stance_pair_panels(axes, gait, *, n: int = 81):
    """F contours of each stance pair of ``gait`` (a TwoBeatGait) with its stance path.

    One panel per subgait: the contours of F on ``B_ij``, the singular shapes and the
    stance path from ``alpha_0`` to ``alpha_pi`` with the reference shape ``alpha_*``.
    """
    arts = []
    for ax, sg, (i, j) in zip(axes, gait.subgaits, gait.pairs):
        shape_axes(ax, title=f"{gait.name}: $S_{{{i}{j}}}$")
        ax.set_xlabel(rf"$\alpha_{i}$ (rad)")
        ax.set_ylabel(rf"$\alpha_{j}$ (rad)")
        arts.append(draw_F_contours(ax, sg.stance, n=n))
        mark_singular(ax, sg.stance, annotate=False)
        arts.append(draw_stance_path(ax, sg))
    return arts


def input_labels(axes, gait_name: str, subspace: str):
    """Name the two input axes of a field panel by the gait's stance pairs."""
    (a, b), (c, d) = GAIT_PAIRS[gait_name]
    u = "1" if subspace == "scaling" else "2"
    for ax in axes:
        ax.set_xlabel(rf"$u_{u}^{{{a}{b}}}$")
        ax.set_ylabel(rf"$u_{u}^{{{c}{d}}}$")


def metric_map(ax, doc, gait: str, values, *, k_angle: int, label: str, signed=False,
               fiducial=(1.0, 1.0), title=None, cmap="viridis"):
    """Heatmap of one metric over aspect (x) and hind ratio (y) at hip angle ``k_angle``.

    ``values`` is an array shaped like the sweep grid ``(n_aspect, n_hind, n_angle)``; NaN
    cells (failed or infeasible) are grey.  Both ratio axes are logarithmic (base 2).  The
    fiducial body (aspect 1, hind ratio 1) is marked with a white star when it is on the
    grid.  ``signed`` uses a diverging map centred on zero.
    """
    asp = np.asarray(doc["grid"]["aspect"], float)
    hind = np.asarray(doc["grid"]["hind_ratio"], float)
    v = np.asarray(values, float)[:, :, k_angle]
    X, Y = np.meshgrid(np.log2(asp), np.log2(hind), indexing="ij")
    if signed:
        out = diverging_heatmap(ax, X, Y, v, label=label)
    else:
        import matplotlib.pyplot as plt

        cm = plt.get_cmap(cmap).copy()
        cm.set_bad("0.8")
        mesh = ax.pcolormesh(X, Y, np.ma.masked_invalid(v), cmap=cm, shading="nearest")
        cb = ax.figure.colorbar(mesh, ax=ax, label=label)
        out = {"mesh": mesh, "colorbar": cb}
    ticks = np.log2(asp)
    ax.set_xticks(ticks, [f"{a:.2g}" for a in asp] if len(asp) <= 5 else None)
    yt = np.log2(hind)
    ax.set_yticks(yt, [f"{h:.2g}" for h in hind] if len(hind) <= 5 else None)
    if len(asp) > 5:
        ax.set_xticks([-1, 0, 1], ["0.5", "1", "2"])
        ax.set_yticks([-1, 0, 1], ["0.5", "1", "2"])
    ax.set_xlabel("aspect $h_x / h_y$")
    ax.set_ylabel("hind / front leg length")
    ang = doc["grid"]["hip_angle"][k_angle]
    ax.set_title(title or f"{gait}, hip angle {ang:+.2f} rad")
    if fiducial is not None and np.isclose(ang, 0.0):
        ax.plot(np.log2(fiducial[0]), np.log2(fiducial[1]), "*", color="w", mec="k", ms=14,
                zorder=5)
    ax.set_aspect("equal")
    return out


def claim_scatter(ax, doc, gait: str = "trot", by: str = "hip_angle"):
    """Needed ``t0 / tpi`` for a pure translation against the limb-length ratio, every cell.

    One colour per value of the grid parameter ``by`` (``"hip_angle"`` or ``"aspect"``), and
    the literal reading of the paper's claim, ``needed = limb ratio``, as a dashed line.
    """
    if by not in ("hip_angle", "aspect"):
        raise ValueError(f"by must be 'hip_angle' or 'aspect', not {by!r}")
    m = doc["gaits"][gait]["metrics"]
    need, limb = m["pure_ratio"][..., 0], m["limb_ratio"][..., 0]
    axis = 2 if by == "hip_angle" else 0
    values = doc["grid"][by]
    arts = []
    for k in np.unique(np.linspace(0, len(values) - 1, min(len(values), 5)).round().astype(int)):
        sel = np.take(need, k, axis=axis), np.take(limb, k, axis=axis)
        label = (f"hip angle {values[k]:+.2f} rad" if by == "hip_angle"
                 else f"aspect {values[k]:.2g}")
        arts += ax.plot(sel[1].ravel(), sel[0].ravel(), "o", ms=4, alpha=0.7, label=label)
    lo = np.nanmin(limb)
    hi = np.nanmax(limb)
    arts += ax.plot([lo, hi], [lo, hi], "k--", lw=1.2, label="needed = limb ratio")
    arts += ax.plot([lo, hi], [1, 1], ":", color="0.4", lw=1.2, label="no scaling (ratio 1)")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log", base=2)
    ax.set_xlabel("limb-length ratio $L_3 / L_1$")
    ax.set_ylabel(r"needed $t_0 / t_\pi$ (S13)")
    ax.legend(fontsize=10, loc="upper left")  # the data lie below the diagonal there
    return arts
