r"""Pure SE(2) on arrays shaped ``(..., 3)``.

A pose is ``g = (x, y, theta)``; a body velocity (twist) is
``xi = (xi_x, xi_y, xi_theta)`` expressed in the body frame.  World motion is the
left action :math:`\dot g = g\,\hat\xi`, so over a step of constant twist
``g_next = compose(g, exp(xi * dt))`` exactly.  The net displacement of a motion
from ``g_a`` to ``g_b`` is ``relative(g_a, g_b) = inverse(g_a) * g_b``, in the
starting body frame.

Every function broadcasts over leading axes; angles are returned wrapped to
``(-pi, pi]``.

Examples
--------
>>> import numpy as np
>>> g = np.array([1.0, 0.0, np.pi / 2])
>>> np.round(compose(g, g), 12) + 0.0
array([1.        , 1.        , 3.14159265])
>>> np.allclose(compose(g, inverse(g)), 0.0)
True
"""

from __future__ import annotations

import math

import numpy as np

from geogait._arrays import as_count, as_last, finite
from geogait.errors import InputRangeError, ShapeInputError

__all__ = [
    "wrap",
    "unwind",
    "wrap_mod",
    "rot",
    "compose",
    "inverse",
    "relative",
    "act",
    "exp",
    "log",
    "adjoint",
    "power",
    "integrate",
    "identity",
]

_SMALL = 1e-4  # below this |theta| the series forms of exp/log are used
#: Most poses :func:`identity` makes at once (80 MB of float64).
MAX_POSES = 10**7


def identity(shape=()) -> np.ndarray:
    """Identity poses, shape ``shape + (3,)``.

    >>> identity()
    array([0., 0., 0.])
    """
    dims = (shape,) if isinstance(shape, (int, np.integer)) else shape
    if isinstance(dims, (str, bytes)):
        raise ShapeInputError(f"shape must be an int or a tuple of ints; got {shape!r}")
    try:
        dims = tuple(as_count(d, "shape", lo=0) for d in dims)
    except TypeError:
        raise ShapeInputError(f"shape must be an int or a tuple of ints; got {shape!r}") from None
    if math.prod(dims) > MAX_POSES:
        raise InputRangeError(
            f"identity poses of shape {dims} exceed the limit of {MAX_POSES} poses")
    return np.zeros(dims + (3,))


def wrap(theta):
    """Wrap angles to ``(-pi, pi]``.

    >>> round(float(wrap(3 * np.pi / 2)), 12)
    -1.570796326795
    """
    t = finite(theta, "theta")
    w = np.arctan2(np.sin(t), np.cos(t))
    return np.where(w == -np.pi, np.pi, w)


def unwind(x):
    """Wrap by rounding, ``x - 2 pi round(x / 2 pi)``: ``[-pi, pi]``, exact for ``|x| < pi``.

    The convention of the schedule's and the planner's plain-float kernels (their bits depend
    on it; it differs from :func:`wrap` in the last bit for some angles).  A float stays a
    float (Python's ``round``), anything else is an array (``np.round``); both round half to
    even.  No input checks: it is an inner-loop kernel.

    >>> unwind(3 * np.pi / 2) == -np.pi / 2, unwind(np.array([0.5, 7.0])).round(6)
    (True, array([0.5     , 0.716815]))
    """
    if isinstance(x, float):
        return x - 2 * math.pi * round(x / (2 * math.pi))
    x = np.asarray(x, dtype=float)
    return x - 2 * np.pi * np.round(x / (2 * np.pi))


def wrap_mod(x):
    """Wrap by the modulo, ``(x + pi) % 2 pi - pi``: ``[-pi, pi)``.

    The convention of the fast level-curve walk (``geogait.mechanics.walk``), whose bits
    depend on it.  A float stays a float, anything else is an array; no input checks.

    >>> wrap_mod(np.pi), wrap_mod(np.array([0.5, 7.0])).round(6)
    (-3.141592653589793, array([0.5     , 0.716815]))
    """
    if isinstance(x, float):
        return (x + math.pi) % (2 * math.pi) - math.pi
    return (np.asarray(x, dtype=float) + np.pi) % (2 * np.pi) - np.pi


def rot(theta) -> np.ndarray:
    """Rotation matrices ``R(theta)``, shape ``(..., 2, 2)``.

    >>> rot(np.pi / 2).round(12) + 0.0
    array([[ 0., -1.],
           [ 1.,  0.]])
    """
    t = finite(theta, "theta")
    c, s = np.cos(t), np.sin(t)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def act(g, p) -> np.ndarray:
    """Apply poses ``g (..., 3)`` to points ``p (..., 2)``: ``R(theta) p + (x, y)``.

    >>> act([1.0, 2.0, np.pi], [1.0, 0.0]).round(12) + 0.0
    array([0., 2.])
    """
    g = as_last(g, 3, "g")
    p = as_last(p, 2, "p")
    c, s = np.cos(g[..., 2]), np.sin(g[..., 2])
    return np.stack(
        [c * p[..., 0] - s * p[..., 1] + g[..., 0], s * p[..., 0] + c * p[..., 1] + g[..., 1]], -1
    )


def compose(g, h) -> np.ndarray:
    r"""Group product ``g * h`` of poses shaped ``(..., 3)``.

    Notes
    -----
    :math:`(t_g, \theta_g)(t_h, \theta_h) = (t_g + R(\theta_g) t_h, \theta_g + \theta_h)`.

    Examples
    --------
    >>> compose([0, 0, np.pi / 2], [1, 0, 0]).round(12) + 0.0
    array([0.        , 1.        , 1.57079633])
    """
    g = as_last(g, 3, "g")
    h = as_last(h, 3, "h")
    xy = act(g, h[..., :2])
    return np.concatenate([xy, wrap(g[..., 2] + h[..., 2])[..., None]], -1)


def inverse(g) -> np.ndarray:
    """Group inverse of poses ``(..., 3)``.

    >>> inverse([1.0, 0.0, np.pi / 2]).round(12) + 0.0
    array([ 0.        ,  1.        , -1.57079633])
    """
    g = as_last(g, 3, "g")
    c, s = np.cos(g[..., 2]), np.sin(g[..., 2])
    x = -(c * g[..., 0] + s * g[..., 1])
    y = -(-s * g[..., 0] + c * g[..., 1])
    return np.stack([x, y, wrap(-g[..., 2])], -1)


def relative(g_a, g_b) -> np.ndarray:
    """Net displacement ``inverse(g_a) * g_b`` from ``g_a`` to ``g_b``, in ``g_a``'s frame.

    >>> relative([1.0, 1.0, 0.0], [2.0, 1.0, 0.0])
    array([1., 0., 0.])
    """
    return compose(inverse(g_a), g_b)


def _series(theta):
    """Return ``sin(t)/t`` and ``(1 - cos t)/t`` accurate for every ``t``."""
    t = np.asarray(theta, dtype=float)
    small = np.abs(t) < _SMALL
    ts = np.where(small, 1.0, t)  # the closed forms, away from 0
    tn = np.where(small, t, 0.0)  # the series, near 0 (so no huge t is squared)
    t2 = tn * tn
    s = np.where(small, 1 - t2 / 6 + t2 * t2 / 120, np.sin(ts) / ts)
    c = np.where(small, tn / 2 - tn * t2 / 24 + tn * t2 * t2 / 720, 2 * np.sin(ts / 2) ** 2 / ts)
    return s, c


def exp(xi) -> np.ndarray:
    r"""Exponential map of body twists ``xi (..., 3)`` to poses ``(..., 3)``.

    Notes
    -----
    :math:`\exp(v, \omega) = (V(\omega) v, \omega)` with
    :math:`V = \begin{bmatrix} s & -c \\ c & s \end{bmatrix}`,
    :math:`s = \sin\omega/\omega`, :math:`c = (1-\cos\omega)/\omega`.
    The angle is wrapped to ``(-pi, pi]``.

    Examples
    --------
    >>> exp([np.pi / 2, 0.0, np.pi / 2]).round(12)
    array([1.        , 1.        , 1.57079633])
    """
    xi = as_last(xi, 3, "xi")
    w = xi[..., 2]
    s, c = _series(w)
    x = s * xi[..., 0] - c * xi[..., 1]
    y = c * xi[..., 0] + s * xi[..., 1]
    return np.stack([x, y, wrap(w)], -1)


def log(g) -> np.ndarray:
    r"""Logarithm of poses ``(..., 3)``: the twist ``xi`` with ``exp(xi) == g``.

    The rotation part is the wrapped angle, ``|xi_theta| <= pi``.

    Notes
    -----
    :math:`V^{-1}(\omega) = \begin{bmatrix} a & \omega/2 \\ -\omega/2 & a \end{bmatrix}`,
    :math:`a = (\omega/2)\cot(\omega/2)`.

    Examples
    --------
    >>> log(exp([0.3, -0.2, 0.5])).round(12)
    array([ 0.3, -0.2,  0.5])
    """
    g = as_last(g, 3, "g")
    w = wrap(g[..., 2])
    small = np.abs(w) < _SMALL
    half = np.where(small, 1.0, w / 2)
    a = np.where(small, 1 - w * w / 12 - w**4 / 720, half / np.tan(half))
    vx = a * g[..., 0] + w / 2 * g[..., 1]
    vy = -w / 2 * g[..., 0] + a * g[..., 1]
    return np.stack([vx, vy, w], -1)


def adjoint(g) -> np.ndarray:
    r"""Adjoint matrices ``Ad_g``, shape ``(..., 3, 3)``, acting on twists ``(v_x, v_y, omega)``.

    Notes
    -----
    :math:`\mathrm{Ad}_g \xi = (R v + \omega (y, -x), \omega)`, so that
    ``g * exp(xi) * inverse(g) == exp(Ad_g xi)``.

    Examples
    --------
    >>> adjoint([1.0, 2.0, 0.0]) + 0.0
    array([[ 1.,  0.,  2.],
           [ 0.,  1., -1.],
           [ 0.,  0.,  1.]])
    """
    g = as_last(g, 3, "g")
    out = np.zeros(g.shape[:-1] + (3, 3))
    out[..., :2, :2] = rot(g[..., 2])
    out[..., 0, 2] = g[..., 1]
    out[..., 1, 2] = -g[..., 0]
    out[..., 2, 2] = 1.0
    return out


def power(g, n: int) -> np.ndarray:
    """Group power ``g^n`` for an integer ``n`` (negative allowed), by repeated squaring.

    Raises :class:`~geogait.errors.ShapeInputError` for an ``n`` that is not an int (a
    fractional power of a pose is not defined here; ``2.5`` is not rounded).

    >>> power([1.0, 0.0, 0.0], 3)
    array([3., 0., 0.])
    >>> np.allclose(power([0.2, 0.1, 2 * np.pi / 5], 5), 0.0)
    True
    """
    g = as_last(g, 3, "g")
    n = as_count(n, "n", lo=None)
    if n < 0:
        g, n = inverse(g), -n
    out = np.zeros_like(g)
    base = g
    while n:
        if n & 1:
            out = compose(out, base)
        base = compose(base, base)
        n >>= 1
    return out


def integrate(xi, dt, g0=None) -> np.ndarray:
    """Integrate a piecewise-constant body-velocity path by the left action.

    Parameters
    ----------
    xi : array, shape (N, 3)
        Body twist held during each step.
    dt : float or array, shape (N,)
        Step durations.
    g0 : array, shape (3,), optional
        Starting pose (identity by default).

    Returns
    -------
    g : array, shape (N + 1, 3)
        Poses ``g_{k+1} = g_k * exp(xi_k dt_k)``; exact for piecewise-constant twists.

    Examples
    --------
    >>> integrate([[1.0, 0.0, np.pi]] * 2, 1.0)[-1].round(12) + 0.0
    array([0., 0., 0.])
    """
    xi = as_last(xi, 3, "xi")
    if xi.ndim != 2:
        raise ShapeInputError(f"xi must be shaped (N, 3), one twist per step; got {xi.shape}")
    dt = finite(dt, "dt")
    if dt.shape not in ((), xi.shape[:1]):
        raise ShapeInputError(
            f"dt must be one step duration or one per twist, shape ({xi.shape[0]},); got "
            f"shape {dt.shape}"
        )
    dt = np.broadcast_to(dt, xi.shape[:1])
    with np.errstate(over="ignore", invalid="ignore"):
        step_twists = xi * dt[:, None]
    if not np.all(np.isfinite(step_twists)):
        raise ShapeInputError("xi * dt overflows floating point; pass smaller steps or twists")
    steps = exp(step_twists)
    g = np.zeros((xi.shape[0] + 1, 3))
    if g0 is not None:
        g[0] = as_last(g0, 3, "g0")
    for k in range(xi.shape[0]):
        g[k + 1] = compose(g[k], steps[k])
    return g
