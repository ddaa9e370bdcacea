#!/usr/bin/env python
"""Benchmark: gain schedules, inverse design, planning and the separable field (issue 13).

In one process, on one seeded sample, each item is timed against a straightforward
in-process baseline and reported as a ratio:

* **schedule lookup** (vectorised, per query) vs the exact fast evaluator
  :func:`geogait.cycle_displacement` on the same queries;
* **inverse design** (:func:`geogait.design.inverse.design_gait`, median per target, exact to 1e-10 on
  the fast evaluator) vs ``scipy.optimize.least_squares`` from a fixed start
  ``u = (0.5, 0.5, 0, 0)`` on the exact evaluator (one ``cycle_displacement`` call per
  residual, finite-difference Jacobian, no schedule, no effort rule);
* **planning** (one receding-horizon cycle of the closed-loop figure-eight against the
  schedule, median per cycle) vs the same planner with the baseline inverse design;
* **201 x 201 scaling field**, warm: :func:`geogait.gaits.fields.separable_field` (2 x 201 subgait
  evaluations and one group product per point) and :func:`geogait.gaits.fields.scaling_field`
  (which calls it) vs both subgaits evaluated at every grid point
  (:func:`geogait.cycle_displacement` on the grid, what ``scaling_field`` did before).

It also prints the schedule's error table (resolutions x degree x storage type: max, rms and
99th percentile of the per-cycle error against the exact evaluator over 20000 random inputs,
with the size of the tables in bytes), the reachable set's extent, and the closed- vs
open-loop tracking errors of the seeded figure-eight.

Times are wall-clock (``perf_counter``) and CPU (``process_time``) seconds of this process;
on a shared machine the CPU figure is the steadier one.  Vectorised items take the best of
several calls; per-target and per-cycle items the best of ``REPEAT`` calls of each target
(deterministic, so every repeat does the same work), then the median over targets.  The load
average is printed.

Usage::

    python benchmarks/bench_planning.py [--quick] [--json out.json]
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
from scipy.optimize import least_squares  # noqa: E402

import geogait as gg  # noqa: E402
import geogait.design as pl  # noqa: E402
from geogait.mechanics import se2  # noqa: E402
from geogait.design.schedule import Schedule  # noqa: E402
from geogait.gaits.fields import separable_field  # noqa: E402


#: Each target (and each planning cycle) is timed this many times; the least time counts.
REPEAT = 3


def say(*a):
    print(*a, file=sys.stderr, flush=True)


def clock():
    return time.perf_counter(), time.process_time()


def since(t):
    w, c = clock()
    return w - t[0], c - t[1]


def best_of(fn, repeat):
    """Least wall and CPU time of ``repeat`` calls of ``fn`` and its last result."""
    bw, bc, out = np.inf, np.inf, None
    for _ in range(repeat):
        t = clock()
        out = fn()
        w, c = since(t)
        bw, bc = min(bw, w), min(bc, c)
    return bw, bc, out


def wrapped(d):
    d = np.array(d, float)
    d[..., 2] = se2.wrap(d[..., 2])
    return d


def exact(u):
    u = np.asarray(u, float)
    return gg.cycle_displacement("trot", u[..., 0], u[..., 1], u[..., 2], u[..., 3])


# ---------------------------------------------------------------------------- items
def error_table(resolutions, n_err, seed):
    rows = []
    for degree in (3, 5):
        for n in resolutions:
            for dtype in ("float64", "float32"):
                e = Schedule.build("trot", resolution=n, dtype=dtype, degree=degree).error(n_err, seed)
                rows.append({"degree": degree, "resolution": n, "dtype": dtype, **e})
                say(f"  error table: degree {degree}, {n} x {n}, {dtype}: max {e['max']:.2e}")
    return rows


def lookup_speed(sched, n_query, seed, repeat):
    u = np.random.default_rng(seed).uniform(-1, 1, size=(n_query, 4))
    sched.lookup(u[:10])
    w, c, z = best_of(lambda: sched.lookup(u), repeat)
    bw, bc, zb = best_of(lambda: exact(u), max(1, repeat // 2))
    return {"n_query": n_query, "lookup_us_per_query_wall": w / n_query * 1e6,
            "lookup_us_per_query_cpu": c / n_query * 1e6,
            "baseline_us_per_query_wall": bw / n_query * 1e6,
            "baseline_us_per_query_cpu": bc / n_query * 1e6,
            "ratio_cpu": bc / c, "ratio_wall": bw / w,
            "max_error": float(np.abs(wrapped(z - zb)).max())}


def baseline_inverse(zt, u0=(0.5, 0.5, 0.0, 0.0)):
    """``scipy.optimize.least_squares`` from a fixed start on the exact evaluator."""
    def res(u):
        return wrapped(exact(u) - zt)

    sol = least_squares(res, np.asarray(u0, float), bounds=(-1.0, 1.0), xtol=1e-15, ftol=1e-15,
                        gtol=1e-15, max_nfev=400)
    return sol.x, float(np.abs(sol.fun).max())


def inverse_speed(n_targets, n_base, seed):
    rng = np.random.default_rng(seed)
    U = rng.uniform(-1, 1, size=(n_targets, 4))
    Z = exact(U)
    pl.design_gait(Z[0])  # warm: default schedule, model and seed tree
    wall, cpu, res, excess = [], [], [], []
    for k, (u, z) in enumerate(zip(U, Z)):
        w, c, d = best_of(lambda: pl.design_gait(z), REPEAT)
        wall.append(w)
        cpu.append(c)
        res.append(float(np.abs(wrapped(exact(d.u) - z)).max()))  # on the library evaluator
        excess.append(float(d.effort - u @ u))
        if k % 50 == 0:
            say(f"  inverse design: {k + 1}/{n_targets}")
    bw, bc, bres = [], [], []
    for k, z in enumerate(Z[:n_base]):
        t = clock()
        _, r = baseline_inverse(z)  # one shot: it is slow enough
        w, c = since(t)
        bw.append(w)
        bc.append(c)
        bres.append(r)
        say(f"  baseline least_squares: {k + 1}/{n_base} ({w:.2f} s, residual {r:.1e})")
    return {"n_targets": n_targets, "n_baseline": n_base,
            "median_ms_wall": 1e3 * float(np.median(wall)),
            "median_ms_cpu": 1e3 * float(np.median(cpu)),
            "p90_ms_cpu": 1e3 * float(np.quantile(cpu, 0.9)),
            "max_residual": max(res),
            "effort_above_forward_input": int(sum(x > 1e-12 for x in excess)),
            "baseline_median_ms_wall": 1e3 * float(np.median(bw)),
            "baseline_median_ms_cpu": 1e3 * float(np.median(bc)),
            "baseline_max_residual": max(bres),
            "baseline_solved_to_1e-10": int(sum(r < 1e-10 for r in bres)),
            "ratio_cpu": float(np.median(bc) / np.median(cpu)),
            "ratio_wall": float(np.median(bw) / np.median(wall))}


def planning_speed(n_base_cycles):
    ref = pl.reference_path("figure8")
    sched = pl.default_schedule()
    slip = pl.SlipModel()
    f, e = slip.draw(ref.cycles)
    plant = sched.model()

    def run(plan, cycles):
        g, prev, wall, cpu = ref.poses[0].copy(), None, [], []
        for k in range(cycles):
            w, c, u = best_of(lambda: plan(g, ref.poses[k + 1], prev), REPEAT)
            wall.append(w)
            cpu.append(c)
            prev = u
            g = se2.compose(g, pl.SlipModel.apply(plant.jacobian1(u)[0], f[k], e[k]))
        return wall, cpu

    def ours(g, r, prev):
        return pl.plan_cycle(g, r, "trot", "schedule", sched, prev).u

    def base(g, r, prev):
        return baseline_inverse(se2.relative(g, r))[0]

    w, c = run(ours, ref.cycles)
    say(f"  planning: {ref.cycles} cycles of the figure-eight")
    bw, bc = run(base, n_base_cycles)
    say(f"  baseline planning: {n_base_cycles} cycles")
    return {"cycles": ref.cycles, "median_ms_wall": 1e3 * float(np.median(w)),
            "median_ms_cpu": 1e3 * float(np.median(c)),
            "max_ms_cpu": 1e3 * float(np.max(c)),
            "baseline_cycles": n_base_cycles,
            "baseline_median_ms_wall": 1e3 * float(np.median(bw)),
            "baseline_median_ms_cpu": 1e3 * float(np.median(bc)),
            "ratio_cpu": float(np.median(bc) / np.median(c)),
            "ratio_wall": float(np.median(bw) / np.median(w))}


def per_point_field(grid):
    """The baseline: both subgaits evaluated at every grid point, then their product."""
    g = np.linspace(-1.0, 1.0, grid)
    A, B = np.meshgrid(g, g, indexing="ij")
    return gg.cycle_displacement("trot", A, B, 0.0, 0.0)


def field_speed(grid, repeat):
    separable_field("trot", grid=grid)  # warm the level curves
    per_point_field(5)
    w, c, f = best_of(lambda: separable_field("trot", grid=grid), repeat)
    cw, cc, h = best_of(lambda: gg.gaits.control.scaling_field("trot", grid=grid), repeat)
    bw, bc, z = best_of(lambda: per_point_field(grid), max(1, repeat // 3))
    return {"grid": grid, "warm_ms_wall": 1e3 * w, "warm_ms_cpu": 1e3 * c,
            "control_warm_ms_wall": 1e3 * cw, "control_warm_ms_cpu": 1e3 * cc,
            "baseline_warm_ms_wall": 1e3 * bw, "baseline_warm_ms_cpu": 1e3 * bc,
            "ratio_cpu": bc / c, "ratio_wall": bw / w, "control_ratio_cpu": bc / cc,
            "max_difference": float(np.abs(wrapped(f.z - z)).max()),
            "control_max_difference": float(np.abs(wrapped(h.z - z)).max())}


def follow_errors():
    runs = pl.compare_loops("figure8")
    out = {}
    for name, r in runs.items():
        s = r.summary()
        out[name] = {k: v for k, v in s.items()}
        out[name]["per_cycle"] = {"cross_track": r.cross_track.tolist(),
                                  "heading": r.heading_error.tolist(),
                                  "position": r.position_error.tolist()}
    return out


def run(quick=False, seed=12345):
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    sched = pl.default_schedule()
    say("schedule error table")
    table = error_table((9, 13, 17) if quick else (9, 13, 17, 25, 33), 4000 if quick else 20000,
                        seed)
    say("schedule lookup")
    lookup = lookup_speed(sched, 20000 if quick else 200000, seed, 3 if quick else 7)
    say("inverse design")
    inv = inverse_speed(40 if quick else 300, 3 if quick else 10, seed)
    say("planning")
    plan = planning_speed(2 if quick else 5)
    say("separable field")
    field = field_speed(201, 3 if quick else 10)
    say("reachable extent")
    ext = pl.reachable_extent("trot", samples=pl.reachable_set(n=13))
    say("closed vs open loop")
    loops = follow_errors()
    return {"geogait_version": gg.__version__, "python": platform.python_version(),
            "numpy": np.__version__, "machine": platform.machine(), "threads": 1,
            "load_average_1min": load, "seed": seed, "default_schedule": sched.meta,
            "default_schedule_bytes": sched.nbytes, "error_table": table, "lookup": lookup,
            "inverse": inv, "planning": plan, "field": field, "extent": ext, "loops": loops,
            "targets": {"lookup_us": 2.0, "inverse_ms": 1.0, "planning_ms": 5.0,
                        "field_ms": 10.0, "schedule_error": 1e-4}}


def report(r) -> str:
    L = []
    L.append(f"geogait {r['geogait_version']}, python {r['python']}, numpy {r['numpy']}, "
             f"load average {r['load_average_1min']:.1f}")
    L.append("")
    L.append("schedule error per cycle vs exact (random inputs), by resolution / degree / storage:")
    L.append(f"  {'degree':>6} {'n x n':>7} {'dtype':>8} {'max':>9} {'rms':>9} {'p99':>9} "
             f"{'bytes':>7}")
    for row in r["error_table"]:
        L.append(f"  {row['degree']:>6} {row['resolution']:>3} x{row['resolution']:>3} "
                 f"{row['dtype']:>8} {row['max']:>9.2e} {row['rms']:>9.2e} {row['p99']:>9.2e} "
                 f"{row['bytes']:>7}")
    m = r["default_schedule"]
    L.append(f"default: {m['resolution']} x {m['resolution']}, degree {m['degree']}, "
             f"{m['dtype']}, {r['default_schedule_bytes']} bytes of tables")
    L.append("")
    lk, inv, pln, fld = r["lookup"], r["inverse"], r["planning"], r["field"]
    L.append(f"lookup: {lk['lookup_us_per_query_cpu']:.3f} us/query cpu "
             f"({lk['lookup_us_per_query_wall']:.3f} wall) over {lk['n_query']} queries; baseline "
             f"(exact evaluator) {lk['baseline_us_per_query_cpu']:.2f} us/query; ratio "
             f"{lk['ratio_cpu']:.1f}x (target <= 2 us)")
    L.append(f"inverse design: median {inv['median_ms_cpu']:.3f} ms cpu ({inv['median_ms_wall']:.3f} "
             f"wall), p90 {inv['p90_ms_cpu']:.2f} ms, over {inv['n_targets']} targets, max residual "
             f"{inv['max_residual']:.1e} on the fast evaluator, effort above the forward "
             f"input's in {inv['effort_above_forward_input']}; baseline least_squares median "
             f"{inv['baseline_median_ms_cpu']:.0f} ms cpu, {inv['baseline_solved_to_1e-10']}/"
             f"{inv['n_baseline']} solved to 1e-10; ratio {inv['ratio_cpu']:.0f}x (target <= 1 ms)")
    L.append(f"planning: median {pln['median_ms_cpu']:.3f} ms/cycle cpu ({pln['median_ms_wall']:.3f}"
             f" wall), max {pln['max_ms_cpu']:.2f} ms, {pln['cycles']} cycles; baseline "
             f"{pln['baseline_median_ms_cpu']:.0f} ms/cycle; ratio {pln['ratio_cpu']:.0f}x "
             "(target <= 5 ms)")
    L.append(f"201 x 201 scaling field warm: separable_field {fld['warm_ms_cpu']:.2f} ms cpu "
             f"({fld['warm_ms_wall']:.2f} wall), control.scaling_field "
             f"{fld['control_warm_ms_cpu']:.2f} ms cpu; baseline (both subgaits at every point) "
             f"{fld['baseline_warm_ms_cpu']:.0f} ms; ratios {fld['ratio_cpu']:.0f}x, "
             f"{fld['control_ratio_cpu']:.0f}x; max difference {fld['max_difference']:.1e}, "
             f"{fld['control_max_difference']:.1e} (target <= 10 ms)")
    L.append("")
    L.append("reachable extent per cycle (any inputs / pure motion):")
    for k, v in r["extent"].items():
        L.append(f"  {k:>10}: {v['any']['value']:+.6f} at u = {np.round(v['any']['u'], 4).tolist()}"
                 f" / {v['pure']['value']:+.6f} at u = {np.round(v['pure']['u'], 4).tolist()}")
    L.append("")
    L.append("seeded figure-eight (64 cycles, slip 0.9-1.1 and +-0.02 rad, seed 0):")
    for name, s in r["loops"].items():
        L.append(f"  {name:>6} loop: cross-track max {s['cross_track']['max']:.3f} rms "
                 f"{s['cross_track']['rms']:.3f} final {s['cross_track']['final']:.3f}; heading max "
                 f"{s['heading']['max']:.3f} rms {s['heading']['rms']:.3f}; position max "
                 f"{s['position']['max']:.3f} final {s['position']['final']:.3f}; clipped "
                 f"{s['clipped_cycles']}")
    return "\n".join(L)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="small samples (about a minute)")
    p.add_argument("--json", type=Path, metavar="OUT", help="also write the results as JSON")
    p.add_argument("--seed", type=int, default=12345)
    args = p.parse_args(argv)
    r = run(args.quick, args.seed)
    print(report(r))
    if args.json:
        from geogait._io import atomic_write

        atomic_write(args.json, lambda f: f.write((json.dumps(r, indent=2) + "\n").encode()))
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
