r"""Flows along the unit field ``DeltaAlpha_F``, level curves of ``F``, and exact stance motion.

The flow :math:`\Phi^t` solves :math:`\dot\alpha = \Delta\alpha_F(\alpha)`; the field
has unit speed, so the flow time ``t`` is arc length in shape space (conventions C4).
Three tools:

* :func:`flow` -- one tight-tolerance ODE solve (DOP853, ``rtol = atol = 1e-12``) followed
  by a Newton projection back onto the level set; accurate to about ``1e-11``.
* :class:`LevelCurve` -- the closed level curve through a shape, solved once and then
  evaluated at any arc lengths at once (vectorised), with its period.
* :func:`integrate_stance` -- the body motion of a stance by integrating
  ``xi = -A alpha_dot`` on SE(2) together with the shape.  It is the independent
  cross-check of the closed form :meth:`geogait.mechanics.stance.StancePair.stance_displacement`.
* :func:`level_contours` -- contour lines of ``F`` in the swing window, each traced as a
  :class:`LevelCurve` (what the book, the recordings and the animations draw).

>>> import geogait as gg
>>> s = gg.rigid_quadruped().stance(1, 3)
>>> a1 = s.flow([0.0, 0.0], 0.8)
>>> float(abs(s.F(a1) - s.F([0.0, 0.0]))) < 1e-12
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from geogait.mechanics import se2
from geogait._arrays import as_count, as_last, as_scalar, finite
from geogait.errors import (
    GeogaitError,
    InputRangeError,
    LevelSetError,
    ShapeInputError,
    SingularShapeError,
    SwingLimitError,
)
from geogait.tolerances import NEAR_SINGULAR, ODE_ATOL, ODE_RTOL, ON_LEVEL_TOL, WINDOW_SLACK

__all__ = [
    "flow",
    "LevelCurve",
    "LevelContours",
    "level_contours",
    "integrate_stance",
    "reference_point",
    "project_to_level",
]

_MAX_STEP = 0.02  # step cap on separatrices, so that the solver cannot jump a saddle
#: A level curve is solved in pieces of this arc length, up to ``_MAX_ARC`` in all.
_PIECE, _MAX_ARC = 20.0, 400.0
#: The closure event counts only past this arc length (not at the start) and within this
#: distance of ``alpha0`` (not where the curve crosses the start's normal line elsewhere).
_CLOSURE_MIN_ARC, _CLOSURE_RADIUS = 1e-6, 1e-3
#: ``xtol`` of the root finder for the swing-window edges (arc length).
_EDGE_XTOL = 1e-14
#: ``xtol`` of the root finder for the theta-panel zero of the reference shape (arc length).
_ROOT_XTOL = 1e-15
#: A start shape whose theta-panel is below this already is the reference shape.
_THETA_ZERO = 1e-14
#: Bounds on the counts a caller may ask for (points along a curve, contour levels, grid
#: samples per axis, ODE output samples): far above what a figure needs, far below what
#: would exhaust the memory.
MAX_POINTS, MAX_LEVELS, MAX_GRID = 100_000, 100, 1001
#: Longest flow :func:`flow` and :func:`integrate_stance` integrate (arc length): the same
#: bound as a level curve's (every level curve here closes within 30); for longer times on
#: a closed curve use :meth:`geogait.mechanics.stance.StancePair.level_set`, which is periodic.
MAX_FLOW = _MAX_ARC


def _check_flow_time(t) -> None:
    if np.any(np.abs(t) > MAX_FLOW):
        raise InputRangeError(
            f"a flow time of {float(np.max(np.abs(t))):.6g} is beyond the limit of {MAX_FLOW:g} "
            "(arc length); for a closed level curve evaluate level_set(alpha0) at the time "
            "modulo its period"
        )


def _check_stance(stance) -> None:
    from geogait.mechanics.stance import StancePair

    if not isinstance(stance, StancePair):
        raise ShapeInputError(
            f"stance must be a StancePair (e.g. system.stance(1, 3)); got {type(stance).__name__}"
        )


def check_contour_counts(n_levels, n_points, grid) -> tuple:
    """Checked ``(n_levels, n_points, grid)`` of :func:`level_contours`, as ints."""
    return (as_count(n_levels, "n_levels", lo=1, hi=MAX_LEVELS),
            as_count(n_points, "n_points", lo=2, hi=MAX_POINTS),
            as_count(grid, "grid", lo=2, hi=MAX_GRID))


def project_to_level(stance, alpha, F0, steps: int = 3) -> np.ndarray:
    """Newton-project shapes ``alpha (..., 2)`` along ``grad F`` onto the level ``F = F0``."""
    a = np.array(as_last(alpha, 2, "alpha"))
    F0 = finite(F0, "F0")
    for _ in range(steps):
        g = stance.grad_F(a)
        r = stance.F(a) - F0
        a = a - (r / np.einsum("...k,...k->...", g, g))[..., None] * g
    return a


def _sing_event(stance):
    def ev(_t, y):
        return float(np.linalg.norm(stance.grad_F(y[:2]))) - NEAR_SINGULAR

    ev.terminal = True
    return ev


def _saddle_events(stance, F0: float, sign: float = 1.0):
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


def _raise_singular(stance, alpha0, y):
    raise SingularShapeError(
        f"the flow of {stance.name} from {np.array2string(np.asarray(alpha0), precision=6)} runs "
        f"into the singular shape near {np.array2string(y[:2], precision=6)} (a critical point of F, "
        "where every limb motion slips). Shorten the flow time or start on another level set."
    )


def flow(stance, alpha0, t, project: bool = True) -> np.ndarray:
    r"""Flow ``alpha0`` along ``DeltaAlpha_F`` for signed arc length ``t``: :math:`\Phi^t(\alpha_0)`.

    Paper eq. 5 with unit pacing (flow time is arc length).

    Parameters
    ----------
    stance : StancePair
    alpha0 : array, shape (2,)
        Start shape (not singular).
    t : float or array, shape (n,)
        Signed flow times; negative flows against the field.

    Returns
    -------
    alpha : array, shape (2,) or (n, 2)

    Raises
    ------
    SingularShapeError
        If ``alpha0`` is singular or the flow runs into a singular shape.

    Examples
    --------
    >>> import geogait as gg
    >>> s = gg.rigid_quadruped().stance(1, 3)
    >>> a = s.flow([0.0, 0.0], [0.5, -0.5])
    >>> np.allclose(s.flow(a[0], -0.5), [0.0, 0.0], atol=1e-10)
    True
    """
    _check_stance(stance)
    a0 = as_last(alpha0, 2, "alpha0")
    if a0.size == 0:
        return np.zeros(a0.shape[:-1] + np.shape(finite(t, "t")) + (2,))
    if a0.shape != (2,):
        return np.stack([flow(stance, a, t, project) for a in a0.reshape(-1, 2)]).reshape(
            a0.shape[:-1] + np.shape(t) + (2,)
        )
    stance.flow_field(a0)  # raises at a singular start
    ts = finite(t, "t")
    _check_flow_time(ts)
    scalar = ts.ndim == 0
    ts = np.atleast_1d(ts)
    out = np.empty(ts.shape + (2,))
    F0 = stance.F(a0)
    for sign in (1.0, -1.0):
        sel = (ts * sign) > 0
        if not np.any(sel):
            continue
        T = float(np.max(np.abs(ts[sel])))
        saddle_events, saddles = _saddle_events(stance, F0, sign)
        sol = solve_ivp(
            lambda _s, y: sign * stance.flow_field_scalar(y),
            (0.0, T),
            a0,
            method="DOP853",
            rtol=ODE_RTOL,
            atol=ODE_ATOL,
            dense_output=True,
            events=[_sing_event(stance)] + saddle_events,
            max_step=_MAX_STEP if saddles else np.inf,
        )
        if sol.status == 1:
            hit = next(k for k, te in enumerate(sol.t_events) if te.size)
            _raise_singular(stance, a0, sol.y_events[hit][0])
        out[sel] = sol.sol(np.abs(ts[sel])).T
    out[ts == 0] = a0
    if project:
        out = project_to_level(stance, out, F0)
    return out[0] if scalar else out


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
        _check_stance(stance)
        a0 = as_last(alpha0, 2, "alpha0")
        if a0.shape != (2,):
            raise ShapeInputError(f"LevelCurve needs one start shape, shaped (2,); got {a0.shape}")
        tau0 = stance.flow_field(a0)  # raises at a singular start
        self.stance, self.alpha0, self.F0 = stance, a0.copy(), float(stance.F(a0))
        fwd, s_plus, period = self._solve(+1.0, tau0)
        if period is not None:
            self.closed, self.period, self.ends = True, period, (-np.inf, np.inf)
            self._branches = {+1.0: (fwd, self._bounds_of(fwd))}
            end = self._raw(np.array([period]))[0]
            # over one period the curve advances by `shift` (0 unless it wraps the torus)
            self._shift = np.round((end - a0) / (2 * np.pi)) * 2 * np.pi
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
        saddle_events, saddles = _saddle_events(st, self.F0, sign)
        y, s0, segments = a0.copy(), 0.0, []
        while s0 <= _MAX_ARC:
            sol = solve_ivp(rhs, (s0, s0 + _PIECE), y, method="DOP853", rtol=ODE_RTOL,
                            atol=ODE_ATOL, dense_output=True,
                            events=[closure, _sing_event(st)] + saddle_events,
                            max_step=_MAX_STEP if saddles else np.inf)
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


def integrate_stance(stance, alpha0, t, g0=None, n_eval: int | None = None, check_window: bool = True):
    r"""Integrate a stance: flow the shape for arc length ``t`` and reconstruct the body on SE(2).

    Solves :math:`\dot\alpha = \sigma\,\Delta\alpha_F`, :math:`\xi = -A\dot\alpha`,
    :math:`\dot g = g\,\hat\xi` (:math:`\sigma = \operatorname{sign} t`; paper eqs. 7-8) with
    DOP853 at ``rtol = atol = 1e-12``.  Independent of the closed form of
    :meth:`~geogait.mechanics.stance.StancePair.stance_displacement`; the two agree to 1e-9.

    Parameters
    ----------
    stance : StancePair
    alpha0 : array, shape (2,)
    t : float
        Signed arc length.
    g0 : array, shape (3,), optional
        Body pose at the start (identity by default).
    n_eval : int, optional
        Also return the path sampled at ``n_eval`` evenly spaced arc lengths.

    Returns
    -------
    alpha_end : array, shape (2,)
    g_end : array, shape (3,)
        Body pose at the end; with ``g0`` the identity this is the displacement.
    path : (s, alpha, g), only with ``n_eval``
        Arc lengths ``(n,)``, shapes ``(n, 2)`` and poses ``(n, 3)``.

    Raises
    ------
    SwingLimitError
        If ``check_window`` and the path leaves the swing limits.
    SingularShapeError
        If the path runs into a singular shape.

    Examples
    --------
    >>> import geogait as gg
    >>> s = gg.rigid_quadruped().stance(1, 3)
    >>> a1, z = integrate_stance(s, [0.0, 0.0], -0.8)
    >>> np.allclose(z, s.stance_displacement([0.0, 0.0], a1), atol=1e-10)
    True
    """
    _check_stance(stance)
    a0 = as_last(alpha0, 2, "alpha0")
    t = as_scalar(t, "t")
    _check_flow_time(t)
    g0 = np.zeros(3) if g0 is None else as_last(g0, 3, "g0")
    if a0.shape != (2,) or g0.shape != (3,):
        raise ShapeInputError(
            f"integrate_stance needs one start shape (2,) and one pose (3,); got shapes "
            f"{a0.shape}, {g0.shape}"
        )
    if n_eval is not None:
        n_eval = as_count(n_eval, "n_eval", lo=2, hi=MAX_POINTS)
    if check_window:
        stance.check_window(a0, "start shape")
    sign = 1.0 if t >= 0 else -1.0
    lim = stance.limits()

    def rhs(_s, y):
        ad = sign * stance.flow_field(y[:2], on_singular="nan")
        xi = -stance.connection(y[:2]) @ ad
        c, sn = np.cos(y[4]), np.sin(y[4])
        return np.array([ad[0], ad[1], c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]])

    def leave(_s, y):
        return np.min(np.concatenate([y[:2] - lim[:, 0], lim[:, 1] - y[:2]])) + WINDOW_SLACK

    leave.terminal = True
    events = [_sing_event(stance)] + ([leave] if check_window else [])
    T = abs(t)
    s_eval = np.linspace(0.0, T, n_eval) if n_eval else None
    saddle_events, saddles = _saddle_events(stance, float(stance.F(a0)), sign)
    events = events + saddle_events
    sol = solve_ivp(rhs, (0.0, T), np.r_[a0, g0], method="DOP853", rtol=ODE_RTOL, atol=ODE_ATOL,
                    t_eval=s_eval, events=events, max_step=_MAX_STEP if saddles else np.inf)
    if sol.status == 1:
        for k in [0] + list(range(len(events) - len(saddle_events), len(events))):
            if sol.t_events[k].size:
                _raise_singular(stance, a0, sol.y_events[k][0])
        raise SwingLimitError(
            f"the stance of {stance.name} from {np.array2string(a0, precision=6)} over arc length "
            f"{t:.6g} leaves the swing limits at arc length {sol.t_events[1][0]:.6g}; use a "
            "shorter stance or another start shape."
        )
    yend = sol.y[:, -1]
    a_end, g_end = yend[:2], yend[2:].copy()
    g_end[2] = se2.wrap(g_end[2])
    if n_eval:
        return a_end, g_end, (sign * sol.t, sol.y[:2].T, sol.y[2:].T)
    return a_end, g_end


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

    Examples
    --------
    >>> import geogait as gg
    >>> a = gg.rigid_quadruped().stance(1, 3).reference_point()
    >>> np.allclose(a, 0.0, atol=1e-12)
    True
    """
    _check_stance(stance)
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

    roots = np.array([curve(np.array([r]))[0]
                      for r in panel_zeros(stance, curve.F0, s, th, theta_panel)])
    pool = roots[in_window_zeros(stance, curve.F0, roots)]
    return pool[np.argmin(np.linalg.norm(se2.wrap(pool - near), axis=-1))]


# ---------------------------------------------------------------------- contour lines of F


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
    each level set that crosses the grid is traced with :class:`LevelCurve` (so the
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
    _check_stance(stance)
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
