r"""Contour lines of ``F`` in the swing window and the reference shape on the theta-panel's zero.

>>> import geogait as gg
>>> a = gg.rigid_quadruped().stance(1, 3).reference_point()
>>> np.allclose(a, 0.0, atol=1e-12)
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from geogait.mechanics import se2
from geogait._arrays import as_count, as_last, as_scalar
from geogait.errors import GeogaitError, LevelSetError, ShapeInputError, SingularShapeError
from geogait.mechanics.levelcurve import MAX_POINTS, LevelCurve, check_pair, project_to_level
from geogait.tolerances import NEAR_SINGULAR, ON_LEVEL_TOL

__all__ = ["reference_point", "select_zero", "panel_zeros", "in_window_zeros",
           "LevelContours", "level_contours", "check_contour_counts"]

#: ``xtol`` of the root finder for the theta-panel zero of the reference shape (arc length).
_ROOT_XTOL = 1e-15
#: A start shape whose theta-panel is below this already is the reference shape.
_THETA_ZERO = 1e-14
#: Bounds on the contour levels and the grid samples per axis a caller may ask for.
MAX_LEVELS, MAX_GRID = 100, 1001


def check_contour_counts(n_levels, n_points, grid) -> tuple:
    """Checked ``(n_levels, n_points, grid)`` of :func:`level_contours`, as ints."""
    return (as_count(n_levels, "n_levels", lo=1, hi=MAX_LEVELS),
            as_count(n_points, "n_points", lo=2, hi=MAX_POINTS),
            as_count(grid, "grid", lo=2, hi=MAX_GRID))


def panel_zeros(stance, F0, s, th, theta_at) -> list:
    """Arc lengths where the theta-panel changes sign on a level curve, refined by ``brentq``.

    ``th (n,)`` holds the theta-panel at the samples ``s (n,)``; ``theta_at(x)`` evaluates it
    at one arc length.  Raises :class:`~geogait.errors.LevelSetError` when it has no zero on
    the level ``F0``.  Shared by :func:`reference_point` and the fast finder.
    """
    roots = [brentq(theta_at, s[k], s[k + 1], xtol=_ROOT_XTOL) if th[k] != 0 else s[k]
             for k in np.nonzero(np.sign(th[:-1]) * np.sign(th[1:]) <= 0)[0]]
    if not roots:
        raise LevelSetError(
            f"{stance.name}: the theta-panel has no zero on the level F = {F0:g}; "
            "choose another level."
        )
    return roots


def in_window_zeros(stance, F0, pts) -> np.ndarray:
    """Mask ``(n,)`` of the zero shapes ``pts (n, 2)`` in the swing window; raises
    :class:`~geogait.errors.LevelSetError` when none is."""
    inside = stance.in_window(pts)
    if not np.any(inside):
        raise LevelSetError(
            f"{stance.name}: on the level F = {F0:g} the theta-panel vanishes only outside "
            "the swing window; choose another level (F_level or near), or give alpha_star "
            "directly."
        )
    return inside


def select_zero(stance, F0, s, th, theta_at, points_at, near, wrap=se2.wrap):
    """The zero of the theta-panel on a level curve inside the swing window nearest ``near``.

    ``th (n,)`` samples the theta-panel at arc lengths ``s (n,)``; ``theta_at(x)`` evaluates
    it at one arc length and ``points_at(r)`` gives the shapes ``(m, 2)`` at arc lengths
    ``r (m,)``; the distance to ``near`` is measured with ``wrap``.  Returns the arc length
    and the shape.  Shared by :func:`reference_point` and the fast walk's finder, each with
    its own theta-panel, points and wrap.
    """
    roots = np.array(panel_zeros(stance, F0, s, th, theta_at))
    pts = points_at(roots)
    inside = in_window_zeros(stance, F0, pts)
    k = np.argmin(np.linalg.norm(wrap(pts[inside] - near), axis=-1))
    return roots[inside][k], pts[inside][k]


def reference_point(stance, F_level=None, near=(0.0, 0.0)) -> np.ndarray:
    r"""The reference shape :math:`\alpha_*`: on the theta-panel's zero contour at level ``F_level``.

    Walks the level curve ``F = F_level`` (through ``near`` when ``F_level`` is
    None), brackets every zero of the theta-panel, and returns the root inside the
    swing window that is closest to ``near``.  Raises
    :class:`~geogait.errors.LevelSetError` when no zero lies inside the window, and
    :class:`~geogait.errors.SingularShapeError` when ``near`` is a singular shape.  For the trot pairs of the rigid
    quadruped it returns the origin of ``B_ij`` (conventions C6).

    Parameters
    ----------
    stance : StancePair
    F_level : float, optional
    near : array, shape (2,)

    Returns
    -------
    alpha_star : array, shape (2,)
    """
    check_pair(stance)
    near = as_last(near, 2, "near")
    if near.shape != (2,):
        raise ShapeInputError(f"near must be one shape, shaped (2,); got {near.shape}")
    if np.linalg.norm(stance.grad_F(near)) < NEAR_SINGULAR:
        raise SingularShapeError(
            f"near = {np.array2string(near, precision=6)} is (next to) a singular shape of "
            f"{stance.name}, so it fixes no level set; pass another `near` (or an alpha_star), "
            "e.g. one off the critical points listed by critical_points()."
        )
    start = near.copy()
    if F_level is not None:
        F_level = as_scalar(F_level, "F_level")
        start = project_to_level(stance, start, F_level, steps=30)
        if abs(stance.F(start) - F_level) > ON_LEVEL_TOL * max(1.0, F_level):
            raise LevelSetError(
                f"{stance.name}: no shape near {near} reaches the level F = {F_level:g}; "
                "choose a level between the extremes of F (see critical_points())."
            )
    if abs(stance.panel(start)[2]) < _THETA_ZERO:
        return start
    curve = LevelCurve(stance, start)
    s = (np.linspace(0.0, curve.period, 2001) if curve.closed
         else np.linspace(curve.ends[0], curve.ends[1], 2001))
    th = stance.panel(curve(s))[:, 2]

    def theta_panel(x):
        return float(stance.panel(curve(np.array([x]))[0])[2])

    return select_zero(stance, curve.F0, s, th, theta_panel,
                       lambda r: np.array([curve(np.array([x]))[0] for x in r]), near)[1]


@dataclass(frozen=True)
class LevelContours:
    """Contour lines of ``F`` of one stance pair inside its swing window.

    Attributes
    ----------
    name : str
        The stance pair, ``"S13"`` etc.
    limits : array, shape (2, 2)
        Swing window, rows ``alpha_i``, ``alpha_j``.
    lines : list of array, shape (m, 2)
        Polylines on level sets of ``F``, clipped to the window.
    levels : array, shape (len(lines),)
        The level of each polyline.
    singular : array, shape (p, 2)
        Singular shapes (critical points of ``F``) inside the window.
    """

    name: str
    limits: np.ndarray
    lines: list
    levels: np.ndarray
    singular: np.ndarray


def _clip_runs(pts: np.ndarray, lim: np.ndarray) -> list:
    """Split a polyline ``(m, 2)`` into the runs inside the rectangle ``lim (2, 2)``."""
    inside = np.all((pts >= lim[:, 0]) & (pts <= lim[:, 1]), -1)
    runs, start = [], None
    for k, ok in enumerate(np.append(inside, False)):
        if ok and start is None:
            start = k
        elif not ok and start is not None:
            if k - start >= 2:
                runs.append(pts[start:k])
            start = None
    return runs


def _crossings(F: np.ndarray, A: np.ndarray, level: float) -> np.ndarray:
    """Points where ``F - level`` changes sign along grid edges (both axes), ``(c, 2)``."""
    out = []
    for ax in (0, 1):
        f0 = np.take(F, range(F.shape[ax] - 1), axis=ax) - level
        f1 = np.take(F, range(1, F.shape[ax]), axis=ax) - level
        a0 = np.take(A, range(A.shape[ax] - 1), axis=ax)
        a1 = np.take(A, range(1, A.shape[ax]), axis=ax)
        m = f0 * f1 < 0
        w = (f0[m] / (f0[m] - f1[m]))[:, None]
        out.append(a0[m] + w * (a1[m] - a0[m]))
    return np.concatenate(out)


def level_contours(stance, n_levels: int = 10, n_points: int = 400,
                   grid: int = 41) -> LevelContours:
    """Contour lines of ``F`` (paper eq. 3) in the swing window, traced along its level curves.

    The levels are evenly spaced between the smallest and largest ``F`` on a
    ``grid x grid`` sample of the window (ends excluded; levels within 1 % of a saddle's
    are dropped, since their level sets are separatrices).  Every connected piece of
    each level set that crosses the grid is traced with :class:`~geogait.mechanics.levelcurve.LevelCurve` (so the
    polylines lie on the level set to about 1e-11) and clipped to the window.
    :meth:`geogait.mechanics.stance.StancePair.level_contours` caches the result on the pair.

    Parameters
    ----------
    stance : StancePair
    n_levels : int
    n_points : int
        Points per traced level curve (before clipping).
    grid : int
        Samples per axis used to find the range of ``F`` and to seed the pieces.

    Returns
    -------
    LevelContours

    Examples
    --------
    >>> import geogait as gg
    >>> s = gg.rigid_quadruped().stance(1, 3)
    >>> c = level_contours(s, n_levels=4)
    >>> bool(np.allclose(s.F(c.lines[0]), c.levels[0], atol=1e-9))
    True
    >>> c.singular.round(6).tolist()    # F's maximum at (pi/4, pi/4)
    [[0.785398, 0.785398]]
    """
    check_pair(stance)
    n_levels, n_points, grid = check_contour_counts(n_levels, n_points, grid)
    lim = stance.limits()
    g1 = np.linspace(lim[0, 0], lim[0, 1], grid)
    g2 = np.linspace(lim[1, 0], lim[1, 1], grid)
    A = np.stack(np.meshgrid(g1, g2, indexing="ij"), -1)
    F = stance.F(A)
    crit = stance.critical_points_cached()
    singular = np.array([c.alpha for c in crit if c.in_window], float).reshape(-1, 2)
    saddles = np.array([c.F for c in crit if c.kind == "saddle"])
    fmin, fmax = float(F.min()), float(F.max())
    span = fmax - fmin
    h = float(max(g1[1] - g1[0], g2[1] - g2[0]))
    lines, levels = [], []
    for level in np.linspace(fmin, fmax, n_levels + 2)[1:-1]:
        if saddles.size and np.min(np.abs(saddles - level)) < 0.01 * span:
            continue
        todo = _crossings(F, A, level)
        while len(todo):
            seed = project_to_level(stance, todo[0], level, steps=8)
            try:
                pts = se2.wrap(LevelCurve(stance, seed).points(n_points))
            except GeogaitError:  # a separatrix or a singular seed: skip this piece
                todo = todo[1:]
                continue
            tol = max(2 * h, 2 * float(np.max(np.linalg.norm(np.diff(pts, axis=0), axis=-1))))
            d = np.min(np.linalg.norm(todo[:, None, :] - pts[None, :, :], axis=-1), axis=1)
            todo = todo[(d > tol) & (np.arange(len(todo)) > 0)]
            for run in _clip_runs(pts, lim):
                lines.append(run)
                levels.append(float(level))
    return LevelContours(stance.name, lim, lines, np.array(levels), singular)
