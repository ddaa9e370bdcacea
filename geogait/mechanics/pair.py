r"""A stance pair's geometry: ``F``, the connection, the unit flow field, panels, holonomy.

:class:`PairGeometry` is everything of a stance pair ``S_ij`` that is closed form and
vectorised over leading axes of ``alpha (..., 2)``; :class:`~geogait.mechanics.stance.StancePair`
adds the level curves and contours (paper Sec. II-B to II-D, conventions C3 to C5; the
quantities are listed on the book's API page).

>>> import geogait as gg
>>> s13 = gg.rigid_quadruped().stance(1, 3)
>>> float(s13.F([0.0, 0.0])), s13.panel([0.0, 0.0]).round(6) + 0.0
(20.0, array([ 0.      , -0.707107,  0.      ]))
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from geogait._arrays import as_last
from geogait.errors import (
    InputRangeError,
    LevelSetError,
    ShapeInputError,
    SingularShapeError,
    SwingLimitError,
    UnknownNameError,
)
from geogait.mechanics.critical import NEWTON_TOL, critical_points
from geogait.mechanics.kernel import PairKernel, holonomy
from geogait.tolerances import LEVEL_TOL, SINGULAR_TOL, WINDOW_SLACK

__all__ = ["PairGeometry"]


def _dot(u, v):
    """Dot product over the last axis, shape ``(...)``."""
    return np.einsum("...k,...k->...", u, v)


class PairGeometry:
    """The closed-form geometry of the stance pair ``S_ij`` of a system.

    Parameters
    ----------
    system : System
        A :class:`~geogait.mechanics.systems.System` (anything with ``legs``, ``leg(k)`` and
        ``name``).
    i, j : int
        The pinned legs (1-based, ``i != j``).

    Raises
    ------
    UnknownLegError
        A leg the system does not have.
    InputRangeError
        ``i == j``.

    Examples
    --------
    >>> import geogait as gg
    >>> s = gg.four_bar().stance(1, 2)
    >>> s.pair, s.name
    ((1, 2), 'S12')
    """

    def __init__(self, system, i: int, j: int):
        if not (hasattr(system, "legs") and callable(getattr(system, "leg", None))
                and isinstance(getattr(system, "name", None), str)):
            raise ShapeInputError(
                f"system must be a geogait System (e.g. rigid_quadruped()); got "
                f"{type(system).__name__}"
            )
        for k in (i, j):
            system.leg(k)  # raises UnknownLegError
        if i == j:
            raise InputRangeError(
                f"a stance pair needs two different legs; got ({i}, {j}). Pick i != j."
            )
        self.system = system
        self.pair = (int(i), int(j))
        self.legs = (system.leg(i), system.leg(j))
        self.name = f"S{i}{j}"

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.system.name!r}, {self.pair[0]}, {self.pair[1]})"

    @cached_property
    def kernel(self) -> PairKernel:
        """The pair's plain-float :class:`~geogait.mechanics.kernel.PairKernel`, built once."""
        return PairKernel(self)

    # ------------------------------------------------------------------ geometry
    def limits(self) -> np.ndarray:
        """Swing limits of the two legs, shape ``(2, 2)`` (rows ``alpha_i``, ``alpha_j``)."""
        return np.array([self.legs[0].limits, self.legs[1].limits])

    def in_window(self, alpha) -> np.ndarray:
        """Boolean ``(...)``: shape inside both swing limits."""
        alpha = as_last(alpha, 2, "alpha")
        lim = self.limits()
        return np.all((alpha >= lim[:, 0] - WINDOW_SLACK) & (alpha <= lim[:, 1] + WINDOW_SLACK), -1)

    def check_window(self, alpha, what: str = "shape") -> None:
        """Raise :class:`~geogait.errors.SwingLimitError` unless ``alpha`` is in the swing window."""
        alpha = as_last(alpha, 2, "alpha")
        ok = self.in_window(alpha)
        if not np.all(ok):
            bad = alpha[~ok][0] if alpha.ndim > 1 else alpha
            lim = self.limits()
            raise SwingLimitError(
                f"{what} {np.array2string(bad, precision=6)} of {self.name} is outside the swing "
                f"limits alpha_{self.pair[0]} in [{lim[0, 0]:.6g}, {lim[0, 1]:.6g}], "
                f"alpha_{self.pair[1]} in [{lim[1, 0]:.6g}, {lim[1, 1]:.6g}]; "
                "choose a shape (or a shorter path) inside them."
            )

    def foot_positions(self, alpha) -> np.ndarray:
        """Pinned feet ``(p_i, p_j)`` in the body frame, shape ``(..., 2, 2)``."""
        alpha = as_last(alpha, 2, "alpha")
        return np.stack([self.legs[0].foot(alpha[..., 0]), self.legs[1].foot(alpha[..., 1])], -2)

    def _d(self, alpha):
        """``d = p_i - p_j`` and its partials ``d_i``, ``d_j`` (each ``(..., 2)``)."""
        alpha = as_last(alpha, 2, "alpha")
        li, lj = self.legs
        d = li.foot(alpha[..., 0]) - lj.foot(alpha[..., 1])
        di = li.foot_velocity_direction(alpha[..., 0])
        dj = -lj.foot_velocity_direction(alpha[..., 1])
        return d, di, dj

    def F(self, alpha) -> np.ndarray:
        r"""Squared distance of the pinned feet, :math:`F = |p_i - p_j|^2`, shape ``(...)``.

        This is the paper's eq. 3 read as the inter-foot distance (conventions C4).

        >>> import geogait as gg
        >>> float(gg.four_bar().stance(1, 2).F([0.0, 0.0]))
        16.0
        """
        d, _, _ = self._d(alpha)
        return np.einsum("...k,...k->...", d, d)

    def grad_F(self, alpha) -> np.ndarray:
        r"""Analytic gradient :math:`\nabla F = 2 (d \cdot \partial_i d, d \cdot \partial_j d)`, shape ``(..., 2)``.

        >>> import geogait as gg
        >>> s = gg.four_bar().stance(1, 2)
        >>> a, h = np.array([0.3, -0.2]), 1e-6
        >>> fd = [(s.F(a + h * e) - s.F(a - h * e)) / (2 * h) for e in np.eye(2)]
        >>> np.allclose(s.grad_F(a), fd, atol=1e-8)
        True
        """
        d, di, dj = self._d(alpha)
        return 2 * np.stack(
            [np.einsum("...k,...k->...", d, di), np.einsum("...k,...k->...", d, dj)], -1
        )

    def hess_F(self, alpha) -> np.ndarray:
        """Analytic Hessian of ``F``, shape ``(..., 2, 2)``."""
        alpha = as_last(alpha, 2, "alpha")
        d, di, dj = self._d(alpha)
        li, lj = self.legs
        # second partials: d_ii = -(p_i - h_i), d_jj = +(p_j - h_j), d_ij = 0
        dii = -(li.foot(alpha[..., 0]) - np.array(li.hip[:2]))
        djj = lj.foot(alpha[..., 1]) - np.array(lj.hip[:2])
        hii = 2 * (_dot(di, di) + _dot(d, dii))
        hjj = 2 * (_dot(dj, dj) + _dot(d, djj))
        hij = 2 * _dot(di, dj)
        return np.stack([np.stack([hii, hij], -1), np.stack([hij, hjj], -1)], -2)

    # ------------------------------------------------------------------ connection
    def jacobians(self, alpha) -> np.ndarray:
        """Both pinned feet's Jacobians on ``(xi, alpha_dot_i, alpha_dot_j)``, shape ``(..., 2, 3, 5)``.

        For the four-bar's leg 1 this is the paper's eq. 1 exactly.

        >>> import geogait as gg
        >>> J1 = gg.four_bar().stance(1, 2).jacobians([0.0, 0.0])[0]
        >>> J1.round(12) + 0.0
        array([[1., 0., 0., 0., 0.],
               [0., 1., 2., 1., 0.],
               [0., 0., 1., 1., 0.]])
        """
        alpha = as_last(alpha, 2, "alpha")
        out = np.zeros(alpha.shape[:-1] + (2, 3, 5))
        for n, leg in enumerate(self.legs):
            J = leg.jacobian(alpha[..., n])
            out[..., n, :, :3] = J[..., :3]
            out[..., n, :, 3 + n] = J[..., 3]
        return out

    def pfaffian(self, alpha) -> np.ndarray:
        """The stacked no-slip constraint ``omega = [C_xy J_i ; C_xy J_j]``, shape ``(..., 4, 5)``.

        ``omega @ (xi, alpha_dot) = 0`` whenever both feet are pinned (paper eq. 2).
        """
        J = self.jacobians(alpha)
        return np.concatenate([J[..., 0, :2, :], J[..., 1, :2, :]], -2)

    def connection(self, alpha) -> np.ndarray:
        r"""Local connection ``A`` with ``xi = -A alpha_dot``, shape ``(..., 3, 2)``.

        The paper states it in the text of Sec. II-B (unnumbered), from the Pfaffian of
        paper eq. 2.

        Examples
        --------
        >>> import geogait as gg
        >>> s = gg.rigid_quadruped().stance(1, 3)
        >>> a = np.array([0.2, -0.1]); ad = s.flow_field(a)
        >>> xi = -s.connection(a) @ ad
        >>> np.allclose(s.pfaffian(a) @ np.r_[xi, ad], 0.0)
        True
        """
        om = self.pfaffian(alpha)
        return np.linalg.pinv(om[..., :3]) @ om[..., 3:]

    def flow_field(self, alpha, on_singular: str = "raise") -> np.ndarray:
        r"""Unit flow field :math:`\Delta\alpha_F = [[0, 1], [-1, 0]]\,\nabla F / |\nabla F|`, shape ``(..., 2)``.

        This is paper eq. 4.  It is tangent to the level sets of ``F`` and circulates
        anticlockwise around a maximum of ``F``.

        Parameters
        ----------
        on_singular : {"raise", "nan"}
            At a critical point of ``F`` the field is undefined.  ``"raise"`` (default)
            raises :class:`~geogait.errors.SingularShapeError`; ``"nan"`` returns NaN there,
            for masked plots only.  Another value raises
            :class:`~geogait.errors.UnknownNameError`.

        Examples
        --------
        >>> import geogait as gg
        >>> gg.four_bar().stance(1, 2).flow_field([0.0, 0.0])  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        geogait.errors.SingularShapeError: shape [0. 0.] of S12 is a singular shape ...
        """
        if not isinstance(on_singular, str) or on_singular not in ("raise", "nan"):
            raise UnknownNameError(
                f"unknown on_singular {on_singular!r}; choose one of raise, nan"
            )
        g = self.grad_F(alpha)
        n = np.linalg.norm(g, axis=-1)
        sing = n < SINGULAR_TOL
        if np.any(sing):
            if on_singular == "raise":
                a = as_last(alpha, 2, "alpha")
                bad = a[sing][0] if a.ndim > 1 else a
                raise SingularShapeError(
                    f"shape {np.array2string(bad, precision=6)} of {self.name} is a singular shape "
                    f"(|grad F| = {n[sing].flat[0]:.3g} < {SINGULAR_TOL:g}): every limb motion slips "
                    "there. Move the shape off the critical points of F (see critical_points())."
                )
        with np.errstate(invalid="ignore", divide="ignore"):
            u = g / np.where(sing, np.nan, n)[..., None]
        return np.stack([u[..., 1], -u[..., 0]], -1)

    def flow_field_scalar(self, a) -> np.ndarray:
        """:meth:`flow_field` for one shape ``a (2,)`` in plain floats (the ODE right-hand side),
        NaN at a singular shape: :meth:`PairKernel.field1 <geogait.mechanics.kernel.PairKernel.field1>`."""
        t = self.kernel.field1(a[0], a[1])
        return np.array([np.nan, np.nan]) if t is None else np.array(t)

    def panel(self, alpha, on_singular: str = "raise") -> np.ndarray:
        r"""Stratified panel :math:`dz = -A\,\Delta\alpha_F`, rows ``(x, y, theta)``: shape ``(..., 3)``.

        This is paper eq. 9.  Moving along ``+DeltaAlpha_F`` for arc length ``ds`` accrues
        ``dz ds``; moving against it accrues ``-dz ds`` (conventions C5).

        Examples
        --------
        >>> import geogait as gg
        >>> s = gg.four_bar().stance(1, 2)
        >>> a = np.array([0.4, -0.3])
        >>> bool(np.isclose(s.panel(a)[2], -s.panel(a[::-1])[2]))
        True
        """
        return -np.einsum("...ij,...j->...i", self.connection(alpha), self.flow_field(alpha, on_singular))

    # ------------------------------------------------------------------ singular shapes
    def critical_points(self, seeds: int = 24, tol: float = NEWTON_TOL) -> list:
        """All critical points of ``F`` on the torus; see :func:`geogait.mechanics.critical.critical_points`.

        >>> import geogait as gg
        >>> cps = gg.four_bar().stance(1, 2).critical_points()
        >>> [(c.kind, round(c.F, 9), c.in_window) for c in cps if c.in_window]
        [('maximum', 16.0, True)]
        """
        return critical_points(self, seeds, tol)

    def critical_points_cached(self) -> list:
        """:meth:`critical_points` with the default settings, computed once per stance pair."""
        if getattr(self, "_critical", None) is None:
            self._critical = self.critical_points()
        return self._critical

    # ------------------------------------------------------------------ holonomy
    def check_same_level(self, alpha_a, alpha_b) -> None:
        """Raise :class:`~geogait.errors.LevelSetError` unless both shapes share a level set of ``F``."""
        fa, fb = self.F(alpha_a), self.F(alpha_b)
        bad = np.abs(fa - fb) > LEVEL_TOL * np.maximum(1.0, np.abs(fa))
        if np.any(bad):
            i = np.argwhere(np.atleast_1d(bad))[0]
            raise LevelSetError(
                f"{self.name}: the shapes lie on different level sets of F "
                f"(F = {np.atleast_1d(fa)[tuple(i)]:.12g} vs {np.atleast_1d(fb)[tuple(i)]:.12g}); "
                "a no-slip stance keeps F constant, so pick an end shape on the start's level set "
                "(for example with flow())."
            )

    def stance_displacement(self, alpha_start, alpha_end, check: bool = True) -> np.ndarray:
        r"""Exact body displacement of a stance from ``alpha_start`` to ``alpha_end``, closed form.

        Both feet stay pinned, so the body pose is a function of the shape alone
        (holonomy, :func:`geogait.mechanics.kernel.holonomy`; the book's API page states it).

        Parameters
        ----------
        alpha_start, alpha_end : array, shape (..., 2)
            End shapes on one level set of ``F``.
        check : bool
            Check that both ends are inside the swing window and on one level set.

        Returns
        -------
        z : array, shape (..., 3)
            ``(x, y, theta)`` in the starting body frame, ``theta`` in ``(-pi, pi]``.

        Examples
        --------
        >>> import geogait as gg
        >>> s = gg.four_bar().stance(1, 2)
        >>> a0 = np.array([0.5, 0.2]); a1 = s.flow(a0, -0.7)
        >>> np.allclose(s.stance_displacement(a0, a1), gg.mechanics.flows.integrate_stance(s, a0, -0.7)[1])
        True
        """
        a0 = as_last(alpha_start, 2, "alpha_start")
        a1 = as_last(alpha_end, 2, "alpha_end")
        if check:
            self.check_window(a0, "start shape")
            self.check_window(a1, "end shape")
            self.check_same_level(a0, a1)
        return holonomy(*self.kernel.frames(a0), *self.kernel.frames(a1))
