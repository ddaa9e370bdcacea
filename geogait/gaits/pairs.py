"""Two-beat gaits and their stance pairs: the one gait resolver, inputs and angle wraps.

:func:`resolve_gait` turns a gait name, a system and optional reference shapes into a
:class:`GaitParts`; :func:`check_gait` is the one "unknown gait" check (used by gaits,
design, mobility and audit).

>>> resolve_gait("trot").stances[0].pair
(1, 3)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from geogait._arrays import as_float, as_last
from geogait.errors import InputRangeError, ShapeInputError, UnknownNameError
from geogait.mechanics.systems import rigid_quadruped

__all__ = [
    "GAIT_PAIRS", "SIGMA", "T0", "REFERENCE_NEAR", "GaitParts", "check_gait", "resolve_gait",
    "default_reference", "check_inputs", "stance_arc", "broadcast_inputs", "check_stance"
]

#: The stance pairs of each two-beat gait, first and second (conventions C3).
GAIT_PAIRS = {"trot": ((1, 3), (2, 4)), "bound": ((1, 2), (3, 4)), "pace": ((2, 3), (1, 4))}
#: The slide unit: ``u2 = 1`` shifts the stance window by ``SIGMA`` in arc length.
SIGMA = 0.4
#: The fiducial path lengths ``(t0, tpi)``.
T0 = (0.8, 0.8)
#: Default reference shapes of each gait's two pairs, ``("zero_theta", start, level_of)``: the
#: theta-panel zero nearest ``start`` on the level of F through ``level_of`` (through ``start``
#: when None), found by :func:`geogait.mechanics.contours.reference_point` (why: :doc:`/api_gaits`).
REFERENCE_NEAR = {
    "trot": (("zero_theta", (0.0, 0.0), None), ("zero_theta", (0.0, 0.0), None)),
    "bound": (("zero_theta", (-0.8, -0.2), (-0.5, -0.5)),
              ("zero_theta", (0.8, 0.2), (0.5, 0.5))),
    "pace": (("zero_theta", (0.0, 0.0), None), ("zero_theta", (0.0, 0.0), None)),
}


def default_reference(name: str, stances) -> list:
    """Default reference shapes ``[alpha*_a, alpha*_b]`` of gait ``name`` (:data:`REFERENCE_NEAR`).

    >>> import geogait as gg
    >>> q = gg.rigid_quadruped()
    >>> [a.round(12) + 0.0 for a in default_reference("trot", [q.stance(1, 3), q.stance(2, 4)])]
    [array([0., 0.]), array([0., 0.])]
    """
    check_gait(name)
    stances = list(stances) if isinstance(stances, (list, tuple)) else [stances]
    if len(stances) != 2:
        raise ShapeInputError(f"a {name} has two stance pairs; got {len(stances)} stances")
    for st in stances:
        check_stance(st)
    out = []
    for (_, start, level_of), st in zip(REFERENCE_NEAR[name], stances):
        level = None if level_of is None else float(st.F(np.asarray(level_of, float)))
        out.append(st.reference_point(F_level=level, near=start))
    return out


def check_inputs(name: str, value, lo: float = -1.0, hi: float = 1.0, allow: bool = False):
    """Return ``value`` as a finite float array inside ``[lo, hi]``.

    Raises :class:`~geogait.errors.ShapeInputError` on NaN or inf and
    :class:`~geogait.errors.InputRangeError` outside ``[lo, hi]`` (unless ``allow``).

    >>> check_inputs("u1", [0.5, -1.0])
    array([ 0.5, -1. ])
    """
    v = as_float(value, name)
    if not np.all(np.isfinite(v)):
        raise ShapeInputError(
            f"{name} must be finite; got {value!r}. Inputs are real numbers in [{lo:g}, {hi:g}]."
        )
    if not allow and (np.any(v < lo) or np.any(v > hi)):
        bad = v[(v < lo) | (v > hi)].flat[0]
        raise InputRangeError(
            f"{name} = {bad:g} is outside the allowed range [{lo:g}, {hi:g}]; choose a value "
            "inside it (or pass allow_out_of_range=True to explore beyond the paper's range)."
        )
    return v


def stance_arc(u1, u2, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    """Arc lengths ``(s0, spi)`` of the stance ends from ``alpha*`` (paper eq. 14, slide unit).

    ``s0 = u1 t0 + sigma u2`` and ``spi = -u1 tpi + sigma u2``; broadcasts over arrays.

    >>> stance_arc(1.0, 0.5)
    (1.0, -0.6000000000000001)
    """
    return u1 * t0 + sigma * u2, -u1 * tpi + sigma * u2



class GaitParts(NamedTuple):
    """A resolved two-beat gait: its name, system, two stance pairs and reference shapes."""

    name: str
    system: object
    stances: list
    alpha_star: object  # two shapes, (2, 2) or a list of two (2,) arrays


def check_gait(name, where: str = "") -> str:
    """``name`` if it is a two-beat gait of :data:`GAIT_PAIRS`, else an :class:`~geogait.errors.UnknownNameError`.

    ``where`` is added to the message (e.g. ``" in record 3"``).

    >>> check_gait("trot")
    'trot'
    """
    if not isinstance(name, str) or name not in GAIT_PAIRS:
        raise UnknownNameError(
            f"unknown gait {name!r}{where}; choose one of {', '.join(sorted(GAIT_PAIRS))}"
        )
    return name


def resolve_gait(name, system=None, alpha_star=None) -> GaitParts:
    """The system, stance pairs and reference shapes of gait ``name`` (the one gait resolver).

    Parameters
    ----------
    name : {"trot", "bound", "pace"}
    system : System, optional
        A quadruped; the rigid quadruped by default.
    alpha_star : array, shape (2, 2), optional
        One reference shape per stance pair; :func:`default_reference` by default.

    Raises
    ------
    UnknownNameError, ShapeInputError, InputRangeError

    >>> parts = resolve_gait("bound")
    >>> [st.pair for st in parts.stances]
    [(1, 2), (3, 4)]
    """
    from geogait.mechanics.systems import System

    check_gait(name)
    system = rigid_quadruped() if system is None else system
    if not isinstance(system, System):
        raise ShapeInputError(
            f"system must be a geogait System (e.g. sprawled_quadruped(...)); got "
            f"{type(system).__name__}"
        )
    if system.n_legs < 4:
        raise InputRangeError(
            f"a {name} needs a quadruped (legs 1-4); {system.name} has {system.n_legs} legs"
        )
    stances = [system.stance(*p) for p in GAIT_PAIRS[name]]
    if alpha_star is None:
        alpha_star = default_reference(name, stances)
    else:
        alpha_star = as_last(alpha_star, 2, "alpha_star")
        if alpha_star.shape != (2, 2):
            raise ShapeInputError(
                f"alpha_star must be two reference shapes, one per stance pair, shape (2, 2); "
                f"got shape {alpha_star.shape}"
            )
    return GaitParts(name, system, stances, alpha_star)


def broadcast_inputs(*arrays):
    """``np.broadcast_arrays`` raising :class:`~geogait.errors.ShapeInputError` when the shapes do not fit."""
    try:
        return np.broadcast_arrays(*arrays)
    except ValueError:
        raise ShapeInputError(
            f"the input arrays do not broadcast to one shape ({[np.shape(v) for v in arrays]}); "
            "pass arrays of one shape or scalars"
        ) from None


def check_stance(stance) -> None:
    from geogait.mechanics.stance import StancePair

    if not isinstance(stance, StancePair):
        raise ShapeInputError(
            f"stance must be a StancePair (e.g. system.stance(1, 3)); got {type(stance).__name__}"
        )
