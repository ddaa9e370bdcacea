"""Sampled runs: :class:`Trajectory` and the sampler of subgaits and two-beat gaits.

>>> import geogait as gg
>>> tr = subgait_trajectory(gg.Subgait(gg.rigid_quadruped().stance(1, 3)), n_per_cycle=8)
>>> tr.pose.shape
(9, 3)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geogait._arrays import as_count, as_last
from geogait.errors import InputRangeError, ShapeInputError
from geogait.mechanics import se2
from geogait.gaits.subgaits import Subgait

__all__ = [
    "Trajectory", "subgait_trajectory", "check_samples", "sample_trajectory", "MAX_SAMPLES"
]

#: Most samples a trajectory may hold (``cycles * n_per_cycle + 1``, summed over the steps
#: of a composite): about 400 MB at its peak, so that a request for 10^9 cycles is refused
#: up front instead of exhausting the memory.
MAX_SAMPLES = 1_000_000


@dataclass(frozen=True)
class Trajectory:
    """A sampled gait trajectory; every array's first axis is the sample.

    Attributes
    ----------
    tau : array, shape (n,)
        Gait phase, accumulated over cycles (cycle ``k`` covers ``[2 pi k, 2 pi (k + 1)]``).
    cycle : array of int, shape (n,)
    alpha : array, shape (n, n_legs)
        Full shape (every leg's swing angle).
    contact : array of bool, shape (n, n_legs)
    pose : array, shape (n, 3)
        World body pose ``(x, y, theta)``; ``theta`` is continuous (not wrapped).
    feet : array, shape (n, n_legs, 2)
        World foot positions.
    segment : array of int, shape (n,)
        Which gait of a composite run each sample belongs to (0 otherwise).
    system : System
    """

    tau: np.ndarray
    cycle: np.ndarray
    alpha: np.ndarray
    contact: np.ndarray
    pose: np.ndarray
    feet: np.ndarray
    segment: np.ndarray
    system: object

    def __len__(self) -> int:
        return len(self.tau)


def subgait_trajectory(subgait, cycles=1, n_per_cycle=200, g0=None) -> Trajectory:
    """Trajectory of a single subgait repeated (the four-bar gait of Sec. II-D, paper eq. 6)."""
    if not isinstance(subgait, Subgait):
        raise ShapeInputError(f"subgait must be a Subgait; got {type(subgait).__name__}")
    return sample_trajectory([(subgait, subgait.stance.pair, 0.0)], subgait.stance.system, cycles,
                   n_per_cycle, g0)


def check_samples(cycles, n_per_cycle, used: int = 0):
    """Checked ``(cycles, n_per_cycle)`` of a trajectory that adds to ``used`` samples."""
    cycles = as_count(cycles, "cycles", lo=1)
    n = as_count(n_per_cycle, "n_per_cycle", lo=2)
    if used + cycles * n + 1 > MAX_SAMPLES:
        raise InputRangeError(
            f"{cycles} cycles of {n} samples ({used + cycles * n + 1} samples in all) exceed the "
            f"limit of {MAX_SAMPLES} samples per trajectory; ask for fewer cycles or samples"
        )
    return cycles, n


def sample_trajectory(parts, system, cycles, n_per_cycle, g0) -> Trajectory:
    cycles, n = check_samples(cycles, n_per_cycle)
    g = np.zeros(3) if g0 is None else as_last(g0, 3, "g0")
    if g.shape != (3,):
        raise ShapeInputError(f"g0 must be one pose (x, y, theta), shape (3,); got {g.shape}")
    tau1 = np.arange(n) * (2 * np.pi / n)
    nl = system.n_legs
    alpha1 = np.zeros((n, nl))
    contact1 = np.zeros((n, nl), bool)
    rel = np.zeros((n, 3))  # body pose relative to the cycle start
    acc = np.zeros(3)  # displacement of the parts already finished in the cycle
    for sg, pair, phase in parts:
        local = tau1 - phase
        cols = [p - 1 for p in pair]
        alpha1[:, cols] = sg.shape(local)
        contact1[:, cols] = sg.in_stance(local)[:, None]
    for sg, pair, phase in parts:
        local = np.mod(tau1 - phase, 2 * np.pi)
        during = (tau1 >= phase) & (tau1 < phase + np.pi)
        after = tau1 >= phase + np.pi
        if np.any(during):
            rel[during] = se2.compose(np.broadcast_to(acc, (during.sum(), 3)),
                                      sg.stance_pose(local[during]))
        acc = se2.compose(acc, sg.displacement())
        rel[after] = acc
    z = acc
    taus, cyc, alphas, contacts, poses = [], [], [], [], []
    for k in range(cycles):
        taus.append(tau1 + 2 * np.pi * k)
        cyc.append(np.full(n, k))
        alphas.append(alpha1)
        contacts.append(contact1)
        poses.append(se2.compose(np.broadcast_to(g, rel.shape), rel))
        g = se2.compose(g, z)
    taus.append([2 * np.pi * cycles])
    cyc.append([cycles - 1])
    alphas.append(alpha1[:1])
    contacts.append(contact1[:1])
    poses.append(g[None])
    pose = np.concatenate(poses)
    pose[:, 2] = np.unwrap(pose[:, 2])
    alpha = np.concatenate(alphas)
    feet_body = system.foot_positions(alpha)
    feet = se2.act(pose[:, None, :], feet_body)
    return Trajectory(np.concatenate(taus), np.concatenate(cyc).astype(int), alpha,
                      np.concatenate(contacts), pose, feet, np.zeros(len(pose), int), system)

