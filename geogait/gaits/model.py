"""The exact gait model: per-cycle displacement ``z(u)`` of a two-beat gait and its Jacobian.

:class:`GaitModel` evaluates the library's level curves (as quintic splines) and the
closed-form holonomy with its derivatives, for one input in microseconds; see
:doc:`/api_planning` for the holonomy and the Jacobian.

>>> z, jac = GaitModel("trot").jacobian1([1.0, 1.0, 0.0, 0.0])
>>> z.round(6) + 0.0, jac.shape
(array([0.      , 1.734284, 0.      ]), (3, 4))
"""

from __future__ import annotations

import functools
from math import cos, sin

import numpy as np
from scipy.interpolate import make_interp_spline

from geogait._arrays import as_last
from geogait.errors import InputRangeError
from geogait.mechanics import se2

# scipy's own C evaluator behind BSpline.__call__ (scipy 1.15+), without its checks: the same
# bits (tests/test_schedule.py), but the public call costs 32 us per _jac_lists against 20 us
# (issue 17, measured), which the solver's inner loop pays at every step. Its one home is here.
try:
    from scipy.interpolate._dierckx import evaluate_spline as _evaluate_spline
except ImportError:  # pragma: no cover - another scipy: the public call does the same
    _evaluate_spline = None

from geogait.gaits.evaluator import CycleEvaluator
from geogait.gaits.pairs import SIGMA, T0
from geogait.mechanics.kernel import holonomy1
from geogait.mechanics.se2 import unwind

__all__ = [
    "GaitModel", "compose_jacobian", "compose_jacobian1", "check_u", "fiducial_model",
    "INPUT_NAMES"
]

INPUT_NAMES = ("u1_a", "u1_b", "u2_a", "u2_b")

_FIT_STEP = 0.002  # arc-length spacing of the level-curve spline in GaitModel
_FIT_TOL = 1e-13  # largest allowed deviation of that spline from the library's level curve


def check_u(u, name: str = "u") -> np.ndarray:
    """``u`` as a float array shaped ``(..., 4)`` inside ``[-1, 1]``, or a named error."""
    u = as_last(u, 4, name)
    if np.any(np.abs(u) > 1.0):
        bad = np.argwhere(np.abs(u) > 1.0)[0]
        raise InputRangeError(
            f"{name}[{', '.join(map(str, bad))}] = {u[tuple(bad)]:g} ({INPUT_NAMES[bad[-1]]}) is "
            "outside [-1, 1]; every input of a schedule or gait model lies in [-1, 1]."
        )
    return u


def compose_jacobian(za, ja, zb, jb):
    r"""Group product ``z = z_a * z_b`` of two subgaits and its Jacobian over the four inputs.

    Parameters
    ----------
    za, zb : array, shape (..., 3)
        Subgait displacements.
    ja, jb : array, shape (..., 3, 2)
        Their derivatives with respect to their own ``(u1, u2)``.

    Returns
    -------
    z : array, shape (..., 3)
    jac : array, shape (..., 3, 4)
        ``dz/du`` with columns ordered ``(u1_a, u1_b, u2_a, u2_b)``.

    Notes
    -----
    :math:`z_{xy} = z_{a,xy} + R(\theta_a) z_{b,xy}`, :math:`z_\theta = \theta_a + \theta_b`, so
    :math:`\partial z_{xy} / \partial u_a = \partial z_{a,xy} / \partial u_a
    + J R(\theta_a) z_{b,xy}\, \partial\theta_a / \partial u_a` with
    :math:`J = [[0, -1], [1, 0]]`, and :math:`\partial z_{xy} / \partial u_b =
    R(\theta_a)\, \partial z_{b,xy} / \partial u_b`.

    Examples
    --------
    >>> z, jac = compose_jacobian([1.0, 0, 0], np.ones((3, 2)), [0, 1.0, 0], np.eye(3)[:, :2])
    >>> z.tolist(), jac[:, 1].tolist()
    ([1.0, 1.0, 0.0], [1.0, 0.0, 0.0])
    """
    za, zb = np.asarray(za, float), np.asarray(zb, float)
    ja, jb = np.asarray(ja, float), np.asarray(jb, float)
    c, s = np.cos(za[..., 2]), np.sin(za[..., 2])
    rx = c * zb[..., 0] - s * zb[..., 1]
    ry = s * zb[..., 0] + c * zb[..., 1]
    z = np.stack([za[..., 0] + rx, za[..., 1] + ry, se2.wrap(za[..., 2] + zb[..., 2])], -1)
    jac = np.empty(z.shape[:-1] + (3, 4))
    # subgait a: columns 0 (u1_a) and 2 (u2_a)
    jac[..., 0, 0::2] = ja[..., 0, :] - ry[..., None] * ja[..., 2, :]
    jac[..., 1, 0::2] = ja[..., 1, :] + rx[..., None] * ja[..., 2, :]
    jac[..., 2, 0::2] = ja[..., 2, :]
    # subgait b: columns 1 (u1_b) and 3 (u2_b)
    jac[..., 0, 1::2] = c[..., None] * jb[..., 0, :] - s[..., None] * jb[..., 1, :]
    jac[..., 1, 1::2] = s[..., None] * jb[..., 0, :] + c[..., None] * jb[..., 1, :]
    jac[..., 2, 1::2] = jb[..., 2, :]
    return z, jac


class _PairKernel:
    """One stance pair's level curve through ``alpha*`` and its pinned-feet frame, fast.

    The library's :class:`~geogait.mechanics.levelcurve.LevelCurve` (DOP853 at 1e-12, projected onto the
    level set) is sampled once at arc-length spacing ``_FIT_STEP`` over the arc lengths that
    inputs in ``[-1, 1]`` reach and interpolated by a quintic spline.  ``fit_error`` is the
    largest deviation from the library's curve at the midpoints between the samples (about
    2e-15, so no projection back onto the level set is needed).
    The per-point arithmetic is plain Python floats: one input is evaluated in microseconds.
    """

    def __init__(self, stance, curve, s):
        self.spline = make_interp_spline(s, curve(s), k=5)
        self.legs = tuple((*leg.hip, leg.length) for leg in stance.legs)
        #: ``(mx, my, psi, dmx, dmy, dpsi)`` at a shape: the mechanics kernel's plain-float frame
        self.frame = stance.kernel.frame1
        self.F0 = float(curve.F0)
        mid = 0.5 * (s[1:] + s[:-1])
        self.fit_error = float(np.abs(self.spline(mid) - curve(mid)).max())
        if self.fit_error > _FIT_TOL:  # pragma: no cover - a guard, not a code path
            raise RuntimeError(f"level-curve spline of {stance.name} deviates by {self.fit_error}")

    def frames(self, a):
        """:meth:`frame` without derivatives for many shapes ``a (..., 2)``: ``m (..., 2)``, ``psi (...)``."""
        (hxi, hyi, phi, li), (hxj, hyj, phj, lj) = self.legs
        ai, aj = a[..., 0] + phi, a[..., 1] + phj
        pix, piy = hxi + li * np.cos(ai), hyi + li * np.sin(ai)
        pjx, pjy = hxj + lj * np.cos(aj), hyj + lj * np.sin(aj)
        m = np.stack([0.5 * (pix + pjx), 0.5 * (piy + pjy)], -1)
        return m, np.arctan2(piy - pjy, pix - pjx)


def compose_jacobian1(za, ja, zb, jb):
    """:func:`compose_jacobian` for one input in plain floats: lists ``z (3)``, ``jac (3 x 4)``."""
    c, sn = cos(za[2]), sin(za[2])
    rx, ry = c * zb[0] - sn * zb[1], sn * zb[0] + c * zb[1]
    th = za[2] + zb[2]
    z = [za[0] + rx, za[1] + ry, unwind(th)]
    (xa1, xa2), (ya1, ya2), (ta1, ta2) = ja
    (xb1, xb2), (yb1, yb2), (tb1, tb2) = jb
    # columns (u1_a, u1_b, u2_a, u2_b)
    jac = [[xa1 - ry * ta1, c * xb1 - sn * yb1, xa2 - ry * ta2, c * xb2 - sn * yb2],
           [ya1 + rx * ta1, sn * xb1 + c * yb1, ya2 + rx * ta2, sn * xb2 + c * yb2],
           [ta1, tb1, ta2, tb2]]
    return z, jac


class GaitModel(CycleEvaluator):
    r"""Exact per-cycle displacement ``z(u)`` of a two-beat gait and its Jacobian ``dz/du``.

    Parameters and errors as :class:`~geogait.gaits.evaluator.CycleEvaluator`; also a
    :class:`~geogait.errors.SwingLimitError` if some inputs in ``[-1, 1]^4`` would leave the
    swing window.

    Notes
    -----
    Subgait ``k`` displaces the body by :math:`z_k = K(s_0) K(s_\pi)^{-1}`, ``K`` the
    pinned-feet frame; its derivatives along the level curve give the Jacobian in closed form
    (:doc:`/api_planning`).  :meth:`displacement` is the exact evaluator
    (:class:`~geogait.gaits.evaluator.CycleEvaluator`); :meth:`jacobian1` evaluates the same
    level curves and holonomy for one input in plain floats, to about 1e-15 of it.

    Examples
    --------
    >>> model = GaitModel("trot")
    >>> z, jac = model.jacobian1([1.0, 1.0, 0.0, 0.0])
    >>> z.round(6) + 0.0, jac.shape
    (array([0.      , 1.734284, 0.      ]), (3, 4))
    """

    def __init__(self, gait="trot", system=None, t0=T0[0], tpi=T0[1], sigma=SIGMA,
                 alpha_star=None):
        super().__init__(gait, system, float(t0), float(tpi), float(sigma), alpha_star)
        s_max = max(abs(self.t0), abs(self.tpi)) + abs(self.sigma)
        curves = [st.level_set(a) for st, a in zip(self.stances, self.alpha_star)]
        for c in curves:
            c.check_arc(-s_max, s_max, "stance")  # SwingLimitError if the box does not fit
        lo = max([-s_max - 0.02] + [c.ends[0] + 1e-3 for c in curves])
        hi = min([s_max + 0.02] + [c.ends[1] - 1e-3 for c in curves])
        s = np.linspace(lo, hi, int(np.ceil((hi - lo) / _FIT_STEP)) + 1)
        self._pairs = [_PairKernel(st, c, s) for st, c in zip(self.stances, curves)]
        # one spline through both curves, so that one call serves all four stance ends
        self._spline = make_interp_spline(s, np.concatenate([c(s) for c in curves], 1), k=5)
        # the solver's inner loop evaluates it at 4 points per step: call scipy's evaluator
        # directly on contiguous knots and coefficients (the same numbers, 3x less overhead)
        self._spline_tck = (np.ascontiguousarray(self._spline.t, float),
                            np.ascontiguousarray(self._spline.c, float), int(self._spline.k))
        #: Largest deviation of the kernel's level curves from the library's (about 1e-15).
        self.fit_error = max(k.fit_error for k in self._pairs)

    def __repr__(self):
        return f"GaitModel({self.gait!r})"

    def subgaits(self, k: int, u1, u2) -> np.ndarray:
        """Displacements ``(..., 3)`` of subgait ``k`` (0 or 1) at many ``(u1, u2)`` (broadcast).

        Vectorised (no derivatives); inputs are not range-checked here.

        >>> model = GaitModel("trot")
        >>> z = model.subgaits(0, np.linspace(-1, 1, 5), 0.0)
        >>> bool(np.allclose(z[::-1], __import__("geogait").se2.inverse(z), atol=1e-12))
        True
        """
        u1, u2 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(u2, float))
        ker = self._pairs[k]
        s0 = u1 * self.t0 + self.sigma * u2
        spi = -u1 * self.tpi + self.sigma * u2
        (m0, p0), (m1, p1) = ker.frames(ker.spline(s0)), ker.frames(ker.spline(spi))
        th = p0 - p1
        th = unwind(th)
        c, sn = np.cos(th), np.sin(th)
        return np.stack([m0[..., 0] - (c * m1[..., 0] - sn * m1[..., 1]),
                         m0[..., 1] - (sn * m1[..., 0] + c * m1[..., 1]), th], -1)

    def subgait1(self, k: int, u1: float, u2: float):
        """Subgait ``k``'s (0 or 1) displacement ``(3,)`` at one ``(u1, u2)``, and ``dz/d(u1, u2)`` ``(3, 2)``.

        >>> model = GaitModel("trot")
        >>> za, ja = model.subgait1(0, 1.0, 0.0)
        >>> zb, jb = model.subgait1(1, 1.0, 0.0)
        >>> bool(np.allclose(za, [-zb[0], zb[1], -zb[2]], atol=1e-12))  # the mirror pair
        True
        """
        ker = self._pairs[k]
        s = np.array([u1 * self.t0 + self.sigma * u2, -u1 * self.tpi + self.sigma * u2])
        a0, a1 = ker.spline(s).tolist()
        z, jac = holonomy1(ker.frame(*a0), ker.frame(*a1), self.t0, self.tpi,
                                      self.sigma)
        return np.array(z), np.array(jac)

    def jacobian1(self, u):
        """Per-cycle displacement ``(3,)`` and Jacobian ``(3, 4)`` at one input ``u (4,)`` in ``[-1, 1]``.

        The fast path for solvers: no broadcasting, plain floats (not range-checked).
        """
        z, jac = self._jac_lists(u)
        return np.array(z), np.array(jac)

    def _jac_lists(self, u):
        """:meth:`jacobian1` as plain lists (the solver's inner loop)."""
        u1a, u1b, u2a, u2b = u
        t0, tpi, sg = self.t0, self.tpi, self.sigma
        s = np.array([u1a * t0 + sg * u2a, -u1a * tpi + sg * u2a,
                      u1b * t0 + sg * u2b, -u1b * tpi + sg * u2b])
        if _evaluate_spline is None:
            r = self._spline(s).tolist()  # rows: the four ends; columns: curve a, curve b
        else:
            r = _evaluate_spline(*self._spline_tck, s, 0, True).tolist()
        ka, kb = self._pairs
        za, ja = holonomy1(ka.frame(*r[0][:2]), ka.frame(*r[1][:2]), t0, tpi, sg)
        zb, jb = holonomy1(kb.frame(*r[2][2:]), kb.frame(*r[3][2:]), t0, tpi, sg)
        return compose_jacobian1(za, ja, zb, jb)

    def jacobian(self, u):
        """Per-cycle displacement and Jacobian at inputs ``u (..., 4)`` in ``[-1, 1]``.

        Returns
        -------
        z : array, shape (..., 3)
        jac : array, shape (..., 3, 4)
        """
        u = check_u(u)
        flat = u.reshape(-1, 4)
        out = [self.jacobian1(v) for v in flat]
        z = np.array([o[0] for o in out]).reshape(u.shape[:-1] + (3,))
        return z, np.array([o[1] for o in out]).reshape(u.shape[:-1] + (3, 4))

    def displacement(self, u) -> np.ndarray:
        """Per-cycle displacement ``z (..., 3)`` at inputs ``u (..., 4)``: the fast evaluator."""
        u = check_u(u)
        return self.cycle(u[..., 0], u[..., 1], u[..., 2], u[..., 3])

    __call__ = displacement



@functools.lru_cache(maxsize=None)
def fiducial_model(gait: str) -> GaitModel:
    """The :class:`GaitModel` of ``gait`` with the fiducial parameters (built once, cached)."""
    return GaitModel(gait)
