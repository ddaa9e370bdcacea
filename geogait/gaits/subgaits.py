r"""Subgaits with scaling and sliding inputs: stance ends, exact displacements, :class:`Subgait`.

A subgait of a stance pair stands from ``alpha_0`` to ``alpha_pi`` on the level curve through
its reference shape (paper eqs. 6, 10, 13, 14; conventions C6; :doc:`/api_gaits`).
:func:`stance_ends` and :func:`subgait_displacement` work on arrays of inputs at once.

>>> import geogait as gg
>>> z = subgait_displacement(gg.rigid_quadruped().stance(1, 3), [0.0, 0.0], 1.0, 0.0)
>>> bool(z[1] > 0.8 and abs(z[2]) < 0.5)
True
"""

from __future__ import annotations

import numpy as np

from geogait._arrays import as_last, as_scalar, finite
from geogait.errors import ShapeInputError, UnknownNameError
from geogait.mechanics.flows import flow, integrate_stance
from geogait.tolerances import ROTATION_ZERO
from geogait.gaits.pairs import SIGMA, T0, broadcast_inputs, check_inputs, check_stance, stance_arc

__all__ = [
    "stance_ends", "subgait_displacement", "turning_radius", "Subgait"
]

def stance_ends(stance, alpha_star, u1, u2, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    r"""Stance end shapes :math:`(\alpha_0, \alpha_\pi)` of many subgaits of one pair (paper eqs. 13-14).

    Evaluates the level curve through ``alpha_star`` (solved once, cached on the stance)
    at the end arc lengths :func:`~geogait.gaits.pairs.stance_arc` of every subgait; no ODE solve per subgait.

    Parameters
    ----------
    stance : StancePair
    alpha_star : array, shape (2,)
    u1, u2 : array, broadcastable shapes ``(...)``
        Scaling and sliding inputs (not range-checked here; see :func:`~geogait.gaits.pairs.check_inputs`).
    t0, tpi, sigma : float

    Returns
    -------
    alpha_0, alpha_pi : arrays, shape (..., 2)

    Raises
    ------
    ShapeInputError
        On NaN or inf inputs.
    SwingLimitError
        If a stance path leaves the swing limits.

    Examples
    --------
    >>> import geogait as gg
    >>> s13 = gg.rigid_quadruped().stance(1, 3)
    >>> a0, api = stance_ends(s13, [0.0, 0.0], [1.0, -1.0], 0.0)
    >>> a0.shape, bool(np.allclose(a0[0], api[1]))   # u1 -> -u1 swaps the ends
    ((2, 2), True)
    """
    check_stance(stance)
    u1, u2 = broadcast_inputs(finite(u1, "u1"), finite(u2, "u2"))
    t0, tpi, sigma = (as_scalar(v, n) for v, n in ((t0, "t0"), (tpi, "tpi"), (sigma, "sigma")))
    curve = stance.level_set(alpha_star)
    s0, spi = stance_arc(u1, u2, t0, tpi, sigma)
    curve.check_arc(s0, spi)
    return curve(s0), curve(spi)


def subgait_displacement(stance, alpha_star, u1, u2, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    """Exact displacements ``z`` of many subgaits of one pair at once (the fast evaluator).

    The stance ends of :func:`stance_ends`, then the closed-form holonomy
    (:meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`).

    Parameters and errors as :func:`stance_ends`.

    Returns
    -------
    z : array, shape (..., 3)
        ``(x, y, theta)`` per subgait, in the body frame at the start of its stance.

    Examples
    --------
    >>> import geogait as gg
    >>> s13 = gg.rigid_quadruped().stance(1, 3)
    >>> z = subgait_displacement(s13, [0.0, 0.0], [1.0, -1.0], 0.0)
    >>> np.allclose(z[1], gg.se2.inverse(z[0]), atol=1e-12)   # u1 -> -u1 reverses the stance
    True
    """
    a0, api = stance_ends(stance, alpha_star, u1, u2, t0, tpi, sigma)
    return stance.stance_displacement(a0, api, check=False)


def turning_radius(z):
    r"""Signed turning radius of paper eq. 16, :math:`r = |z_{xy}| / (2 \sin(z_\theta / 2))`.

    ``inf`` when the gait does not rotate, i.e. ``|z_theta| < 1e-12`` (numerical zero:
    exact results carry rounding errors of about 1e-13).

    Parameters
    ----------
    z : array, shape (..., 3)

    Examples
    --------
    >>> float(turning_radius([0.0, 2.0, 0.0]))
    inf
    >>> round(float(turning_radius([1.0, 1.0, np.pi / 2])), 12)
    1.0
    """
    z = as_last(z, 3, "z")
    d = np.hypot(z[..., 0], z[..., 1])
    s = 2 * np.sin(z[..., 2] / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(z[..., 2]) < ROTATION_ZERO, np.inf, d / np.where(s == 0, 1.0, s))


class Subgait:
    """One subgait of a stance pair (paper eq. 6; its stance ends by paper eqs. 10, 13, 14).

    Parameters
    ----------
    stance : StancePair
    alpha_star : array, shape (2,), optional
        Reference shape; found on the theta-panel's zero contour near the origin if omitted.
    u1, u2 : float
        Scaling and sliding inputs in ``[-1, 1]``.
    t0, tpi : float
        Path lengths (fiducial 0.8, 0.8).
    sigma : float
        Slide unit (0.4).
    allow_out_of_range : bool
        Permit inputs outside ``[-1, 1]``.

    Raises
    ------
    ShapeInputError, InputRangeError, SwingLimitError, SingularShapeError

    Examples
    --------
    >>> import geogait as gg
    >>> sg = Subgait(gg.rigid_quadruped().stance(1, 3), u1=1.0)
    >>> sg.displacement().round(6) + 0.0
    array([-0.244297,  0.867142,  0.      ])
    """

    def __init__(self, stance, alpha_star=None, u1=1.0, u2=0.0, t0=T0[0], tpi=T0[1],
                 sigma=SIGMA, allow_out_of_range=False):
        check_stance(stance)
        self.stance = stance
        self.u1, self.u2 = (check_inputs(n, v, allow=allow_out_of_range)
                            for n, v in (("u1", u1), ("u2", u2)))
        if self.u1.shape != () or self.u2.shape != ():
            raise ShapeInputError(
                f"a subgait has one scaling and one sliding input; got u1 = {u1!r}, u2 = {u2!r}"
            )
        self.u1, self.u2 = float(self.u1), float(self.u2)
        self.t0, self.tpi, self.sigma = (as_scalar(v, n)
                                         for v, n in ((t0, "t0"), (tpi, "tpi"), (sigma, "sigma")))
        self.alpha_star = (stance.reference_point() if alpha_star is None
                           else as_last(alpha_star, 2, "alpha_star"))
        self.curve = stance.level_set(self.alpha_star)
        self.s0, self.spi = stance_arc(self.u1, self.u2, self.t0, self.tpi, self.sigma)
        self.alpha_0, self.alpha_pi = stance_ends(stance, self.alpha_star, self.u1, self.u2,
                                                  self.t0, self.tpi, self.sigma)

    def __repr__(self):
        return f"Subgait({self.stance.name}, u1={self.u1:g}, u2={self.u2:g})"

    @property
    def path_length(self) -> float:
        """Signed stance arc length ``spi - s0`` (negative: against ``DeltaAlpha_F``)."""
        return self.spi - self.s0

    def displacement(self, method: str = "closed_form") -> np.ndarray:
        """Net displacement ``(x, y, theta)`` of one subgait cycle, shape ``(3,)``.

        ``method="closed_form"`` (default) uses the pinned-feet holonomy;
        ``method="ode"`` solves the flow from ``alpha_star`` and integrates the stance on
        SE(2) (the independent baseline).  Another method raises
        :class:`~geogait.errors.UnknownNameError`.
        """
        if not isinstance(method, str) or method not in ("closed_form", "ode"):
            raise UnknownNameError(f"unknown method {method!r}; choose one of closed_form, ode")
        if method == "closed_form":
            return self.stance.stance_displacement(self.alpha_0, self.alpha_pi, check=False)
        if method == "ode":
            a0 = flow(self.stance, self.alpha_star, self.s0) if self.s0 else self.alpha_star
            return integrate_stance(self.stance, a0, self.path_length)[1]
        raise UnknownNameError(f"unknown method {method!r}; choose one of closed_form, ode")

    def shape(self, tau) -> np.ndarray:
        """Reduced shape at gait phase ``tau (...)`` (any real; taken mod 2 pi): ``(..., 2)``."""
        tau = np.mod(finite(tau, "tau"), 2 * np.pi)
        frac = np.where(tau <= np.pi, tau / np.pi, (2 * np.pi - tau) / np.pi)
        return self.curve(self.s0 + frac * self.path_length)

    def in_stance(self, tau) -> np.ndarray:
        """Contact state at ``tau``: True on ``[0, pi)``, False on ``[pi, 2 pi)``."""
        return np.mod(finite(tau, "tau"), 2 * np.pi) < np.pi

    def stance_velocity(self, tau) -> np.ndarray:
        """Body velocity per unit gait phase during the stance, body frame, shape ``(..., 3)``.

        The panel along the stance path times the signed path speed:
        ``dz(alpha(tau)) * path_length / pi`` for ``tau`` in ``[0, pi]``.  Integrating its
        theta row over the stance gives the subgait's rotation exactly (rotations commute);
        the translation rows are body-frame rates and integrate to the displacement only
        when the body does not turn during the stance.
        """
        tau = finite(tau, "tau")
        return self.stance.panel(self.shape(np.clip(tau, 0.0, np.pi))) * (self.path_length / np.pi)

    def stance_pose(self, tau) -> np.ndarray:
        """Body displacement from the cycle start at phase ``tau (...)``, shape ``(..., 3)``."""
        tau = np.mod(finite(tau, "tau"), 2 * np.pi)
        s = self.s0 + np.minimum(tau, np.pi) / np.pi * self.path_length
        return self.stance.stance_displacement(self.alpha_0, self.curve(s), check=False)

