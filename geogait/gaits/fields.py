r"""Displacement fields over the input subspaces, direction gains and anisotropy (Sec. IV).

:func:`scaling_field` (Fig. 6a) and :func:`sliding_field` (Fig. 6d, 6e) on the exact
evaluator (:func:`~geogait.gaits.evaluator.cycle_displacement`; separably, by
:func:`separable_field`, where it can); :func:`direction_gains`, paper eq. 15 (Fig. 6c).

>>> f = scaling_field(grid=5)
>>> f.z.shape, float(np.abs(f.z[..., 2]).max()) < 1e-10
((5, 5, 3), True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geogait._arrays import as_count, as_last, as_pair, finite
from geogait.errors import InputRangeError, ShapeInputError, UnknownNameError
from geogait.mechanics import se2
from geogait.gaits.evaluator import cycle_displacement, subgait_pair
from geogait.gaits.model import fiducial_model
from geogait.mechanics.se2 import unwind

__all__ = [
    "Field", "input_grid", "scaling_field", "sliding_field", "separable_field",
    "direction_gains", "anisotropy", "diagonal_profile", "fit_circle", "MAX_GRID",
    "MAX_DIRECTIONS", "COLLINEAR_RTOL"
]

#: :func:`fit_circle` calls points collinear when the smallest singular value of its
#: least-squares matrix is below this fraction of the largest.
COLLINEAR_RTOL = 1e-12
#: Most grid points per axis of a field: 1001 x 1001 = 10^6 gaits (about 10 s and 0.5 GB on
#: the benchmark machine); larger grids are refused before any work is done.
MAX_GRID = 1001
#: Most directions on a circle of gains (:func:`direction_gains`, :func:`anisotropy`).
MAX_DIRECTIONS = 100_000
#: Options a field passes on to :func:`geogait.gaits.evaluator.cycle_displacement`.
_FIELD_OPTIONS = ("system", "t0", "tpi", "sigma", "alpha_star", "allow_out_of_range")


@dataclass(frozen=True)
class Field:
    """A displacement field on a grid of two inputs.

    Attributes
    ----------
    subspace : {"scaling", "sliding"}
    gait : str
    a, b : array, shape (n, n)
        The two inputs (``indexing="ij"``: ``a`` varies along axis 0).
    z : array, shape (n, n, 3)
        Net displacement per cycle, exact group product.
    z_sum : array, shape (n, n, 3)
        The paper's sum reading ``z_a + z_b``, for comparison.
    fixed : tuple of float
        The inputs held fixed (slides for a scaling field, scalings for a sliding field).
    """

    subspace: str
    gait: str
    a: np.ndarray
    b: np.ndarray
    z: np.ndarray
    z_sum: np.ndarray
    fixed: tuple


def input_grid(grid):
    """The values of one input axis: ``grid`` points on [-1, 1] (an int), or the checked values
    given (1-D, finite).

    >>> input_grid(3).tolist()
    [-1.0, 0.0, 1.0]
    """
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, (bool, np.bool_)):
        return np.linspace(-1.0, 1.0, as_count(grid, "grid (points per axis)", lo=2, hi=MAX_GRID))
    g = finite(grid, "grid")
    if g.ndim != 1:
        raise ShapeInputError(
            f"grid must be an int or a 1-D array of input values; got shape {g.shape}"
        )
    if not 2 <= g.size <= MAX_GRID:
        raise InputRangeError(
            f"grid must have between 2 and {MAX_GRID} input values; got {g.size}")
    return g


def _check_options(kw) -> None:
    unknown = sorted(set(kw) - set(_FIELD_OPTIONS))
    if unknown:
        raise UnknownNameError(
            f"unknown option {unknown[0]!r}; choose among {', '.join(_FIELD_OPTIONS)}")


def scaling_field(gait: str = "trot", grid=41, u2=(0.0, 0.0), **kw) -> Field:
    """Net displacement over the scaling subspace ``(u1_a, u1_b)`` in ``[-1, 1]^2`` (Fig. 6a).

    Parameters
    ----------
    gait : str
    grid : int or array, shape (n,)
        Points per axis, or the input values themselves.
    u2 : pair of float
        Fixed slides.
    **kw
        Passed to :func:`geogait.gaits.evaluator.cycle_displacement` (``system``, ``t0``, ...).

    Notes
    -----
    Over this subspace subgait ``a`` depends only on ``u1_a`` and subgait ``b`` only on
    ``u1_b``, so with the fiducial parameters (no ``**kw``) and inputs in ``[-1, 1]`` the
    field is computed separably (:func:`geogait.gaits.fields.separable_field`: ``2 n`` subgait
    evaluations and one group product per point, the same numbers to about 1e-15);
    otherwise every grid point's two subgaits are evaluated.
    """
    _check_options(kw)
    u2 = as_pair(u2, "u2")
    g = input_grid(grid)
    slides = finite(u2, "u2")
    if not kw and slides.shape == (2,) and max(np.abs(g).max(), np.abs(slides).max()) <= 1.0:
        return separable_field(gait, "scaling", g, fixed=tuple(map(float, slides)))
    A, B = np.meshgrid(g, g, indexing="ij")
    za, zb = subgait_pair(gait, A, B, u2[0], u2[1], **kw)
    return Field("scaling", gait, A, B, se2.compose(za, zb), za + zb, tuple(map(float, u2)))


def sliding_field(gait: str = "trot", u1=(1.0, 1.0), grid=41, **kw) -> Field:
    """Net displacement over the sliding subspace ``(u2_a, u2_b)`` for fixed scalings (Fig. 6d/6e).

    Parameters as in :func:`scaling_field`, with ``u1`` the fixed scalings.
    """
    _check_options(kw)
    u1 = as_pair(u1, "u1")
    g = input_grid(grid)
    A, B = np.meshgrid(g, g, indexing="ij")
    za, zb = subgait_pair(gait, u1[0], u1[1], A, B, **kw)
    return Field("sliding", gait, A, B, se2.compose(za, zb), za + zb, tuple(map(float, u1)))


def diagonal_profile(field: Field, sign: int = 1):
    """Net rotation per cycle along a diagonal of a field's input square (Fig. 6d/6e).

    Picks the grid points with ``a = sign * b`` (``sign=+1``: the diagonal, equal inputs;
    ``sign=-1``: the anti-diagonal, opposite inputs) and orders them by ``a``.

    Parameters
    ----------
    field : Field
        A field on a square grid, ``a`` and ``b`` shaped ``(n, n)``.
    sign : {1, -1}

    Returns
    -------
    u : array, shape (m,)
        The first input ``a`` on the diagonal, increasing (``m = n`` on a symmetric grid).
    theta : array, shape (m,)
        Net rotation per cycle there, ``field.z[..., 2]``.

    Examples
    --------
    >>> f = sliding_field(grid=5)
    >>> u, th = diagonal_profile(f, -1)
    >>> u.tolist(), bool(th[0] * th[-1] < 0)  # opposite slides turn the body, left vs right
    ([-1.0, -0.5, 0.0, 0.5, 1.0], True)
    """
    if not isinstance(field, Field):
        raise ShapeInputError(f"field must be a Field; got {type(field).__name__}")
    if isinstance(sign, (bool, np.bool_)) or not isinstance(sign, (int, float, np.number)) \
            or sign not in (1, -1):
        raise InputRangeError(f"sign must be +1 or -1; got {sign!r}")
    m = np.isclose(field.a, sign * field.b)
    order = np.argsort(field.a[m])
    return field.a[m][order], field.z[..., 2][m][order]


def fit_circle(xy):
    r"""Least-squares circle through planar points: ``(center (2,), radius)``.

    An algebraic (Kasa) fit, used to cross-check a steering gait's turning radius
    against the points its body reaches at the end of each cycle.  Exact for points on
    one circle (three or more, not all on a line).

    Parameters
    ----------
    xy : array, shape (k, 2)
        At least three points, not collinear.

    Returns
    -------
    center : array, shape (2,)
    radius : float

    Raises
    ------
    ShapeInputError
        Points not shaped ``(k, 2)``, or NaN/inf among them.
    InputRangeError
        Fewer than three points, or collinear points (no finite circle).

    Notes
    -----
    A circle with center :math:`c` and radius :math:`r` satisfies
    :math:`|p|^2 = 2\, c \cdot p + (r^2 - |c|^2)`, which is linear in
    :math:`(c, r^2 - |c|^2)`; the fit solves it in the least-squares sense, on the points
    centred on their bounding box and scaled to it (so that neither huge nor tiny
    coordinates overflow or lose the fit to rounding).

    Examples
    --------
    >>> t = np.linspace(0.0, 2.0, 5)
    >>> c, r = fit_circle(np.c_[1.0 + 2.0 * np.cos(t), -3.0 + 2.0 * np.sin(t)])
    >>> c.round(10) + 0.0, round(r, 10)
    (array([ 1., -3.]), 2.0)
    """
    p = as_last(xy, 2, "xy")
    if p.ndim != 2:
        raise ShapeInputError(f"xy must be points shaped (k, 2); got shape {p.shape}")
    if len(p) < 3:
        raise InputRangeError(f"a circle needs at least 3 points; got {len(p)}")
    lo, hi = p.min(0), p.max(0)
    mid = lo / 2 + hi / 2
    scale = float(np.max(hi / 2 - lo / 2))
    collinear = InputRangeError("the points are collinear (or coincide): no circle through them")
    if not scale > 0:
        raise collinear
    q = (p - mid) / scale
    A = np.c_[2 * q, np.ones(len(q))]
    try:
        sol, _, rank, sv = np.linalg.lstsq(A, (q ** 2).sum(1), rcond=None)
    except np.linalg.LinAlgError:  # pragma: no cover - q is finite and of order 1
        raise collinear from None
    r2 = sol[2] + sol[:2] @ sol[:2]
    if rank < 3 or sv[-1] <= COLLINEAR_RTOL * sv[0] or not r2 > 0:
        raise collinear
    center, radius = mid + scale * sol[:2], scale * float(np.sqrt(r2))
    if not (np.all(np.isfinite(center)) and np.isfinite(radius)):
        raise InputRangeError(
            "the circle through these points is too large to represent in floating point")
    return center, radius


def direction_gains(a: float, n: int = 72) -> np.ndarray:
    r"""Circular scaling gains of paper eq. 15, :math:`a(\cos\delta, \sin\delta)`.

    The gains are :math:`(u_1^{13}, u_1^{24})` of a trot.

    Returns
    -------
    delta : array, shape (n,)
    u1 : array, shape (n, 2)

    Examples
    --------
    >>> d, u = direction_gains(0.4, 4)
    >>> np.abs(u.round(12)).tolist()
    [[0.4, 0.0], [0.0, 0.4], [0.4, 0.0], [0.0, 0.4]]
    """
    a = _radius(a)
    if not 0 <= a <= 1:
        raise InputRangeError(
            f"the gain radius a = {a:g} must be in [0, 1] so that the inputs stay in [-1, 1]"
        )
    n = as_count(n, "n (directions)", lo=1, hi=MAX_DIRECTIONS)
    delta = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return delta, a * np.stack([np.cos(delta), np.sin(delta)], -1)


def _radius(a) -> float:
    v = finite(a, "a")
    if v.shape != ():
        raise ShapeInputError(f"the gain radius a must be one number; got {a!r}")
    return float(v)


def anisotropy(gait: str = "trot", a: float = 1.0, n: int = 360, **kw) -> dict:
    """Translational anisotropy on the circle of gains of radius ``a``.

    Returns the largest ``|z_y|`` and ``|z_x|`` reached, their ratio, and the
    displacement around the circle.  ``n >= 4`` directions, so that the circle is
    sampled on both axes of the gain plane.

    >>> r = anisotropy(a=0.7, n=36)
    >>> bool(r["ratio"] > 1)
    True
    """
    a = _radius(a)
    if not 0 < a <= 1:
        raise InputRangeError(
            f"the gain radius a = {a:g} must be in (0, 1] for an anisotropy ratio"
        )
    n = as_count(n, "n (directions)", lo=4, hi=MAX_DIRECTIONS)
    _check_options(kw)
    delta, u = direction_gains(a, n)
    z = cycle_displacement(gait, u[:, 0], u[:, 1], **kw)
    ymax, xmax = float(np.abs(z[:, 1]).max()), float(np.abs(z[:, 0]).max())
    if not xmax > 0:
        raise InputRangeError(
            f"the {gait} moves no sideways distance on this circle of gains, so the anisotropy "
            "ratio is undefined; choose another gait or radius")
    return {"a": a, "delta": delta, "z": z, "max_abs_x": xmax, "max_abs_y": ymax,
            "ratio": ymax / xmax}




def separable_field(gait="trot", subspace="scaling", grid=201, fixed=None, model=None):
    """A displacement field over one input subspace, computed subgait by subgait.

    Over the scaling subspace (fixed slides) subgait ``a`` depends only on ``u1_a`` and
    subgait ``b`` only on ``u1_b``; over the sliding subspace (fixed scalings) on ``u2_a``
    and ``u2_b``.  So an ``n x n`` field needs ``2 n`` exact subgait evaluations
    (:meth:`GaitModel.subgaits`) and one group product per grid point.  Same result as
    :func:`geogait.gaits.fields.scaling_field` / :func:`~geogait.gaits.fields.sliding_field` (to about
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
    geogait.gaits.fields.Field

    Examples
    --------
    >>> f = separable_field("trot", grid=5)
    >>> g = __import__("geogait.gaits.control").gaits.control.scaling_field("trot", grid=5)
    >>> bool(np.allclose(f.z, g.z, atol=1e-13))
    True
    """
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
        model = fiducial_model(gait)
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
    z[..., 2] = unwind(th)
    A, B = np.meshgrid(g, g, indexing="ij")
    return Field(subspace, gait, A, B, z, za[:, None, :] + zb[None, :, :], (fa, fb))


