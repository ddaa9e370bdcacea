r"""Gain schedules: the per-cycle displacement of a two-beat gait over its four inputs.

A two-beat gait (trot, bound, pace) has four inputs, ordered as in
:func:`geogait.gaits.subgaits.cycle_displacement`,

.. math:: u = (u_{1,a}, u_{1,b}, u_{2,a}, u_{2,b}) \in [-1, 1]^4,

the scaling (paper eq. 13) and sliding (paper eq. 14) inputs of its first subgait ``a`` (S13 for the
trot) and second subgait ``b`` (S24).  Each subgait's displacement depends only on its own
two inputs, and the cycle's is their group product ``z = z_a * z_b`` (conventions C7).
This module exploits that separation twice:

* :class:`GaitModel` -- the exact per-cycle displacement ``z(u)`` *and its Jacobian*
  ``dz/du`` (3 x 4), for one input or many, fast enough to be called inside a solver.
  It evaluates the same level curves as the fast evaluator
  :func:`geogait.gaits.subgaits.subgait_displacement` and the same closed-form holonomy, and equals
  it to about 1e-14.
* :class:`Schedule` -- the gain schedule: two 2-D tables, ``z_a`` over ``(u1_a, u2_a)`` and
  ``z_b`` over ``(u1_b, u2_b)``, sampled with the exact evaluator on a regular grid and
  interpolated by a tensor-product spline (scipy's :class:`~scipy.interpolate.NdBSpline`);
  a lookup is two spline evaluations and one group product.  It is saved as one ``.npz``
  file with its metadata and a sha256 checksum.
* :func:`separable_field` -- a displacement field over one input subspace from ``2 n``
  subgait evaluations and one group product per grid point.

Holonomy in one line: with both feet pinned the body pose is a function of the shape, so a
stance from ``alpha_0`` to ``alpha_pi`` displaces the body by :math:`z = K(\alpha_0)
K(\alpha_\pi)^{-1}`, where :math:`K(\alpha) = (\bar p(\alpha), \arg(p_i - p_j))` is the
frame of the pinned feet (midpoint and direction) in the body frame
(:meth:`geogait.mechanics.pair.PairGeometry.stance_displacement`).  Differentiating ``K`` along the
level curve gives the Jacobian in closed form.

>>> sched = Schedule.build("trot", resolution=9)
>>> z = sched.lookup([1.0, 1.0, 0.0, 0.0])           # the fiducial forward trot
>>> bool(abs(z[1] - 1.734284) < 1e-5 and abs(z[0]) < 1e-9)
True
"""

from __future__ import annotations

import functools
import hashlib
import io
import json
import zipfile
from math import atan2, cos, hypot, pi, sin
from pathlib import Path

import numpy as np
from scipy.interpolate import NdBSpline, make_interp_spline

try:  # scipy's own C evaluator behind BSpline.__call__ (scipy 1.15+), without its checks
    from scipy.interpolate._dierckx import evaluate_spline as _evaluate_spline
except ImportError:  # pragma: no cover - another scipy: the public call does the same
    _evaluate_spline = None

from geogait.mechanics import se2
from geogait._arrays import as_last
from geogait._io import atomic_write
from geogait.errors import DataFileError, InputRangeError, UnknownNameError
from geogait.gaits.subgaits import (
    GAIT_PAIRS,
    SIGMA,
    T0,
    cycle_displacement,
    default_reference,
    subgait_displacement,
)
from geogait.mechanics.systems import Leg, System, rigid_quadruped

__all__ = [
    "GaitModel",
    "Schedule",
    "separable_field",
    "compose_jacobian",
    "SCHEDULE_SCHEMA",
    "SCHEDULE_FORMAT",
    "DEFAULT_RESOLUTION",
    "DEFAULT_DEGREE",
    "DEFAULT_DTYPE",
    "INPUT_NAMES",
]

#: The schedule file's schema tag and format version (bumped when the layout changes).
SCHEDULE_SCHEMA, SCHEDULE_FORMAT = "geogait.schedule", 1
#: Default grid points per input axis of each subgait table (see ``benchmarks/bench_planning.py``:
#: about 4e-5 per cycle for the trot, 6936 bytes in float32).
DEFAULT_RESOLUTION = 17
#: Default spline degree of the interpolant (bicubic).
DEFAULT_DEGREE = 3
#: Default storage type of the tables.
DEFAULT_DTYPE = "float32"
#: Names of the four inputs in the order of the last axis of ``u``.
INPUT_NAMES = ("u1_a", "u1_b", "u2_a", "u2_b")

_FIT_STEP = 0.002  # arc-length spacing of the level-curve spline in GaitModel
_FIT_TOL = 1e-13  # largest allowed deviation of that spline from the library's level curve


def gait_parts(gait, system, alpha_star):
    """System, the two stance pairs and their reference shapes of ``gait``."""
    if gait not in GAIT_PAIRS:
        raise UnknownNameError(f"unknown gait {gait!r}; choose one of {sorted(GAIT_PAIRS)}")
    system = rigid_quadruped() if system is None else system
    stances = [system.stance(*p) for p in GAIT_PAIRS[gait]]
    if alpha_star is None:
        alpha_star = default_reference(gait, stances)
    return system, stances, [np.asarray(a, float) for a in alpha_star]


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
        self.F0 = float(curve.F0)
        mid = 0.5 * (s[1:] + s[:-1])
        self.fit_error = float(np.abs(self.spline(mid) - curve(mid)).max())
        if self.fit_error > _FIT_TOL:  # pragma: no cover - a guard, not a code path
            raise RuntimeError(f"level-curve spline of {stance.name} deviates by {self.fit_error}")

    def frame(self, ai, aj):
        r"""Pinned-feet frame ``K = (m, psi)`` at a shape on the curve, and its arc-length rate.

        Returns ``(mx, my, psi, dmx, dmy, dpsi)``: the midpoint of the pinned feet and the
        direction of ``d = p_i - p_j`` in the body frame, and their derivatives along the unit
        flow :math:`\Delta\alpha_F` (the curve's tangent).
        """
        (hxi, hyi, phi, li), (hxj, hyj, phj, lj) = self.legs
        ci, si, cj, sj = cos(phi + ai), sin(phi + ai), cos(phj + aj), sin(phj + aj)
        dx = hxi + li * ci - hxj - lj * cj
        dy = hyi + li * si - hyj - lj * sj
        gi = 2.0 * li * (dy * ci - dx * si)  # dF/dalpha_i = 2 d . L_i (-sin, cos)_i
        gj = -2.0 * lj * (dy * cj - dx * sj)
        ng = hypot(gi, gj)
        ti, tj = gj / ng, -gi / ng  # DeltaAlpha_F: grad F rotated clockwise, unit length
        mx = 0.5 * (hxi + hxj + li * ci + lj * cj)
        my = 0.5 * (hyi + hyj + li * si + lj * sj)
        dmx = -0.5 * (li * si * ti + lj * sj * tj)
        dmy = 0.5 * (li * ci * ti + lj * cj * tj)
        ddx, ddy = -li * si * ti + lj * sj * tj, li * ci * ti - lj * cj * tj
        dpsi = (dx * ddy - dy * ddx) / (dx * dx + dy * dy)
        return mx, my, atan2(dy, dx), dmx, dmy, dpsi

    def frames(self, a):
        """:meth:`frame` without derivatives for many shapes ``a (..., 2)``: ``m (..., 2)``, ``psi (...)``."""
        (hxi, hyi, phi, li), (hxj, hyj, phj, lj) = self.legs
        ai, aj = a[..., 0] + phi, a[..., 1] + phj
        pix, piy = hxi + li * np.cos(ai), hyi + li * np.sin(ai)
        pjx, pjy = hxj + lj * np.cos(aj), hyj + lj * np.sin(aj)
        m = np.stack([0.5 * (pix + pjx), 0.5 * (piy + pjy)], -1)
        return m, np.arctan2(piy - pjy, pix - pjx)


def _subgait_from_frames(f0, f1, t0, tpi, sigma):
    """Subgait displacement ``K0 K1^-1`` and its ``(u1, u2)`` derivatives from two frames."""
    mx0, my0, psi0, dmx0, dmy0, d0 = f0[:6]
    mx1, my1, psi1, dmx1, dmy1, d1 = f1[:6]
    th = psi0 - psi1
    th = th - 2 * pi * round(th / (2 * pi))
    c, s = cos(th), sin(th)
    rx, ry = c * mx1 - s * my1, s * mx1 + c * my1
    z = (mx0 - rx, my0 - ry, th)
    zs0 = (dmx0 + d0 * ry, dmy0 - d0 * rx, d0)
    zs1 = (-d1 * ry - (c * dmx1 - s * dmy1), d1 * rx - (s * dmx1 + c * dmy1), -d1)
    jac = [(t0 * a - tpi * b, sigma * (a + b)) for a, b in zip(zs0, zs1)]
    return z, jac


def _compose1(za, ja, zb, jb):
    """:func:`compose_jacobian` for one input in plain floats: lists ``z (3)``, ``jac (3 x 4)``."""
    c, sn = cos(za[2]), sin(za[2])
    rx, ry = c * zb[0] - sn * zb[1], sn * zb[0] + c * zb[1]
    th = za[2] + zb[2]
    z = [za[0] + rx, za[1] + ry, th - 2 * pi * round(th / (2 * pi))]
    (xa1, xa2), (ya1, ya2), (ta1, ta2) = ja
    (xb1, xb2), (yb1, yb2), (tb1, tb2) = jb
    # columns (u1_a, u1_b, u2_a, u2_b)
    jac = [[xa1 - ry * ta1, c * xb1 - sn * yb1, xa2 - ry * ta2, c * xb2 - sn * yb2],
           [ya1 + rx * ta1, sn * xb1 + c * yb1, ya2 + rx * ta2, sn * xb2 + c * yb2],
           [ta1, tb1, ta2, tb2]]
    return z, jac


class GaitModel:
    r"""Exact per-cycle displacement ``z(u)`` of a two-beat gait and its Jacobian ``dz/du``.

    Parameters
    ----------
    gait : {"trot", "bound", "pace"}
    system : System, optional
        The rigid quadruped by default.
    t0, tpi, sigma : float
        Path lengths and slide unit (paper eqs. 13-14).
    alpha_star : pair of arrays shaped (2,), optional
        Reference shapes; the library's defaults (:data:`geogait.gaits.subgaits.REFERENCE_NEAR`).

    Raises
    ------
    UnknownNameError
        For an unknown gait.
    SwingLimitError
        If some inputs in ``[-1, 1]^4`` would leave the swing window.

    Notes
    -----
    Subgait ``k`` stands from :math:`\alpha_0 = c_k(s_0)` to :math:`\alpha_\pi = c_k(s_\pi)`
    on the level curve :math:`c_k` through :math:`\alpha_*`, with
    :math:`s_0 = u_1 t_0 + \sigma u_2` and :math:`s_\pi = -u_1 t_\pi + \sigma u_2`
    (paper eqs. 10, 13, 14), and displaces the body by :math:`z_k = K(s_0) K(s_\pi)^{-1}`.  With
    :math:`K = (m, \psi)`:
    :math:`\theta = \psi(s_0) - \psi(s_\pi)`, :math:`z_{xy} = m(s_0) - R(\theta) m(s_\pi)`,
    :math:`\partial_{s_0} z = (m'(s_0) - \psi'(s_0) J R(\theta) m(s_\pi), \psi'(s_0))`,
    :math:`\partial_{s_\pi} z = (\psi'(s_\pi) J R(\theta) m(s_\pi) - R(\theta) m'(s_\pi),
    -\psi'(s_\pi))`, with :math:`J = [[0, -1], [1, 0]]`; the cycle composes the two
    (:func:`compose_jacobian`).  :meth:`displacement` of many inputs is the library's fast
    evaluator :func:`geogait.gaits.subgaits.cycle_displacement`; :meth:`jacobian1` evaluates the same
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
        self.gait = gait
        self.system, self.stances, self.alpha_star = gait_parts(gait, system, alpha_star)
        self.t0, self.tpi, self.sigma = float(t0), float(tpi), float(sigma)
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
        th = th - 2 * np.pi * np.round(th / (2 * np.pi))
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
        z, jac = _subgait_from_frames(ker.frame(*a0), ker.frame(*a1), self.t0, self.tpi,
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
        za, ja = _subgait_from_frames(ka.frame(*r[0][:2]), ka.frame(*r[1][:2]), t0, tpi, sg)
        zb, jb = _subgait_from_frames(kb.frame(*r[2][2:]), kb.frame(*r[3][2:]), t0, tpi, sg)
        return _compose1(za, ja, zb, jb)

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
        return cycle_displacement(self.gait, u[..., 0], u[..., 1], u[..., 2], u[..., 3],
                                  system=self.system, t0=self.t0, tpi=self.tpi, sigma=self.sigma,
                                  alpha_star=self.alpha_star)

    __call__ = displacement


def _meta_system(system) -> dict:
    return {"name": system.name,
            "legs": [[*leg.hip, leg.length, *leg.limits] for leg in system.legs]}


def _tensor_spline(grid, values, k):
    """Interpolating tensor-product spline of degree ``k`` through ``values (n, n, 3)``.

    Built from two 1-D interpolations (:func:`scipy.interpolate.make_interp_spline`, not-a-knot,
    direct banded solves), one per axis; the result is the same spline as
    ``RegularGridInterpolator(method="cubic", solver=spsolve)`` builds, evaluated in C by
    :class:`scipy.interpolate.NdBSpline`.
    """
    s0 = make_interp_spline(grid, values, k=k, axis=0)
    s1 = make_interp_spline(grid, s0.c, k=k, axis=1)
    return NdBSpline((s0.t, s1.t), np.moveaxis(s1.c, 0, 1), k)  # BSpline puts its axis first


def _checksum(meta: dict, tables: np.ndarray) -> str:
    h = hashlib.sha256(json.dumps(meta, sort_keys=True).encode())
    h.update(str(tables.dtype).encode())
    h.update(repr(tables.shape).encode())
    h.update(np.ascontiguousarray(tables).tobytes())
    return h.hexdigest()


class Schedule:
    r"""A gain schedule: the two subgait tables of a two-beat gait and their interpolant.

    Build one with :meth:`build` (or read one with :meth:`load`); look up per-cycle
    displacements with :meth:`lookup`.

    Parameters
    ----------
    tables : array, shape (2, n, n, 3)
        ``tables[k, i, j]`` is the exact displacement of subgait ``k`` at
        ``(u1, u2) = (grid[i], grid[j])``, ``grid = linspace(-1, 1, n)``.
    meta : dict
        The parameters the tables were computed with (see :attr:`meta`).

    Attributes
    ----------
    meta : dict
        ``schema``, ``format``, ``geogait_version``, ``gait``, ``pairs``, ``system`` (name and
        legs ``[h_x, h_y, phi, L, lo, hi]``), ``t0``, ``tpi``, ``sigma``, ``alpha_star``,
        ``resolution``, ``degree``, ``dtype``.
    grid : array, shape (n,)
    nbytes : int
        Size of the tables (the numbers a controller stores).

    Notes
    -----
    The interpolant of each table is the tensor-product spline of degree ``degree``
    (not-a-knot) through its samples, vector-valued over ``(x, y, theta)``.  A lookup
    evaluates both splines and composes the results, ``z = z_a(u1_a, u2_a) * z_b(u1_b,
    u2_b)``; with :math:`(n, k) = (17, 3)` its error is about 4e-5 per cycle for the trot
    (``benchmarks/bench_planning.py``).  The theta tables never wrap: a subgait turns by
    less than pi inside the swing limits.

    Examples
    --------
    >>> sched = Schedule.build("trot", resolution=9)
    >>> sched.resolution, sched.nbytes, sched.tables.dtype.name
    (9, 1944, 'float32')
    """

    def __init__(self, tables, meta):
        self.tables = np.asarray(tables)
        self.meta = dict(meta)
        n, k = int(meta["resolution"]), int(meta["degree"])
        self.grid = np.linspace(-1.0, 1.0, n)
        vals = self.tables.astype(float)
        self._splines = [_tensor_spline(self.grid, vals[p], k) for p in range(2)]
        self._derivs = [[spl.derivative(nu) for nu in ((1, 0), (0, 1))] for spl in self._splines]

    # ------------------------------------------------------------------ construction
    @classmethod
    def build(cls, gait="trot", resolution=DEFAULT_RESOLUTION, dtype=DEFAULT_DTYPE,
              degree=DEFAULT_DEGREE, system=None, t0=T0[0], tpi=T0[1], sigma=SIGMA,
              alpha_star=None):
        """Sample both subgait tables with the exact fast evaluator and build the schedule.

        Parameters
        ----------
        gait : {"trot", "bound", "pace"}
        resolution : int
            Grid points per input axis, ``>= degree + 1``.
        dtype : {"float32", "float64"}
            Storage type of the tables.
        degree : {1, 3, 5}
            Spline degree of the interpolant.
        system, t0, tpi, sigma, alpha_star
            As for :func:`geogait.gaits.subgaits.cycle_displacement`.

        Raises
        ------
        InputRangeError
            For a resolution, degree or dtype out of range.
        """
        if degree not in (1, 3, 5):
            raise InputRangeError(f"degree must be 1, 3 or 5; got {degree!r}")
        if not isinstance(resolution, (int, np.integer)) or resolution < degree + 1:
            raise InputRangeError(
                f"resolution must be an integer >= degree + 1 = {degree + 1}; got {resolution!r}")
        if str(dtype) not in ("float32", "float64"):
            raise InputRangeError(f"dtype must be 'float32' or 'float64'; got {dtype!r}")
        system, stances, refs = gait_parts(gait, system, alpha_star)
        grid = np.linspace(-1.0, 1.0, int(resolution))
        U1, U2 = np.meshgrid(grid, grid, indexing="ij")
        tables = np.stack([subgait_displacement(st, a, U1, U2, t0, tpi, sigma)
                           for st, a in zip(stances, refs)]).astype(str(dtype))
        from geogait._version import __version__

        meta = {
            "schema": SCHEDULE_SCHEMA, "format": SCHEDULE_FORMAT, "geogait_version": __version__,
            "gait": gait, "pairs": [list(p) for p in GAIT_PAIRS[gait]],
            "system": _meta_system(system), "t0": float(t0), "tpi": float(tpi),
            "sigma": float(sigma), "alpha_star": [list(map(float, a)) for a in refs],
            "resolution": int(resolution), "degree": int(degree), "dtype": str(dtype),
            "input_order": list(INPUT_NAMES),
        }
        return cls(tables, meta)

    # ------------------------------------------------------------------ properties
    gait = property(lambda self: self.meta["gait"])
    resolution = property(lambda self: int(self.meta["resolution"]))
    degree = property(lambda self: int(self.meta["degree"]))
    nbytes = property(lambda self: int(self.tables.nbytes))

    def __repr__(self):
        return (f"Schedule({self.gait!r}, resolution={self.resolution}, degree={self.degree}, "
                f"dtype={self.meta['dtype']!r}, {self.nbytes} bytes)")

    # ------------------------------------------------------------------ lookup
    def subgait(self, k: int, u1, u2, derivatives: bool = False):
        """Interpolated displacement of subgait ``k`` at ``(u1, u2)`` (broadcast), ``(..., 3)``.

        With ``derivatives=True`` also ``dz/d(u1, u2)``, shape ``(..., 3, 2)``.
        """
        u1, u2 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(u2, float))
        pts = np.stack([u1, u2], -1)
        flat = pts.reshape(-1, 2)
        z = self._splines[k](flat).reshape(pts.shape[:-1] + (3,))
        if not derivatives:
            return z
        jac = np.stack([d(flat) for d in self._derivs[k]], -1)
        return z, jac.reshape(pts.shape[:-1] + (3, 2))

    def lookup(self, u) -> np.ndarray:
        """Per-cycle displacement ``z (..., 3)`` at inputs ``u (..., 4)`` in ``[-1, 1]``.

        Two spline evaluations (one per subgait table) and one group product, vectorised.

        >>> sched = Schedule.build("trot", resolution=9)
        >>> sched.lookup(np.zeros((2, 5, 4))).shape
        (2, 5, 3)
        """
        u = check_u(u)
        za = self.subgait(0, u[..., 0], u[..., 2])
        zb = self.subgait(1, u[..., 1], u[..., 3])
        c, s = np.cos(za[..., 2]), np.sin(za[..., 2])
        return np.stack([za[..., 0] + c * zb[..., 0] - s * zb[..., 1],
                         za[..., 1] + s * zb[..., 0] + c * zb[..., 1],
                         se2.wrap(za[..., 2] + zb[..., 2])], -1)

    displacement = lookup
    __call__ = lookup

    def jacobian(self, u):
        """Interpolated displacement and its Jacobian at ``u (..., 4)``: ``(..., 3)``, ``(..., 3, 4)``."""
        u = check_u(u)
        za, ja = self.subgait(0, u[..., 0], u[..., 2], derivatives=True)
        zb, jb = self.subgait(1, u[..., 1], u[..., 3], derivatives=True)
        return compose_jacobian(za, ja, zb, jb)

    def jacobian1(self, u):
        """Interpolated displacement ``(3,)`` and Jacobian ``(3, 4)`` at one input ``u (4,)``.

        The fast path for solvers (not range-checked).
        """
        z, jac = self._jac_lists(u)
        return np.array(z), np.array(jac)

    def _jac_lists(self, u):
        """:meth:`jacobian1` as plain lists (the solver's inner loop)."""
        u1a, u1b, u2a, u2b = u
        out = []
        for k, pt in ((0, [[u1a, u2a]]), (1, [[u1b, u2b]])):
            z = self._splines[k](pt)[0].tolist()
            d1, d2 = (d(pt)[0].tolist() for d in self._derivs[k])
            out += [z, [[a, b] for a, b in zip(d1, d2)]]
        return _compose1(*out)

    def samples(self, stride: int = 1):
        """The exact grid samples composed over the 4-D grid: every ``stride``-th node per axis.

        Returns
        -------
        u : array, shape (m**4, 4)
            Inputs ``(u1_a, u1_b, u2_a, u2_b)`` on the grid ``grid[::stride]``.
        z : array, shape (m**4, 3)
            Their per-cycle displacements, group products of the stored table entries (no
            interpolation).
        """
        g = self.grid[::stride]
        ta = self.tables[0, ::stride, ::stride].astype(float)  # (m, m, 3) over (u1_a, u2_a)
        tb = self.tables[1, ::stride, ::stride].astype(float)
        z = se2.compose(ta[:, None, :, None, :], tb[None, :, None, :, :])  # (u1a, u1b, u2a, u2b)
        u = np.stack(np.meshgrid(g, g, g, g, indexing="ij"), -1)
        return u.reshape(-1, 4), z.reshape(-1, 3)

    def system(self):
        """The :class:`~geogait.mechanics.systems.System` the tables were computed for (from :attr:`meta`)."""
        legs = tuple(Leg(tuple(v[:3]), v[3], tuple(v[4:])) for v in self.meta["system"]["legs"])
        quad = rigid_quadruped()
        return quad if legs == quad.legs else System(legs, self.meta["system"]["name"])

    def model(self) -> GaitModel:
        """The exact :class:`GaitModel` with this schedule's parameters (built once, cached)."""
        if getattr(self, "_model", None) is None:
            m = self.meta
            refs = [np.array(a) for a in m["alpha_star"]]
            system = self.system()
            fiducial = (system is rigid_quadruped() and (m["t0"], m["tpi"], m["sigma"]) ==
                        (*T0, SIGMA) and all(np.array_equal(a, b) for a, b in
                                             zip(refs, gait_parts(m["gait"], None, None)[2])))
            self._model = (_cached_model(m["gait"]) if fiducial else
                           GaitModel(m["gait"], system, m["t0"], m["tpi"], m["sigma"], refs))
        return self._model

    def error(self, n: int = 20000, seed: int = 0) -> dict:
        """Lookup error against the exact fast evaluator over ``n`` seeded random inputs.

        Returns ``max``, ``rms`` and ``p99`` of the largest component of ``|lookup - exact|``
        per input (angle wrapped), the ``bytes`` of the tables, and ``n`` and ``seed``.
        """
        u = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(int(n), 4))
        m = self.meta
        z = cycle_displacement(m["gait"], u[:, 0], u[:, 1], u[:, 2], u[:, 3],
                              system=self.system(), t0=m["t0"], tpi=m["tpi"], sigma=m["sigma"],
                              alpha_star=[np.array(a) for a in m["alpha_star"]])
        d = self.lookup(u) - z
        d[:, 2] = se2.wrap(d[:, 2])
        e = np.abs(d).max(-1)
        return {"max": float(e.max()), "rms": float(np.sqrt(np.mean(e * e))),
                "p99": float(np.quantile(e, 0.99)), "bytes": self.nbytes, "n": int(n),
                "seed": int(seed)}

    # ------------------------------------------------------------------ files
    def save(self, path) -> Path:
        """Write the schedule to one ``.npz`` file (atomically), with metadata and checksum.

        Entries: ``metadata`` (a JSON string: :attr:`meta` plus ``sha256``) and ``tables``.
        """
        meta = dict(self.meta)
        meta["sha256"] = _checksum(self.meta, self.tables)
        buf = io.BytesIO()
        np.savez(buf, metadata=np.array(json.dumps(meta, sort_keys=True)), tables=self.tables)
        return atomic_write(path, lambda f: f.write(buf.getvalue()))

    @classmethod
    def load(cls, path, gait: str | None = None) -> "Schedule":
        """Read a schedule written by :meth:`save`, checking everything about it.

        Parameters
        ----------
        path : str or Path
        gait : str, optional
            If given, the schedule must be of this gait.

        Raises
        ------
        DataFileError
            If the file is missing, not a readable ``.npz`` (truncated or corrupt), not a
            geogait schedule, of another format or geogait version, of another gait, fails
            its checksum, or holds tables that disagree with its metadata.  The message says
            which, and how to make a new one.
        """
        from geogait._version import __version__

        path = Path(path)
        redo = (f"rebuild it with geogait.design.schedule.Schedule.build(...).save({str(path)!r}) "
                "(or `python -m geogait schedule`)")
        if not path.is_file():
            raise DataFileError(f"schedule file {path} does not exist; {redo}")
        try:
            with np.load(path, allow_pickle=False) as npz:
                keys = sorted(npz.files)
                if "metadata" not in keys or "tables" not in keys:
                    raise DataFileError(
                        f"{path} is not a geogait schedule: it has entries {keys}, not "
                        f"'metadata' and 'tables'; {redo}")
                meta_text = str(npz["metadata"][()])
                tables = npz["tables"]
        except DataFileError:
            raise
        except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
            raise DataFileError(
                f"{path} is not a readable .npz file (truncated or corrupt: {e}); {redo}") from e
        try:
            meta = json.loads(meta_text)
            if not isinstance(meta, dict):
                raise ValueError("metadata is not a JSON object")
        except ValueError as e:
            raise DataFileError(f"{path}: its metadata is not valid JSON ({e}); {redo}") from e
        if meta.get("schema") != SCHEDULE_SCHEMA:
            raise DataFileError(
                f"{path} is not a geogait schedule (schema {meta.get('schema')!r}, expected "
                f"{SCHEDULE_SCHEMA!r}); {redo}")
        if meta.get("format") != SCHEDULE_FORMAT or meta.get("geogait_version") != __version__:
            raise DataFileError(
                f"{path} was written by geogait {meta.get('geogait_version')} (schedule format "
                f"{meta.get('format')}); this is geogait {__version__} (format {SCHEDULE_FORMAT}). "
                f"A schedule holds numbers of one library version; {redo}")
        stored = meta.pop("sha256", None)
        if stored != _checksum(meta, tables):
            raise DataFileError(
                f"{path} fails its sha256 checksum (stored {str(stored)[:12]}..., computed "
                f"{_checksum(meta, tables)[:12]}...): its tables or metadata were changed or "
                f"damaged after it was written; {redo}")
        try:
            n, k = int(meta["resolution"]), int(meta["degree"])
            want = (2, n, n, 3)
            ok = (tables.shape == want and tables.dtype.name == meta["dtype"]
                  and k in (1, 3, 5) and n >= k + 1 and meta["gait"] in GAIT_PAIRS)
        except (KeyError, TypeError, ValueError) as e:
            raise DataFileError(f"{path}: its metadata lacks {e}; {redo}") from e
        if not ok or not np.all(np.isfinite(tables)):
            raise DataFileError(
                f"{path}: its tables (shape {tables.shape}, {tables.dtype}) do not match its "
                f"metadata (resolution {n}, degree {k}, dtype {meta.get('dtype')}, gait "
                f"{meta.get('gait')!r}) or are not finite; {redo}")
        if gait is not None and meta["gait"] != gait:
            raise DataFileError(
                f"{path} is a schedule of the {meta['gait']}, not the {gait}; pass the {gait}'s "
                f"schedule or {redo}")
        return cls(tables, meta)


def separable_field(gait="trot", subspace="scaling", grid=201, fixed=None, model=None):
    """A displacement field over one input subspace, computed subgait by subgait.

    Over the scaling subspace (fixed slides) subgait ``a`` depends only on ``u1_a`` and
    subgait ``b`` only on ``u1_b``; over the sliding subspace (fixed scalings) on ``u2_a``
    and ``u2_b``.  So an ``n x n`` field needs ``2 n`` exact subgait evaluations
    (:meth:`GaitModel.subgaits`) and one group product per grid point.  Same result as
    :func:`geogait.gaits.control.scaling_field` / :func:`~geogait.gaits.control.sliding_field` (to about
    1e-15).

    Parameters
    ----------
    gait : {"trot", "bound", "pace"}
    subspace : {"scaling", "sliding"}
    grid : int or array, shape (n,)
        Points per axis in ``[-1, 1]``, or the input values.
    fixed : pair of float, optional
        The inputs held fixed: slides (default ``(0, 0)``) or scalings (default ``(1, 1)``).
    model : GaitModel, optional
        The exact model to evaluate (another system or other parameters); by default the
        gait's fiducial model, built once and cached.

    Returns
    -------
    geogait.gaits.control.Field

    Examples
    --------
    >>> f = separable_field("trot", grid=5)
    >>> g = __import__("geogait.gaits.control").gaits.control.scaling_field("trot", grid=5)
    >>> bool(np.allclose(f.z, g.z, atol=1e-13))
    True
    """
    from geogait.gaits.control import Field, input_grid

    if subspace not in ("scaling", "sliding"):
        raise InputRangeError(f"subspace must be 'scaling' or 'sliding'; got {subspace!r}")
    g = input_grid(grid)
    if np.any(np.abs(g) > 1.0) or not np.all(np.isfinite(g)):
        raise InputRangeError("grid values must be finite and inside [-1, 1]")
    fixed = ((0.0, 0.0) if subspace == "scaling" else (1.0, 1.0)) if fixed is None else fixed
    fa, fb = (float(v) for v in fixed)
    if max(abs(fa), abs(fb)) > 1.0:
        raise InputRangeError(f"fixed inputs must lie in [-1, 1]; got {fixed!r}")
    if model is None:
        model = _cached_model(gait)
    elif model.gait != gait:
        raise InputRangeError(f"the model is of the {model.gait}, not the {gait}")
    if subspace == "scaling":
        za, zb = model.subgaits(0, g, fa), model.subgaits(1, g, fb)
    else:
        za, zb = model.subgaits(0, fa, g), model.subgaits(1, fb, g)
    n = len(g)
    c, s = np.cos(za[:, 2])[:, None], np.sin(za[:, 2])[:, None]
    z = np.empty((n, n, 3))
    z[..., 0] = c * zb[None, :, 0]
    z[..., 0] -= s * zb[None, :, 1]
    z[..., 0] += za[:, None, 0]
    z[..., 1] = s * zb[None, :, 0]
    z[..., 1] += c * zb[None, :, 1]
    z[..., 1] += za[:, None, 1]
    th = za[:, None, 2] + zb[None, :, 2]
    z[..., 2] = th - 2 * np.pi * np.round(th / (2 * np.pi))
    A, B = np.meshgrid(g, g, indexing="ij")
    return Field(subspace, gait, A, B, z, za[:, None, :] + zb[None, :, :], (fa, fb))


@functools.lru_cache(maxsize=None)
def _cached_model(gait: str) -> GaitModel:
    return GaitModel(gait)
