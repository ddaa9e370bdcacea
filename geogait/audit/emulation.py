r"""Reproduction audit: the reference implementation's bookkeeping, emulated, against the paper.

The published numbers of the paper (read from the authors' saved MATLAB outputs,
``data/published_values.json``) are not exact SE(2) results: the authors'
code computed a subgait's displacement with its own bookkeeping (the book's conventions, C8).
This module emulates that bookkeeping on top of the library's exact integration, so that
each published reading can be set beside three numbers:

* **emulated** -- the authors' bookkeeping, with the stance integrated exactly (the
  library's level curves, DOP853 at ``rtol = atol = 1e-12``, and the closed-form
  holonomy of :meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`);
* **emulated at default tolerances** -- the same bookkeeping with every ODE solved by
  RK45 at MATLAB ode45's defaults (``RelTol = 1e-3``, ``AbsTol = 1e-6``,
  ``MaxStep = 0.1 |t_f - t_0|``);
* **exact** -- the library's own result for the same stance paths (group products,
  :class:`~geogait.gaits.subgaits.TwoBeatGait`).

The recipe (conventions C8).  Let :math:`V = d\,\Delta\alpha_F` with ``d = -1`` for
the forward trot's subgaits, ``t = (t0, tpi) = (0.8, 0.8)``, and let the body start at the
identity at the start of one *full* stance path.

* *scaling* ``u1``: the full path starts at :math:`\Phi_V^{-t_0}(\alpha_*)` and lasts
  ``t0 + tpi``; the window of flow time ``|u1| (t0 + tpi)`` centred on it is stored as the
  **world-frame difference** ``g(s_b) - g(s_a)`` of the body poses at its ends (not
  ``g(s_a)^-1 g(s_b)``), and negated componentwise for ``u1 < 0``;
* *sliding* ``u2`` (at ``|u1| = 1``): the full path starts at
  :math:`\Phi_V^{-1.5 t_0}(\alpha_*)` and lasts ``1.5 (t0 + tpi)``; the window starts at flow
  time ``(1 - u2) t0 / 2`` and lasts ``t0 + tpi``; stored as the world-frame difference;
* *composition*: per cycle ``z = z13 * z24``, ``N`` cycles ``z^N``, a sequence of gaits by
  the group product of the cycle results (:func:`gait_sequence`).

The world-frame difference is the exact displacement rotated by the body's heading at the
window start: same rotation, same length of translation, another direction.  So it is
exact exactly when the window starts where the body is at the identity (``u1 = +-1`` on a
scaling path, ``u2 = +1`` on a sliding path).

The labelled gaits of ``data/gaits.json`` are stored in the library's convention.  For
the lateral gaits (``u1_13 = -1``, gaits 10-15) the authors reversed S13's flow (``d = +1``)
instead of negating ``u1_13``, which flips the sign of ``u2_13`` (conventions C7);
:func:`emulated_inputs` maps a record to the authors' inputs, :func:`library_inputs` back.

:func:`audit_entries` compares every published reading with all three numbers and states a
verdict computed from them.  No matplotlib, no rerun.

>>> import geogait as gg
>>> s13 = gg.rigid_quadruped().stance(1, 3)
>>> z = emulated_sliding_displacement(s13, [-0.5, 0.5], d=+1)     # Fig. 1 of the live script
>>> z.round(4) + 0.0
array([[ 0.3364, -0.8086, -0.0988],
       [ 0.3364, -0.8086,  0.0988]])
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from geogait.mechanics import se2
from geogait._arrays import as_last, finite
from geogait.gaits.control import DATA_DIR, labelled_gaits
from geogait.errors import DataFileError, InputRangeError, ShapeInputError, UnknownNameError
from geogait.gaits.subgaits import (
    T0,
    TwoBeatGait,
    default_reference,
    stance_ends,
    subgait_displacement,
    turning_radius,
)
from geogait.gaits.subgaits import GAIT_PAIRS
from geogait.mechanics.systems import rigid_quadruped

__all__ = [
    "ODE45_RTOL",
    "ODE45_ATOL",
    "ODE45_MAX_STEP_FRACTION",
    "AGREEMENT",
    "PUBLISHED_PATH",
    "PROVENANCE_KEYS",
    "FullStance",
    "full_stance",
    "stance_window",
    "EmulatedSubgait",
    "emulated_subgait",
    "emulated_scaling_displacement",
    "emulated_sliding_displacement",
    "library_inputs",
    "emulated_inputs",
    "emulated_subgait_displacements",
    "emulated_cycle_displacement",
    "sum_cycle_displacement",
    "exact_cycle_displacement",
    "labelled_cycle_displacement",
    "GaitSequence",
    "gait_sequence",
    "speed_control_run",
    "steering_composite_run",
    "turning_radii",
    "labelled_gait_comparison",
    "SlideCurves",
    "slide_curves",
    "load_published",
    "last_digit",
    "verdict",
    "audit_entries",
]

#: MATLAB ode45 default relative tolerance (``RelTol``).
ODE45_RTOL = 1e-3
#: MATLAB ode45 default absolute tolerance (``AbsTol``).
ODE45_ATOL = 1e-6
#: MATLAB ode45 default ``MaxStep`` as a fraction of the integration interval.
ODE45_MAX_STEP_FRACTION = 0.1
#: Agreement asked of the emulation (issue 9): within 0.01 of each reading.
AGREEMENT = 0.01
#: ``<repo>/data/published_values.json``, the published readings with their provenance.
#:
#: :meta hide-value:
PUBLISHED_PATH = DATA_DIR / "published_values.json"
#: Optional provenance keys of a published reading (strings when present; the project's own
#: file gives all three for every entry).
PROVENANCE_KEYS = ("paper_figure", "script_figure", "how_read")
RECIPES = ("scaling", "sliding")
BOOKKEEPINGS = ("exact", "emulated", "sum")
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


def _check_unit(name, u) -> np.ndarray:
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
    a_star = (_reference_point(stance) if alpha_star is None
              else as_last(alpha_star, 2, "alpha_star"))
    if a_star.shape != (2,):
        raise ShapeInputError(f"alpha_star must be one shape, shaped (2,); got {a_star.shape}")
    return _full_stance(stance, recipe, d, tuple(map(float, a_star)), t0, tpi, _tolerances(tol))


@functools.lru_cache(maxsize=None)
def _reference_point(stance):
    """The stance's default reference shape, found once per stance pair."""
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
    u = _check_unit("u", u)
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

    Parameters
    ----------
    stance : StancePair
    recipe : {"scaling", "sliding"}
    u : array, shape (...)
        ``u1`` for scaling, ``u2`` for sliding (the sliding recipe is at ``u1 = 1``).
    d : {-1, +1}
        Flow direction ``V = d * DeltaAlpha_F``.
    alpha_star, t0, tpi, tol
        See :func:`full_stance`.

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
    u = _check_unit("u2" if recipe == "sliding" else "u1", u)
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


def _gait_parts(rec, system):
    name = rec.get("gait", "trot")
    if name not in GAIT_PAIRS:
        raise UnknownNameError(f"unknown gait {name!r} in record {rec!r}; choose one of "
                              f"{sorted(GAIT_PAIRS)}")
    system = rigid_quadruped() if system is None else system
    stances = [system.stance(*p) for p in GAIT_PAIRS[name]]
    return system, stances, default_reference(name, stances)


def emulated_subgait_displacements(rec: dict, tol="exact", system=None) -> np.ndarray:
    """Both subgaits' stored displacements of a labelled gait, shape ``(2, 3)``.

    >>> rec = labelled_gaits([6])[0]
    >>> emulated_subgait_displacements(rec).round(4) + 0.0
    array([[-0.3477,  0.725 , -0.1911],
           [ 0.3477,  0.725 , -0.1911]])
    """
    _, stances, stars = _gait_parts(rec, system)
    return np.stack([emulated_subgait(st, recipe, u, d, alpha_star=a, tol=tol).z
                     for st, a, (recipe, u, d) in zip(stances, stars, emulated_inputs(rec))])


def emulated_cycle_displacement(rec: dict, tol="exact", system=None) -> np.ndarray:
    """The authors' per-cycle displacement ``z13 * z24`` of a labelled gait, shape ``(3,)``.

    >>> rec = labelled_gaits([1])[0]
    >>> emulated_cycle_displacement(rec).round(5) + 0.0    # exact: 0.22568
    array([0.     , 0.22386, 0.     ])
    """
    za, zb = emulated_subgait_displacements(rec, tol, system)
    return se2.compose(za, zb)


def _exact_gait(rec, system):
    return TwoBeatGait(rec.get("gait", "trot"), u1=rec["u1"], u2=rec["u2"], system=system)


def exact_cycle_displacement(rec: dict, system=None) -> np.ndarray:
    """The library's exact per-cycle displacement of a labelled gait, shape ``(3,)``."""
    return _exact_gait(rec, system).net_displacement()


def sum_cycle_displacement(rec: dict, system=None) -> np.ndarray:
    """Eq. 11 read literally: the sum ``z13 + z24`` of the exact subgaits, shape ``(3,)``."""
    return _exact_gait(rec, system).sum_approximation()


def labelled_cycle_displacement(rec: dict, bookkeeping="emulated", tol="exact", system=None):
    """Per-cycle displacement ``(3,)`` of a labelled gait under one bookkeeping.

    Parameters
    ----------
    rec : dict
    bookkeeping : {"exact", "emulated", "sum"}
        The library's group product, the authors' recipe, or paper eq. 11's sum of the exact
        subgait displacements.
    tol : "exact", "ode45" or (rtol, atol)
        Used by ``"emulated"`` only.
    """
    if bookkeeping == "emulated":
        return emulated_cycle_displacement(rec, tol, system)
    if bookkeeping == "exact":
        return exact_cycle_displacement(rec, system)
    if bookkeeping == "sum":
        return sum_cycle_displacement(rec, system)
    raise UnknownNameError(
        f"unknown bookkeeping {bookkeeping!r}; choose one of {', '.join(BOOKKEEPINGS)}"
    )


@dataclass(frozen=True)
class GaitSequence:
    """Labelled gaits run in sequence, each for its cycles, sampled at the cycle ends.

    Attributes
    ----------
    labels, cycles : tuples of int, length k
    bookkeeping : str
    per_cycle : array, shape (k, 3)
        Each gait's per-cycle displacement.
    poses : array, shape (n + 1, 3)
        World body pose at the start and at the end of each of the ``n`` cycles; heading
        unwrapped.
    gait : array of int, shape (n + 1,)
        Index (0..k-1) of the gait whose cycle ends at each pose (0 for the start).
    gait_end : array, shape (k, 3)
        Pose at the end of each gait.
    """

    labels: tuple
    cycles: tuple
    bookkeeping: str
    per_cycle: np.ndarray
    poses: np.ndarray
    gait: np.ndarray
    gait_end: np.ndarray

    @property
    def end(self) -> np.ndarray:
        """Pose at the end of the sequence, shape ``(3,)``."""
        return self.gait_end[-1]


def gait_sequence(labels, bookkeeping="emulated", tol="exact", g0=None, path=None,
                  system=None) -> GaitSequence:
    """Run labelled gaits in sequence and sample the body at every cycle end.

    Cycles and gaits are chained by the group product in every bookkeeping (``"sum"``
    changes only the per-cycle displacement).

    Parameters
    ----------
    labels : iterable of int
    bookkeeping : {"exact", "emulated", "sum"}
    tol : "exact", "ode45" or (rtol, atol)
    g0 : array, shape (3,), optional
    path : str or Path, optional
        The labelled-gaits file (``data/gaits.json`` by default).

    Examples
    --------
    >>> run = gait_sequence([1, 2, 3])
    >>> run.poses.shape, run.gait_end[:, 1].round(3)       # published: 1.114, 5.41, 12.287
    ((16, 3), array([ 1.119,  5.412, 12.291]))
    """
    recs = labelled_gaits(list(labels), path)
    per = np.stack([labelled_cycle_displacement(r, bookkeeping, tol, system) for r in recs])
    g = np.zeros(3) if g0 is None else as_last(g0, 3, "g0").astype(float)
    poses, gait, ends = [g], [0], []
    for k, (r, z) in enumerate(zip(recs, per)):
        for _ in range(r["cycles"]):
            g = se2.compose(g, z)
            poses.append(g)
            gait.append(k)
        ends.append(g)
    poses = np.array(poses)
    poses[:, 2] = np.unwrap(poses[:, 2])
    return GaitSequence(tuple(r["label"] for r in recs), tuple(r["cycles"] for r in recs),
                        bookkeeping, per, poses, np.array(gait), np.array(ends))


def speed_control_run(bookkeeping="emulated", tol="exact", path=None) -> GaitSequence:
    """The Fig. 6b speed-control run: gaits 1-3, 5 cycles each, from the identity."""
    return gait_sequence(range(1, 4), bookkeeping, tol, path=path)


def steering_composite_run(bookkeeping="emulated", tol="exact", path=None) -> GaitSequence:
    """The Fig. 6f steering composite: gaits 4-15, 3 cycles each, from the identity.

    >>> steering_composite_run().end.round(2) + 0.0          # published: (19.74, 15.25)
    array([19.74, 15.25,  0.  ])
    """
    return gait_sequence(range(4, 16), bookkeeping, tol, path=path)


#: The labelled gaits that turn (Fig. 6f-g).
TURNING_LABELS = (5, 6, 7, 8, 11, 12, 13, 14)


def turning_radii(labels=TURNING_LABELS, bookkeeping="emulated", tol="exact",
                  path=None) -> np.ndarray:
    """Signed turning radii (paper eq. 16) of labelled gaits, shape ``(k,)``.

    >>> turning_radii([5, 11], "exact").round(3)
    array([-8.368, -2.981])
    """
    recs = labelled_gaits(list(labels), path)
    return np.array([float(turning_radius(labelled_cycle_displacement(r, bookkeeping, tol)))
                     for r in recs])


def labelled_gait_comparison(labels=range(4, 16), tol="exact", path=None) -> list:
    """Exact beside emulated per-cycle displacement and turning radius of labelled gaits.

    Returns
    -------
    list of dict
        One per gait: ``label``, ``role``, ``u1``, ``u2``, ``exact`` and ``emulated``
        (lists of 3), ``difference`` (emulated minus exact), ``radius_exact``,
        ``radius_emulated``, ``radius_difference`` (``inf`` radii for gaits that do not
        turn; their difference is then 0 if both are infinite).
    """
    rows = []
    for r in labelled_gaits(list(labels), path):
        ze, zm = exact_cycle_displacement(r), emulated_cycle_displacement(r, tol)
        re, rm = float(turning_radius(ze)), float(turning_radius(zm))
        rows.append({
            "label": r["label"], "role": r.get("role", ""), "u1": list(r["u1"]),
            "u2": list(r["u2"]), "exact": ze.tolist(), "emulated": zm.tolist(),
            "difference": (zm - ze).tolist(), "radius_exact": re, "radius_emulated": rm,
            "radius_difference": 0.0 if np.isinf(re) and re == rm else rm - re,
        })
    return rows


@dataclass(frozen=True)
class SlideCurves:
    """A subgait's displacement against its sliding input, emulated and exact.

    Attributes
    ----------
    u2 : array, shape (n,)
        The authors' sliding input.
    emulated, emulated_default_tol, exact : arrays, shape (n, 3)
        ``(x, y, theta)``; ``exact`` is the library's stance over the same path
        (:func:`library_inputs`).
    """

    u2: np.ndarray
    emulated: np.ndarray
    emulated_default_tol: np.ndarray
    exact: np.ndarray


def slide_curves(pair=(1, 3), d=+1, u2=np.linspace(-1.0, 1.0, 41), system=None) -> SlideCurves:
    """The S13 slide curves of the live script's Fig. 1 (lateral convention by default).

    >>> c = slide_curves(u2=[-1.0, 1.0])
    >>> c.emulated[:, 0].round(4), c.exact[:, 0].round(4)   # emulated symmetric, exact not
    (array([0.3477, 0.3477]), array([0.2037, 0.3477]))
    """
    system = rigid_quadruped() if system is None else system
    st = system.stance(*pair)
    u2 = _check_unit("u2", u2)
    em = emulated_sliding_displacement(st, u2, d)
    em45 = emulated_sliding_displacement(st, u2, d, tol="ode45")
    lu1, lu2 = library_inputs("sliding", u2, d)
    ex = subgait_displacement(st, _reference_point(st), lu1, lu2)
    return SlideCurves(u2, em, em45, ex)


# ---------------------------------------------------------------------------- audit
def load_published(path=None) -> list:
    """The entries of ``published_values.json`` (default :data:`PUBLISHED_PATH`), validated.

    Each entry has an ``id`` (str), ``what`` and ``source`` (str), a ``value`` (a number or
    a list of numbers) and, optionally, ``u2``: a list as long as ``value``, and the
    provenance strings of :data:`PROVENANCE_KEYS` (the paper's panel, the live script's
    figure, and what was read off it).

    Raises
    ------
    DataFileError
        Missing file, not JSON, no ``values`` list, or a malformed entry.

    Examples
    --------
    >>> [e["id"] for e in load_published()][:2]
    ['s13_slide_zx', 's13_slide_zy']
    """
    path = Path(PUBLISHED_PATH if path is None else path)
    try:
        doc = json.loads(path.read_text())
    except FileNotFoundError as e:
        raise DataFileError(
            f"the published values file {path} does not exist; pass the path of a readings "
            "file laid out like the repository's data/published_values.json"
        ) from e
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise DataFileError(f"the published values file {path} is not readable JSON ({e}); "
                            "restore it") from e
    vals = doc.get("values") if isinstance(doc, dict) else None
    if not isinstance(vals, list) or not vals:
        raise DataFileError(f"{path} has no non-empty list under the key 'values'; restore it")

    def num(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    seen = set()
    for e in vals:
        ok = (isinstance(e, dict) and isinstance(e.get("id"), str)
              and all(isinstance(e.get(k), str) for k in ("what", "source"))
              and all(isinstance(e.get(k, ""), str) for k in PROVENANCE_KEYS))
        v = e.get("value") if ok else None
        ok = ok and (num(v) or (isinstance(v, list) and v and all(num(x) for x in v)))
        if ok and "u2" in e:
            u = e["u2"]
            ok = (isinstance(u, list) and isinstance(v, list) and len(u) == len(v)
                  and all(num(x) for x in u))
        if not ok or e["id"] in seen:
            raise DataFileError(
                f"entry {e!r} of {path} is malformed (or its id repeats): each entry needs a "
                "unique string id, strings what and source, a number or a non-empty list of "
                "numbers as value, optionally u2, a list of numbers as long as value, and "
                "optionally the strings " + ", ".join(PROVENANCE_KEYS)
            )
        seen.add(e["id"])
    return vals


def last_digit(value):
    """Unit of the last digit of a reading (``10^-decimals``), shaped like ``value``.

    Read from the shortest decimal form of the float, so trailing zeros of the file's text
    (``1.10``) are not seen: write readings without them.

    >>> last_digit([1.114, 5.41, 12.287])
    [0.001, 0.01, 0.001]
    >>> last_digit(0.0422)
    0.0001
    """
    def unit(x):
        s = repr(float(x))
        if "e" in s or "E" in s:
            mant, ex = s.lower().split("e")
            dec = len(mant.split(".")[1]) if "." in mant else 0
            return 10.0 ** (int(ex) - dec)
        dec = len(s.split(".")[1].rstrip("0")) if "." in s else 0
        return 10.0 ** -dec
    return [unit(x) for x in value] if isinstance(value, list) else unit(value)


def _gap(a, b, unit):
    """Largest absolute gap and largest gap in units of the last digit."""
    a, b, u = (np.atleast_1d(np.asarray(x, float)) for x in (a, b, unit))
    d = np.abs(a - b)
    return float(d.max()), float((d / u).max())


def verdict(published, emulated, emulated_default_tol, exact) -> str:
    """A one-line verdict on one reading, computed from the four numbers.

    A value *matches to the last digit* when every component lies within half a unit of
    the reading's last digit (the reading is the value rounded); otherwise "within 0.01" is
    the agreement issue 9 asks of the emulation (:data:`AGREEMENT`).  The cases, in order:
    both exact and emulated match; the bookkeeping leaves the number unchanged (emulated
    equals exact to 1e-9); the emulation matches; only the ode45-tolerance emulation
    matches; exact is at least as close as the emulation; the emulation is within
    :data:`AGREEMENT`; it is not.

    Parameters
    ----------
    published, emulated, emulated_default_tol, exact : float or list of float

    Returns
    -------
    str

    Examples
    --------
    >>> v = verdict([19.74, 15.25], [19.7416, 15.2467], [19.7416, 15.2467], [19.15, 16.88])
    >>> print(v.replace(": ", ":\\n"))
    bookkeeping explains it:
    the emulation matches the reading to its last digit (exact is 1.6 away)
    >>> print(verdict(0.3328, 0.3322, 0.3322, 0.2443).replace(": ", ":\\n"))
    bookkeeping explains most of it:
    the emulation is 0.0006 from the reading (6 units of its last digit), exact 0.088
    >>> verdict(1.11, 1.1105, 1.1104, 1.1105)
    'nothing to explain: exact and emulated both match the reading to its last digit'
    """
    unit = last_digit(published)
    dm, nm = _gap(emulated, published, unit)
    _, no = _gap(emulated_default_tol, published, unit)
    dx, nx = _gap(exact, published, unit)
    same = _gap(emulated, exact, 1.0)[0] <= 1e-9
    if nm <= 0.5 and nx <= 0.5:
        return "nothing to explain: exact and emulated both match the reading to its last digit"
    if same:
        return (f"the bookkeeping does not change it (emulated = exact): both are {dm:.2g} from "
                f"the reading ({nm:.0f} units of its last digit)")
    if nm <= 0.5:
        return ("bookkeeping explains it: the emulation matches the reading to its last digit "
                f"(exact is {dx:.2g} away)")
    if no <= 0.5:
        return ("bookkeeping and default tolerances explain it: the emulation at ode45 "
                f"tolerances matches the reading to its last digit (at exact integration it is "
                f"{dm:.2g} away, exact {dx:.2g})")
    if dm >= dx:
        return (f"not explained by the bookkeeping: exact is as close or closer ({dx:.2g}) than "
                f"the emulation ({dm:.2g})")
    if dm <= AGREEMENT:
        return (f"bookkeeping explains most of it: the emulation is {dm:.1g} from the reading "
                f"({nm:.0f} units of its last digit), exact {dx:.2g}")
    return (f"not explained: the emulation misses the reading by {dm:.2g} (exact by {dx:.2g}), "
            f"more than {AGREEMENT:g}")


def _slide_component(pair, d, k):
    """Component ``k`` of a pair's sliding subgait at the entry's ``u2`` (authors' input)."""
    def emulated(entry, tol):
        st = rigid_quadruped().stance(*pair)
        return emulated_sliding_displacement(st, entry["u2"], d, tol=tol)[:, k]

    def exact(entry):
        st = rigid_quadruped().stance(*pair)
        u1, u2 = library_inputs("sliding", entry["u2"], d)
        return subgait_displacement(st, _reference_point(st), u1, u2)[:, k]

    return emulated, exact


def _slide_start(pair, d, u2=1.0):
    """Stance start shape of a pair's sliding subgait at ``u2`` (authors' input)."""
    def emulated(entry, tol):
        st = rigid_quadruped().stance(*pair)
        return emulated_subgait(st, "sliding", u2, d, tol=tol).alpha_start

    def exact(entry):
        st = rigid_quadruped().stance(*pair)
        u1, lu2 = library_inputs("sliding", u2, d)
        return stance_ends(st, _reference_point(st), u1, lu2)[0]

    return emulated, exact


#: How each published id is computed: ``id -> (emulated(entry, tol), exact(entry))``.
EVALUATORS = {
    "s13_slide_zx": _slide_component((1, 3), +1, 0),
    "s13_slide_zy": _slide_component((1, 3), +1, 1),
    "s13_slide_ztheta": _slide_component((1, 3), +1, 2),
    "s13_slide_alpha_start": _slide_start((1, 3), +1),
    "s24_slide_alpha_start": _slide_start((2, 4), -1),
    "composite_end_xy": (
        lambda entry, tol: steering_composite_run("emulated", tol).end[:2],
        lambda entry: steering_composite_run("exact").end[:2],
    ),
    "speed_boxes_y": (
        lambda entry, tol: speed_control_run("emulated", tol).gait_end[:, 1],
        lambda entry: speed_control_run("exact").gait_end[:, 1],
    ),
}


def _like(value, x):
    """``x`` as plain floats, shaped like the entry's ``value`` (a float or a list)."""
    x = np.asarray(x, float)
    if isinstance(value, list):
        if x.shape != (len(value),):
            raise DataFileError(f"an evaluator returned shape {x.shape} for a reading of "
                                f"{len(value)} numbers")
        return [float(v) for v in x]
    return float(x.reshape(-1)[0])


def audit_entries(path=None) -> list:
    """Every published reading beside the emulated, ode45-tolerance and exact values.

    Parameters
    ----------
    path : str or Path, optional
        ``published_values.json`` (default :data:`PUBLISHED_PATH`).

    Returns
    -------
    list of dict
        One per entry, in file order, with keys ``id``, ``what``, ``source``,
        ``published``, ``emulated``, ``emulated_default_tol``, ``exact`` (each shaped like
        the entry's ``value``: a float or a list of floats), ``emulated_minus_published``,
        ``emulated_default_tol_minus_published``, ``exact_minus_published``,
        ``last_digit`` and ``verdict`` (one line, from the numbers).  An id without an
        evaluator in :data:`EVALUATORS` gets None values and the verdict ``"not audited"``.

    Raises
    ------
    DataFileError
        If the file is missing or malformed.

    Examples
    --------
    >>> rows = {r["id"]: r for r in audit_entries()}
    >>> print(rows["composite_end_xy"]["verdict"].replace(": ", ":\\n"))
    bookkeeping explains it:
    the emulation matches the reading to its last digit (exact is 1.6 away)
    """
    out = []
    for e in load_published(path):
        pub = e["value"]
        row = {"id": e["id"], "what": e["what"], "source": e["source"], "published": pub}
        fns = EVALUATORS.get(e["id"])
        if fns is None:
            row.update({k: None for k in ("emulated", "emulated_default_tol", "exact",
                                          "emulated_minus_published",
                                          "emulated_default_tol_minus_published",
                                          "exact_minus_published")})
            row.update(last_digit=last_digit(pub),
                       verdict="not audited: no evaluator for this id in geogait.audit.emulation")
            out.append(row)
            continue
        em_fn, ex_fn = fns
        em, em45, ex = (_like(pub, em_fn(e, "exact")), _like(pub, em_fn(e, "ode45")),
                        _like(pub, ex_fn(e)))

        def diff(a, pub=pub):
            return _like(pub, np.asarray(a) - np.asarray(pub))

        row.update(emulated=em, emulated_default_tol=em45, exact=ex,
                   emulated_minus_published=diff(em),
                   emulated_default_tol_minus_published=diff(em45),
                   exact_minus_published=diff(ex), last_digit=last_digit(pub),
                   verdict=verdict(pub, em, em45, ex))
        out.append(row)
    return out
