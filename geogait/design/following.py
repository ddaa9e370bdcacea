"""Receding-horizon path following, one gait per cycle, against a slipping robot.

At cycle ``k`` the planner aims at the reference pose one cycle ahead,
:math:`z^* = g_k^{-1} r_{k+1}`, designs the gait (:func:`~geogait.design.inverse.design_gait`,
against the schedule by default) and clips to the reachable set; the run is simulated in
closed loop (the planner sees the measured pose) or open loop (the plan executed blind).

>>> res = follow("lane_change", cycles=2)
>>> res.u.shape
(2, 4)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from geogait.errors import InputRangeError
from geogait.mechanics import se2
from geogait.design.inverse import default_schedule, design_gait, solve_models
from geogait.gaits.trajectory import Trajectory
from geogait.gaits.twobeat import TwoBeatGait
from geogait.design.paths import ReferencePath, reference_path, tracking_errors
from geogait.design.schedule import Schedule

__all__ = [
    "SlipModel", "FollowResult", "plan_cycle", "follow", "compare_loops"
]

@dataclass(frozen=True)
class SlipModel:
    """A seeded random slip of every executed cycle.

    Cycle ``k``'s displacement ``(x, y, theta)`` is executed as
    ``(f_k x, f_k y, f_k theta + e_k)``, with the scale ``f_k`` uniform in ``scale`` and the
    heading error ``e_k`` uniform in ``[-heading, heading]``, drawn from
    ``numpy.random.default_rng(seed)`` (scales first, then heading errors).

    >>> f, e = SlipModel(seed=1).draw(3)
    >>> bool(np.all((0.9 <= f) & (f <= 1.1)) and np.all(np.abs(e) <= 0.02))
    True
    """

    scale: tuple = (0.9, 1.1)
    heading: float = 0.02
    seed: int = 0

    def draw(self, n: int):
        """Scales and heading errors of ``n`` cycles: two arrays shaped ``(n,)``."""
        rng = np.random.default_rng(self.seed)
        return rng.uniform(*self.scale, size=n), rng.uniform(-self.heading, self.heading, size=n)

    @staticmethod
    def apply(z, f, e) -> np.ndarray:
        """The slipped displacement ``(f x, f y, f theta + e)``, shape ``(3,)``."""
        return np.array([f * z[0], f * z[1], f * z[2] + e])


@dataclass(frozen=True)
class FollowResult:
    """One simulated run of :func:`follow`; every per-cycle array has ``N`` rows, per-pose ``N + 1``.

    Attributes
    ----------
    path : ReferencePath
    closed_loop : bool
    gait, model : str
    u : array, shape (N, 4)
        The planned inputs of each cycle.
    z_planned : array, shape (N, 3)
        The displacement the planner expected (by its model).
    z_executed : array, shape (N, 3)
        What the robot did: the exact displacement of ``u``, slipped.
    poses : array, shape (N + 1, 3)
        The robot's cycle-end poses (heading unwrapped).
    clipped : array of bool, shape (N,)
        Cycles whose target was unreachable (clipped to the nearest reachable point).
    clip_distance : array, shape (N,)
    slip_scale, slip_heading : arrays, shape (N,)
    cross_track, heading_error, position_error : arrays, shape (N + 1,)
        See :func:`~geogait.design.paths.tracking_errors`.
    """

    path: ReferencePath
    closed_loop: bool
    gait: str
    model: str
    u: np.ndarray
    z_planned: np.ndarray
    z_executed: np.ndarray
    poses: np.ndarray
    clipped: np.ndarray
    clip_distance: np.ndarray
    slip_scale: np.ndarray
    slip_heading: np.ndarray
    cross_track: np.ndarray = field(repr=False)
    heading_error: np.ndarray = field(repr=False)
    position_error: np.ndarray = field(repr=False)

    def summary(self) -> dict:
        """Largest and root-mean-square errors, and the final ones."""
        out = {}
        for name, v in (("cross_track", self.cross_track), ("heading", self.heading_error),
                        ("position", self.position_error)):
            out[name] = {"max": float(np.abs(v).max()), "rms": float(np.sqrt(np.mean(v * v))),
                         "final": float(abs(v[-1]))}
        out["clipped_cycles"] = int(self.clipped.sum())
        return out

    @property
    def planned_ends(self) -> np.ndarray:
        """Where the planner expected each cycle to end, ``(N, 3)`` (heading unwrapped).

        Closed loop: the measured pose at the cycle's start times the planned displacement,
        ``g_k z_planned_k``; open loop: the blind plan, ``g_0 z_planned_0 ... z_planned_k``.
        """
        if self.closed_loop:
            ends = se2.compose(self.poses[:-1], self.z_planned)
        else:
            ends, g = [], self.poses[0]
            for z in self.z_planned:
                g = se2.compose(g, z)
                ends.append(g)
            ends = np.array(ends)
        th = np.unwrap(np.r_[self.poses[0, 2], ends[:, 2]])
        ends[:, 2] = th[1:] + (self.poses[0, 2] - th[0])
        return ends

    def trajectory(self, n_per_cycle: int = 48, schedule: Schedule | None = None,
                   cycles=None):
        r"""The executed run as a sampled :class:`~geogait.gaits.trajectory.Trajectory` of the robot.

        Cycle ``k`` runs the planned gait ``u_k`` (its shapes, contacts and nominal body
        motion ``h_k(tau)`` from :meth:`geogait.gaits.twobeat.TwoBeatGait.trajectory`), started at the
        measured pose ``g_k``; the slip is spread evenly over the cycle in the body frame,
        :math:`g(\tau) = g_k\, h_k(\tau) \exp(s\, \log(h_k(2\pi)^{-1} z_k))` with
        ``s = tau / 2 pi`` and ``z_k`` the executed (slipped) displacement, so that every cycle
        ends at the executed pose :attr:`poses` ``[k + 1]``; the feet keep their body-frame
        positions, so the stance feet slide by the slip.

        Parameters
        ----------
        n_per_cycle : int
            Samples per cycle (at least 2).
        schedule : Schedule, optional
            The schedule the run was planned with (its system, path lengths and reference
            shapes); the gait's default.
        cycles : range, optional
            Only these consecutive cycles (e.g. ``range(24, 40)``); all by default.

        Returns
        -------
        Trajectory
            ``len(cycles) * n_per_cycle + 1`` samples; ``cycle`` is the run's cycle index
            (``tau`` runs on from ``2 pi cycles[0]``) and ``segment`` the gait's position in
            ``cycles``; the pose at sample ``i * n_per_cycle`` is :attr:`poses`
            ``[cycles[0] + i]``.

        Raises
        ------
        InputRangeError
            For ``cycles`` that are not a non-empty range of step 1 inside the run.
        """
        sched = default_schedule(self.gait) if schedule is None else schedule
        m = sched.meta
        system, refs = sched.system(), [np.array(a) for a in m["alpha_star"]]
        n = int(n_per_cycle)
        cycles = range(len(self.u)) if cycles is None else cycles
        if (not isinstance(cycles, range) or cycles.step != 1 or len(cycles) == 0
                or cycles.start < 0 or cycles.stop > len(self.u)):
            raise InputRangeError(f"cycles must be a non-empty range(a, b) with 0 <= a < b <= "
                                  f"{len(self.u)}; got {cycles!r}")
        s = np.linspace(0.0, 1.0, n + 1)[:, None]
        taus, cyc, alphas, contacts, poses, seg = [], [], [], [], [], []
        for k in cycles:
            u = self.u[k]
            gait = TwoBeatGait(self.gait, u1=(u[0], u[1]), u2=(u[2], u[3]), system=system,
                               t0=m["t0"], tpi=m["tpi"], sigma=m["sigma"], alpha_star=refs)
            tr = gait.trajectory(1, n)
            slip = se2.log(se2.relative(tr.pose[-1], self.z_executed[k]))
            g = se2.compose(self.poses[k], se2.compose(tr.pose, se2.exp(s * slip)))
            keep = slice(None) if k == cycles[-1] else slice(0, -1)
            taus.append(tr.tau[keep] + 2 * np.pi * k)
            cyc.append(tr.cycle[keep] + k)
            alphas.append(tr.alpha[keep])
            contacts.append(tr.contact[keep])
            poses.append(g[keep])
            seg.append(np.full(len(g[keep]), k - cycles[0]))
        pose = np.concatenate(poses)
        pose[:, 2] = np.unwrap(pose[:, 2])
        pose[:, 2] += self.poses[cycles[0], 2] - pose[0, 2]
        alpha = np.concatenate(alphas)
        feet = se2.act(pose[:, None, :], system.foot_positions(alpha))
        return Trajectory(np.concatenate(taus), np.concatenate(cyc).astype(int), alpha,
                          np.concatenate(contacts), pose, feet, np.concatenate(seg), system)

    def to_dict(self) -> dict:
        """Plain-JSON view of the run (per-cycle arrays as lists)."""
        return {"path": self.path.name, "cycles": self.path.cycles, "gait": self.gait,
                "model": self.model, "closed_loop": self.closed_loop,
                "u": self.u.tolist(), "z_planned": self.z_planned.tolist(),
                "z_executed": self.z_executed.tolist(), "poses": self.poses.tolist(),
                "reference": self.path.poses.tolist(), "clipped": self.clipped.tolist(),
                "cross_track": self.cross_track.tolist(),
                "heading_error": self.heading_error.tolist(),
                "position_error": self.position_error.tolist(), "summary": self.summary()}


def plan_cycle(g, r_next, gait, model, sched, prev):
    """One receding-horizon step: the design aimed at ``r_next`` from the pose ``g``."""
    zt = se2.relative(g, r_next)
    return design_gait(zt, gait, clip=True, model=model, schedule=sched,
                   seeds=() if prev is None else (prev,), n_seeds=2)


def follow(path="figure8", gait="trot", *, cycles=None, closed_loop=True, slip=None,
           model="schedule", schedule=None) -> FollowResult:
    """Follow a reference path, planning one gait per cycle, against a slipping robot.

    At cycle ``k`` the planner aims at the next reference pose: :math:`z^* = g_k^{-1}
    r_{k+1}`, solved by :func:`~geogait.design.inverse.design_gait` (``clip=True``: an unreachable target is replaced by
    the nearest reachable displacement).  The robot executes the exact displacement of the
    planned inputs, slipped by ``slip``.

    * ``closed_loop=True``: ``g_k`` is the measured pose of the robot.
    * ``closed_loop=False``: the whole plan is made first from the planner's own
      predictions (no slip), then executed blind.

    Parameters
    ----------
    path : str, ReferencePath or array shaped (N + 1, 3)
    gait : {"trot", "bound", "pace"}
    cycles : int, optional
        For a named path (see :func:`~geogait.design.paths.reference_path`).
    closed_loop : bool
    slip : SlipModel, optional
        ``SlipModel()`` (seed 0) by default; ``SlipModel(scale=(1, 1), heading=0)`` for none.
    model : {"schedule", "exact"}
        What the planner solves against (the robot is always exact).
    schedule : Schedule, optional

    Returns
    -------
    FollowResult

    Examples
    --------
    >>> res = follow("lane_change", cycles=16)
    >>> res.u.shape, bool(res.summary()["position"]["max"] < 0.3)
    ((16, 4), True)
    """
    ref = path if isinstance(path, ReferencePath) else reference_path(path, cycles)
    plant, _, sched = solve_models(gait, model, schedule)
    slip = SlipModel() if slip is None else slip
    n = ref.cycles
    f, e = slip.draw(n)
    U, Zp, Ze, clipped, dist = (np.zeros((n, 4)), np.zeros((n, 3)), np.zeros((n, 3)),
                                np.zeros(n, bool), np.zeros(n))
    g, prev = ref.poses[0].copy(), None
    if not closed_loop:  # plan blind on the planner's own predictions
        for k in range(n):
            d = plan_cycle(g, ref.poses[k + 1], gait, model, sched, prev)
            U[k], Zp[k], clipped[k], dist[k], prev = d.u, d.z, d.clipped, d.distance, d.u
            g = se2.compose(g, d.z)
        g = ref.poses[0].copy()
    poses = [g.copy()]
    for k in range(n):
        if closed_loop:
            d = plan_cycle(g, ref.poses[k + 1], gait, model, sched, prev)
            U[k], Zp[k], clipped[k], dist[k], prev = d.u, d.z, d.clipped, d.distance, d.u
        Ze[k] = SlipModel.apply(plant.jacobian1(U[k])[0], f[k], e[k])
        g = se2.compose(g, Ze[k])
        poses.append(g.copy())
    poses = np.array(poses)
    poses[:, 2] = np.unwrap(poses[:, 2])
    poses[:, 2] += ref.poses[0, 2] - poses[0, 2]
    ct, hd, pos = tracking_errors(ref, poses)
    return FollowResult(ref, bool(closed_loop), gait, model, U, Zp, Ze, poses, clipped, dist,
                        f, e, ct, hd, pos)


def compare_loops(path="figure8", gait="trot", **kw) -> dict:
    """Closed and open loop on the same path and the same slips: ``{"closed": ..., "open": ...}``.

    Keyword arguments go to :func:`follow`.
    """
    return {"closed": follow(path, gait, closed_loop=True, **kw),
            "open": follow(path, gait, closed_loop=False, **kw)}
