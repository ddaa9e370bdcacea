r"""Plain-float kernel of a stance pair: ``DeltaAlpha_F``, the pinned-feet frame, the holonomy.

One home for the per-point arithmetic of a pair ``S_ij`` that the flows, the fast walk
(``geogait.mechanics.walk``) and the schedule's kernels evaluate millions of times.  Two
arithmetics are kept, each named, because the book's numbers depend on their last bits:

* the *library's* (hips first, ``dx = hxi + Li ci - hxj - Lj cj``): :meth:`PairKernel.field1`,
  :meth:`~PairKernel.frame1`, :meth:`~PairKernel.frames` and :func:`holonomy`, the right-hand
  side of every library level curve and the closed-form stance displacement;
* the *walk's* (hip difference first, ``dx = cx + Li ci - Lj cj``): the ``walk_*`` methods,
  :meth:`~PairKernel.project`, :meth:`~PairKernel.project_feet`, :meth:`~PairKernel.theta_panel`
  and :func:`feet_displacement`, the fast walk of chapter 09 and the sweeps.

>>> import geogait as gg
>>> k = gg.rigid_quadruped().stance(1, 3).kernel
>>> t = k.field1(0.2, -0.1)
>>> bool(np.allclose(t, k.walk_field(0.2, -0.1), rtol=0, atol=1e-15))
True
"""

from __future__ import annotations

import math

import numpy as np

from geogait.mechanics import se2
from geogait.tolerances import SINGULAR_TOL

__all__ = ["PairKernel", "NeedsLibrary", "holonomy", "holonomy1", "feet_displacement"]


class NeedsLibrary(Exception):
    """The fast walk met a case it does not handle; use the library's LevelCurve instead."""


def _cross(u, v):
    """z-component of the cross product of vectors ``(..., 2)``."""
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


class PairKernel:
    """The leg constants of a stance pair and its per-point geometry in plain floats.

    Built once per pair (:attr:`geogait.mechanics.pair.PairGeometry.kernel`).  Attributes:
    the hips ``hxi, hyi, phi`` and ``hxj, hyj, phj``, the lengths ``li, lj``, and the hip
    difference ``cx, cy = hxi - hxj, hyi - hyj``.  Scalars ``ai, aj`` are the two swing
    angles of one shape; arrays ``alpha`` are shaped ``(..., 2)``.
    """

    def __init__(self, stance):
        (self.hxi, self.hyi, self.phi), self.li = stance.legs[0].hip, stance.legs[0].length
        (self.hxj, self.hyj, self.phj), self.lj = stance.legs[1].hip, stance.legs[1].length
        self.cx, self.cy = self.hxi - self.hxj, self.hyi - self.hyj

    # ------------------------------------------------------------ library arithmetic
    def field1(self, ai, aj):
        """``DeltaAlpha_F`` at one shape, ``(ti, tj)``; None where ``|grad F| < SINGULAR_TOL``."""
        hxi, hyi, pi, Li = self.hxi, self.hyi, self.phi, self.li
        hxj, hyj, pj, Lj = self.hxj, self.hyj, self.phj, self.lj
        ci, si = math.cos(pi + ai), math.sin(pi + ai)
        cj, sj = math.cos(pj + aj), math.sin(pj + aj)
        dx = hxi + Li * ci - hxj - Lj * cj
        dy = hyi + Li * si - hyj - Lj * sj
        gi = Li * (-dx * si + dy * ci)
        gj = -Lj * (-dx * sj + dy * cj)
        n = math.hypot(gi, gj)
        if n < SINGULAR_TOL:
            return None
        return gj / n, -gi / n

    def frame1(self, ai, aj):
        r"""Pinned-feet frame ``K = (m, psi)`` at one shape and its rate along ``DeltaAlpha_F``.

        Returns ``(mx, my, psi, dmx, dmy, dpsi)``: the feet's midpoint, the direction of
        ``d = p_i - p_j`` and their derivatives in arc length (the tangent is bitwise
        :meth:`field1`'s).
        """
        hxi, hyi, phi, li = self.hxi, self.hyi, self.phi, self.li
        hxj, hyj, phj, lj = self.hxj, self.hyj, self.phj, self.lj
        cos, sin = math.cos, math.sin
        ci, si, cj, sj = cos(phi + ai), sin(phi + ai), cos(phj + aj), sin(phj + aj)
        dx = hxi + li * ci - hxj - lj * cj
        dy = hyi + li * si - hyj - lj * sj
        gi = 2.0 * li * (dy * ci - dx * si)
        gj = -2.0 * lj * (dy * cj - dx * sj)
        ng = math.hypot(gi, gj)
        ti, tj = gj / ng, -gi / ng
        mx = 0.5 * (hxi + hxj + li * ci + lj * cj)
        my = 0.5 * (hyi + hyj + li * si + lj * sj)
        dmx = -0.5 * (li * si * ti + lj * sj * tj)
        dmy = 0.5 * (li * ci * ti + lj * cj * tj)
        ddx, ddy = -li * si * ti + lj * sj * tj, li * ci * ti - lj * cj * tj
        dpsi = (dx * ddy - dy * ddx) / (dx * dx + dy * dy)
        return mx, my, math.atan2(dy, dx), dmx, dmy, dpsi

    def frames(self, alpha):
        """The frames of many shapes ``alpha (..., 2)``: midpoints ``m (..., 2)``, ``psi (...)``.

        The feet are ``Leg.foot``'s bits, so this with :func:`holonomy` is bitwise
        :meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`.
        """
        ai, aj = alpha[..., 0] + self.phi, alpha[..., 1] + self.phj
        pix, piy = self.hxi + self.li * np.cos(ai), self.hyi + self.li * np.sin(ai)
        pjx, pjy = self.hxj + self.lj * np.cos(aj), self.hyj + self.lj * np.sin(aj)
        m = np.stack([0.5 * (pix + pjx), 0.5 * (piy + pjy)], -1)
        return m, np.arctan2(piy - pjy, pix - pjx)

    # ------------------------------------------------------------ walk arithmetic
    def walk_scalar(self, a, b):
        """Unit tangent, curvature vector and ``|grad F| / 2`` at one shape: ``(tx, ty, wx, wy, n)``.

        Raises :class:`NeedsLibrary` where ``|grad F| / 2 <= 1e-12``.
        """
        Li, Lj = self.li, self.lj
        ci, si = math.cos(self.phi + a), math.sin(self.phi + a)
        cj, sj = math.cos(self.phj + b), math.sin(self.phj + b)
        dx, dy = self.cx + Li * ci - Lj * cj, self.cy + Li * si - Lj * sj
        uix, uiy, ujx, ujy = -Li * si, Li * ci, Lj * sj, -Lj * cj
        gi, gj = dx * uix + dy * uiy, dx * ujx + dy * ujy
        n = math.hypot(gi, gj)
        if not n > 1e-12:
            raise NeedsLibrary("singular shape on the walk")
        tx, ty = gj / n, -gi / n
        # half Hessian of F: [[ui.ui + d.dii, ui.uj], [ui.uj, uj.uj + d.djj]]
        hii = Li * Li - Li * (dx * ci + dy * si)
        hjj = Lj * Lj + Lj * (dx * cj + dy * sj)
        hij = uix * ujx + uiy * ujy
        vx, vy = hii * tx + hij * ty, hij * tx + hjj * ty
        nx, ny = gi / n, gj / n
        p = nx * vx + ny * vy
        vx, vy = (vx - p * nx) / n, (vy - p * ny) / n
        return tx, ty, vy, -vx, n

    def walk_field(self, a, b):
        """``DeltaAlpha_F`` at one shape, ``(ti, tj)``; raises :class:`NeedsLibrary` if singular."""
        Li, Lj = self.li, self.lj
        ci, si = math.cos(self.phi + a), math.sin(self.phi + a)
        cj, sj = math.cos(self.phj + b), math.sin(self.phj + b)
        dx, dy = self.cx + Li * ci - Lj * cj, self.cy + Li * si - Lj * sj
        gi = Li * (-dx * si + dy * ci)
        gj = Lj * (dx * sj - dy * cj)
        n = math.hypot(gi, gj)
        if not n > 1e-12:
            raise NeedsLibrary("singular shape on the walk")
        return gj / n, -gi / n

    def d_and_partials(self, alpha):
        """``d = p_i - p_j`` and its partials ``d_i``, ``d_j`` at shapes ``(..., 2)``, each ``(..., 2)``."""
        a, b = alpha[..., 0] + self.phi, alpha[..., 1] + self.phj
        ci, si, cj, sj = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        d = np.stack([self.cx + self.li * ci - self.lj * cj,
                      self.cy + self.li * si - self.lj * sj], -1)
        di = self.li * np.stack([-si, ci], -1)
        dj = self.lj * np.stack([sj, -cj], -1)
        return d, di, dj

    def _newton(self, a, b, F0):
        Li, Lj = self.li, self.lj
        ci, si, cj, sj = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        dx = self.cx + Li * ci - Lj * cj
        dy = self.cy + Li * si - Lj * sj
        gi = Li * (dy * ci - dx * si)
        gj = Lj * (dx * sj - dy * cj)
        q = 0.5 * (dx * dx + dy * dy - F0) / (gi * gi + gj * gj)
        return ci, si, cj, sj, -q * gi, -q * gj

    def project(self, alpha, F0, steps: int = 1):
        """Newton-project shapes ``(..., 2)`` onto ``F = F0`` along ``grad F`` (``steps`` steps).

        Points within about ``1e-11`` of the level reach rounding level in one step.
        """
        a, b = alpha[..., 0], alpha[..., 1]
        for _ in range(steps):
            *_, da, db = self._newton(a + self.phi, b + self.phj, F0)
            a, b = a + da, b + db
        return np.stack([a, b], -1)

    def project_feet(self, alpha, F0):
        """Feet ``(p_ix, p_iy, p_jx, p_jy)`` of shapes ``(..., 2)`` one Newton step onto ``F0``.

        The step moves each angle by about ``1e-12``, so the projected cosines and sines
        follow to first order (error ``1e-24``); they are recomputed where a step exceeds 1e-8.
        """
        a, b = alpha[..., 0] + self.phi, alpha[..., 1] + self.phj
        ci, si, cj, sj, da, db = self._newton(a, b, F0)
        if np.any(np.abs(da) + np.abs(db) > 1e-8):
            a, b = a + da, b + db
            ci, si, cj, sj = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        else:
            ci, si = ci - si * da, si + ci * da
            cj, sj = cj - sj * db, sj + cj * db
        Li, Lj = self.li, self.lj
        return self.hxi + Li * ci, self.hyi + Li * si, self.hxj + Lj * cj, self.hyj + Lj * sj

    def theta_panel(self, alpha):
        r"""Theta row of the panel at shapes ``(..., 2)``: ``-grad psi . DeltaAlpha_F``, ``(...)``.

        The body turns by ``psi(start) - psi(end)`` over a stance, so its rate along
        ``+DeltaAlpha_F`` is ``-d psi / ds``; equal to ``stance.panel(alpha)[..., 2]``.
        """
        d, di, dj = self.d_and_partials(alpha)
        g = np.stack([(d * di).sum(-1), (d * dj).sum(-1)], -1)
        t = np.stack([g[..., 1], -g[..., 0]], -1) / np.linalg.norm(g, axis=-1)[..., None]
        dpsi = np.stack([_cross(d, di), _cross(d, dj)], -1) / (d * d).sum(-1)[..., None]
        return -(dpsi * t).sum(-1)


def holonomy(m0, psi0, m1, psi1, wrap=se2.wrap):
    """Stance displacement ``K0 K1^-1`` from the frames at its two ends: ``(..., 3)``.

    ``theta = wrap(psi0 - psi1)`` turns the inter-foot direction at the end onto the start's
    and ``(x, y) = m0 - R(theta) m1`` (conventions C5).  ``m (..., 2)``, ``psi (...)`` as
    :meth:`PairKernel.frames`; ``wrap`` is :func:`~geogait.mechanics.se2.wrap` for the
    library, :func:`~geogait.mechanics.se2.unwind` for the schedule's fields.

    >>> import geogait as gg
    >>> s = gg.four_bar().stance(1, 2)
    >>> a0 = np.array([0.5, 0.2]); a1 = s.flow(a0, -0.7)
    >>> z = holonomy(*s.kernel.frames(a0), *s.kernel.frames(a1))
    >>> bool(np.all(z == s.stance_displacement(a0, a1)))
    True
    """
    theta = wrap(psi0 - psi1)
    c, s = np.cos(theta), np.sin(theta)
    x = m0[..., 0] - (c * m1[..., 0] - s * m1[..., 1])
    y = m0[..., 1] - (s * m1[..., 0] + c * m1[..., 1])
    return np.stack([x, y, theta], -1)


def holonomy1(f0, f1, t0, tpi, sigma):
    """:func:`holonomy` of two :meth:`PairKernel.frame1` in plain floats (unwound), and its
    ``(u1, u2)`` Jacobian for a subgait ``s0 = u1 t0 + sigma u2``, ``spi = -u1 tpi + sigma u2``.

    Returns ``z (3,)`` and ``jac``, three ``(dz/du1, dz/du2)`` pairs.
    """
    mx0, my0, psi0, dmx0, dmy0, d0 = f0[:6]
    mx1, my1, psi1, dmx1, dmy1, d1 = f1[:6]
    th = se2.unwind(psi0 - psi1)
    c, s = math.cos(th), math.sin(th)
    rx, ry = c * mx1 - s * my1, s * mx1 + c * my1
    z = (mx0 - rx, my0 - ry, th)
    zs0 = (dmx0 + d0 * ry, dmy0 - d0 * rx, d0)
    zs1 = (-d1 * ry - (c * dmx1 - s * dmy1), d1 * rx - (s * dmx1 + c * dmy1), -d1)
    jac = [(t0 * a - tpi * b, sigma * (a + b)) for a, b in zip(zs0, zs1)]
    return z, jac


def feet_displacement(feet_start, feet_end):
    """Stance displacement from the pinned feet ``(p_ix, p_iy, p_jx, p_jy)`` at both ends, ``(..., 3)``.

    The walk's form of :func:`holonomy`: one ``atan2`` of the cross and dot products of the
    inter-foot vectors, ``theta`` in ``(-pi, pi]``.
    """
    (aix, aiy, ajx, ajy), (bix, biy, bjx, bjy) = feet_start, feet_end
    px, py, qx, qy = aix - ajx, aiy - ajy, bix - bjx, biy - bjy
    c, s = px * qx + py * qy, qx * py - qy * px
    theta = np.arctan2(s, c)
    theta = np.where(theta == -np.pi, np.pi, theta)
    r = np.hypot(c, s)
    c, s = c / r, s / r
    mpx, mpy = 0.5 * (aix + ajx), 0.5 * (aiy + ajy)
    mqx, mqy = 0.5 * (bix + bjx), 0.5 * (biy + bjy)
    return np.stack([mpx - (c * mqx - s * mqy), mpy - (s * mqx + c * mqy), theta], -1)
