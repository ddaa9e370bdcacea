r"""Inverse gait design, the reachable set, and receding-horizon path following.

A two-beat gait maps its four inputs ``u = (u1_a, u1_b, u2_a, u2_b)`` in ``[-1, 1]^4`` to
the displacement per cycle ``z(u) = z_a(u1_a, u2_a) * z_b(u1_b, u2_b)`` in SE(2)
(:mod:`geogait.design.schedule`).  This module runs that map backwards and uses it to follow paths.

* :func:`inverse` -- inputs whose exact displacement is a target ``z*`` (to 1e-10).  Four
  inputs and three targets leave a one-parameter family of solutions; the **rule** is
  *least input effort*: of all ``u`` in ``[-1, 1]^4`` with ``z(u) = z*``, the one that
  minimises :math:`|u|^2 = u_{1,a}^2 + u_{1,b}^2 + u_{2,a}^2 + u_{2,b}^2`.
* :func:`nearest_reachable` -- when ``z*`` is not reachable, the reachable displacement
  nearest to it (:class:`~geogait.errors.UnreachableError` reports it; the planner clips
  to it).  Distance is Euclidean in ``(x, y, theta)`` with the angle difference wrapped and
  weighted by ``theta_weight`` (length units per radian, 1 by default).
* :func:`reachable_set` / :func:`reachable_extent` -- the set ``{z(u)}`` sampled exactly on
  a grid, and its extremes found by constrained optimisation.
* :func:`reference_path` -- named reference paths (``circle``, ``figure8``, ``lane_change``,
  ``parallel_park``) as one pose per cycle.
* :func:`follow` -- receding-horizon planning, one gait per cycle: at cycle ``k`` aim at
  the reference pose one cycle ahead, :math:`z^* = g_k^{-1} r_{k+1}`, solve the inverse
  design (against the schedule by default) and clip to the reachable set; simulate it in
  closed loop (the planner sees the measured pose) or open loop (the plan executed blind),
  against a robot whose every cycle slips (:class:`SlipModel`, seeded).

The solver (:func:`inverse`) is sequential quadratic programming on the exact model
(:class:`~geogait.design.schedule.GaitModel`, with its closed-form Jacobian).  Each iteration
linearises ``z(u) = z*``; its solutions form a line ``u + d_p + t n`` (``d_p`` the
least-norm correction, ``n`` the unit null vector of the 3 x 4 Jacobian), and the step
minimises the effort along that line inside the box, with the effort's curvature along the
family estimated by secants and the move along it kept inside a trust radius that shrinks
whenever the residual fails to halve.  It starts from the gain schedule's grid samples: the
one nearest to the target, then near ones in order of effort and at least 0.5 apart; later
starts stop early when they join an earlier solution or head for a clearly worse one, and the
least-effort converged result is kept.  If no start converges, more (and finer) samples are
tried before the target is declared unreachable.  Where the Jacobian at the solution has
rank 2 (the pace, which never turns), the family is two-dimensional and scipy's SLSQP
minimises the effort on it instead.

The rule picks the least-effort point the starts lead to, a local minimum along the family:
on 1500 random reachable trot targets it was the global one (no more effort than the
forward input, which lies on the family) in all but one.

>>> d = inverse([0.1, 1.2, 0.05])                 # forward, a little right, turning left
>>> z = default_model().displacement(d.u)          # the exact fast evaluator
>>> bool(np.abs(z - [0.1, 1.2, 0.05]).max() < 1e-10), d.clipped
(True, False)
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass, field
from math import pi

import numpy as np
from scipy.optimize import least_squares, minimize
from scipy.spatial import cKDTree

from geogait.mechanics import se2
from geogait._arrays import as_last, finite
from geogait.errors import InputRangeError, ShapeInputError, UnknownNameError, UnreachableError
from geogait.gaits.subgaits import SIGMA, T0, subgait_displacement
from geogait.design.schedule import GaitModel, Schedule, gait_parts
from geogait.gaits.subgaits import GAIT_PAIRS

__all__ = [
    "InverseDesign",
    "inverse",
    "solution_family",
    "nearest_reachable",
    "effort",
    "ReachableSet",
    "reachable_set",
    "reachable_extent",
    "ReferencePath",
    "reference_path",
    "PATH_NAMES",
    "SlipModel",
    "FollowResult",
    "follow",
    "compare_loops",
    "tracking_errors",
    "default_model",
    "default_schedule",
]

#: A target counts as reached when every component of the residual is below this.
SOLVE_TOL = 1e-12
#: ... and as reachable (on the boundary) when its distance to the reachable set is below this.
REACH_TOL = 1e-10
#: Default number of schedule samples the solver starts from, per gait (the bound's families
#: fold more: with three starts about 1 target in 20 ends on a higher local minimum).
N_SEEDS = {"trot": 3, "bound": 6, "pace": 3}


# ---------------------------------------------------------------------------- models
@functools.lru_cache(maxsize=None)
def default_schedule(gait: str = "trot") -> Schedule:
    """The default :class:`~geogait.design.schedule.Schedule` of ``gait`` (17 x 17, bicubic, float32; cached)."""
    if gait not in GAIT_PAIRS:
        raise UnknownNameError(f"unknown gait {gait!r}; choose one of {sorted(GAIT_PAIRS)}")
    return Schedule.build(gait)


def default_model(gait: str = "trot") -> GaitModel:
    """The exact :class:`~geogait.design.schedule.GaitModel` of ``gait`` with the fiducial parameters (cached)."""
    return default_schedule(gait).model()


def _models(gait, model, schedule):
    """The plant (exact model), the model to solve against, and the schedule (for seeds).

    The plant has the schedule's parameters (system, path lengths, reference shapes)."""
    sched = default_schedule(gait) if schedule is None else schedule
    if sched.gait != gait:
        raise InputRangeError(f"the schedule is of the {sched.gait}, not the {gait}; pass "
                              f"gait={sched.gait!r} or a schedule of the {gait}")
    exact = sched.model()
    if model == "exact":
        return exact, exact, sched
    if model == "schedule":
        return exact, sched, sched
    raise InputRangeError(f"model must be 'exact' or 'schedule'; got {model!r}")


def effort(u) -> np.ndarray:
    """Input effort :math:`|u|^2` of inputs ``u (..., 4)``: shape ``(...)``.

    >>> float(effort([1.0, 1.0, 0.0, 0.5]))
    2.25
    """
    u = as_last(u, 4, "u")
    return np.einsum("...k,...k->...", u, u)


def _residual(z, zt):
    """``z - z*`` with the angle wrapped to ``[-pi, pi]``: a list of 3 floats."""
    dth = z[2] - zt[2]
    return [float(z[0] - zt[0]), float(z[1] - zt[1]), float(dth - 2 * pi * round(dth / (2 * pi)))]


# ---------------------------------------------------------------------------- the solver
def _null_step(J, r):
    """Least-norm correction ``d_p = -J^+ r`` and the unit null vector ``n`` of a 3 x 4 ``J``.

    Plain floats for speed.  Returns None when ``J`` has rank below 3 (then see
    :func:`_null_step_svd`).  Uses the cofactors of ``J J^T`` and, for ``n``, the signed
    3 x 3 minors of ``J`` (Cauchy-Binet: ``|n|^2 = det(J J^T)``).
    """
    (a0, a1, a2, a3), (b0, b1, b2, b3), (c0, c1, c2, c3) = J
    aa = a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3
    bb = b0 * b0 + b1 * b1 + b2 * b2 + b3 * b3
    cc = c0 * c0 + c1 * c1 + c2 * c2 + c3 * c3
    ab = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3
    ac = a0 * c0 + a1 * c1 + a2 * c2 + a3 * c3
    bc = b0 * c0 + b1 * c1 + b2 * c2 + b3 * c3
    k00, k01, k02 = bb * cc - bc * bc, ac * bc - ab * cc, ab * bc - ac * bb
    k11, k12, k22 = aa * cc - ac * ac, ab * ac - aa * bc, aa * bb - ab * ab
    det = aa * k00 + ab * k01 + ac * k02
    if not det > 1e-14 * ((aa + bb + cc) / 3) ** 3:
        return None
    r0, r1, r2 = r
    l0 = -(k00 * r0 + k01 * r1 + k02 * r2) / det
    l1 = -(k01 * r0 + k11 * r1 + k12 * r2) / det
    l2 = -(k02 * r0 + k12 * r1 + k22 * r2) / det
    dp = [a0 * l0 + b0 * l1 + c0 * l2, a1 * l0 + b1 * l1 + c1 * l2,
          a2 * l0 + b2 * l1 + c2 * l2, a3 * l0 + b3 * l1 + c3 * l2]
    # 2 x 2 minors m_ij of rows b, c; then n_k = (-1)^k det(J without column k)
    m01, m02, m03 = b0 * c1 - b1 * c0, b0 * c2 - b2 * c0, b0 * c3 - b3 * c0
    m12, m13, m23 = b1 * c2 - b2 * c1, b1 * c3 - b3 * c1, b2 * c3 - b3 * c2
    n = [a1 * m23 - a2 * m13 + a3 * m12, -(a0 * m23 - a2 * m03 + a3 * m02),
         a0 * m13 - a1 * m03 + a3 * m01, -(a0 * m12 - a1 * m02 + a2 * m01)]
    s = det ** 0.5
    return dp, [v / s for v in n]


def _null_step_svd(J, r):
    """:func:`_null_step` for any rank, by SVD: ``d_p (4,)`` and an orthonormal null basis ``(4, k)``."""
    U, S, Vt = np.linalg.svd(np.asarray(J, float))
    rank = int(np.sum(S > max(S[0], 1e-300) * 1e-9))
    dp = -Vt[:rank].T @ ((U[:, :rank].T @ np.asarray(r, float)) / S[:rank])
    return dp, Vt[rank:].T


def _box_interval(w, n):
    """Interval ``[lo, hi]`` of ``t`` with ``|w + t n| <= 1`` componentwise (``lo > hi``: empty)."""
    lo, hi = -1e300, 1e300
    for wi, ni in zip(w, n):
        if ni > 1e-14:
            t1, t2 = (-1.0 - wi) / ni, (1.0 - wi) / ni
        elif ni < -1e-14:
            t2, t1 = (-1.0 - wi) / ni, (1.0 - wi) / ni
        elif -1.0 <= wi <= 1.0:
            continue
        else:
            return 1.0, -1.0
        if t1 > lo:
            lo = t1
        if t2 < hi:
            hi = t2
    return lo, hi


def _box_min_norm(w, N):
    """Least-norm point of ``{w + N t}`` inside ``[-1, 1]^4`` (null space of any dimension).

    ``w`` is orthogonal to the columns of the orthonormal ``N (4, k)``, so ``|w + N t|^2 =
    |w|^2 + |t|^2``: the optimum has the least ``|t|`` among the feasible candidates, which
    are ``t = 0`` and the least-norm ``t`` meeting every set of up to ``k`` box faces.
    Returns None when the set misses the box.
    """
    w = np.asarray(w, float)
    if np.all(np.abs(w) <= 1.0):
        return w
    best, best_t = None, np.inf
    k = N.shape[1]
    for size in range(1, k + 1):
        for idx in itertools.combinations(range(4), size):
            for sign in itertools.product((-1.0, 1.0), repeat=size):
                A, c = N[list(idx)], np.array(sign) - w[list(idx)]
                t = np.linalg.lstsq(A, c, rcond=None)[0]
                if np.abs(A @ t - c).max() > 1e-12:
                    continue
                v = w + N @ t
                if np.abs(v).max() <= 1.0 + 1e-12 and t @ t < best_t:
                    best, best_t = np.clip(v, -1.0, 1.0), t @ t
    return best


class _SQPRun:
    """One start of the least-effort solver of ``z(u) = zt`` in the box; see the module docstring.

    :meth:`step` does one iteration; ``done`` turns True when the residual at the current
    inputs is below ``tol`` and the next step would move them by less than ``step_tol``
    (``converged``: the inputs stay), or after ``maxiter`` iterations, or when the residual
    stays above 1e-5 after 10 without halving in the last four (no
    solution near this start: the map folds, and the target lies beyond the fold on this sheet).
    """

    def __init__(self, model, zt, u0, tol=SOLVE_TOL, maxiter=40, step_tol=1e-7):
        self.model, self.tol, self.maxiter, self.step_tol = model, tol, maxiter, step_tol
        self.zt = [float(v) for v in zt]
        self.u = [float(v) for v in u0]
        self.h, self.n_prev, self.g_prev, self.t_prev = 1.0, None, None, None
        self.it, self.done, self.converged, self.best, self.rn = 0, False, False, np.inf, np.inf
        self.deficient = False  # the Jacobian at the inputs has rank below 3 (family dim > 1)
        self.radius = np.inf  # trust radius of the move along the family
        self.history = []  # residuals

    def step(self):
        u = self.u
        z, J = self.model._jac_lists(u)
        zt = self.zt
        dth = z[2] - zt[2]
        r = [z[0] - zt[0], z[1] - zt[1], dth - 2 * pi * round(dth / (2 * pi))]
        rn = max(abs(r[0]), abs(r[1]), abs(r[2]))
        if self.t_prev is not None and rn > 1e-9:
            if rn > 0.5 * self.rn:  # the last move along the family was too long: shorten
                self.radius = 0.25 * abs(self.t_prev)
            else:
                self.radius = 2.0 * self.radius
        step = _null_step(J, r)
        self.deficient = step is None
        if step is None:  # rank-deficient Jacobian (e.g. the pace, which never turns)
            dp, N = _null_step_svd(J, r)
            w = np.asarray(u) + dp
            v = _box_min_norm(w, N) if N.shape[1] else w
            new = np.clip(w if v is None else v, -1.0, 1.0).tolist()
            self.h, self.n_prev, self.g_prev, self.t_prev = 1.0, None, None, None
        else:
            (d0, d1, d2, d3), n = step
            p = self.n_prev
            if p is not None and n[0] * p[0] + n[1] * p[1] + n[2] * p[2] + n[3] * p[3] < 0:
                n = [-n[0], -n[1], -n[2], -n[3]]  # keep the family's orientation step to step
            w = [u[0] + d0, u[1] + d1, u[2] + d2, u[3] + d3]
            g = n[0] * w[0] + n[1] * w[1] + n[2] * w[2] + n[3] * w[3]  # effort slope on family
            if self.t_prev is not None and abs(self.t_prev) > 1e-13:
                h_new = (g - self.g_prev) / self.t_prev  # secant: effort curvature on the family
                if 0.02 < h_new < 50.0:
                    self.h = h_new
            lo, hi = _box_interval(w, n)
            t = min(max(-g / self.h, -self.radius), self.radius)
            t = (lo if t < lo else hi if t > hi else t) if lo <= hi else 0.5 * (lo + hi)
            new = [min(1.0, max(-1.0, w[k] + t * n[k])) for k in range(4)]
            self.n_prev, self.g_prev, self.t_prev = n, g, t
        moved = max(abs(new[0] - u[0]), abs(new[1] - u[1]), abs(new[2] - u[2]),
                    abs(new[3] - u[3]))
        self.it += 1
        self.z, self.rn = z, rn
        self.history.append(rn)
        if rn < self.best:
            self.best = rn
        if rn < self.tol and moved < self.step_tol:  # u solves it and is (near) stationary
            self.done = self.converged = True
            return
        self.u = new
        h = self.history
        if self.it >= self.maxiter or (self.it >= 10 and self.best > 1e-5
                                       and min(h[-4:]) > 0.5 * min(h[:-4])):
            self.done = True  # no progress in the last four iterations

    def result(self):
        """``(u (4,), z (3,), max |residual|, iterations)`` at the current inputs."""
        if not self.converged:
            self.z = self.model._jac_lists(self.u)[0]
            self.rn = max(abs(v) for v in _residual(self.z, self.zt))
        return np.array(self.u), np.array(self.z), self.rn, self.it


def _solve(model, zt, starts, tol=SOLVE_TOL, same=5e-2, worse=0.1):
    """Run the solver from each start in turn.  A later run is stopped early when it comes
    within ``same`` (max-norm) of a converged run's inputs (a duplicate), or when it is nearly
    on the family (residual below 1e-2) with an effort above the best converged one by more
    than ``worse`` (a worse local minimum).  Returns the finished runs' results ``(u, z,
    residual, iterations)`` in start order, the stopped ones left out, and whether any run
    converged where the Jacobian is rank-deficient (a family of more than one dimension)."""
    runs, out = [], []
    best = np.inf
    for u0 in starts:
        run = _SQPRun(model, zt, u0, tol)
        runs.append(run)
        stopped = False
        while not run.done:
            run.step()
            if run.done:
                continue
            if any(o.converged and max(abs(a - b) for a, b in zip(run.u, o.u)) < same
                   for o in runs[:-1]) or (run.rn < 1e-2 and sum(v * v for v in run.u) > best + worse):
                stopped = True
                break
        if not stopped:
            out.append(run.result())
            if run.converged:
                best = min(best, sum(v * v for v in run.u))
    return (out,
            any(run.converged and run.deficient for run in runs))


def _slsqp(model, zt, starts, tol=SOLVE_TOL):
    """The least-effort solver's fallback, for families of more than one dimension (the pace,
    whose rotation row of ``dz/du`` vanishes): ``scipy.optimize.minimize(method="SLSQP")`` of
    ``|u|^2`` subject to the rows of ``z(u) = zt`` that depend on ``u``, then Gauss-Newton
    least-norm corrections until the residual is below ``tol``.  Results as :func:`_solve`."""
    out = []
    for u0 in starts:
        z0, J0 = model.jacobian1(u0)
        rows = [k for k in range(3) if np.abs(J0[k]).max() > 1e-10]
        if any(abs(_residual(z0, zt)[k]) > tol for k in range(3) if k not in rows):
            continue  # a constant component that misses the target: unreachable from here
        cons = {"type": "eq", "fun": lambda u: np.array(_residual(model.jacobian1(u)[0], zt))[rows],
                "jac": lambda u: model.jacobian1(u)[1][rows]}
        sol = minimize(lambda u: (u @ u, 2 * u), u0, jac=True, bounds=[(-1.0, 1.0)] * 4,
                       constraints=[cons], method="SLSQP", options={"ftol": 1e-14, "maxiter": 200})
        u = np.clip(sol.x, -1.0, 1.0)
        for it in range(8):
            z, J = model.jacobian1(u)
            r = np.array(_residual(z, zt))
            if np.abs(r).max() < tol:
                break
            u = np.clip(u - np.linalg.pinv(J[rows], rcond=1e-10) @ r[rows], -1.0, 1.0)
        z = model.jacobian1(u)[0]
        out.append((u, z, max(abs(v) for v in _residual(z, zt)), sol.nit + it))
    return out


def _candidates(sched, w_theta, fine=False):
    """Seeds of the solver: the schedule's grid samples every other node (every node if
    ``fine``), with a k-d tree of their weighted displacements ``(x, y, w_theta * theta)``;
    cached on the schedule."""
    cache = sched.__dict__.setdefault("_seed_candidates", {})
    if (w_theta, fine) not in cache:
        u, z = sched.samples(stride=1 if fine or sched.resolution < 9 else 2)
        # a zero scaling input is a degenerate start: the stance has no length, so the
        # subgait's slide has no effect there and dz/du loses rank
        keep = (u[:, 0] != 0.0) & (u[:, 1] != 0.0)
        u, z = u[keep], z[keep]
        # u also as a list of lists: the seed loop reads a few rows per call as plain floats
        cache[w_theta, fine] = (u, z, effort(u), cKDTree(z * [1.0, 1.0, w_theta]), u.tolist())
    return cache[w_theta, fine]


def _seeds(sched, zt, w_theta, n_seeds, extra=(), k=48, apart=0.5, fine=False):
    """Seeds: the extra ones, the sample nearest to ``zt``, then near samples (within three
    times the nearest distance plus 0.05) in order of effort, each more than ``apart``
    (max-norm) from the seeds already taken.  Also returns the ``k`` nearest samples."""
    u, z, eff, tree, rows = _candidates(sched, w_theta, fine)
    th = float(zt[2])
    q = [float(zt[0]), float(zt[1]), w_theta * (th - 2 * pi * round(th / (2 * pi)))]
    dist, near = tree.query(q, k=min(k, len(u)))
    ok = near[dist <= 3 * dist[0] + 0.05]
    order = [int(near[0])] + ok[np.argsort(eff[ok], kind="stable")].tolist()
    taken = []
    for i in order:
        if len(taken) >= n_seeds:
            break
        c = rows[i]
        if not any(max(abs(c[0] - t[0]), abs(c[1] - t[1]), abs(c[2] - t[2]),
                       abs(c[3] - t[3])) <= apart for t in taken):
            taken.append(c)
    return [np.asarray(e, float) for e in extra] + [np.array(t) for t in taken], near


@dataclass(frozen=True)
class InverseDesign:
    """The result of :func:`inverse`.

    Attributes
    ----------
    u : array, shape (4,)
        Inputs ``(u1_a, u1_b, u2_a, u2_b)``.
    z : array, shape (3,)
        Their displacement per cycle, by the model solved against.
    target : array, shape (3,)
    residual : float
        Largest component of ``|z - target|`` (angle wrapped); below 1e-10 when reached.
    effort : float
        ``|u|^2``, the quantity the rule minimises.
    clipped : bool
        True when the target was unreachable and ``z`` is the nearest reachable point.
    distance : float
        Distance from the target to ``z`` (0 when reached).
    gait, model : str
    iterations : int
        Solver iterations of the returned solution.
    """

    u: np.ndarray
    z: np.ndarray
    target: np.ndarray
    residual: float
    effort: float
    clipped: bool
    distance: float
    gait: str
    model: str
    iterations: int

    @property
    def u1(self) -> tuple:
        """Scaling inputs ``(u1_a, u1_b)`` (``(u1_13, u1_24)`` for the trot)."""
        return float(self.u[0]), float(self.u[1])

    @property
    def u2(self) -> tuple:
        """Sliding inputs ``(u2_a, u2_b)``."""
        return float(self.u[2]), float(self.u[3])

    def to_dict(self) -> dict:
        """Plain-JSON view: ``u1``, ``u2`` (pairs), ``z``, ``target``, ``residual``, ..."""
        return {"gait": self.gait, "model": self.model, "u1": list(self.u1), "u2": list(self.u2),
                "z": self.z.tolist(), "target": self.target.tolist(),
                "residual": float(self.residual), "effort": float(self.effort),
                "clipped": bool(self.clipped), "distance": float(self.distance),
                "iterations": int(self.iterations)}


def _check_target(z_target):
    zt = as_last(z_target, 3, "z_target")
    if zt.shape != (3,):
        raise ShapeInputError(f"z_target must be one displacement (x, y, theta); got {zt.shape}")
    return zt


def nearest_reachable(z_target, gait="trot", model="exact", schedule=None, theta_weight=1.0,
                      seeds=()):
    """The reachable displacement per cycle nearest to ``z_target``, and the inputs reaching it.

    Minimises :math:`|W (z(u) - z^*)|`, :math:`W = \\mathrm{diag}(1, 1, w_\\theta)`, over
    ``u`` in ``[-1, 1]^4`` (bounded nonlinear least squares, ``scipy.optimize.least_squares``
    with the exact Jacobian), from the schedule's grid samples nearest to the target.

    Parameters
    ----------
    z_target : array, shape (3,)
    gait : {"trot", "bound", "pace"}
    model : {"exact", "schedule"}
    schedule : Schedule, optional
    theta_weight : float
        Length units per radian in the distance.
    seeds : sequence of arrays shaped (4,)
        Extra starting inputs (the two nearest the target are used).

    Returns
    -------
    u : array, shape (4,)
    z : array, shape (3,)
    distance : float

    Examples
    --------
    >>> u, z, dist = nearest_reachable([0.0, 3.0, 0.0])   # far beyond the fastest trot
    >>> bool(np.isclose(dist, np.linalg.norm(z - [0.0, 3.0, 0.0]))), bool(1.2 < dist < 1.3)
    (True, True)
    """
    zt = _check_target(z_target)
    _, mdl, sched = _models(gait, model, schedule)
    w = float(finite(theta_weight, "theta_weight"))
    W = np.array([1.0, 1.0, w])
    memo = {}

    def evaluate(u):
        key = tuple(u)
        if key not in memo:
            memo.clear()
            z, J = mdl.jacobian1(u)
            memo[key] = (np.array(_residual(z, zt)) * W, J * W[:, None])
        return memo[key]

    def fun(u):
        return evaluate(u)[0]

    def jac(u):
        return evaluate(u)[1]

    # starts: the two given ones nearest the target, then the two nearest samples
    given = sorted((np.clip(np.asarray(u, float), -1, 1) for u in seeds),
                   key=lambda u: float(np.linalg.norm(fun(u))))[:2]
    cand_u, near = _candidates(sched, w)[0], _seeds(sched, zt, w, 0)[1]
    starts = given + [cand_u[i] for i in near[:2]]
    best = None
    for u0 in starts:
        sol = least_squares(fun, np.clip(u0, -1, 1), jac=jac, bounds=(-1.0, 1.0), method="trf",
                            ftol=1e-12, xtol=1e-12, gtol=1e-12, max_nfev=60)
        d = float(np.linalg.norm(sol.fun))
        if best is None or d < best[2]:
            best = (sol.x, mdl.jacobian1(sol.x)[0], d)
    return best


def inverse(z_target, gait="trot", *, clip=False, model="exact", schedule=None,
            theta_weight=1.0, n_seeds=None, seeds=(), tol=SOLVE_TOL) -> InverseDesign:
    r"""Inputs whose displacement per cycle is ``z_target``, by the least-effort rule.

    Of the one-parameter family of inputs ``u`` in ``[-1, 1]^4`` with ``z(u) = z*``, returns
    the one that minimises the effort :math:`|u|^2` (a local minimum along the family; the
    solver starts from several of the schedule's samples and keeps the least-effort result).

    Parameters
    ----------
    z_target : array, shape (3,)
        Target displacement per cycle ``(x, y, theta)`` in the starting body frame.
    gait : {"trot", "bound", "pace"}
    clip : bool
        If the target is unreachable, return the nearest reachable displacement (``clipped``
        True) instead of raising.
    model : {"exact", "schedule"}
        Solve against the exact model (default; residual below ``tol``) or the gain schedule
        (the online controller's view; exact on the schedule, about 1e-4 off the exact model).
    schedule : Schedule, optional
        Source of the seeds (and the model if ``model="schedule"``); the gait's default.
    theta_weight : float
        Length units per radian in the distance to the reachable set.
    n_seeds : int, optional
        Number of schedule samples to start from (:data:`N_SEEDS` by default).
    seeds : sequence of arrays shaped (4,)
        Extra starting inputs, tried first (e.g. the previous cycle's).
    tol : float
        A start has converged when each residual component is below ``tol``.

    Returns
    -------
    InverseDesign

    Raises
    ------
    UnreachableError
        If no input reaches the target (and ``clip`` is False); it carries the nearest
        reachable displacement (``.nearest``), its distance (``.distance``) and inputs (``.u``).
    ShapeInputError, InputRangeError, UnknownNameError
        For a malformed target, a bad option or an unknown gait.

    Examples
    --------
    >>> z = default_model().displacement([0.3, 0.9, -0.2, 0.4])
    >>> d = inverse(z)
    >>> d.residual < 1e-10, d.effort <= 0.3**2 + 0.9**2 + 0.2**2 + 0.4**2
    (True, True)
    >>> inverse([0.0, 2.0, 0.0])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geogait.errors.UnreachableError: z_target = (0, 2, 0) is not reachable by the trot...
    """
    zt = _check_target(z_target)
    _, mdl, sched = _models(gait, model, schedule)
    w = float(finite(theta_weight, "theta_weight"))
    n_seeds = N_SEEDS.get(gait, 3) if n_seeds is None else int(n_seeds)
    starts, _ = _seeds(sched, zt, w, n_seeds, extra=seeds)
    best, tried = None, []
    results, deficient = _solve(mdl, zt, starts, tol)
    if not any(res < tol for _, _, res, _ in results):  # no solution near these starts: more
        more, _ = _seeds(sched, zt, w, 4 * n_seeds, k=256, apart=0.2, fine=True)
        more = [s for s in more if not any(np.array_equal(s, t) for t in starts)]
        extra, deficient2 = _solve(mdl, zt, more, tol)
        results, deficient, starts = results + extra, deficient or deficient2, starts + more
    if deficient:  # a family of more than one dimension: the SQP runs may stop at saddles
        results += _slsqp(mdl, zt, starts, tol)
    for u, z, res, it in results:
        tried.append(u)
        if res < tol:
            e = float(u @ u)
            if best is None or e < best[3] - 1e-12:
                best = (u, z, res, e, it)
    if best is not None:
        u, z, res, e, it = best
        return InverseDesign(u, z, zt, res, e, False, 0.0, gait, model, it)
    u, z, dist = nearest_reachable(zt, gait, model, sched, w, seeds=tried)
    res = max(abs(v) for v in _residual(z, zt))
    if dist < REACH_TOL:  # on the boundary of the reachable set
        return InverseDesign(u, z, zt, res, float(u @ u), False, dist, gait, model, 0)
    if clip:
        return InverseDesign(u, z, zt, res, float(u @ u), True, dist, gait, model, 0)

    def f(v):
        return ", ".join(f"{x:.6g}" for x in v)

    raise UnreachableError(
        f"z_target = ({f(zt)}) is not reachable by the {gait} in one cycle; the nearest "
        f"reachable displacement is ({f(z)}), at distance {dist:.6g} (x, y and theta "
        f"weighted 1, 1, {w:g}), reached by u = ({f(u)}). Ask for less per cycle, split the "
        "motion over more cycles, or clip to the nearest point.",
        nearest=z, distance=dist, u=u)


def solution_family(z_target, gait="trot", u0=None, step=0.02, max_points=4000,
                    tol=SOLVE_TOL):
    """Trace the one-parameter family of inputs ``{u in [-1, 1]^4 : z(u) = z*}`` through ``u0``.

    Four inputs and three targets: where ``dz/du`` has rank 3 the solutions form a curve.
    It is followed both ways from ``u0`` (by default the least-effort solution of
    :func:`inverse`) by predictor-corrector continuation on the exact model: a step of
    arc length ``step`` along the unit null vector of ``dz/du``, then least-norm Newton
    corrections until every residual component is below ``tol``.  A branch stops before it
    leaves the box, where the Jacobian loses rank, or when the corrector fails.

    Parameters
    ----------
    z_target : array, shape (3,)
    gait : {"trot", "bound", "pace"}
    u0 : array, shape (4,), optional
        A solution to start from (residual below 1e-8).
    step : float
        Arc length between consecutive points, in input units.
    max_points : int
        Largest number of points per branch.
    tol : float

    Returns
    -------
    s : array, shape (m,)
        Arc length along the family, 0 at ``u0``, increasing.
    u : array, shape (m, 4)
        The solutions.

    Raises
    ------
    InputRangeError
        If ``u0`` does not solve ``z(u0) = z*``, or lies outside the box.

    Examples
    --------
    >>> s, u = solution_family([0.1, 1.2, 0.05])
    >>> z = default_model().displacement(u)
    >>> bool(np.abs(z - [0.1, 1.2, 0.05]).max() < 1e-10), bool(s[0] < 0 < s[-1])
    (True, True)
    """
    zt = _check_target(z_target)
    mdl = default_model(gait)
    u0 = inverse(zt, gait).u if u0 is None else as_last(u0, 4, "u0")
    if np.abs(u0).max() > 1.0 or max(abs(v) for v in _residual(
            mdl.jacobian1(u0)[0], zt)) > 1e-8:
        raise InputRangeError("u0 must lie in [-1, 1]^4 and solve z(u0) = z_target (to 1e-8); "
                              "start from inverse(z_target).u")
    h = float(step)
    branches = []
    for sign in (1.0, -1.0):
        u, n_prev, pts, arc = [float(v) for v in u0], None, [], 0.0
        for _ in range(int(max_points)):
            z, J = mdl._jac_lists(u)
            st = _null_step(J, _residual(z, zt))
            if st is None:
                break
            n = st[1]
            ref = n_prev if n_prev is not None else [sign * v for v in n]
            if sum(a * b for a, b in zip(n, ref)) < 0:
                n = [-v for v in n]
            v = [a + h * b for a, b in zip(u, n)]
            for _ in range(12):  # corrector
                zv, Jv = mdl._jac_lists(v)
                r = _residual(zv, zt)
                if max(abs(x) for x in r) < tol:
                    break
                cv = _null_step(Jv, r)
                if cv is None:
                    break
                v = [a + b for a, b in zip(v, cv[0])]
            else:
                break
            if max(abs(x) for x in r) >= tol or max(abs(x) for x in v) > 1.0:
                break
            arc += float(np.linalg.norm(np.subtract(v, u)))
            pts.append((sign * arc, v))
            u, n_prev = v, n
        branches.append(pts)
    pts = branches[1][::-1] + [(0.0, list(map(float, u0)))] + branches[0]
    return np.array([p[0] for p in pts]), np.array([p[1] for p in pts])


# ---------------------------------------------------------------------------- reachable set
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
        dth = (self.z[:, 2] - theta + np.pi) % (2 * np.pi) - np.pi
        return self.z[np.abs(dth) <= tol, :2]

    def bounds(self) -> np.ndarray:
        """Componentwise ``[min, max]`` of the samples, shape ``(3, 2)`` (rows x, y, theta)."""
        return np.stack([self.z.min(0), self.z.max(0)], -1)


def reachable_set(gait="trot", n=25, system=None, t0=T0[0], tpi=T0[1], sigma=SIGMA,
                  alpha_star=None) -> ReachableSet:
    """Sample the reachable set exactly on an ``n``-point grid per input.

    Each subgait's table needs ``n**2`` exact evaluations
    (:func:`geogait.gaits.subgaits.subgait_displacement`); the ``n**4`` cycles are their group
    products.

    >>> rs = reachable_set(n=5)
    >>> rs.z.shape, bool(np.allclose(rs.bounds()[2], [-rs.bounds()[2, 1], rs.bounds()[2, 1]]))
    ((625, 3), True)
    """
    if not isinstance(n, (int, np.integer)) or n < 2:
        raise InputRangeError(f"n must be an integer >= 2; got {n!r}")
    _, stances, refs = gait_parts(gait, system, alpha_star)
    g = np.linspace(-1.0, 1.0, int(n))
    U1, U2 = np.meshgrid(g, g, indexing="ij")
    ta, tb = (subgait_displacement(st, a, U1, U2, t0, tpi, sigma) for st, a in zip(stances, refs))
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


# ---------------------------------------------------------------------------- reference paths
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
        cycle (so that a figure-eight's crossing does not confuse the branches).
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
    """
    poses = as_last(poses, 3, "poses")
    D, cyc = path.dense, path.dense_cycle
    seg_a, seg_b = D[:-1], D[1:]
    cross, head = np.empty(len(poses)), np.empty(len(poses))
    for k, g in enumerate(poses):
        m = np.nonzero((cyc[1:] >= k - 1.5) & (cyc[:-1] <= k + 1.5))[0]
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


# ---------------------------------------------------------------------------- simulation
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
        See :func:`tracking_errors`.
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
        r"""The executed run as a sampled :class:`~geogait.gaits.subgaits.Trajectory` of the robot.

        Cycle ``k`` runs the planned gait ``u_k`` (its shapes, contacts and nominal body
        motion ``h_k(tau)`` from :meth:`geogait.gaits.subgaits.TwoBeatGait.trajectory`), started at the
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
        from geogait.gaits.subgaits import Trajectory, TwoBeatGait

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


def _plan_cycle(g, r_next, gait, model, sched, prev):
    """One receding-horizon step: the design aimed at ``r_next`` from the pose ``g``."""
    zt = se2.relative(g, r_next)
    return inverse(zt, gait, clip=True, model=model, schedule=sched,
                   seeds=() if prev is None else (prev,), n_seeds=2)


def follow(path="figure8", gait="trot", *, cycles=None, closed_loop=True, slip=None,
           model="schedule", schedule=None) -> FollowResult:
    """Follow a reference path, planning one gait per cycle, against a slipping robot.

    At cycle ``k`` the planner aims at the next reference pose: :math:`z^* = g_k^{-1}
    r_{k+1}`, solved by :func:`inverse` (``clip=True``: an unreachable target is replaced by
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
        For a named path (see :func:`reference_path`).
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
    plant, _, sched = _models(gait, model, schedule)
    slip = SlipModel() if slip is None else slip
    n = ref.cycles
    f, e = slip.draw(n)
    U, Zp, Ze, clipped, dist = (np.zeros((n, 4)), np.zeros((n, 3)), np.zeros((n, 3)),
                                np.zeros(n, bool), np.zeros(n))
    g, prev = ref.poses[0].copy(), None
    if not closed_loop:  # plan blind on the planner's own predictions
        for k in range(n):
            d = _plan_cycle(g, ref.poses[k + 1], gait, model, sched, prev)
            U[k], Zp[k], clipped[k], dist[k], prev = d.u, d.z, d.clipped, d.distance, d.u
            g = se2.compose(g, d.z)
        g = ref.poses[0].copy()
    poses = [g.copy()]
    for k in range(n):
        if closed_loop:
            d = _plan_cycle(g, ref.poses[k + 1], gait, model, sched, prev)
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
