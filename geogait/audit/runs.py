"""Labelled gaits and runs under each bookkeeping: exact, emulated (the authors') or summed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geogait._arrays import as_last
from geogait.audit.emulation import (
    check_unit,
    emulated_inputs,
    emulated_sliding_displacement,
    emulated_subgait,
    library_inputs,
    reference_shape,
)
from geogait.errors import UnknownNameError
from geogait.gaits import check_gait, labelled_gaits
from geogait.gaits import (
    GAIT_PAIRS,
    TwoBeatGait,
    default_reference,
    subgait_displacement,
    turning_radius,
)
from geogait.mechanics import se2
from geogait.mechanics.systems import rigid_quadruped

__all__ = [
    "BOOKKEEPINGS", "TURNING_LABELS", "emulated_subgait_displacements",
    "emulated_cycle_displacement", "exact_cycle_displacement", "sum_cycle_displacement",
    "labelled_cycle_displacement", "GaitSequence", "gait_sequence", "speed_control_run",
    "steering_composite_run", "turning_radii", "labelled_gait_comparison", "SlideCurves",
    "slide_curves",
]

#: The three bookkeepings of a labelled gait's cycle.
BOOKKEEPINGS = ("exact", "emulated", "sum")


def _gait_parts(rec, system):
    name = rec.get("gait", "trot")
    check_gait(name, f" in record {rec!r}")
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
        (:func:`~geogait.audit.emulation.library_inputs`).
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
    u2 = check_unit("u2", u2)
    em = emulated_sliding_displacement(st, u2, d)
    em45 = emulated_sliding_displacement(st, u2, d, tol="ode45")
    lu1, lu2 = library_inputs("sliding", u2, d)
    ex = subgait_displacement(st, reference_shape(st), lu1, lu2)
    return SlideCurves(u2, em, em45, ex)
