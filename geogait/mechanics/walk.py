r"""A fast exact level curve of ``F`` and reference-shape finder for sweeps (private).

:class:`FastLevelCurve` walks a level curve with a fixed-step DOP853 in the kernel's walk
arithmetic; :func:`reference_and_curve` finds the reference shape on it.  Both agree with
the library's objects to about ``1e-11``; an unusual case raises :class:`NeedsLibrary` and
the caller falls back to the library (the book's API page, "mechanics", tells more).

>>> import geogait as gg
>>> st = gg.rigid_quadruped().stance(1, 3)
>>> a_star, c = reference_and_curve(st, (0.0, 0.0))
>>> s = np.array([-0.8, 0.8])
>>> bool(np.allclose(c(s), st.level_set([0.0, 0.0])(s), atol=1e-11))
True
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import DOP853
from scipy.optimize import brentq

from geogait.mechanics import se2
from geogait.mechanics.contours import select_zero
from geogait.mechanics.kernel import NeedsLibrary, feet_displacement
from geogait.mechanics.levelcurve import arc_window, lift_shift

#: Walk step in arc length (shortened where the curve bends, see :data:`TURN`).
STEP = 0.05
#: Largest turn of the tangent per step, radians: the step is ``min(STEP, TURN / curvature)``.
TURN = 0.2
_STEP_MIN = 1e-7
_MAX_STEPS = 100_000
#: Largest arc length walked before giving up (as :class:`~geogait.mechanics.levelcurve.LevelCurve`).
MAX_ARC = 400.0
_N = DOP853.n_stages


def _nz(row, n):
    """The nonzero coefficients ``(j, c)`` among the first ``n`` of a tableau row."""
    return [(j, float(row[j])) for j in range(n) if row[j] != 0.0]


#: DOP853: stages, weights, the three extra stages and the dense-output matrix (nonzeros).
_A = [_nz(DOP853.A[i], i) for i in range(_N)]
_B = _nz(DOP853.B, _N)
_AX = [_nz(DOP853.A_EXTRA[r], _N + 1 + r) for r in range(len(DOP853.A_EXTRA))]
_DM = np.asarray(DOP853.D, dtype=float)  # (4, 16)
_TURN = math.cos(0.45)  # consecutive tangents closer than this: too close to a saddle
_GRAD_MIN = 1e-3  # |grad F| / 2 below this on the walk: too close to a singular shape


def _dop853(field, a, b, f0, h, rows):
    """One DOP853 step of ``alpha' = field(alpha)`` from ``(a, b)``, keeping its 16 stages.

    ``f0`` is the field at the start, ``rows`` the tableau's nonzero coefficients times ``h``
    (:func:`_rows`).  Returns the end point, the field there (stage 13) and the stages
    ``(ka, kb)``; :func:`_dense_coefficients` turns them into the dense output.
    """
    ka, kb = [f0[0]], [f0[1]]
    hA, hB, hX = rows

    def stages(tableau):
        for row in tableau:
            ya, yb = a, b
            for j, c in row:
                ya += c * ka[j]
                yb += c * kb[j]
            fa, fb = field(ya, yb)
            ka.append(fa)
            kb.append(fb)

    stages(hA)
    na, nb = a, b
    for i, c in hB:
        na += c * ka[i]
        nb += c * kb[i]
    f1 = field(na, nb)
    ka.append(f1[0])
    kb.append(f1[1])
    stages(hX)
    return na, nb, f1, (ka, kb)


def _rows(h):
    """The DOP853 coefficients times ``h``: stages 2-12, weights, extra stages 14-16."""
    return ([[(j, h * c) for j, c in row] for row in _A[1:]], [(i, h * c) for i, c in _B],
            [[(j, h * c) for j, c in row] for row in _AX])


def _dense_coefficients(y0, y1, h, K):
    """The seven dense-output coefficients of many steps at once, shape ``(n, 7, 2)``.

    As :meth:`scipy.integrate.DOP853._dense_output_impl`: with ``dy = y1 - y0``,
    ``F0 = dy``, ``F1 = h f0 - dy``, ``F2 = 2 dy - h (f1 + f0)``, ``F3..6 = h D K``.
    ``y0, y1 (n, 2)``, ``h (n,)``, ``K (n, 16, 2)`` the stages.
    """
    dy, hh = y1 - y0, h[:, None]
    f0, f1 = K[:, 0], K[:, _N]
    rest = hh[:, None] * np.einsum("rj,njc->nrc", _DM, K)
    return np.concatenate([np.stack([dy, hh * f0 - dy, 2 * dy - hh * (f1 + f0)], 1), rest], 1)


class FastLevelCurve:
    """The level curve of ``F`` through ``start``, by a fixed-step 8th-order walk.

    The interface follows :class:`geogait.mechanics.levelcurve.LevelCurve` where the sweep needs it:
    ``curve(s)`` for signed arc lengths ``s (...)`` from ``alpha0`` (shape ``(..., 2)``),
    ``F0``, ``period``, ``closed``, ``alpha0``, ``window``.

    Without ``reach`` the whole closed curve is walked (``closed`` is True, ``period`` its
    length).  With ``reach`` only the arc ``[-reach, reach]`` around ``start`` is walked,
    unless the curve closes sooner; then ``closed`` is False, ``period`` is inf, points
    beyond the arc are NaN; with ``reach`` the ``window`` is searched within ``+-reach``
    and clipped to it (``(-inf, inf)`` if a closed curve fits the swing window whole).

    Parameters
    ----------
    stance : StancePair
    start : array, shape (2,)
    reach : float, optional

    Raises
    ------
    NeedsLibrary
        Walks that pass close to a singular shape (open level arcs, saddles) or do not close.
    """

    def __init__(self, stance, start, reach=None, _origin: float = 0.0, _walk=None):
        self.stance, self.reach = stance, reach
        self.pair = stance.kernel
        if _walk is None:
            _walk = self._walk(np.asarray(start, dtype=float), reach)
        (self._lo, self._t, self._h, self._y, self._F, self.period, self._shift, self.F0,
         self.closed) = _walk
        self._origin = float(_origin)
        self.alpha0 = self._eval(np.array([0.0]))[0]
        self.window = self._window()

    def _march(self, a0, sign, limit, closing):
        """Steps ``(t_start, h, alpha_start, alpha_end, stages)`` along ``sign * DeltaAlpha_F``.

        Stops after arc length ``limit``, or (``closing``) once the curve is back at ``a0``.
        The step is :data:`STEP`, shortened where the curve bends so that the tangent turns
        by at most :data:`TURN` per step (tight loops round an extremum of ``F``).
        """
        pair, tables = self.pair, {}
        a, b = float(a0[0]), float(a0[1])
        tx0, ty0, *_ = pair.walk_scalar(a, b)
        f = pair.walk_field(a, b)
        steps, s, prev_dot, prev_t, closed = [], 0.0, None, (tx0, ty0), False
        while True:
            tx, ty, wx, wy, n = pair.walk_scalar(a, b)
            if n < _GRAD_MIN or tx * prev_t[0] + ty * prev_t[1] < _TURN:
                raise NeedsLibrary("the walk passes close to a singular shape")
            h = min(STEP, TURN / max(math.hypot(wx, wy), 1e-300))
            if closing and steps:
                dx, dy = se2.wrap_mod(a - a0[0]), se2.wrap_mod(b - a0[1])
                dot = dx * tx0 + dy * ty0
                if prev_dot is not None and prev_dot < 0 <= dot and math.hypot(dx, dy) < 4 * h:
                    closed = True
                    break
                prev_dot = dot
            if s >= limit:
                break
            if s > MAX_ARC or h < _STEP_MIN or len(steps) > _MAX_STEPS:
                raise NeedsLibrary("the level curve does not close or bends too tightly")
            key = sign * h
            if key not in tables:
                tables[key] = _rows(key)
            na, nb, f1, K = _dop853(pair.walk_field, a, b, f, key, tables[key])
            steps.append((sign * s, key, (a, b), (na, nb), K))
            prev_t = (tx, ty)
            a, b, f = na, nb, f1
            s += h
        return steps, closed

    def _walk(self, a0, reach):
        F0 = float(((self.pair.d_and_partials(a0)[0]) ** 2).sum())
        limit = MAX_ARC if reach is None else float(reach)
        steps, closed = self._march(a0, 1.0, limit, True)
        if not closed and reach is None:
            raise NeedsLibrary("the level curve does not close")
        if not closed:
            back, _ = self._march(a0, -1.0, limit, False)
            steps = back[::-1] + steps
        t = np.array([v[0] for v in steps])
        h = np.array([v[1] for v in steps])
        y = np.array([v[2] for v in steps])
        K = np.array([v[4] for v in steps]).transpose(0, 2, 1)
        F = _dense_coefficients(y, np.array([v[3] for v in steps]), h, K)
        lo = np.minimum(t, t + h)
        walk = [lo, t, h, y, F]
        if not closed:
            return (*walk, np.inf, np.zeros(2), F0, False)
        self._lo, self._t, self._h, self._y, self._F = walk
        tan0 = np.array(self.pair.walk_field(*a0))

        def closure(x):
            return float(se2.wrap_mod(self._dense(np.array([x]))[0] - a0) @ tan0)

        end = t[-1] + h[-1]
        period = brentq(closure, t[-1], end, xtol=1e-15)
        shift = lift_shift(self._dense(np.array([period]))[0], a0)
        return (*walk, float(period), shift, F0, True)

    def _dense(self, s):
        """The walk's dense output at raw arc lengths ``s (...)`` (inside the walked range)."""
        s = np.asarray(s, dtype=float)
        k = np.clip(np.searchsorted(self._lo, s, side="right") - 1, 0, len(self._lo) - 1)
        x = ((s - self._t[k]) / self._h[k])[..., None]
        F = self._F[k]
        y = F[..., 6, :] * x
        for i in range(5, -1, -1):
            y = (y + F[..., i, :]) * ((1 - x) if i % 2 else x)
        return y + self._y[k]

    def _raw(self, s):
        """Unprojected points of the walk at arc lengths ``s`` from ``alpha0`` (NaN off the arc)."""
        x = np.asarray(s, dtype=float) + self._origin
        if self.closed:
            n = np.floor(x / self.period)
            return self._dense(x - n * self.period) + n[..., None] * self._shift
        pts = self._dense(x)
        out = (x < self._lo[0] - 1e-12) | (x > self._lo[-1] + abs(self._h[-1]) + 1e-12)
        return np.where(out[..., None], np.nan, pts)

    def _eval(self, s):
        return self.pair.project(self._raw(s), self.F0)

    def __call__(self, s) -> np.ndarray:
        """Points at signed arc lengths ``s (...)`` from ``alpha0``: shape ``(..., 2)``."""
        return self._eval(s)

    def displacement(self, s_start, s_end) -> np.ndarray:
        """Stance displacement from ``curve(s_start)`` to ``curve(s_end)``: ``(..., 3)``."""
        pts = self._raw(np.stack([np.asarray(s_start, float), np.asarray(s_end, float)]))
        feet = self.pair.project_feet(pts, self.F0)
        return feet_displacement(tuple(f[0] for f in feet), tuple(f[1] for f in feet))

    def recentred(self, s_new: float, reach=None) -> "FastLevelCurve":
        """The same closed curve with arc length measured from the point now at ``s_new``.

        With ``reach``, its window is searched (and clipped) within ``+-reach`` only.
        """
        if not self.closed:
            raise NeedsLibrary("only a closed curve can be re-centred")
        walk = (self._lo, self._t, self._h, self._y, self._F, self.period, self._shift,
                self.F0, True)
        return FastLevelCurve(self.stance, None, reach, self._origin + s_new, walk)

    def _window(self):
        """Arc-length interval around 0 inside the swing window, as LevelCurve.window."""
        if self.closed and self.reach is None:
            return arc_window(self, self.stance, self.alpha0, period=self.period)
        # within the reach (a closed curve's window clipped to it, or the walked arc)
        ends = ((-self.reach, self.reach) if self.closed else
                (self._lo[0] - self._origin, self._lo[-1] + abs(self._h[-1]) - self._origin))
        bounds = arc_window(self, self.stance, self.alpha0, ends=ends, samples=1001)
        if self.closed and bounds == (float(ends[0]), float(ends[1])) \
                and self.reach >= self.period:
            return (-np.inf, np.inf)                  # the whole closed curve fits
        return bounds


def reference_and_curve(stance, near, F_level=None, reach=None):
    r"""The reference shape of :func:`geogait.mechanics.contours.reference_point` and its level curve, fast.

    Parameters
    ----------
    stance : StancePair
    near : array, shape (2,)
        Where the search starts; the level set through ``near`` is searched.
    F_level : None
        Only the level through ``near`` is supported (pass None).
    reach : float, optional
        When ``near`` itself is the reference shape, walk only ``[-reach, reach]`` (see
        :class:`FastLevelCurve`); otherwise the whole curve is walked to find it, and its
        window is searched within ``+-reach`` of the reference shape.

    Returns
    -------
    alpha_star : array, shape (2,)
    curve : FastLevelCurve
        Arc length measured from ``alpha_star``.

    Raises
    ------
    LevelSetError
        As the library's finder, with its message: no zero of the theta-panel on the level,
        or none inside the swing window.
    NeedsLibrary
        For the cases :class:`FastLevelCurve` does not handle, and for a singular ``near``:
        the caller then calls the library (which raises the named error).
    """
    if F_level is not None:
        raise NeedsLibrary("only the level through `near` is supported")
    near = np.asarray(near, dtype=float)
    if np.linalg.norm(stance.grad_F(near)) < 1e-6:
        raise NeedsLibrary("near is a singular shape")
    if abs(stance.panel(near)[2]) < 1e-14:
        return near.copy(), FastLevelCurve(stance, near, reach)
    curve = FastLevelCurve(stance, near)
    pair = curve.pair
    s = np.linspace(0.0, curve.period, 2001)
    th = pair.theta_panel(curve(s))

    def theta_at(x):
        return float(pair.theta_panel(curve(np.array([x])))[0])

    r, a_star = select_zero(stance, curve.F0, s, th, theta_at, curve, near, se2.wrap_mod)
    return a_star, curve.recentred(r, reach)
