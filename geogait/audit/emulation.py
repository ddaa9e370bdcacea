r"""The authors' bookkeeping of one subgait (conventions C8), emulated on exact integration.

The recipe, its three numbers and why they differ: the book's API page (The reproduction audit).

>>> import geogait as gg
>>> s13 = gg.rigid_quadruped().stance(1, 3)
>>> z = emulated_sliding_displacement(s13, [-0.5, 0.5], d=+1)     # Fig. 1 of the live script
>>> z.round(4) + 0.0
array([[ 0.3364, -0.8086, -0.0988],
       [ 0.3364, -0.8086,  0.0988]])
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from geogait._arrays import as_last, finite
from geogait.errors import InputRangeError, ShapeInputError, UnknownNameError
from geogait.gaits import T0

__all__ = [
    "ODE45_RTOL", "ODE45_ATOL", "ODE45_MAX_STEP_FRACTION", "RECIPES", "FullStance",
    "full_stance", "stance_window", "EmulatedSubgait", "emulated_subgait",
    "emulated_scaling_displacement", "emulated_sliding_displacement", "library_inputs",
    "emulated_inputs", "reference_shape", "check_unit",
]

#: MATLAB ode45 default relative tolerance (``RelTol``).
ODE45_RTOL = 1e-3
#: MATLAB ode45 default absolute tolerance (``AbsTol``).
ODE45_ATOL = 1e-6
#: MATLAB ode45 default ``MaxStep`` as a fraction of the integration interval.
ODE45_MAX_STEP_FRACTION = 0.1
#: The authors' two recipes: the scaling and the sliding full stance path.
RECIPES = ("scaling", "sliding")
#: The path lengths ``(t0, tpi)`` of the authors' code (the fiducial).
_T0, _TPI = T0


# ---------------------------------------------------------------------------- tolerances
def _tolerances(tol):
    """``None`` for exact integration, else ``(rtol, atol)`` of an RK45 run."""
    if isinstance(tol, str):
        if tol == "exact":
            return None
        if tol == "ode45":
            return (ODE45_RTOL, ODE45_ATOL)
        raise UnknownNameError(f"unknown tolerance preset {tol!r}; choose exact, ode45, or pass a "
                               "pair (rtol, atol) of positive numbers")
    elif np.shape(tol) == (2,):
        try:
            rtol, atol = (float(v) for v in tol)
        except (TypeError, ValueError):
            rtol = atol = np.nan
        if np.isfinite(rtol) and np.isfinite(atol) and rtol > 0 and atol > 0:
            return (rtol, atol)
    raise InputRangeError(
        f"tol must be 'exact', 'ode45' or a pair (rtol, atol) of positive numbers; got {tol!r}"
    )


def _check_d(d) -> float:
    if d not in (1, -1):
        raise InputRangeError(
            f"the flow direction d must be +1 or -1 (V = d * DeltaAlpha_F); got {d!r}. "
            "d = -1 is the forward trot's subgaits, d = +1 S13 of the lateral gaits."
        )
    return float(d)


def _check_recipe(recipe) -> str:
    if recipe not in RECIPES:
        raise UnknownNameError(f"unknown recipe {recipe!r}; choose one of {', '.join(RECIPES)}")
    return recipe


def check_unit(name, u) -> np.ndarray:
    """``u`` as a float array, or :class:`~geogait.errors.InputRangeError` outside [-1, 1]."""
    u = np.asarray(finite(u, name), float)
    if np.any(np.abs(u) > 1.0):
        bad = u[np.abs(u) > 1.0].flat[0]
        raise InputRangeError(
            f"{name} = {bad:g} is outside [-1, 1]: the authors' window must fit inside its full "
            "stance path; choose an input in [-1, 1]."
        )
    return u


# ---------------------------------------------------------------------------- full path
@dataclass(frozen=True)
class FullStance:
    r"""One full stance path of the authors' recipe, the body at the identity at its start.

    Path time ``s`` runs from 0 to ``length``; the shape at ``s`` is
    :math:`\Phi_V^{s - t_{back}}(\alpha_*)` with :math:`V = d\,\Delta\alpha_F`.

    Attributes
    ----------
    stance : StancePair
    recipe : {"scaling", "sliding"}
    d : float
    alpha_star : array, shape (2,)
    t_back : float
        Flow time from the start back to ``alpha*`` (``t0`` or ``1.5 t0``).
    length : float
        Flow time of the full path (``t0 + tpi`` or ``1.5 (t0 + tpi)``).
    tol : None or (float, float)
        None: exact; else the RK45 ``(rtol, atol)``.
    """

    stance: object
    recipe: str
    d: float
    alpha_star: np.ndarray
    t_back: float
    length: float
    tol: object
    _evaluate: object

    def shape_and_pose(self, s):
        """Shape ``(..., 2)`` and world body pose ``(..., 3)`` at path times ``s (...)``."""
        s = np.asarray(finite(s, "s"), float)
        if np.any((s < -1e-12) | (s > self.length + 1e-12)):
            raise InputRangeError(
                f"path time must lie in [0, {self.length:g}] (the full stance path); got "
                f"{s[(s < 0) | (s > self.length)].flat[0]:g}"
            )
        return self._evaluate(s)


def full_stance(stance, recipe="scaling", d=-1, alpha_star=None, t0=_T0, tpi=_TPI,
                tol="exact") -> FullStance:
    r"""The full stance path the authors integrated for one recipe.

    Parameters
    ----------
    stance : StancePair
    recipe : {"scaling", "sliding"}
    d : {-1, +1}
        Flow direction, :math:`V = d\,\Delta\alpha_F`.
    alpha_star : array, shape (2,), optional
        Reference shape; the stance's :meth:`~geogait.mechanics.stance.StancePair.reference_point` by
        default.
    t0, tpi : float
        Path lengths.
    tol : "exact", "ode45" or (rtol, atol)
        ``"exact"``: shapes from the library's level curve (DOP853, ``1e-12``) and poses
        from the closed-form holonomy.  Otherwise RK45 at those tolerances (``"ode45"``:
        MATLAB's defaults) with MATLAB's default step cap, for the flow back to the path
        start and for the path (shape and body together, ``xi = -A alpha_dot``).

    Returns
    -------
    FullStance

    Raises
    ------
    InputRangeError
        Unknown recipe, ``d`` not +-1, bad ``tol``.
    SwingLimitError
        If the full path leaves the swing limits.

    Notes
    -----
    scipy's RK45 is the Dormand-Prince 5(4) pair of MATLAB's ode45, with the same default
    ``MaxStep`` here; the two differ in the initial step and the error norm, so the
    ``"ode45"`` variant shows the size of default-tolerance errors, not MATLAB's exact
    rounding.  Paths are cached per (stance, recipe, d, alpha*, t0, tpi, tol).

    Examples
    --------
    >>> import geogait as gg
    >>> p = full_stance(gg.rigid_quadruped().stance(2, 4), "sliding")
    >>> a, g = p.shape_and_pose([0.0, p.length])
    >>> a[0].round(4) + 0.0, p.length      # the u2 = +1 stance start of S24
    (array([-1.1105,  0.0422]), 2.4000000000000004)
    """
    recipe, d = _check_recipe(recipe), _check_d(d)
    t0, tpi = float(finite(t0, "t0")), float(finite(tpi, "tpi"))
    a_star = (reference_shape(stance) if alpha_star is None
              else as_last(alpha_star, 2, "alpha_star"))
    if a_star.shape != (2,):
        raise ShapeInputError(f"alpha_star must be one shape, shaped (2,); got {a_star.shape}")
    return _full_stance(stance, recipe, d, tuple(map(float, a_star)), t0, tpi, _tolerances(tol))


@functools.lru_cache(maxsize=None)
def reference_shape(stance):
    """The stance's default reference shape, found once per stance pair (cached)."""
    # issue17: adopt the cached StancePair.reference_point
    return stance.reference_point()


@functools.lru_cache(maxsize=256)
def _full_stance(stance, recipe, d, a_star, t0, tpi, tols):
    """:func:`full_stance` on checked, hashable arguments; each path is solved once."""
    a_star = np.array(a_star)
    scale = 1.0 if recipe == "scaling" else 1.5
    t_back, length = scale * t0, scale * (t0 + tpi)
    curve = stance.level_set(a_star)
    curve.check_arc(-d * t_back, d * (length - t_back), what="full stance")
    if tols is None:
        a_begin = curve(np.array(-d * t_back))

        def evaluate(s):
            a = curve(d * (s - t_back))
            return a, stance.stance_displacement(np.broadcast_to(a_begin, a.shape), a,
                                                 check=False)
    else:
        evaluate = _rk45_path(stance, a_star, d, t_back, length, *tols)
    return FullStance(stance, recipe, d, a_star, t_back, length, tols, evaluate)


def _rk45_path(stance, a_star, d, t_back, length, rtol, atol):
    """RK45 flow back to the path start, then shape and body along the path (dense output)."""
    kw = dict(method="RK45", rtol=rtol, atol=atol)
    back = solve_ivp(lambda _s, a: -d * stance.flow_field_scalar(a), (0.0, t_back), a_star,
                     max_step=ODE45_MAX_STEP_FRACTION * t_back, **kw)

    def rhs(_s, y):
        ad = d * stance.flow_field_scalar(y[:2])
        xi = -stance.connection(y[:2]) @ ad
        c, sn = np.cos(y[4]), np.sin(y[4])
        return np.array([ad[0], ad[1], c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]])

    sol = solve_ivp(rhs, (0.0, length), np.r_[back.y[:, -1], 0.0, 0.0, 0.0], dense_output=True,
                    max_step=ODE45_MAX_STEP_FRACTION * length, **kw)

    def evaluate(s):
        y = np.moveaxis(sol.sol(np.ravel(s)), 0, -1).reshape(np.shape(s) + (5,))
        return y[..., :2], y[..., 2:]

    return evaluate


def stance_window(recipe, u, t0=_T0, tpi=_TPI):
    """Path times ``(s_a, s_b)`` of the authors' stance window on the full path.

    Parameters
    ----------
    recipe : {"scaling", "sliding"}
    u : array, shape (...)
        ``u1`` (scaling; only ``|u1|`` matters) or ``u2`` (sliding), in ``[-1, 1]``.
    t0, tpi : float

    Returns
    -------
    s_a, s_b : arrays, shape (...)

    Examples
    --------
    >>> [float(w) for w in stance_window("scaling", 0.5)]   # centred, half the full path
    [0.4, 1.2000000000000002]
    >>> [w.round(12) for w in stance_window("sliding", [1.0, -1.0])]   # the full path: 2.4
    [array([0. , 0.8]), array([1.6, 2.4])]
    """
    u = check_unit("u", u)
    if _check_recipe(recipe) == "scaling":
        mid, half = 0.5 * (t0 + tpi), 0.5 * np.abs(u) * (t0 + tpi)
        return np.asarray(mid - half), np.asarray(mid + half)
    s_a = np.asarray((1.0 - u) * 0.5 * t0)
    return s_a, np.asarray(s_a + t0 + tpi)


# ---------------------------------------------------------------------------- subgaits
@dataclass(frozen=True)
class EmulatedSubgait:
    """A subgait as the authors' code stored it.

    Attributes
    ----------
    z : array, shape (..., 3)
        The stored displacement: world-frame difference of the window's end poses
        (negated componentwise for ``u1 < 0``).
    alpha_start, alpha_end : arrays, shape (..., 2)
        Shapes at the window's start and end (for ``u1 < 0`` those of the ``|u1|`` window
        that was integrated).
    g_start, g_end : arrays, shape (..., 3)
        World body poses there, the body at the identity at the full path's start.
    window : (array, array)
        Path times ``(s_a, s_b)``.
    path : FullStance
    """

    z: np.ndarray
    alpha_start: np.ndarray
    alpha_end: np.ndarray
    g_start: np.ndarray
    g_end: np.ndarray
    window: tuple
    path: FullStance


def emulated_subgait(stance, recipe, u, d=-1, *, alpha_star=None, t0=_T0, tpi=_TPI,
                     tol="exact") -> EmulatedSubgait:
    """One subgait (or many, vectorised over ``u``) by the authors' recipe (conventions C8).

    Parameters as :func:`full_stance`, and ``u (...)``: ``u1`` for scaling, ``u2`` for
    sliding (the sliding recipe is at ``u1 = 1``).

    Returns
    -------
    EmulatedSubgait

    Examples
    --------
    >>> import geogait as gg
    >>> e = emulated_subgait(gg.rigid_quadruped().stance(1, 3), "sliding", 1.0, d=+1)
    >>> e.alpha_start.round(4) + 0.0        # published: (-0.0422, 1.11)
    array([-0.0422,  1.1105])
    """
    u = check_unit("u2" if recipe == "sliding" else "u1", u)
    path = full_stance(stance, recipe, d, alpha_star, t0, tpi, tol)
    s_a, s_b = stance_window(recipe, u, t0, tpi)
    a_a, g_a = path.shape_and_pose(s_a)
    a_b, g_b = path.shape_and_pose(s_b)
    z = g_b - g_a
    if recipe == "scaling":
        z = np.where((u < 0)[..., None], -z, z)
    return EmulatedSubgait(z, a_a, a_b, g_a, g_b, (s_a, s_b), path)


def emulated_scaling_displacement(stance, u1, d=-1, **kw) -> np.ndarray:
    """Stored displacement ``(..., 3)`` of the authors' scaling recipe at ``u1 (...)``.

    Keywords as :func:`emulated_subgait`.  At ``|u1| = 1`` the window is the whole path and
    the result is exact.

    >>> import geogait as gg
    >>> s13 = gg.rigid_quadruped().stance(1, 3)
    >>> emulated_scaling_displacement(s13, [1.0, 0.1]).round(6) + 0.0   # exact at 0.1:
    array([[-0.244297,  0.867142,  0.      ],
           [-0.01428 ,  0.111929,  0.      ]])

    (the exact displacement at ``u1 = 0.1`` is ``(-0.00036, 0.112836, 0)``: the same
    rotation and translation length, turned by the heading at the window start).
    """
    return emulated_subgait(stance, "scaling", u1, d, **kw).z


def emulated_sliding_displacement(stance, u2, d=-1, **kw) -> np.ndarray:
    """Stored displacement ``(..., 3)`` of the authors' sliding recipe at ``u2 (...)``, ``u1 = 1``.

    Keywords as :func:`emulated_subgait`.  Symmetric in ``u2`` for the trot pairs
    (``x``, ``y`` even, ``theta`` odd), like the published curve; the exact one is not.

    >>> import geogait as gg
    >>> s24 = gg.rigid_quadruped().stance(2, 4)
    >>> emulated_sliding_displacement(s24, 0.0).round(4) + 0.0
    array([0.3322, 0.8374, 0.    ])
    """
    return emulated_subgait(stance, "sliding", u2, d, **kw).z


def library_inputs(recipe, u, d):
    """The library's ``(u1, u2)`` of the stance path behind an authors' ``(recipe, u, d)``.

    The authors' window on a ``V = d DeltaAlpha_F`` path is the library's stance with
    ``u1 = -d u`` (scaling) or ``u1 = -d, u2 = -d u`` (sliding), for ``t0 = tpi``; the
    exact displacement of that stance is the exact counterpart of the emulated one.

    Returns
    -------
    u1, u2 : arrays, shape (...)

    Examples
    --------
    >>> library_inputs("sliding", 0.5, +1)      # lateral S13: the sign of u2 flips
    (array(-1.), array(-0.5))
    """
    u, d = np.asarray(finite(u, "u"), float), _check_d(d)
    if _check_recipe(recipe) == "scaling":
        return np.asarray(-d * u), np.zeros_like(u)
    return np.full_like(u, -d), np.asarray(-d * u)


# ---------------------------------------------------------------------------- labelled gaits
def emulated_inputs(rec: dict) -> tuple:
    """The authors' ``(recipe, u, d)`` of both subgaits of a labelled-gait record.

    * A gait with any slide ran through the sliding recipe (both subgaits, ``|u1| = 1``);
      ``u1 = -1`` there means the reversed flow ``d = +1`` with ``u2`` negated
      (conventions C7, the lateral gaits 11-14).
    * A gait without slides ran through the scaling recipe; ``u1 = -1`` is again the reversed
      flow (gaits 10 and 15; the result is exact either way), any other ``u1 < 0`` the
      componentwise negation of section 9.

    This is the choice that reproduces the published steering composite: the sliding recipe
    at ``u2 = 0`` is *not* exact, and using it for gaits 4, 9, 10 and 15 misses the published
    end point by about 1 (see the tests).

    Parameters
    ----------
    rec : dict
        A record of ``data/gaits.json`` (library convention).

    Returns
    -------
    tuple of two (str, float, int)

    Raises
    ------
    InputRangeError
        A sliding gait with ``|u1| != 1`` (the authors' sliding recipe fixes ``u1 = 1``).

    Examples
    --------
    >>> emulated_inputs({"u1": [-1.0, 1.0], "u2": [0.5, 0.5]})
    (('sliding', -0.5, 1), ('sliding', 0.5, -1))
    >>> emulated_inputs({"u1": [0.4, 0.4], "u2": [0.0, 0.0]})
    (('scaling', 0.4, -1), ('scaling', 0.4, -1))
    """
    u1s, u2s = (tuple(float(v) for v in rec[k]) for k in ("u1", "u2"))
    sliding = any(v != 0.0 for v in u2s)
    out = []
    for u1, u2 in zip(u1s, u2s):
        if sliding:
            if abs(u1) != 1.0:
                raise InputRangeError(
                    f"gait {rec.get('label', rec)}: the authors' sliding recipe is defined at "
                    f"|u1| = 1 only; got u1 = {u1:g} with slides {u2s}"
                )
            out.append(("sliding", u1 * u2 + 0.0, -int(u1)))
        elif u1 == -1.0:
            out.append(("scaling", 1.0, 1))
        else:
            out.append(("scaling", u1, -1))
    return tuple(out)
