"""What the drawings place where, as plain arrays (numpy only: no matplotlib, no rerun).

Shared by the matplotlib panels, the animations (:mod:`geogait.plotting.animate`) and
the rerun recordings (:mod:`geogait.output.recording`), so that all three draw the same
geometry:

* :func:`body_outline` -- a system's body polygon in its own frame;
* :func:`frame_poses` -- the body, hip and foot frames of a system at a shape;
* :func:`world_geometry` -- body outline, hips, feet and pinned footholds of a trajectory
  in the world frame;
* :func:`stance_paths` -- the stance path of a pair in its reduced shape space;
* :func:`frame_indices` -- evenly spread samples (animation frames, snapshots).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geogait.mechanics import se2

__all__ = [
    "body_outline",
    "frame_poses",
    "WorldGeometry",
    "world_geometry",
    "stance_paths",
    "frame_indices",
]


def body_outline(system) -> np.ndarray:
    """The body polygon of ``system`` in the body frame, closed, shape ``(m, 2)``.

    The system's ``body_outline`` or, without one, the polygon through its hips; a
    polygon of more than two vertices repeats its first vertex at the end.

    >>> import geogait as gg
    >>> body_outline(gg.rigid_quadruped()).shape
    (5, 2)
    >>> body_outline(gg.four_bar()).tolist()     # a bar between two hips: not closed
    [[-1.0, 0.0], [1.0, 0.0]]
    """
    outline = np.asarray(
        system.body_outline
        if system.body_outline is not None
        else [leg.hip[:2] for leg in system.legs],
        float,
    )
    return np.vstack([outline, outline[:1]]) if len(outline) > 2 else outline


def frame_poses(system, alpha, pose=(0.0, 0.0, 0.0)) -> dict:
    """World SE(2) poses of the body, hip and foot frames of ``system`` (Fig. 2a).

    Parameters
    ----------
    system : System
    alpha : array, shape (n_legs,)
        Full shape (radians).
    pose : array, shape (3,)
        World body pose ``(x, y, theta)``.

    Returns
    -------
    dict
        ``{"g_b": (3,), "g_1b": (3,), "g_1": (3,), ...}``; hip frames ``g_kb`` are
        the hip poses, foot frames ``g_k`` sit at the feet with orientation
        ``phi_k + alpha_k`` (conventions C1).

    Examples
    --------
    >>> import geogait as gg
    >>> fp = frame_poses(gg.four_bar(), [0.0, 0.0])
    >>> fp["g_2"].round(12) + 0.0
    array([-2.        ,  0.        ,  3.14159265])
    """
    alpha = np.asarray(alpha, dtype=float)
    pose = np.asarray(pose, dtype=float)
    out = {"g_b": pose.copy()}
    feet = system.foot_positions(alpha)
    for k, leg in enumerate(system.legs):
        out[f"g_{k + 1}b"] = se2.compose(pose, np.asarray(leg.hip, float))
        foot = np.array([feet[k, 0], feet[k, 1], leg.hip[2] + alpha[k]])
        out[f"g_{k + 1}"] = se2.compose(pose, foot)
    return out


@dataclass(frozen=True)
class WorldGeometry:
    """World-frame drawing data of a trajectory; first axis of each array is the sample.

    Attributes
    ----------
    body : array, shape (n, m, 2)
        Body outline (:func:`body_outline`) at each sample.
    hips : array, shape (n, n_legs, 2)
    feet : array, shape (n, n_legs, 2)
    foothold_step : array of int, shape (f,)
        Sample at which each foothold is pinned (touch-down).
    foothold_leg : array of int, shape (f,)
        1-based leg of each foothold.
    foothold : array, shape (f, 2)
        World position of each pinned foot.
    """

    body: np.ndarray
    hips: np.ndarray
    feet: np.ndarray
    foothold_step: np.ndarray
    foothold_leg: np.ndarray
    foothold: np.ndarray

    def bounds(self, margin: float = 0.5) -> np.ndarray:
        """``[[x_min, x_max], [y_min, y_max]]`` of all drawn, widened by ``margin``, ``(2, 2)``."""
        pts = np.concatenate([self.body.reshape(-1, 2), self.feet.reshape(-1, 2)])
        return np.stack([pts.min(0) - margin, pts.max(0) + margin], -1)


def _in_world(pose, points) -> np.ndarray:
    """Body-frame ``points (m, 2)`` at each world pose ``pose (n, 3)``: ``(n, m, 2)``."""
    n, m = len(pose), len(points)
    return se2.act(np.broadcast_to(pose[:, None, :], (n, m, 3)), np.broadcast_to(points, (n, m, 2)))


def world_geometry(trajectory) -> WorldGeometry:
    """Body outline, hips, feet and footholds of ``trajectory`` in the world frame.

    >>> import geogait as gg
    >>> tr = gg.TwoBeatGait("trot").trajectory(cycles=5, n_per_cycle=16)
    >>> w = world_geometry(tr)
    >>> w.body.shape, w.hips.shape   # 5 cycles x 16 samples + the final sample
    ((81, 5, 2), (81, 4, 2))
    >>> len(w.foothold)               # 4 per cycle, plus S13 touching down at the final sample
    22
    """
    tr, system = trajectory, trajectory.system
    body = _in_world(tr.pose, body_outline(system))
    hips = _in_world(tr.pose, np.array([leg.hip[:2] for leg in system.legs], float))
    c = tr.contact.astype(int)
    down = np.diff(np.vstack([np.zeros((1, c.shape[1]), int), c]), axis=0) == 1
    step, leg = np.nonzero(down)
    order = np.lexsort((leg, step))
    step, leg = step[order], leg[order]
    return WorldGeometry(body, hips, tr.feet.copy(), step, leg + 1, tr.feet[step, leg])


def stance_paths(trajectory, stance) -> list:
    """The stance path of ``stance`` in its reduced shape space, once per composite segment.

    For each segment, the first run of samples with both legs of the pair in contact,
    followed by the sample that ends it (the shape at lift-off).

    Returns
    -------
    list of array, shape (m, 2)

    Examples
    --------
    >>> import geogait as gg
    >>> gait = gg.TwoBeatGait("trot")
    >>> tr = gait.trajectory(cycles=2, n_per_cycle=16)
    >>> p = stance_paths(tr, gait.subgaits[0].stance)[0]
    >>> sg = gait.subgaits[0]
    >>> bool(np.allclose(p[[0, -1]], [sg.alpha_0, sg.alpha_pi], atol=1e-9))
    True
    """
    cols = [k - 1 for k in stance.pair]
    both = trajectory.contact[:, cols].all(-1)
    out = []
    for seg in np.unique(trajectory.segment):
        idx = np.nonzero((trajectory.segment == seg) & both)[0]
        if idx.size == 0:
            continue
        stop = np.nonzero(np.diff(idx) > 1)[0]
        end = idx[stop[0]] if stop.size else idx[-1]
        sl = slice(idx[0], min(end + 2, len(trajectory)))
        out.append(trajectory.alpha[sl][:, cols])
    return out


def frame_indices(n: int, frames: int) -> np.ndarray:
    """``frames`` sample indices spread evenly over ``n`` samples, first and last included.

    >>> frame_indices(81, 5).tolist()
    [0, 20, 40, 60, 80]
    """
    frames = max(1, min(int(frames), n))
    return np.unique(np.round(np.linspace(0, n - 1, frames)).astype(int))
