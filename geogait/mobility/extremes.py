"""The grid-and-zoom search of the mobility metrics' optima (:func:`grid_zoom_maximise`).

>>> P, h, shape = square(((0.0, 1.0), (-1.0, 1.0)), 3)
>>> P[-1].tolist(), h.tolist(), shape
([1.0, 1.0], [0.5, 1.0], (3, 3))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Objective", "grid_zoom_maximise", "local_maxima", "square"]

#: Zoom refinement: (points per axis, levels, shrink per level).  A level's grid spans
#: ``x +- width``, i.e. 8 of its steps each side, and the next level's width is one step.
_ZOOM = (17, 5, 8.0)
#: At most this many of the largest sampled local maxima of each objective are refined, those
#: within ``_NEAR_TIE`` of the best sampled value (as a fraction of the samples' range).
_CANDIDATES, _NEAR_TIE = 3, 0.01
#: Refined optima whose values differ by at most ``_TIE * max(1, |value|)`` are a tie (for
#: example the two mirror images of a left-right symmetric body's backward trot): the
#: lexicographically smallest input wins, so both level-curve methods pick the same one.
_TIE = 1e-9


@dataclass
class Objective:
    """One maximisation: ``value(z)`` over parameters ``p (m, d)`` mapped to inputs ``embed(p)``.

    ``lo, hi``: the parameter box; ``x, best``: the best point so far; ``width``: the
    current zoom half-width per parameter.
    """

    value: object
    embed: object
    lo: np.ndarray
    hi: np.ndarray
    x: np.ndarray = None
    best: float = -math.inf
    width: np.ndarray = None

    def result(self) -> tuple:
        """``(value, point)`` when finished (NaN when it had no feasible input)."""
        if self.x is None:
            return math.nan, (math.nan,) * 2
        return self.best, tuple(float(v) for v in self.x)


def local_maxima(v, shape, k):
    """Indices of up to ``k`` largest local maxima of samples ``v`` (ties: lowest index first).

    ``shape`` is ``(n, n)`` for a grid (8 neighbours, none beyond the edges) or ``(n,)`` for
    samples round a circle (2 neighbours, periodic).
    """
    w = np.where(np.isfinite(v), v, -np.inf).reshape(shape)
    peak = np.isfinite(w)
    if len(shape) == 1:
        peak &= (w >= np.roll(w, 1)) & (w >= np.roll(w, -1))
    else:
        pad = np.pad(w, 1, constant_values=-np.inf)
        n0, n1 = shape
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                if i or j:
                    peak &= w >= pad[1 + i:1 + i + n0, 1 + j:1 + j + n1]
    idx = np.flatnonzero(peak.ravel())
    if idx.size == 0:
        finite = np.flatnonzero(np.isfinite(v))
        return finite[np.argsort(-v[finite], kind="stable")][:1]
    return idx[np.argsort(-w.ravel()[idx], kind="stable")][:k]


def grid_zoom_maximise(evaluate, objectives, samples) -> None:
    """Maximise each objective over its box: the best sampled local maxima, then zoom levels.

    What it searches: for each :class:`Objective`, the parameters ``p`` in its box
    ``[lo, hi]`` that maximise ``value(evaluate(embed(p)))``, where ``evaluate`` maps inputs
    ``U (m, 4) = (u1_a, u1_b, u2_a, u2_b)`` to displacements ``z (m, 3)``
    (:meth:`~geogait.mobility.evaluator.GaitEvaluator.net`).  The answer is written into
    ``ob.x, ob.best`` (:meth:`Objective.result`).

    ``samples[i]`` is the objective's ``(P, h, shape)``: starting parameters ``(m_i, d)``,
    their spacing ``(d,)`` and the sampling's shape (see :func:`local_maxima`);
    ``(None, None, None)``: nothing feasible.  Objectives that share one ``P`` and one
    ``embed`` share its evaluation.  Up to ``_CANDIDATES`` largest sampled local maxima
    within 1 % of the samples' range of the best are refined (so that two separate maxima
    of nearly equal sampled value cannot hide the better one), each by zoom levels: the grid
    of ``n`` points per axis spanning ``x +- width`` (clipped to the box, repeated points
    dropped), keeping its best point if better, then ``width / shrink`` (``_ZOOM``).
    Each stage is one vectorised call of ``evaluate``.  Within a stage ties go to the first
    point; between the refined candidates, values within ``_TIE`` are a tie won by the
    lexicographically smallest input, so the fast and the library level curves (whose
    values differ by about 1e-11) choose the same one of two mirror-image optima.
    """
    def run(blocks):
        U = np.concatenate([embed(P) for embed, P in blocks])
        Z = evaluate(U)
        return np.split(Z, np.cumsum([len(P) for _, P in blocks])[:-1])

    unique = {}
    for ob, (P, h, shape) in zip(objectives, samples):
        if P is not None:
            unique.setdefault((id(ob.embed), id(P)), (ob.embed, P))
    keys = list(unique)
    Zs = dict(zip(keys, run([unique[k] for k in keys]))) if keys else {}
    cands = []  # [objective, x, best, width]
    for ob, (P, h, shape) in zip(objectives, samples):
        if P is None:
            continue
        v = ob.value(Zs[(id(ob.embed), id(P))])
        if np.any(np.isfinite(v)):
            top = local_maxima(v, shape, _CANDIDATES)
            spread = np.nanmax(v) - np.nanmin(v)
            for k in top[v[top] >= v[top[0]] - _NEAR_TIE * spread]:
                cands.append([ob, P[k].astype(float), float(v[k]), np.asarray(h, float)])
    n, levels, shrink = _ZOOM
    base = np.linspace(-1.0, 1.0, n)
    for _ in range(levels):
        if not cands:
            break
        blocks = []
        for ob, x, _, width in cands:
            ax = np.clip(x[:, None] + width[:, None] * base, ob.lo[:, None], ob.hi[:, None])
            axes = [a[np.r_[True, a[1:] > a[:-1]]] for a in ax]   # drop clipped repeats
            blocks.append((ob.embed, np.stack(np.meshgrid(*axes, indexing="ij"), -1)
                           .reshape(-1, x.size)))
        for c, (_, P), Z in zip(cands, blocks, run(blocks)):
            v = c[0].value(Z)
            if np.any(np.isfinite(v)):
                k = int(np.nanargmax(v))
                if v[k] > c[2]:
                    c[1], c[2] = P[k], float(v[k])
            c[3] = c[3] / shrink
    for ob, x, best, _ in cands:
        tie = _TIE * max(1.0, abs(best))
        if best > ob.best + tie or (best >= ob.best - tie and tuple(x) < tuple(ob.x)):
            ob.x, ob.best = x, best


def square(box, n):
    """``n x n`` grid over ``box``, its spacing and shape, or Nones for an empty box."""
    if box is None:
        return None, None, None
    ax = [np.linspace(lo, hi, n) for lo, hi in box]
    P = np.stack(np.meshgrid(*ax, indexing="ij"), -1).reshape(-1, 2)
    return P, np.array([hi - lo for lo, hi in box]) / (n - 1), (n, n)
