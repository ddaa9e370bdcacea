"""A sprawled quadruped described by a few ratios: the bodies of chapter 09 and the sweep.

>>> Body(aspect=2.0).hips()[0]
(2.0, 1.0, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from geogait.errors import InputRangeError
from geogait.mechanics.systems import System, sprawled_quadruped

__all__ = ["Body", "RANGES"]

#: Range of each :class:`Body` parameter: ``name -> (lo, hi, text)``; ``aspect`` and
#: ``hind_ratio`` are closed intervals, the others open.
RANGES = {
    "aspect": (0.05, 20.0, "[0.05, 20]"),
    "hind_ratio": (0.05, 20.0, "[0.05, 20]"),
    "hip_angle": (-math.pi / 2, math.pi / 2, "(-pi/2, pi/2)"),
    "half_length": (0.0, math.inf, "(0, inf)"),
    "front_length": (0.0, math.inf, "(0, inf)"),
    "swing": (0.0, math.pi, "(0, pi)"),
}


@dataclass(frozen=True)
class Body:
    r"""A left-right symmetric sprawled quadruped described by a few ratios.

    Hips sit at ``(+-h_x, +-h_y)`` with ``h_y = half_length`` and ``h_x = aspect * h_y``
    (aspect: hip spacing across the body over hip spacing along it).  Front legs are
    ``front_length`` long, hind legs ``hind_ratio * front_length``.  Each hip frame is turned
    by ``hip_angle`` towards its own end of the body: the front-right hip frame is at angle
    ``+hip_angle``, front-left ``pi - hip_angle``, rear-left ``pi + hip_angle``, rear-right
    ``-hip_angle``, so ``alpha = 0`` points the front legs forward-outward (for
    ``hip_angle > 0``) and the hind legs backward-outward.  Swing limits are ``+-swing``.
    The defaults are the fiducial rigid quadruped (Sec. III-A, conventions C2).

    Each parameter must lie in its range of :data:`RANGES`, else
    :class:`~geogait.errors.InputRangeError` (the message names it).

    Examples
    --------
    >>> b = Body(hind_ratio=1.5)
    >>> b.system().leg(3).length, b.system().leg(3).hip
    (1.5, (-1.0, -1.0, 3.141592653589793))
    """

    aspect: float = 1.0
    hind_ratio: float = 1.0
    hip_angle: float = 0.0
    half_length: float = 1.0
    front_length: float = 1.0
    swing: float = math.pi / 2

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            try:
                x = float(v)
            except (TypeError, ValueError):
                raise InputRangeError(f"Body.{f.name} must be a number; got {v!r}") from None
            lo, hi, text = RANGES[f.name]
            closed = f.name in ("aspect", "hind_ratio")
            inside = (lo <= x <= hi) if closed else (lo < x < hi)
            if not (math.isfinite(x) and inside):
                raise InputRangeError(
                    f"Body.{f.name} = {v!r} is outside its range {text}; choose a value inside it."
                )
            object.__setattr__(self, f.name, x)

    def hips(self) -> tuple:
        """The hip frames ``(h_x, h_y, phi)``: front-right, front-left, rear-left, rear-right."""
        hy = self.half_length
        hx, p = self.aspect * hy, self.hip_angle
        return ((hx, hy, p), (-hx, hy, math.pi - p), (-hx, -hy, math.pi + p), (hx, -hy, -p))

    def lengths(self) -> tuple:
        """Leg lengths ``(L_1, L_2, L_3, L_4)``."""
        f, h = self.front_length, self.front_length * self.hind_ratio
        return (f, f, h, h)

    def system(self) -> System:
        """This body as a :func:`~geogait.mechanics.systems.sprawled_quadruped` (a new system each call)."""
        name = (f"body(aspect={self.aspect:g}, hind_ratio={self.hind_ratio:g}, "
                f"hip_angle={self.hip_angle:g})")
        return sprawled_quadruped(self.hips(), self.lengths(), (-self.swing, self.swing), name)
