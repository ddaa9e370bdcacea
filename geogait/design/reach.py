"""The reachable set of a two-beat gait per cycle, sampled exactly, and its extremes.

>>> reachable_set(n=3).z.shape
(81, 3)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from geogait.errors import InputRangeError
from geogait.gaits.pairs import SIGMA, T0
from geogait.gaits.evaluator import CycleEvaluator
from geogait.mechanics import se2
from geogait.design.inverse import default_model
from geogait.mechanics.se2 import wrap_mod

__all__ = [
    "ReachableSet", "reachable_set", "reachable_extent"
]

@dataclass(frozen=True)
class ReachableSet:
    """Samples of the reachable set ``{z(u) : u in [-1, 1]^4}`` on a regular grid of inputs.

    Attributes
    ----------
    gait : str
    u : array, shape (m, 4)
        Inputs (every combination of ``n`` values per input).
    z : array, shape (m, 3)
        Their exact displacements per cycle.
    """

    gait: str
    u: np.ndarray
    z: np.ndarray

    def slice(self, theta: float, tol: float = 0.01) -> np.ndarray:
        """Positions ``(x, y)`` of the samples whose rotation is within ``tol`` of ``theta``: ``(k, 2)``."""
        dth = wrap_mod(self.z[:, 2] - theta)
        return self.z[np.abs(dth) <= tol, :2]

    def bounds(self) -> np.ndarray:
        """Componentwise ``[min, max]`` of the samples, shape ``(3, 2)`` (rows x, y, theta)."""
        return np.stack([self.z.min(0), self.z.max(0)], -1)


def reachable_set(gait="trot", n=25, system=None, t0=T0[0], tpi=T0[1], sigma=SIGMA,
                  alpha_star=None) -> ReachableSet:
    """Sample the reachable set exactly on an ``n``-point grid per input.

    Each subgait's table needs ``n**2`` exact evaluations
    (:meth:`~geogait.gaits.evaluator.CycleEvaluator.subgait`); the ``n**4`` cycles are their group
    products.

    >>> rs = reachable_set(n=5)
    >>> rs.z.shape, bool(np.allclose(rs.bounds()[2], [-rs.bounds()[2, 1], rs.bounds()[2, 1]]))
    ((625, 3), True)
    """
    if not isinstance(n, (int, np.integer)) or n < 2:
        raise InputRangeError(f"n must be an integer >= 2; got {n!r}")
    ev = CycleEvaluator(gait, system, t0, tpi, sigma, alpha_star)
    g = np.linspace(-1.0, 1.0, int(n))
    U1, U2 = np.meshgrid(g, g, indexing="ij")
    ta, tb = ev.subgait(0, U1, U2), ev.subgait(1, U1, U2)
    z = se2.compose(ta[:, None, :, None, :], tb[None, :, None, :, :])  # (u1a, u1b, u2a, u2b)
    u = np.stack(np.meshgrid(g, g, g, g, indexing="ij"), -1)
    return ReachableSet(gait, u.reshape(-1, 4), z.reshape(-1, 3))


def _extreme(mdl, k, sign, starts, pure):
    """Maximise ``sign * z_k`` over the box (``pure``: with the other two components zero)."""
    def f(u):
        z, J = mdl.jacobian1(np.clip(u, -1, 1))
        return -sign * z[k], -sign * J[k]

    others = [i for i in range(3) if i != k]
    cons = [] if not pure else [
        {"type": "eq", "fun": (lambda u, i=i: mdl.jacobian1(np.clip(u, -1, 1))[0][i]),
         "jac": (lambda u, i=i: mdl.jacobian1(np.clip(u, -1, 1))[1][i])} for i in others]
    best = None
    for u0 in starts:
        sol = minimize(f, u0, jac=True, bounds=[(-1.0, 1.0)] * 4, constraints=cons,
                       method="SLSQP" if pure else "L-BFGS-B",
                       options={"ftol": 1e-15, "maxiter": 500})
        u = np.clip(sol.x, -1, 1)
        z = mdl.jacobian1(u)[0]
        if pure and np.abs(z[others]).max() > 1e-9:
            continue
        if best is None or sign * z[k] > sign * best[1][k]:
            best = (u, z)
    return best


def reachable_extent(gait="trot", samples: ReachableSet | None = None) -> dict:
    """Extremes of the reachable set per cycle, found by optimisation on the exact model.

    For each of ``forward`` (max y), ``backward`` (min y), ``right`` (max x), ``left``
    (min x), ``turn_left`` (max theta) and ``turn_right`` (min theta): the extreme over all
    inputs (``"any"``), and the extreme of a *pure* motion with the other two components zero
    (``"pure"``: straight forward, straight sideways, turning on the spot).  Each entry is a
    dict with ``value``, ``u`` and ``z``; starts are the best grid samples of ``samples``.

    >>> ext = reachable_extent("trot", samples=reachable_set(n=5))
    >>> round(ext["forward"]["pure"]["value"], 6)
    1.734284
    """
    mdl = default_model(gait)
    rs = reachable_set(gait, n=9) if samples is None else samples
    if rs.gait != gait:
        raise InputRangeError(f"the samples are of the {rs.gait}, not the {gait}")
    out = {}
    for name, k, sign in (("forward", 1, 1), ("backward", 1, -1), ("right", 0, 1),
                          ("left", 0, -1), ("turn_left", 2, 1), ("turn_right", 2, -1)):
        entry = {}
        for pure in (False, True):
            score = sign * rs.z[:, k]
            if pure:
                score = score - 10.0 * np.abs(rs.z[:, [i for i in range(3) if i != k]]).sum(1)
            starts = rs.u[np.argsort(-score, kind="stable")[:3]]
            u, z = _extreme(mdl, k, sign, starts, pure)
            entry["pure" if pure else "any"] = {"value": float(z[k]), "u": u.tolist(),
                                                "z": z.tolist()}
        out[name] = entry
    return out

