r"""Leg modules and the planar sprawled systems built from them.

A leg ``k`` is a hip frame ``(h_x, h_y, phi_k)`` in the body frame, a length
``L_k`` and swing limits on its angle ``alpha_k`` (measured anticlockwise from the
hip frame's x axis).  Its foot sits at

.. math:: p_k = (h_x, h_y) + L_k (\cos(\phi_k + \alpha_k), \sin(\phi_k + \alpha_k)),

with foot-frame orientation :math:`\phi_k + \alpha_k` (conventions C1).

Two fiducial systems come ready made: :func:`four_bar` (Sec. II of the paper)
and :func:`rigid_quadruped` (Sec. III-A).  :func:`sprawled_quadruped` builds any
other planar sprawled quadruped.

>>> quad = rigid_quadruped()
>>> quad.foot_positions([0, 0, 0, 0])
array([[ 2.,  1.],
       [-2.,  1.],
       [-2., -1.],
       [ 2., -1.]])
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from geogait._arrays import as_float, as_last, finite
from geogait.errors import InputRangeError, ShapeInputError, UnknownLegError
from geogait.mechanics.stance import StancePair

__all__ = ["Leg", "System", "four_bar", "rigid_quadruped", "sprawled_quadruped"]


@dataclass(frozen=True)
class Leg:
    """One leg module.

    Parameters
    ----------
    hip : tuple of 3 floats
        Hip frame ``(h_x, h_y, phi)`` in the body frame.
    length : float
        Leg length ``L > 0``.
    limits : tuple of 2 floats
        Swing limits ``(lo, hi)`` on ``alpha``, radians, ``lo < hi``.

    Raises
    ------
    ShapeInputError
        A hip that is not three numbers, or a NaN/inf entry.
    InputRangeError
        A length ``<= 0``, or limits with ``lo >= hi``.

    Examples
    --------
    >>> leg = Leg((1.0, 0.0, 0.0))
    >>> leg.foot(0.0)
    array([2., 0.])
    """

    hip: tuple
    length: float = 1.0
    limits: tuple = (-np.pi / 2, np.pi / 2)

    def __post_init__(self):
        hip = tuple(float(v) for v in finite(self.hip, "hip").reshape(-1))
        if len(hip) != 3:
            raise ShapeInputError(f"hip must be (h_x, h_y, phi); got {self.hip!r}")
        length = finite(self.length, "length")
        if length.shape != ():
            raise ShapeInputError(f"length must be one number; got {self.length!r}")
        length = float(length)
        if length <= 0:
            raise InputRangeError(f"leg length must be positive; got {length}")
        lim = finite(self.limits, "limits")
        if lim.shape != (2,):
            raise ShapeInputError(f"limits must be (lo, hi); got {self.limits!r}")
        lo, hi = (float(v) for v in lim)
        if not lo < hi:
            raise InputRangeError(f"swing limits must satisfy lo < hi; got {(lo, hi)}")
        object.__setattr__(self, "hip", hip)
        object.__setattr__(self, "length", length)
        object.__setattr__(self, "limits", (lo, hi))

    def foot(self, alpha) -> np.ndarray:
        """Foot positions in the body frame for swing angles ``alpha (...)``: shape ``(..., 2)``."""
        a = finite(alpha, "alpha") + self.hip[2]
        return np.stack(
            [self.hip[0] + self.length * np.cos(a), self.hip[1] + self.length * np.sin(a)], -1
        )

    def foot_velocity_direction(self, alpha) -> np.ndarray:
        """``d p / d alpha`` in the body frame, shape ``(..., 2)``."""
        a = finite(alpha, "alpha") + self.hip[2]
        return self.length * np.stack([-np.sin(a), np.cos(a)], -1)

    def jacobian(self, alpha) -> np.ndarray:
        r"""Foot-frame velocity Jacobian, shape ``(..., 3, 4)``.

        Columns are ``(xi_x, xi_y, xi_theta, alpha_dot)``; rows are the foot frame's
        ``(x, y, theta)`` velocity in the foot frame.  For the hip ``(1, 0, 0)`` with
        ``L = 1`` this is the paper's eq. 1 without its zero last column.

        Notes
        -----
        With foot position ``p`` and foot angle :math:`\psi = \phi + \alpha`:
        the body-velocity block is
        :math:`[R(\psi)^T \mid R(\psi)^T (-p_y, p_x)^T;\ 0\ 0\ 1]`, and the swing
        column is ``(0, L, 1)``.

        Examples
        --------
        >>> a = 0.3
        >>> J = Leg((1.0, 0.0, 0.0)).jacobian(a)
        >>> paper = [[np.cos(a), np.sin(a), np.sin(a), 0],
        ...          [-np.sin(a), np.cos(a), np.cos(a) + 1, 1], [0, 0, 1, 1]]
        >>> np.allclose(J, paper)
        True
        """
        alpha = finite(alpha, "alpha")
        psi = alpha + self.hip[2]
        p = self.foot(alpha)
        c, s = np.cos(psi), np.sin(psi)
        J = np.zeros(alpha.shape + (3, 4))
        J[..., 0, 0], J[..., 0, 1] = c, s
        J[..., 1, 0], J[..., 1, 1] = -s, c
        J[..., 0, 2] = -c * p[..., 1] + s * p[..., 0]
        J[..., 1, 2] = s * p[..., 1] + c * p[..., 0]
        J[..., 2, 2] = 1.0
        J[..., 1, 3] = self.length
        J[..., 2, 3] = 1.0
        return J


@dataclass(frozen=True)
class System:
    """A planar sprawled system: named legs numbered from 1.

    Parameters
    ----------
    legs : tuple of Leg
        Leg ``k`` is ``legs[k - 1]``.
    name : str
        A label used in figures and recordings.
    body_outline : array, shape (M, 2), optional
        Polygon of the body in the body frame, for drawing only.

    Notes
    -----
    Stance pairs are cached on the system, so ``system.stance(1, 3)`` always returns the
    same object and level curves solved once are reused.

    Examples
    --------
    >>> fb = four_bar()
    >>> fb.n_legs, fb.stance(1, 2).pair
    (2, (1, 2))
    """

    legs: tuple
    name: str = "system"
    body_outline: tuple = field(default=None, compare=False)

    @property
    def n_legs(self) -> int:
        return len(self.legs)

    def leg(self, k: int) -> Leg:
        """Leg ``k`` (1-based); :class:`UnknownLegError` when there is no such leg.

        A leg number is an int: ``1.0`` and ``True`` are not leg numbers.
        """
        if (isinstance(k, (bool, np.bool_)) or not isinstance(k, (int, np.integer))
                or not 1 <= k <= self.n_legs):
            raise UnknownLegError(
                f"{self.name} has legs 1..{self.n_legs}; got leg {k!r}. Pick one of "
                f"{list(range(1, self.n_legs + 1))}."
            )
        return self.legs[k - 1]

    def foot_positions(self, alpha) -> np.ndarray:
        """Feet in the body frame for a full shape ``alpha (..., n_legs)``: ``(..., n_legs, 2)``."""
        alpha = as_last(alpha, self.n_legs, "alpha")
        return np.stack([leg.foot(alpha[..., k]) for k, leg in enumerate(self.legs)], -2)

    def limits(self) -> np.ndarray:
        """Swing limits, shape ``(n_legs, 2)``."""
        return np.array([leg.limits for leg in self.legs])

    def stance(self, i: int, j: int):
        """The stance pair ``S_ij`` (feet i, j pinned), a :class:`~geogait.mechanics.stance.StancePair`.

        Raises :class:`~geogait.errors.UnknownLegError` for a leg the system does not have
        and :class:`~geogait.errors.InputRangeError` when ``i == j``.
        """
        self.leg(i), self.leg(j)  # raise UnknownLegError before the cache is consulted
        cache = self.__dict__.setdefault("_stances", {})
        key = (int(i), int(j))
        if key not in cache:
            cache[key] = StancePair(self, i, j)
        return cache[key]


def four_bar(length: float = 1.0, half_body: float = 1.0, limits=(-np.pi / 2, np.pi / 2)) -> System:
    """The Sec. II four-bar: hips at ``(half_body, 0, 0)`` and ``(-half_body, 0, pi)``.

    The fiducial values give a body link 2 long and legs 1 long.  One system per set of
    arguments (cached), so its stance pairs and their level curves are shared.

    >>> four_bar().foot_positions([0.0, 0.0]).round(12) + 0.0
    array([[ 2.,  0.],
           [-2.,  0.]])
    """
    length = finite(length, "length")
    half_body = finite(half_body, "half_body")
    lim = finite(limits, "limits")
    if length.shape != () or half_body.shape != () or lim.shape != (2,):
        raise ShapeInputError(
            f"four_bar needs one length, one half_body and limits (lo, hi); got {length!r}, "
            f"{half_body!r}, {limits!r}"
        )
    return _four_bar(float(length), float(half_body), (float(lim[0]), float(lim[1])))


@functools.lru_cache(maxsize=None)
def _four_bar(length: float, half_body: float, limits: tuple) -> System:
    legs = (
        Leg((half_body, 0.0, 0.0), length, limits),
        Leg((-half_body, 0.0, np.pi), length, limits),
    )
    outline = ((-half_body, 0.0), (half_body, 0.0))
    return System(legs, "four-bar", outline)


def sprawled_quadruped(
    hips=((1.0, 1.0, 0.0), (-1.0, 1.0, np.pi), (-1.0, -1.0, np.pi), (1.0, -1.0, 0.0)),
    lengths=(1.0, 1.0, 1.0, 1.0),
    limits=(-np.pi / 2, np.pi / 2),
    name: str = "sprawled quadruped",
) -> System:
    """Any planar sprawled quadruped, legs numbered front-right, front-left, rear-left, rear-right.

    Parameters
    ----------
    hips : 4 tuples ``(h_x, h_y, phi)``
        Hip frames in the body frame (+y forward, +x right).
    lengths : float or 4 floats
        Leg lengths.
    limits : (lo, hi) or 4 of them
        Swing limits.

    Raises
    ------
    ShapeInputError
        Hips, lengths or limits of the wrong shape, or NaN/inf entries.
    InputRangeError
        A length ``<= 0``, or limits with ``lo >= hi``.

    Examples
    --------
    >>> q = sprawled_quadruped(lengths=(1, 1, 1.5, 1.5))   # longer hind legs
    >>> q.foot_positions([0, 0, 0, 0])[2]
    array([-2.5, -1. ])
    """
    hips = as_float(hips, "hips")
    if hips.shape != (4, 3):
        raise ShapeInputError(f"hips must be 4 hip frames (h_x, h_y, phi); got shape {hips.shape}")
    lengths = as_float(lengths, "lengths")
    try:
        lengths = np.broadcast_to(lengths, (4,))
    except ValueError:
        raise ShapeInputError(
            f"lengths must be one number or 4 of them; got shape {lengths.shape}"
        ) from None
    lim = as_float(limits, "limits")
    lim = np.broadcast_to(lim, (4, 2)) if lim.shape == (2,) else lim
    if lim.shape != (4, 2):
        raise ShapeInputError(f"limits must be (lo, hi) or 4 of them; got shape {lim.shape}")
    legs = tuple(Leg(tuple(h), float(L), tuple(li)) for h, L, li in zip(hips, lengths, lim))
    xs, ys = hips[:, 0], hips[:, 1]
    outline = tuple(zip(xs, ys))
    return System(legs, name, outline)


@functools.lru_cache(maxsize=None)
def rigid_quadruped() -> System:
    """The Sec. III-A fiducial rigid quadruped (conventions C2).

    Hips at ``(+-1, +-1)``, hips 2 and 3 rotated by pi so that ``alpha = 0`` points
    every leg laterally outward; legs 1 long; swing limits ``+-pi/2``.

    >>> rigid_quadruped().leg(2).hip
    (-1.0, 1.0, 3.141592653589793)
    """
    return sprawled_quadruped(name="rigid quadruped")
