"""A subgait's displacement against one input (the reproduction audit's slide curves, Fig. 5).

Every function draws onto the ``Axes`` it is given and returns what it drew; nothing here
computes locomotion.

>>> import numpy as np
>>> from matplotlib.figure import Figure
>>> axes = Figure(figsize=(7.7, 2.8)).subplots(1, 3)
>>> u = np.linspace(-1, 1, 5)
>>> out = input_curves(axes, u, {"exact": np.c_[u, u ** 2, u]},
...                    readings={1: (np.array([0.5]), np.array([0.3]))})
>>> len(out["lines"]), len(out["readings"])
(3, 1)
"""

from __future__ import annotations

import numpy as np

from geogait.plotting import COMPONENTS, UNITS

__all__ = ["input_curves", "CURVE_STYLES"]

#: line styles of :func:`input_curves`, in the order the curves are given
CURVE_STYLES = (dict(color="k", ls="-", lw=1.8), dict(color="tab:red", ls="--", lw=1.8),
                dict(color="tab:orange", ls=":", lw=1.4))


def input_curves(axes, u, curves, *, readings=None, reading_label="published reading",
                 input_label="$u_2$", styles=CURVE_STYLES, legend=True):
    """Each component ``(x, y, theta)`` of displacement curves against one input.

    Parameters
    ----------
    axes : sequence of 3 Axes
        One per component, in order ``x, y, theta``.
    u : array, shape (n,)
        The input (dimensionless).
    curves : dict
        Legend label -> displacements, array shape (n, 3).
    readings : dict, optional
        Component index -> ``(u, value)``, arrays shape (k,): points to mark (e.g.
        published readings; :func:`geogait.book.audit_tables.slide_readings`).
    reading_label : str
    input_label : str
        The horizontal axis label.
    styles : sequence of dict
        Line keywords of curve ``k``.
    legend : bool
        One legend for all panels, below them (outside the axes with a constrained
        layout).

    Returns
    -------
    dict
        ``"lines"`` (list of Line2D, curve by curve and component by component),
        ``"readings"`` (list of Line2D) and ``"legend"`` (or None).
    """
    u = np.asarray(u, dtype=float)
    lines, marks = [], []
    for k, (ax, sym, unit) in enumerate(zip(axes, COMPONENTS, UNITS)):
        for j, (label, z) in enumerate(curves.items()):
            z = np.asarray(z, dtype=float)
            lines += ax.plot(u, z[:, k], label=label if k == 0 else None,
                             **styles[j % len(styles)])
        if readings is not None and k in readings:
            ru, rv = readings[k]
            marks += ax.plot(ru, rv, "o", ms=6, mfc="white", mec="tab:blue", mew=1.6,
                             label=reading_label, zorder=5)
        ax.set_xlabel(f"{input_label} (dimensionless)")
        ax.set_ylabel(f"${sym}$ ({unit})")
        ax.set_title(f"${sym}$ of the subgait")
        ax.grid(alpha=0.3)
    leg = None
    if legend:
        handles, labels = axes[0].get_legend_handles_labels()
        if readings is not None and 0 not in readings and marks:
            handles, labels = handles + marks[:1], labels + [reading_label]
        fig = axes[0].figure
        loc = "outside lower center" if fig.get_layout_engine() is not None else "lower center"
        leg = fig.legend(handles, labels, loc=loc, ncols=len(labels), fontsize=10,
                         frameon=False)
    return {"lines": lines, "readings": marks, "legend": leg}
