"""One stance pair ``S_ij``: two feet pinned, the other legs in the air.

:class:`StancePair` is the closed-form :class:`~geogait.mechanics.pair.PairGeometry` plus
what is solved and cached once per pair: its level curves, contour lines of ``F`` and
reference shapes.

>>> import geogait as gg
>>> s13 = gg.rigid_quadruped().stance(1, 3)
>>> s13.level_set([0.0, 0.0]) is s13.level_set([0.0, 0.0])
True
"""

from __future__ import annotations

import numpy as np

from geogait._arrays import as_last
from geogait.errors import ShapeInputError
from geogait.mechanics.contours import check_contour_counts, level_contours, reference_point
from geogait.mechanics.flows import flow
from geogait.mechanics.levelcurve import LevelCurve
from geogait.mechanics.pair import PairGeometry

__all__ = ["StancePair"]

#: Decimals of a shape in the cache keys of the level curves and reference shapes.
_KEY_DECIMALS = 15


def _key(a) -> tuple:
    with np.errstate(over="ignore", invalid="ignore"):  # rounding 1e308 overflows
        r = np.round(a, _KEY_DECIMALS)
    return tuple(float(v) for v in np.where(np.isfinite(r), r, a))


class StancePair(PairGeometry):
    """The stance pair ``S_ij`` of a :class:`~geogait.mechanics.systems.System`.

    Parameters as :class:`~geogait.mechanics.pair.PairGeometry`.

    >>> import geogait as gg
    >>> gg.four_bar().stance(1, 2)
    StancePair('four-bar', 1, 2)
    """

    def __init__(self, system, i: int, j: int):
        super().__init__(system, i, j)
        self._curves, self._contours = {}, {}

    def flow(self, alpha0, t, **kw):
        """``Phi^t(alpha0)``: flow along ``DeltaAlpha_F`` for (signed) arc length ``t``; see :func:`geogait.mechanics.flows.flow`."""
        return flow(self, alpha0, t, **kw)

    def level_set(self, alpha0):
        """The level curve of ``F`` through ``alpha0``, cached; see :class:`geogait.mechanics.levelcurve.LevelCurve`."""
        a0 = as_last(alpha0, 2, "alpha0")
        if a0.shape != (2,):
            raise ShapeInputError(f"a level set needs one start shape, shaped (2,); got {a0.shape}")
        key = _key(a0)
        if key not in self._curves:
            self._curves[key] = LevelCurve(self, alpha0)
        return self._curves[key]

    def level_contours(self, n_levels: int = 10, n_points: int = 400, grid: int = 41):
        """Contour lines of ``F`` in the swing window, cached per arguments; see
        :func:`geogait.mechanics.contours.level_contours`."""
        key = check_contour_counts(n_levels, n_points, grid)
        if key not in self._contours:
            self._contours[key] = level_contours(self, *key)
        return self._contours[key]

    def reference_point(self, F_level=None, near=(0.0, 0.0)):
        """Shape on the theta-panel's zero contour at level ``F_level``; see :func:`geogait.mechanics.contours.reference_point`."""
        return reference_point(self, F_level=F_level, near=near)
