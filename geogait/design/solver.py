"""The least-effort solver of ``z(u) = z*``: SQP along the solution family, or SLSQP.

Each iteration linearises ``z(u) = z*`` on the exact model; its solutions form a line
``u + d_p + t n`` (``d_p`` the least-norm correction, ``n`` the unit null vector of the
3 x 4 Jacobian), and the step minimises the effort along that line inside the box (see
:doc:`/api_planning`).

>>> float(effort([1.0, 1.0, 0.0, 0.5]))
2.25
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.optimize import minimize

from geogait._arrays import as_last
from geogait.mechanics.se2 import unwind

__all__ = [
    "null_step", "effort", "residual", "solve_sqp", "solve_slsqp", "SOLVE_TOL"
]

#: A target counts as reached when every component of the residual is below this.
SOLVE_TOL = 1e-12


def effort(u) -> np.ndarray:
    """Input effort :math:`|u|^2` of inputs ``u (..., 4)``: shape ``(...)``.

    >>> float(effort([1.0, 1.0, 0.0, 0.5]))
    2.25
    """
    u = as_last(u, 4, "u")
    return np.einsum("...k,...k->...", u, u)


def residual(z, zt):
    """``z - z*`` with the angle wrapped to ``[-pi, pi]``: a list of 3 floats."""
    dth = z[2] - zt[2]
    return [float(z[0] - zt[0]), float(z[1] - zt[1]), float(unwind(dth))]


# ---------------------------------------------------------------------------- the solver
def null_step(J, r):
    """Least-norm correction ``d_p = -J^+ r`` and the unit null vector ``n`` of a 3 x 4 ``J``.

    Plain floats for speed.  Returns None when ``J`` has rank below 3 (then see
    :func:`null_step_svd`).  Uses the cofactors of ``J J^T`` and, for ``n``, the signed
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


def null_step_svd(J, r):
    """:func:`null_step` for any rank, by SVD: ``d_p (4,)`` and an orthonormal null basis ``(4, k)``."""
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
        r = [z[0] - zt[0], z[1] - zt[1], unwind(dth)]
        rn = max(abs(r[0]), abs(r[1]), abs(r[2]))
        if self.t_prev is not None and rn > 1e-9:
            if rn > 0.5 * self.rn:  # the last move along the family was too long: shorten
                self.radius = 0.25 * abs(self.t_prev)
            else:
                self.radius = 2.0 * self.radius
        step = null_step(J, r)
        self.deficient = step is None
        if step is None:  # rank-deficient Jacobian (e.g. the pace, which never turns)
            dp, N = null_step_svd(J, r)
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
            self.rn = max(abs(v) for v in residual(self.z, self.zt))
        return np.array(self.u), np.array(self.z), self.rn, self.it


def solve_sqp(model, zt, starts, tol=SOLVE_TOL, same=5e-2, worse=0.1):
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


def solve_slsqp(model, zt, starts, tol=SOLVE_TOL):
    """The least-effort solver's fallback, for families of more than one dimension (the pace,
    whose rotation row of ``dz/du`` vanishes): ``scipy.optimize.minimize(method="SLSQP")`` of
    ``|u|^2`` subject to the rows of ``z(u) = zt`` that depend on ``u``, then Gauss-Newton
    least-norm corrections until the residual is below ``tol``.  Results as :func:`solve_sqp`."""
    out = []
    for u0 in starts:
        z0, J0 = model.jacobian1(u0)
        rows = [k for k in range(3) if np.abs(J0[k]).max() > 1e-10]
        if any(abs(residual(z0, zt)[k]) > tol for k in range(3) if k not in rows):
            continue  # a constant component that misses the target: unreachable from here
        cons = {"type": "eq", "fun": lambda u: np.array(residual(model.jacobian1(u)[0], zt))[rows],
                "jac": lambda u: model.jacobian1(u)[1][rows]}
        sol = minimize(lambda u: (u @ u, 2 * u), u0, jac=True, bounds=[(-1.0, 1.0)] * 4,
                       constraints=[cons], method="SLSQP", options={"ftol": 1e-14, "maxiter": 200})
        u = np.clip(sol.x, -1.0, 1.0)
        for it in range(8):
            z, J = model.jacobian1(u)
            r = np.array(residual(z, zt))
            if np.abs(r).max() < tol:
                break
            u = np.clip(u - np.linalg.pinv(J[rows], rcond=1e-10) @ r[rows], -1.0, 1.0)
        z = model.jacobian1(u)[0]
        out.append((u, z, max(abs(v) for v in residual(z, zt)), sol.nit + it))
    return out

