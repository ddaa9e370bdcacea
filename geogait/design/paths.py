"""Named reference paths (one target pose per cycle) and tracking errors against them.

>>> reference_path("circle").poses.shape
(41, 3)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geogait._arrays import as_last
from geogait.errors import InputRangeError, ShapeInputError, UnknownNameError
from geogait.mechanics import se2

__all__ = [
    "PATH_NAMES", "ReferencePath", "reference_path", "tracking_errors"
]

#: The named reference paths of :func:`reference_path` and their default number of cycles.
PATH_NAMES = {"circle": 40, "figure8": 64, "lane_change": 18, "parallel_park": 12}


@dataclass(frozen=True)
class ReferencePath:
    """A reference path: one target pose per cycle, and a dense copy to measure errors against.

    Attributes
    ----------
    name : str
    poses : array, shape (N + 1, 3)
        Target body poses at the cycle ends; ``poses[0]`` is the start (the identity for
        the named paths), heading unwrapped.
    dense : array, shape (M, 3)
        The same path sampled finely (for cross-track errors).
    dense_cycle : array, shape (M,)
        The (fractional) cycle index of each dense sample, increasing from 0 to N.
    """

    name: str
    poses: np.ndarray
    dense: np.ndarray
    dense_cycle: np.ndarray

    @property
    def cycles(self) -> int:
        return len(self.poses) - 1

    @classmethod
    def from_poses(cls, poses, name: str = "poses") -> "ReferencePath":
        """A reference path through given cycle-end poses ``(N + 1, 3)``, ``N >= 1``.

        >>> ReferencePath.from_poses([[0, 0, 0], [0, 1, 0], [0, 2, 0]]).cycles
        2
        """
        p = as_last(poses, 3, "poses")
        if p.ndim != 2 or len(p) < 2:
            raise ShapeInputError(f"poses must be shaped (N + 1, 3) with N >= 1; got {p.shape}")
        p = p.copy()
        p[:, 2] = np.unwrap(p[:, 2])
        return cls(name, p, p, np.arange(len(p), dtype=float))


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x ** 3 * (10 - 15 * x + 6 * x * x)


def _path_geometry(name):
    """Dense positions ``(K, 2)``, and headings ``(K,)`` or None (tangent), for ``tau`` in [0, 1]."""
    tau = np.linspace(0.0, 1.0, 20001)
    if name == "circle":  # radius 6, anticlockwise (turning left), one lap
        R = 6.0
        a = 2 * np.pi * tau
        return np.stack([R * np.cos(a), R * np.sin(a)], -1), None, True
    if name == "figure8":  # two circles of radius 6 touching at the start: left lap, right lap
        R, a = 6.0, 4 * np.pi * tau
        left = np.stack([R * np.cos(a) - R, R * np.sin(a)], -1)
        right = np.stack([R - R * np.cos(a), R * np.sin(a)], -1)
        return np.where((tau <= 0.5)[:, None], left, right), None, True
    if name == "lane_change":  # 18 forward, 2 to the left between 4 and 14
        y = 18.0 * tau
        return np.stack([-2.0 * _smoothstep((y - 4.0) / 10.0), y], -1), None, True
    if name == "parallel_park":  # 2.5 to the right, dipping 0.5 back, heading fixed
        s = _smoothstep(tau)
        return np.stack([2.5 * s, -0.5 * np.sin(np.pi * s)], -1), np.zeros_like(tau), False
    raise UnknownNameError(
        f"unknown reference path {name!r}; choose one of {sorted(PATH_NAMES)} or pass the "
        "poses, shaped (N + 1, 3)")


def reference_path(name, cycles: int | None = None) -> ReferencePath:
    """A named reference path, one pose per cycle, starting at the identity pose.

    * ``circle`` -- one anticlockwise lap of radius 6, heading along the path;
    * ``figure8`` -- two laps of radius 6 that touch at the start, first turning left, then
      right, heading along the path;
    * ``lane_change`` -- 18 forward with a smooth 2 shift to the left (between 4 and 14);
    * ``parallel_park`` -- a sideways parking manoeuvre: 2.5 to the right while dipping 0.5
      backward, heading fixed (the body only translates).

    The body's forward axis is +y (conventions C2), so heading along a path of
    direction ``phi`` means ``theta = phi - pi/2``.  Paths that follow their tangent are
    traversed at constant speed; the parking manoeuvre starts and stops smoothly.

    Parameters
    ----------
    name : str or array, shape (N + 1, 3)
        A name of :data:`PATH_NAMES`, or the poses themselves.
    cycles : int, optional
        Cycles to traverse it in (default :data:`PATH_NAMES`); ignored for given poses.

    Raises
    ------
    UnknownNameError
        For an unknown name.

    Examples
    --------
    >>> p = reference_path("circle")
    >>> p.cycles, bool(np.allclose(p.poses[0], 0)), round(float(p.poses[-1, 2]), 6)
    (40, True, 6.283185)
    """
    if not isinstance(name, str):
        return ReferencePath.from_poses(name)
    xy, heading, tangent = _path_geometry(name)
    n = PATH_NAMES[name] if cycles is None else cycles
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise InputRangeError(f"cycles must be a positive integer; got {cycles!r}")
    n = int(n)
    d = np.diff(xy, axis=0)
    if tangent:
        v = np.gradient(xy, axis=0, edge_order=2)  # tangent, second order also at the ends
        heading = np.unwrap(np.arctan2(v[:, 1], v[:, 0])) - np.pi / 2
        s = np.r_[0.0, np.cumsum(np.hypot(d[:, 0], d[:, 1]))]
        param = s / s[-1]  # constant speed
    else:
        param = np.linspace(0.0, 1.0, len(xy))  # the profile's own timing
    raw = np.column_stack([xy, heading])
    g0 = se2.inverse(raw[0])
    c, sn = np.cos(g0[2]), np.sin(g0[2])

    def place(p):  # g0 * p with the heading kept unwrapped
        return np.column_stack([c * p[:, 0] - sn * p[:, 1] + g0[0],
                                sn * p[:, 0] + c * p[:, 1] + g0[1], p[:, 2] + g0[2]])

    def at(q):
        return np.column_stack([np.interp(q, param, raw[:, k]) for k in range(3)])

    dense_cycle = np.linspace(0.0, n, 40 * n + 1)
    return ReferencePath(name, place(at(np.linspace(0.0, 1.0, n + 1))), place(at(dense_cycle / n)),
                         dense_cycle)


def tracking_errors(path: ReferencePath, poses):
    """Cross-track, heading and position errors of cycle-end poses against a reference path.

    Parameters
    ----------
    path : ReferencePath
    poses : array, shape (N + 1, 3)
        Actual poses at the cycle ends.

    Returns
    -------
    cross_track : array, shape (N + 1,)
        Signed distance from each position to the dense reference polyline (positive to the
        left of the direction of travel), searched within 1.5 cycles of the pose's own
        cycle (so that a figure-eight's crossing does not confuse the branches). On a closed
        path (its dense ends coincide) the cycles wrap round: a pose that overshoots the end
        is measured against the path's start, where it is, not along the track to the end.
    heading : array, shape (N + 1,)
        ``theta - theta_ref`` at that nearest point, wrapped to ``(-pi, pi]``.
    position : array, shape (N + 1,)
        Distance to the reference pose of the same cycle.

    Examples
    --------
    >>> p = ReferencePath.from_poses([[0, 0, 0], [0, 1, 0], [0, 2, 0]])
    >>> ct, hd, pos = tracking_errors(p, [[0.1, 0, 0], [-0.2, 1.5, 0.1], [0, 2, 0]])
    >>> ct.round(12).tolist(), hd.round(12).tolist(), pos.round(6).tolist()
    ([-0.1, 0.2, 0.0], [0.0, 0.1, 0.0], [0.1, 0.538516, 0.0])

    A closed square, and a last pose that overshoots its end by 0.3 along the first side:

    >>> sq = ReferencePath.from_poses([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]])
    >>> float(abs(tracking_errors(sq, [[0, 0, 0]] * 4 + [[0.3, 0.02, 0]])[0][-1]).round(12))
    0.02
    """
    poses = as_last(poses, 3, "poses")
    D, cyc = path.dense, path.dense_cycle
    seg_a, seg_b = D[:-1], D[1:]
    closed = bool(np.hypot(*(D[0, :2] - D[-1, :2])) <= 1e-9)
    shifts = (0, -path.cycles, path.cycles) if closed else (0,)
    cross, head = np.empty(len(poses)), np.empty(len(poses))
    for k, g in enumerate(poses):
        near = np.zeros(len(seg_a), bool)
        for c in (k + d for d in shifts):  # the segments within 1.5 cycles of cycle k
            near |= (cyc[1:] >= c - 1.5) & (cyc[:-1] <= c + 1.5)
        m = np.nonzero(near)[0]
        a, b = seg_a[m], seg_b[m]
        ab = b[:, :2] - a[:, :2]
        L2 = np.einsum("ij,ij->i", ab, ab)
        t = np.clip(np.einsum("ij,ij->i", g[:2] - a[:, :2], ab) / np.where(L2 > 0, L2, 1.0), 0, 1)
        foot = a[:, :2] + t[:, None] * ab
        dist = np.hypot(*(g[:2] - foot).T)
        i = int(np.argmin(dist))
        side = ab[i, 0] * (g[1] - foot[i, 1]) - ab[i, 1] * (g[0] - foot[i, 0])
        cross[k] = dist[i] * (1.0 if side >= 0 else -1.0)
        th_ref = a[i, 2] + t[i] * (b[i, 2] - a[i, 2])
        head[k] = se2.wrap(g[2] - th_ref)
    ref = path.poses[: len(poses)]
    return cross, head, np.hypot(poses[:, 0] - ref[:, 0], poses[:, 1] - ref[:, 1])

