#!/usr/bin/env python
"""Benchmark: the fast exact gait evaluator against a straightforward ODE baseline.

In one process, on one seeded random sample of trot gaits (``u1, u2`` uniform in
``[-1, 1]^2`` per subgait; with the fiducial ``(t0, tpi) = (0.8, 0.8)`` and ``sigma = 0.4``
every such gait fits the swing window), this script compares

* **fast**: :func:`geogait.cycle_displacement`, vectorised over all gaits; the level curves
  are built once (that one-off build is timed separately and also charged to its throughput);
* **baseline**: per gait and per subgait, ``solve_ivp`` of the shape from ``alpha*`` along
  the unit flow to ``alpha_0``, then of the 5-state system ``(alpha, x, y, theta)`` along the
  stance to ``alpha_pi`` with ``xi = -A alpha_dot`` and the world-frame left action
  ``g_dot = g xi^``, DOP853 at ``rtol = atol = 1e-12``; the two subgaits are composed on SE(2);
* **reference**: the same baseline at ``rtol = atol = 1e-13``.

It reports the largest error of fast and of baseline against the reference (on the
baseline's sample), the throughput of both (gaits per second) and their ratio, and the wall
time of a 201 x 201 scaling field.

Usage::

    python benchmarks/bench_gaits.py [--quick] [--json out.json]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import geogait as gg  # noqa: E402
from geogait.mechanics import se2  # noqa: E402
from geogait.gaits import SIGMA, T0, default_reference  # noqa: E402

ROT_CW = np.array([[0.0, 1.0], [-1.0, 0.0]])  # grad F rotated clockwise by 90 degrees
#: ``rtol = atol`` of the baseline and of the reference solves.
BASELINE_TOL, REFERENCE_TOL = 1e-12, 1e-13


def unit_flow(stance, alpha):
    """``DeltaAlpha_F`` at one shape ``alpha (2,)``: ``(2,)``."""
    g = stance.grad_F(alpha)
    return ROT_CW @ g / np.linalg.norm(g)


def baseline_subgait(stance, alpha_star, u1, u2, tol, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    """Displacement ``(3,)`` of one subgait by direct integration at ``rtol = atol = tol``."""
    s0 = u1 * t0 + sigma * u2
    spi = -u1 * tpi + sigma * u2
    a = np.asarray(alpha_star, float)
    if s0 != 0.0:
        d = np.sign(s0)
        sol = solve_ivp(lambda _s, y: d * unit_flow(stance, y), (0.0, abs(s0)), a,
                        method="DOP853", rtol=tol, atol=tol)
        a = sol.y[:, -1]
    d = np.sign(spi - s0)

    def rhs(_s, y):
        ad = d * unit_flow(stance, y[:2])
        xi = -stance.connection(y[:2]) @ ad
        c, s = np.cos(y[4]), np.sin(y[4])
        return np.array([ad[0], ad[1], c * xi[0] - s * xi[1], s * xi[0] + c * xi[1], xi[2]])

    sol = solve_ivp(rhs, (0.0, abs(spi - s0)), np.r_[a, 0.0, 0.0, 0.0],
                    method="DOP853", rtol=tol, atol=tol)
    return sol.y[2:, -1]


def baseline_gait(stances, refs, u, tol):
    """Net per-cycle displacement ``(3,)`` of the trot with inputs ``u = (u1a, u1b, u2a, u2b)``."""
    za = baseline_subgait(stances[0], refs[0], u[0], u[2], tol)
    zb = baseline_subgait(stances[1], refs[1], u[1], u[3], tol)
    return se2.compose(za, zb)


def pose_error(z, ref):
    """Largest componentwise error, with the angle difference wrapped: float."""
    d = np.asarray(z, float) - np.asarray(ref, float)
    d[..., 2] = se2.wrap(d[..., 2])
    return float(np.abs(d).max())


def best_of(fn, repeat):
    """Smallest wall time of ``repeat`` calls of ``fn`` (seconds) and its last result."""
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def run(n_fast=40401, n_base=50, grid=201, seed=12345):
    """Run the benchmark and return its results as a dict."""
    rng = np.random.default_rng(seed)
    u = rng.uniform(-1.0, 1.0, size=(n_fast, 4))  # (u1a, u1b, u2a, u2b); first n_base shared

    # fast: a fresh (uncached) copy of the rigid quadruped, so the build is really measured
    quad = gg.sprawled_quadruped()
    t = time.perf_counter()
    stances = [quad.stance(*p) for p in gg.GAIT_PAIRS["trot"]]
    refs = default_reference("trot", stances)
    for st, r in zip(stances, refs):
        st.level_set(r)
    t_build = time.perf_counter() - t

    def fast():
        return gg.cycle_displacement("trot", u[:, 0], u[:, 1], u[:, 2], u[:, 3], system=quad,
                                     alpha_star=refs)

    t_fast, z_fast = best_of(fast, 3)

    # baseline and reference on the first n_base gaits
    sub = u[:n_base]
    t = time.perf_counter()
    z_base = np.array([baseline_gait(stances, refs, ui, BASELINE_TOL) for ui in sub])
    t_base = time.perf_counter() - t
    t = time.perf_counter()
    z_ref = np.array([baseline_gait(stances, refs, ui, REFERENCE_TOL) for ui in sub])
    t_ref = time.perf_counter() - t

    # scaling field: cold (fresh system, includes the build) and warm (level curves cached)
    quad2 = gg.sprawled_quadruped()
    t = time.perf_counter()
    gg.gaits.control.scaling_field("trot", grid=grid, system=quad2)
    t_field_cold = time.perf_counter() - t
    t_field_warm, field = best_of(
        lambda: gg.gaits.control.scaling_field("trot", grid=grid, system=quad2), 3)

    thr_fast_eval = n_fast / t_fast
    thr_fast = n_fast / (t_fast + t_build)
    thr_base = n_base / t_base
    return {
        "geogait_version": gg.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "threads": 1,
        "seed": seed,
        "n_fast": n_fast,
        "n_baseline": n_base,
        "baseline": f"DOP853 rtol=atol={BASELINE_TOL:g} per subgait "
                    "(flow to alpha_0, then 5-state stance)",
        "reference": f"same at rtol=atol={REFERENCE_TOL:g}",
        "max_error_fast_vs_reference": pose_error(z_fast[:n_base], z_ref),
        "max_error_baseline_vs_reference": pose_error(z_base, z_ref),
        "max_error_fast_vs_baseline": pose_error(z_fast[:n_base], z_base),
        "build_time_s": t_build,
        "fast_eval_time_s": t_fast,
        "fast_throughput_eval_only": thr_fast_eval,
        "fast_throughput_incl_build": thr_fast,
        "baseline_time_s": t_base,
        "baseline_throughput": thr_base,
        "reference_time_s": t_ref,
        "speedup_incl_build": thr_fast / thr_base,
        "speedup_eval_only": thr_fast_eval / thr_base,
        "field_grid": grid,
        "field_time_cold_s": t_field_cold,
        "field_time_warm_s": t_field_warm,
        "field_max_abs_theta": float(np.abs(field.z[..., 2]).max()),
        "targets": {"fast_error": 1e-9, "speedup": 1000.0, "field_time_s": 1.0},
    }


def table(r) -> str:
    """The results as a plain-text table."""
    rows = [
        ("sample", f"{r['n_fast']} gaits fast, {r['n_baseline']} baseline/reference "
                   f"(seed {r['seed']})"),
        ("max |error| fast vs reference",
         f"{r['max_error_fast_vs_reference']:.3e}  (target <= 1e-9)"),
        ("max |error| baseline vs reference", f"{r['max_error_baseline_vs_reference']:.3e}"),
        ("max |error| fast vs baseline", f"{r['max_error_fast_vs_baseline']:.3e}"),
        ("one-off level-curve build", f"{r['build_time_s'] * 1e3:.1f} ms"),
        ("fast evaluation", f"{r['fast_eval_time_s'] * 1e3:.1f} ms for {r['n_fast']} gaits"),
        ("fast throughput (eval only)", f"{r['fast_throughput_eval_only']:.4g} gaits/s"),
        ("fast throughput (incl. build)", f"{r['fast_throughput_incl_build']:.4g} gaits/s"),
        ("baseline throughput", f"{r['baseline_throughput']:.4g} gaits/s "
                                f"({r['baseline_time_s']:.2f} s for {r['n_baseline']})"),
        ("reference time", f"{r['reference_time_s']:.2f} s for {r['n_baseline']}"),
        ("speedup fast/baseline (incl. build)",
         f"{r['speedup_incl_build']:.4g}x  (target >= 1000x)"),
        ("speedup fast/baseline (eval only)", f"{r['speedup_eval_only']:.4g}x"),
        (f"{r['field_grid']}x{r['field_grid']} scaling field (warm)",
         f"{r['field_time_warm_s'] * 1e3:.1f} ms  (target < 1 s)"),
        (f"{r['field_grid']}x{r['field_grid']} scaling field (cold, incl. build)",
         f"{r['field_time_cold_s'] * 1e3:.1f} ms"),
    ]
    w = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{w}}  {v}" for k, v in rows)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="small sample (a few seconds)")
    p.add_argument("--json", type=Path, metavar="OUT", help="also write the results as JSON")
    p.add_argument("--seed", type=int, default=12345)
    args = p.parse_args(argv)
    kw = dict(n_fast=2000, n_base=8, grid=201) if args.quick else {}
    r = run(seed=args.seed, **kw)
    print(table(r))
    if args.json:
        tmp = args.json.with_name(args.json.name + ".tmp")
        tmp.write_text(json.dumps(r, indent=2) + "\n")
        os.replace(tmp, args.json)
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
