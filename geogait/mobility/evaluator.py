"""The exact per-cycle displacements of one gait of one body, over arrays of inputs.

>>> feasible_box((-1.0, 1.0), 0.8, 0.8, 0.4, u2=0.0)     # u1 in [-1, 1] fits a wide window
(-1.0, 1.0)
"""

from __future__ import annotations

import numpy as np

from geogait._arrays import finite
from geogait.errors import InputRangeError
from geogait.gaits import GAIT_PAIRS, REFERENCE_NEAR, SIGMA, T0, check_gait, stance_arc
from geogait.mechanics import se2, walk

__all__ = ["GaitEvaluator", "feasible_box", "METHODS", "EDGE"]

#: Level-curve builders: the fast walk, or the library's LevelCurve / reference_point.
METHODS = ("fast", "library")
#: Tolerance on the window edges, as :meth:`~geogait.mechanics.levelcurve.LevelCurve.check_arc`.
EDGE = 1e-12


def feasible_box(window, t0, tpi, sigma, u1=None, u2=None):
    """Feasible interval of one subgait's free input, the other held fixed (or None if empty).

    With ``u2`` fixed the free input is ``u1``; with ``u1`` fixed it is ``u2``.  The stance
    ends ``s0 = u1 t0 + sigma u2`` and ``spi = -u1 tpi + sigma u2`` must lie in ``window``.
    """
    lo, hi = window
    if u1 is None:
        b = sigma * u2
        cand = [((lo - b) / t0, (hi - b) / t0), ((b - hi) / tpi, (b - lo) / tpi)]
    else:
        cand = [((lo - u1 * t0) / sigma, (hi - u1 * t0) / sigma),
                ((lo + u1 * tpi) / sigma, (hi + u1 * tpi) / sigma)]
    a = max([-1.0] + [c[0] for c in cand])
    b = min([1.0] + [c[1] for c in cand])
    return (a, b) if a <= b else None


class GaitEvaluator:
    """Exact per-cycle displacements of one gait of one system, over arrays of inputs.

    Builds the two reference shapes and level curves once (the library's reference finder
    :data:`~geogait.gaits.pairs.REFERENCE_NEAR`, or the same search done by
    ``geogait.mechanics.walk``), then evaluates the stance ends of paper eq. 13-14 on the level
    curves and the closed-form holonomy, vectorised, and composes the two subgaits on SE(2).

    Parameters as :func:`~geogait.mobility.metrics.metrics` (``system`` a System).

    Attributes
    ----------
    alpha_star : tuple of two arrays, shape (2,)
    windows : tuple of two (lo, hi)
        Arc lengths from ``alpha_star`` within which each stance path must stay, clipped to
        ``+-reach``.
    reach : float
        The longest arc from ``alpha_star`` that any metric evaluates,
        ``max(max(t0, tpi) + sigma, 2 t0)``.
    fallbacks : int
        How many level curves the fast method handed to the library.

    Examples
    --------
    >>> from geogait.mobility.body import Body
    >>> ev = GaitEvaluator(Body().system(), "trot")
    >>> z, ok = ev.net([1.0, -1.0], [1.0, 1.0], 0.0, 0.0)
    >>> (z.round(6) + 0.0).tolist(), ok.tolist()   # forward and right-displacing trots
    ([[0.0, 1.734284, 0.0], [0.488595, 0.0, 0.0]], [True, True])
    """

    def __init__(self, system, gait="trot", t0=T0[0], tpi=T0[1], sigma=SIGMA, alpha_star=None,
                 method="fast"):
        check_gait(gait)
        if method not in METHODS:
            raise InputRangeError(f"method must be one of {METHODS}; got {method!r}")
        self.t0, self.tpi, self.sigma = (float(finite(v, n)) for v, n in
                                         ((t0, "t0"), (tpi, "tpi"), (sigma, "sigma")))
        if not (self.t0 > 0 and self.tpi > 0 and self.sigma > 0):
            raise InputRangeError(
                f"t0, tpi and sigma must be positive; got {self.t0:g}, {self.tpi:g}, "
                f"{self.sigma:g}"
            )
        self.system, self.gait, self.method, self.fallbacks = system, gait, method, 0
        # Longest arc from alpha* any metric evaluates: the inputs' reach and twice t0
        # (the flow-time search); windows are clipped to it.
        self.reach = max(max(self.t0, self.tpi) + self.sigma, 2.0 * self.t0)
        self.stances = tuple(system.stance(*p) for p in GAIT_PAIRS[gait])
        refs, curves = [], []
        for k, st in enumerate(self.stances):
            _, near, level_of = REFERENCE_NEAR[gait][k]
            # the bound's finder starts off the zero set, on the level through ``level_of``;
            # the shape it finds there is ``level_of`` itself (gaits.default_reference)
            near = near if level_of is None else level_of
            fixed = alpha_star[k] if alpha_star is not None else None
            a, c = self._curve(st, near, fixed)
            refs.append(np.asarray(a, dtype=float))
            curves.append(c)
        self.alpha_star, self.curves = tuple(refs), tuple(curves)
        self.windows = tuple((max(float(c.window[0]), -self.reach),
                              min(float(c.window[1]), self.reach)) for c in curves)

    def _curve(self, st, near, fixed):
        if self.method == "fast":
            try:
                if fixed is not None:
                    a = np.asarray(finite(fixed, "alpha_star"), dtype=float)
                    return a, walk.FastLevelCurve(st, a, self.reach)
                return walk.reference_and_curve(st, near, reach=self.reach)
            except walk.NeedsLibrary:
                self.fallbacks += 1
        a = (np.asarray(finite(fixed, "alpha_star"), dtype=float) if fixed is not None
             else st.reference_point(near=near))
        return a, st.level_set(a)

    def subgait(self, k: int, u1, u2, t0=None, tpi=None):
        """Displacements of subgait ``k`` (0 or 1) over inputs ``u1, u2`` (broadcast).

        Returns
        -------
        z : array, shape (..., 3)
            NaN where the stance path leaves the window.
        ok : array of bool, shape (...)
        """
        t0 = self.t0 if t0 is None else t0
        tpi = self.tpi if tpi is None else tpi
        u1, u2 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(u2, float))
        s0, spi = np.broadcast_arrays(*stance_arc(u1, u2, t0, tpi, self.sigma))
        lo, hi = self.windows[k]
        ok = (np.minimum(s0, spi) >= lo - EDGE) & (np.maximum(s0, spi) <= hi + EDGE)
        c = self.curves[k]
        if isinstance(c, walk.FastLevelCurve):
            z = c.displacement(s0, spi)
        else:
            ends = c(np.stack([s0, spi]))
            z = self.stances[k].stance_displacement(ends[0], ends[1], check=False)
        return np.where(ok[..., None], z, np.nan), ok

    def net(self, u1a, u1b, u2a, u2b, tpi=(None, None)):
        """Net displacement per cycle ``z_a * z_b`` over broadcast inputs ``u1a, u1b, u2a, u2b``.

        ``tpi``: per-subgait ``tpi`` (None: the evaluator's).  Returns ``z (..., 3)``, NaN
        where either stance path leaves its window, and ``ok (...)``, as
        :meth:`GaitEvaluator.subgait`.
        """
        u1a, u1b, u2a, u2b = np.broadcast_arrays(*(np.asarray(v, float)
                                                   for v in (u1a, u1b, u2a, u2b)))
        za, oka = self._distinct(0, u1a, u2a, tpi[0])
        zb, okb = self._distinct(1, u1b, u2b, tpi[1])
        ok = oka & okb
        z = se2.compose(np.where(ok[..., None], za, 0.0), np.where(ok[..., None], zb, 0.0))
        return np.where(ok[..., None], z, np.nan), ok

    def _distinct(self, k, u1, u2, tpi):
        """:meth:`subgait` over the distinct input pairs only, then spread back.

        On a grid over a square each subgait sees one input per row or column, so this
        evaluates ``n`` stance paths instead of ``n^2``.
        """
        if u1.size <= 1:
            return self.subgait(k, u1, u2, tpi=tpi)
        key = u1.ravel() + 1j * u2.ravel()  # one complex key per pair: a fast 1-D unique
        uniq, inv = np.unique(key, return_inverse=True)
        if uniq.size > 0.7 * key.size:
            return self.subgait(k, u1, u2, tpi=tpi)
        z, ok = self.subgait(k, uniq.real, uniq.imag, tpi=tpi)
        inv = inv.ravel()
        return z[inv].reshape(u1.shape + (3,)), ok[inv].reshape(u1.shape)

    def scaling_box(self, u2=(0.0, 0.0)):
        """Feasible ``(u1_a, u1_b)`` at fixed slides: ``((lo_a, hi_a), (lo_b, hi_b))`` or None."""
        b = [feasible_box(w, self.t0, self.tpi, self.sigma, u2=v) for w, v in zip(self.windows, u2)]
        return None if None in b else tuple(b)

    def sliding_box(self, u1=(1.0, 1.0)):
        """Feasible ``(u2_a, u2_b)`` at fixed scalings: ``((lo_a, hi_a), (lo_b, hi_b))`` or None."""
        b = [feasible_box(w, self.t0, self.tpi, self.sigma, u1=v) for w, v in zip(self.windows, u1)]
        return None if None in b else tuple(b)
