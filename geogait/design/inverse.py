r"""Gait design: the least-effort inputs whose exact displacement per cycle is a target.

Four inputs and three targets leave a one-parameter family of solutions; the **rule** is
*least input effort* :math:`|u|^2` over the family inside ``[-1, 1]^4`` (the solver and its
starts: :doc:`/api_planning`).  When the target is not reachable,
:func:`nearest_reachable` gives the reachable displacement nearest to it.

>>> d = design_gait([0.1, 1.2, 0.05])             # forward, a little right, turning left
>>> z = default_model().displacement(d.u)          # the exact fast evaluator
>>> bool(np.abs(z - [0.1, 1.2, 0.05]).max() < 1e-10), d.clipped
(True, False)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial import cKDTree

from geogait._arrays import as_last, finite
from geogait.errors import InputRangeError, ShapeInputError, UnreachableError
from geogait.gaits.model import GaitModel
from geogait.design.schedule import Schedule
from geogait.design.solver import SOLVE_TOL, effort, null_step, residual, solve_slsqp, solve_sqp
from geogait.gaits.pairs import check_gait
from geogait.mechanics.se2 import unwind

__all__ = [
    "GaitDesign", "design_gait", "solution_family", "nearest_reachable", "default_model",
    "default_schedule", "solve_models", "check_target", "REACH_TOL", "N_SEEDS"
]

#: A target counts as reachable (on the boundary) within this distance of the reachable set.
REACH_TOL = 1e-10
#: Default number of schedule samples the solver starts from, per gait (the bound's families
#: fold more: with three starts about 1 target in 20 ends on a higher local minimum).
N_SEEDS = {"trot": 3, "bound": 6, "pace": 3}


# ---------------------------------------------------------------------------- models
@functools.lru_cache(maxsize=None)
def default_schedule(gait: str = "trot") -> Schedule:
    """The default :class:`~geogait.design.schedule.Schedule` of ``gait`` (17 x 17, bicubic, float32; cached)."""
    check_gait(gait)
    return Schedule.build(gait)


def default_model(gait: str = "trot") -> GaitModel:
    """The exact :class:`~geogait.gaits.model.GaitModel` of ``gait`` with the fiducial parameters (cached)."""
    return default_schedule(gait).model()


def solve_models(gait, model, schedule):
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
    q = [float(zt[0]), float(zt[1]), w_theta * unwind(th)]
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
class GaitDesign:
    """The result of :func:`design_gait`.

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


def check_target(z_target):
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
    zt = check_target(z_target)
    _, mdl, sched = solve_models(gait, model, schedule)
    w = float(finite(theta_weight, "theta_weight"))
    W = np.array([1.0, 1.0, w])
    memo = {}

    def evaluate(u):
        key = tuple(u)
        if key not in memo:
            memo.clear()
            z, J = mdl.jacobian1(u)
            memo[key] = (np.array(residual(z, zt)) * W, J * W[:, None])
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


def design_gait(z_target, gait="trot", *, clip=False, model="exact", schedule=None,
            theta_weight=1.0, n_seeds=None, seeds=(), tol=SOLVE_TOL) -> GaitDesign:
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
    GaitDesign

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
    >>> d = design_gait(z)
    >>> d.residual < 1e-10, d.effort <= 0.3**2 + 0.9**2 + 0.2**2 + 0.4**2
    (True, True)
    >>> design_gait([0.0, 2.0, 0.0])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geogait.errors.UnreachableError: z_target = (0, 2, 0) is not reachable by the trot...
    """
    zt = check_target(z_target)
    _, mdl, sched = solve_models(gait, model, schedule)
    w = float(finite(theta_weight, "theta_weight"))
    n_seeds = N_SEEDS.get(gait, 3) if n_seeds is None else int(n_seeds)
    starts, _ = _seeds(sched, zt, w, n_seeds, extra=seeds)
    best, tried = None, []
    results, deficient = solve_sqp(mdl, zt, starts, tol)
    if not any(res < tol for _, _, res, _ in results):  # no solution near these starts: more
        more, _ = _seeds(sched, zt, w, 4 * n_seeds, k=256, apart=0.2, fine=True)
        more = [s for s in more if not any(np.array_equal(s, t) for t in starts)]
        extra, deficient2 = solve_sqp(mdl, zt, more, tol)
        results, deficient, starts = results + extra, deficient or deficient2, starts + more
    if deficient:  # a family of more than one dimension: the SQP runs may stop at saddles
        results += solve_slsqp(mdl, zt, starts, tol)
    for u, z, res, it in results:
        tried.append(u)
        if res < tol:
            e = float(u @ u)
            if best is None or e < best[3] - 1e-12:
                best = (u, z, res, e, it)
    if best is not None:
        u, z, res, e, it = best
        return GaitDesign(u, z, zt, res, e, False, 0.0, gait, model, it)
    u, z, dist = nearest_reachable(zt, gait, model, sched, w, seeds=tried)
    res = max(abs(v) for v in residual(z, zt))
    if dist < REACH_TOL:  # on the boundary of the reachable set
        return GaitDesign(u, z, zt, res, float(u @ u), False, dist, gait, model, 0)
    if clip:
        return GaitDesign(u, z, zt, res, float(u @ u), True, dist, gait, model, 0)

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
    :func:`design_gait`) by predictor-corrector continuation on the exact model: a step of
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
    zt = check_target(z_target)
    mdl = default_model(gait)
    u0 = design_gait(zt, gait).u if u0 is None else as_last(u0, 4, "u0")
    if np.abs(u0).max() > 1.0 or max(abs(v) for v in residual(
            mdl.jacobian1(u0)[0], zt)) > 1e-8:
        raise InputRangeError("u0 must lie in [-1, 1]^4 and solve z(u0) = z_target (to 1e-8); "
                              "start from design_gait(z_target).u")
    h = float(step)
    branches = []
    for sign in (1.0, -1.0):
        u, n_prev, pts, arc = [float(v) for v in u0], None, [], 0.0
        for _ in range(int(max_points)):
            z, J = mdl._jac_lists(u)
            st = null_step(J, residual(z, zt))
            if st is None:
                break
            n = st[1]
            ref = n_prev if n_prev is not None else [sign * v for v in n]
            if sum(a * b for a, b in zip(n, ref)) < 0:
                n = [-v for v in n]
            v = [a + h * b for a, b in zip(u, n)]
            for _ in range(12):  # corrector
                zv, Jv = mdl._jac_lists(v)
                r = residual(zv, zt)
                if max(abs(x) for x in r) < tol:
                    break
                cv = null_step(Jv, r)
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

