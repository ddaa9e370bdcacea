r"""Level curves of ``F``: :class:`LevelCurve`, solved once and evaluated at any arc lengths.

The curve protocol the gaits rely on: ``curve(s)`` at signed arc lengths from ``alpha0``,
``F0``, ``alpha0``, ``window``, ``closed``, ``period``, ``check_arc(s_a, s_b, what)``;
the fast walk (``geogait.mechanics.walk.FastLevelCurve``) follows it too.

>>> import geogait as gg
>>> c = gg.rigid_quadruped().stance(1, 3).level_set([0.0, 0.0])
>>> c.closed, bool(np.allclose(c(c.period), [0.0, 0.0], atol=1e-10))
(True, True)
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from geogait.mechanics import se2
from geogait._arrays import as_count, as_last, finite
from geogait.errors import ShapeInputError, SingularShapeError, SwingLimitError
from geogait.mechanics.pair import PairGeometry
from geogait.tolerances import NEAR_SINGULAR, ODE_ATOL, ODE_RTOL, ON_LEVEL_TOL, WINDOW_SLACK

__all__ = ["LevelCurve", "arc_window", "project_to_level", "check_pair", "lift_shift",
           "singular_event", "saddle_events", "SEPARATRIX_STEP", "MAX_POINTS"]

#: Step cap on separatrices, so that the solver cannot jump a saddle.
SEPARATRIX_STEP = 0.02
#: A level curve is solved in pieces of this arc length, up to ``_MAX_ARC`` in all.
_PIECE, _MAX_ARC = 20.0, 400.0
#: The closure event counts only past this arc length (not at the start) and within this
#: distance of ``alpha0`` (not where the curve crosses the start's normal line elsewhere).
_CLOSURE_MIN_ARC, _CLOSURE_RADIUS = 1e-6, 1e-3
#: ``xtol`` of the root finder for the swing-window edges (arc length).
_EDGE_XTOL = 1e-14
#: Most points a caller may ask for along a curve (far above what a figure needs).
MAX_POINTS = 100_000


def check_pair(stance) -> None:
    """Raise :class:`~geogait.errors.ShapeInputError` unless ``stance`` is a stance pair."""
    if not isinstance(stance, PairGeometry):
        raise ShapeInputError(
            f"stance must be a StancePair (e.g. system.stance(1, 3)); got {type(stance).__name__}"
        )


def lift_shift(end, start) -> np.ndarray:
    """The multiple of ``2 pi`` by which a closed curve advances over one period, ``(2,)``
    (0 unless it wraps the torus): ``end`` is the curve at one period from ``start``."""
    return np.round((end - start) / (2 * np.pi)) * 2 * np.pi


def project_to_level(stance, alpha, F0, steps: int = 3) -> np.ndarray:
    """Newton-project shapes ``alpha (..., 2)`` along ``grad F`` onto the level ``F = F0``."""
    a = np.array(as_last(alpha, 2, "alpha"))
    F0 = finite(F0, "F0")
    for _ in range(steps):
        g = stance.grad_F(a)
        r = stance.F(a) - F0
        a = a - (r / np.einsum("...k,...k->...", g, g))[..., None] * g
    return a


def singular_event(stance):
    def ev(_t, y):
        return float(np.linalg.norm(stance.grad_F(y[:2]))) - NEAR_SINGULAR

    ev.terminal = True
    return ev


def saddle_events(stance, F0: float, sign: float = 1.0):
    """Terminal events at the saddles of ``F`` that lie on the level ``F0``.

    A level curve can run into a saddle only when its level equals the saddle's ``F``
    (a separatrix).  There the field flips direction, and an adaptive solver can step
    over the saddle, where the ``|grad F|`` threshold event never fires.  The function
    ``(alpha - S) . sign * DeltaAlpha_F(alpha)`` instead changes sign exactly at the
    saddle ``S``.  Returns ``(events, saddles)``; both empty off separatrices.
    """
    tol = ON_LEVEL_TOL * max(1.0, abs(F0))
    saddles = [c.alpha for c in stance.critical_points_cached()
               if c.kind == "saddle" and abs(c.F - F0) < tol]
    events = []
    for S in saddles:
        def ev(_s, y, S=S):
            u = stance.flow_field_scalar(y[:2])
            return float(se2.wrap(y[:2] - S) @ (sign * u)) if np.all(np.isfinite(u)) else 0.0

        ev.terminal, ev.direction = True, 1.0
        events.append(ev)
    return events, saddles


def arc_window(curve, stance, alpha0, *, period=None, ends=None, samples=2001):
    """Arc-length interval ``(s_lo, s_hi)`` around 0 where ``curve`` stays in the swing window.

    ``curve`` maps arc lengths ``s (n,)`` to shapes ``(n, 2)`` with ``curve(0) = alpha0``.
    With ``period`` (a closed curve) the first exits forwards and backwards from 0 are
    searched over one period, and a curve that never leaves gives ``(-inf, inf)``;  the
    lower edge is searched backwards from 0 (not as the last exit before one period), so
    that a curve that wraps the torus (``curve(s - period) = curve(s) - shift``) gets the
    right edge.  With ``ends = (lo, hi)`` (an open arc, or a closed curve searched within a
    reach) each end is searched from 0 on ``samples`` points and is its own bound when the
    curve stays inside up to it.  Edges are refined with ``brentq`` to ``1e-14``; a start
    outside the window gives ``(0, 0)``.  Shared by :class:`LevelCurve` and the fast walk.
    """
    if not stance.in_window(alpha0):
        return (0.0, 0.0)
    lim = stance.limits()

    def margin(s):
        a = curve(np.atleast_1d(s))
        return np.min(np.concatenate([a - lim[:, 0], lim[:, 1] - a], -1), -1)

    def f(x):
        return float(margin(x)[0])

    if period is not None:
        s = np.linspace(0.0, period, 4001)
        out = np.nonzero(margin(s) < 0)[0]
        if out.size == 0:
            return (-np.inf, np.inf)
        i_hi, i_lo = out[0], np.nonzero(margin(-s) < 0)[0][0]
        s_hi = brentq(f, s[i_hi - 1], s[i_hi], xtol=_EDGE_XTOL)
        s_lo = brentq(f, -s[i_lo], -s[i_lo - 1], xtol=_EDGE_XTOL)
        return (s_lo, s_hi)
    bounds = []
    for end in ends:
        s = np.linspace(0.0, end, samples)
        out = np.nonzero(margin(s) < 0)[0]
        bounds.append(end if out.size == 0
                      else brentq(f, s[out[0] - 1], s[out[0]], xtol=_EDGE_XTOL))
    return tuple(bounds)


class LevelCurve:
    """The level curve of ``F`` through a shape, parametrised by signed arc length.

    Solved once (DOP853, ``rtol = atol = 1e-12``); evaluating it at any number of arc
    lengths is then vectorised, and each point is projected back onto the level set.
    ``curve(0) == alpha0``, and ``curve(s)`` equals ``flow(stance, alpha0, s)`` to about
    ``1e-11``.

    Most level curves are closed, with a period.  A level set through a saddle of ``F``
    (a separatrix) is instead cut into open arcs that end at singular shapes; the curve
    is then the arc through ``alpha0``, defined on ``ends = (s_minus, s_plus)``; the flow
    stops where ``|grad F| = 1e-6``, within about ``1e-6`` of each singular shape.  The pace
    pairs' zero contour of the theta-panel is such an arc (the diagonal, a parallelogram
    linkage).

    Parameters
    ----------
    stance : StancePair
    alpha0 : array, shape (2,)

    Attributes
    ----------
    closed : bool
        Whether the curve closes.
    period : float
        Arc length of the closed curve (``inf`` for an open arc).
    ends : (float, float)
        Arc lengths of the singular ends of an open arc (``(-inf, inf)`` if closed).
    F0 : float
        The level.
    window : (float, float)
        The arc-length interval ``(s_lo, s_hi)`` around 0 on which the curve stays
        inside the swing window and away from singular ends (``(-inf, inf)`` if a closed
        curve never leaves the window; ``(0, 0)`` if ``alpha0`` is outside).

    Examples
    --------
    >>> import geogait as gg
    >>> c = gg.four_bar().stance(1, 2).level_set([0.5, 0.5])
    >>> bool(np.allclose(c(c.period), [0.5, 0.5], atol=1e-10))
    True
    >>> arc = gg.rigid_quadruped().stance(2, 3).level_set([0.0, 0.0])  # pace: the diagonal
    >>> arc.closed, [round(e, 6) for e in arc.ends]
    (False, [-2.221441, 2.221441])
    """

    def __init__(self, stance, alpha0):
        check_pair(stance)
        a0 = as_last(alpha0, 2, "alpha0")
        if a0.shape != (2,):
            raise ShapeInputError(f"LevelCurve needs one start shape, shaped (2,); got {a0.shape}")
        tau0 = stance.flow_field(a0)  # raises at a singular start
        self.stance, self.alpha0, self.F0 = stance, a0.copy(), float(stance.F(a0))
        fwd, s_plus, period = self._solve(+1.0, tau0)
        if period is not None:
            self.closed, self.period, self.ends = True, period, (-np.inf, np.inf)
            self._branches = {+1.0: (fwd, self._bounds_of(fwd))}
            self._shift = lift_shift(self._raw(np.array([period]))[0], a0)
        else:
            bwd, s_minus, _ = self._solve(-1.0, tau0)
            self.closed, self.period, self.ends = False, np.inf, (-s_minus, s_plus)
            self._branches = {+1.0: (fwd, self._bounds_of(fwd)), -1.0: (bwd, self._bounds_of(bwd))}
            self._shift = np.zeros(2)
        self.window = self._window()

    def _solve(self, sign, tau0):
        """Integrate along ``sign * DeltaAlpha_F`` until the curve closes or meets a singular shape.

        Returns the dense segments, the arc length reached at a singular end (or None),
        and the period (or None).
        """
        st, a0 = self.stance, self.alpha0

        def closure(_s, y):
            return sign * (se2.wrap(y[:2] - a0) @ tau0)

        def rhs(_s, y):
            return sign * st.flow_field_scalar(y)

        closure.direction = 1.0
        events_s, saddles = saddle_events(st, self.F0, sign)
        y, s0, segments = a0.copy(), 0.0, []
        while s0 <= _MAX_ARC:
            sol = solve_ivp(rhs, (s0, s0 + _PIECE), y, method="DOP853", rtol=ODE_RTOL,
                            atol=ODE_ATOL, dense_output=True,
                            events=[closure, singular_event(st)] + events_s,
                            max_step=SEPARATRIX_STEP if saddles else np.inf)
            segments.append(sol.sol)
            for te, ye in zip(sol.t_events[0], sol.y_events[0]):
                if (te > _CLOSURE_MIN_ARC
                        and np.linalg.norm(se2.wrap(ye[:2] - a0)) < _CLOSURE_RADIUS):
                    return segments, None, float(te)
            if sol.status == 1:
                return segments, float(sol.t[-1]), None
            y, s0 = sol.y[:, -1], sol.t[-1]
        raise SingularShapeError(
            f"the level curve of {st.name} through {a0} neither closed nor met a singular "
            f"shape within arc length {_MAX_ARC:g}; choose another shape."
        )

    @staticmethod
    def _bounds_of(segments):
        return np.array([seg.t_min for seg in segments[1:]])

    def _raw(self, s):
        out = np.empty(s.shape + (2,))
        for sign, (segments, bounds) in self._branches.items():
            m = (s >= 0) if sign > 0 else (s < 0)
            if not np.any(m):
                continue
            u = s[m] * sign
            k = np.searchsorted(bounds, u, side="right")
            part = np.empty(u.shape + (2,))
            for idx in np.unique(k):
                mm = k == idx
                part[mm] = segments[idx](u[mm]).T
            out[m] = part
        return out

    def __call__(self, s) -> np.ndarray:
        """Points at signed arc lengths ``s (...)`` from ``alpha0``: shape ``(..., 2)``."""
        s = finite(s, "s")
        if self.closed:
            n = np.floor(s / self.period)
            r = np.clip(s - n * self.period, 0.0, self.period)  # rounding at huge |s|
            pts = self._raw(r) + n[..., None] * self._shift
        else:
            lo, hi = self.ends
            if np.any((s < lo) | (s > hi)):
                bad = s[(s < lo) | (s > hi)].flat[0]
                raise SingularShapeError(
                    f"arc length {bad:.6g} runs past a singular end of the level arc of "
                    f"{self.stance.name} through {np.array2string(self.alpha0, precision=6)}, "
                    f"which is defined on [{lo:.6g}, {hi:.6g}]; shorten the path."
                )
            pts = self._raw(np.asarray(s, float))
        return project_to_level(self.stance, pts, self.F0)

    def points(self, n: int = 400) -> np.ndarray:
        """``n + 1`` points around one period (closed polyline) or along the open arc, ``(n + 1, 2)``."""
        n = as_count(n, "n", lo=1, hi=MAX_POINTS)
        if self.closed:
            return self(np.linspace(0.0, self.period, n + 1))
        return self(np.linspace(self.ends[0], self.ends[1], n + 1))

    def _window(self):
        if self.closed:
            return arc_window(self, self.stance, self.alpha0, period=self.period)
        return arc_window(self, self.stance, self.alpha0, ends=self.ends)

    def check_arc(self, s_a, s_b, what: str = "stance") -> None:
        """Raise :class:`~geogait.errors.SwingLimitError` unless the arc ``[s_a, s_b]`` stays in the window."""
        lo, hi = self.window
        s_a, s_b = finite(s_a, "s_a"), finite(s_b, "s_b")
        try:
            s_a, s_b = np.broadcast_arrays(s_a, s_b)
        except ValueError:
            raise ShapeInputError(
                f"the arc ends s_a and s_b must broadcast to one shape; got shapes "
                f"{s_a.shape} and {s_b.shape}"
            ) from None
        bad = ((np.minimum(s_a, s_b) < lo - WINDOW_SLACK)
               | (np.maximum(s_a, s_b) > hi + WINDOW_SLACK))
        if np.any(bad):
            i = np.argwhere(np.atleast_1d(bad))[0]
            sa, sb = np.atleast_1d(s_a)[tuple(i)], np.atleast_1d(s_b)[tuple(i)]
            raise SwingLimitError(
                f"the {what} path of {self.stance.name} over arc lengths [{min(sa, sb):.6g}, "
                f"{max(sa, sb):.6g}] from {np.array2string(self.alpha0, precision=6)} leaves the "
                f"swing limits (or reaches a singular shape); on this level set the path must "
                f"stay within [{lo:.6g}, {hi:.6g}]. Reduce the path lengths, the scaling or the "
                "sliding input."
            )
