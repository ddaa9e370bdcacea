"""The critical (singular) shapes of ``F`` of a stance pair, located by Newton's method.

>>> import geogait as gg
>>> [c.kind for c in critical_points(gg.four_bar().stance(1, 2)) if c.in_window]
['maximum']
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geogait.mechanics import se2
from geogait._arrays import as_count, as_scalar
from geogait.errors import InputRangeError
from geogait.tolerances import SINGULAR_TOL

__all__ = ["CriticalPoint", "critical_points", "NEWTON_TOL", "MAX_SEEDS"]

#: Newton on ``grad F = 0`` stops when every start has ``|grad F|`` below this.
NEWTON_TOL = 1e-12
#: ``|det H|`` below which a Newton step is skipped (the Hessian is numerically singular).
_DET_MIN = 1e-14
#: Largest Newton step (radians), so that a start cannot jump across the torus.
_STEP_CAP = 0.5
#: Newton results closer than this (radians, mod 2 pi) are one critical point.
_SAME_POINT = 1e-6
#: Smallest ``|eigenvalue|`` of the Hessian for a critical point to count as non-degenerate.
_DEGENERATE_EIG = 1e-8
#: Radius of the ring on which a degenerate critical point is classified by F.
_RING_RADIUS = 1e-3
#: Slack in the circle-intersection test for coincident feet (lengths are of order 1).
_TOUCH_SLACK = 1e-12
#: Most Newton starts per axis (the default 24 finds every critical point of the systems
#: here; ``seeds**2`` starts cost memory and time).
MAX_SEEDS = 200


@dataclass(frozen=True)
class CriticalPoint:
    """A critical point of ``F`` (a singular shape of the stance pair).

    Attributes
    ----------
    alpha : array, shape (2,)
        The shape, each angle wrapped to ``(-pi, pi]``.
    F : float
        ``F`` there.
    kind : str
        ``"maximum"``, ``"minimum"`` or ``"saddle"`` (from the Hessian's eigenvalues).
    in_window : bool
        Whether the shape lies inside both legs' swing limits.
    """

    alpha: np.ndarray
    F: float
    kind: str
    in_window: bool


def critical_points(pair, seeds: int = 24, tol: float = NEWTON_TOL) -> list:
    """All critical points of ``F`` of ``pair`` on the torus, sorted by ``F``.

    Newton starts on a ``seeds x seeds`` grid stop when ``|grad F| < tol``; the shapes are
    accurate to about ``1e-10`` or better.  ``pair`` is a
    :class:`~geogait.mechanics.pair.PairGeometry`; returns a list of :class:`CriticalPoint`.
    """
    seeds = as_count(seeds, "seeds", lo=1, hi=MAX_SEEDS)
    tol = as_scalar(tol, "tol")
    if not tol > 0:
        raise InputRangeError(f"tol must be positive; got {tol:g}")
    g1 = np.linspace(-np.pi, np.pi, seeds, endpoint=False) + np.pi / seeds / 3
    a = np.stack(np.meshgrid(g1, g1, indexing="ij"), -1).reshape(-1, 2)
    for _ in range(60):
        g = pair.grad_F(a)
        H = pair.hess_F(a)
        det = H[..., 0, 0] * H[..., 1, 1] - H[..., 0, 1] ** 2
        ok = np.abs(det) > _DET_MIN
        Hs = np.where(ok[:, None, None], H, np.eye(2))
        step = np.linalg.solve(Hs, g[..., None])[..., 0]
        step = np.where(ok[:, None], step, 0.0)
        nrm = np.linalg.norm(step, axis=-1, keepdims=True)
        a = a - step * (_STEP_CAP / np.maximum(nrm, _STEP_CAP))  # longer steps: to the cap
        if np.all(np.linalg.norm(pair.grad_F(a), axis=-1) < tol):
            break
    a = se2.wrap(a)
    keep = np.linalg.norm(pair.grad_F(a), axis=-1) < SINGULAR_TOL
    # shapes where the feet coincide (F = 0) are minima of F that may be degenerate
    # (F grows like delta^4), where Newton converges slowly: put them in exactly first.
    pts = list(coincident_feet(pair))
    for p in a[keep]:
        if not any(np.linalg.norm(se2.wrap(p - q)) < _SAME_POINT for q in pts):
            pts.append(p)
    out = []
    for p in pts:
        ev = np.linalg.eigvalsh(pair.hess_F(p))
        if np.min(np.abs(ev)) > _DEGENERATE_EIG:
            for _ in range(3):  # polish (quadratic convergence at a non-degenerate point)
                p = p - np.linalg.solve(pair.hess_F(p), pair.grad_F(p))
            p = se2.wrap(p)
            ev = np.linalg.eigvalsh(pair.hess_F(p))
            kind = "maximum" if np.all(ev < 0) else "minimum" if np.all(ev > 0) else "saddle"
        else:  # degenerate Hessian: classify by F on a small circle around p
            ring = p + _RING_RADIUS * np.stack([np.cos(np.arange(16) * np.pi / 8),
                                                np.sin(np.arange(16) * np.pi / 8)], -1)
            dF = pair.F(ring) - pair.F(p)
            kind = "minimum" if np.all(dF > 0) else "maximum" if np.all(dF < 0) else "saddle"
        out.append(CriticalPoint(p, float(pair.F(p)), kind, bool(pair.in_window(p))))
    return sorted(out, key=lambda c: (c.F, tuple(c.alpha)))


def coincident_feet(pair) -> list:
    """Shapes with ``p_i = p_j`` exactly: the intersections of the two feet's circles."""
    (li, lj) = pair.legs
    ci, cj = np.array(li.hip[:2]), np.array(lj.hip[:2])
    Ri, Rj = li.length, lj.length
    dvec = cj - ci
    d = float(np.hypot(*dvec))
    if d == 0 or d > Ri + Rj + _TOUCH_SLACK or d < abs(Ri - Rj) - _TOUCH_SLACK:
        return []
    a = (Ri**2 - Rj**2 + d**2) / (2 * d)
    h = math.sqrt(max(Ri**2 - a**2, 0.0))
    base = ci + a * dvec / d
    perp = np.array([-dvec[1], dvec[0]]) / d
    out = []
    for sgn in ((1.0,) if h == 0 else (1.0, -1.0)):
        q = base + sgn * h * perp
        ai = math.atan2(q[1] - ci[1], q[0] - ci[0]) - li.hip[2]
        aj = math.atan2(q[1] - cj[1], q[0] - cj[0]) - lj.hip[2]
        out.append(se2.wrap(np.array([ai, aj])))
    return out
