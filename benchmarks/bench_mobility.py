#!/usr/bin/env python
"""Benchmark: one body's mobility metrics, and the Dask sweep on one and on two workers.

In one process this script measures

* **one body**: :func:`geogait.mobility.metrics.metrics` with the fast level-curve walk
  (``method="fast"``), on a sample of bodies of the default sweep grid (every 20th value of
  each ratio, every other hip angle), trot and bound, in CPU seconds per body;
* **baselines**, on the same bodies: the same metrics on the library's own level curves
  and reference finder (``method="library"``: adaptive DOP853 with events, the whole
  closed curve, saddle events), and the straightforward non-vectorised evaluation -- one
  :class:`geogait.TwoBeatGait` per input, in a Python loop -- timed on 300 gaits per body and
  charged for as many gaits as the fast search evaluates (counted); both as ratios to fast;
* the largest difference between the fast and the library metrics (accuracy);
* **the sweep**: a sample grid of one gait (every fifth value of each ratio, all five hip
  angles: 405 cells) through :func:`geogait.mobility.sweep.sweep` on a
  ``LocalCluster`` with one worker, then with two, each from an empty cache, in the same
  run: throughput in cells per second (steady state, first to last finished cell, and
  overall including the cluster start), and the parallel efficiency
  ``throughput_2 / (2 throughput_1)``;
* the estimated wall time of the full 41 x 41 x 5 sweep of one gait on two workers:
  ``8405`` cells at the two-worker steady-state throughput plus the cluster start; and, since
  other work on a shared machine slows the wall clock, the same from the cells' own CPU
  seconds (recorded by :func:`geogait.mobility.sweep.run_cell`): ``8405 * mean CPU / 2`` plus the
  start; and from the one-body time (the fastest of ``--repeat`` runs per body, the least
  disturbed by other processes) plus the Dask overhead per cell measured on one worker:
  the time on two otherwise idle cores.

The machine may be shared: the load average before and after is printed with the results.

Usage::

    python benchmarks/bench_mobility.py [--quick] [--gait trot] [--json out.json]
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import geogait as gg  # noqa: E402
from geogait.mobility import evaluator  # noqa: E402
from geogait.mobility import metrics as mb  # noqa: E402
from geogait.mobility.body import Body  # noqa: E402
from geogait.mobility import sweep as sw  # noqa: E402

FULL_CELLS = 41 * 41 * 5


def sample_grid(step: int, gaits) -> sw.Grid:
    g = sw.default_grid()
    return sw.Grid(g.aspect[::step], g.hind_ratio[::step], g.hip_angle, tuple(gaits))


class Counter:
    """Counts the gaits a metrics call evaluates (patched GaitEvaluator.net)."""

    def __init__(self):
        self.n = 0
        self._orig = evaluator.GaitEvaluator.net

        def net(ev, *a, **k):
            z = self._orig(ev, *a, **k)
            self.n += int(np.prod(z[0].shape[:-1]))
            return z

        evaluator.GaitEvaluator.net = net

    def close(self):
        evaluator.GaitEvaluator.net = self._orig


def loop_baseline(body, gait, n, rng):
    """CPU seconds per gait of one TwoBeatGait per input (u1 scaling inputs, u2 slides)."""
    system = body.system()
    ref = evaluator.GaitEvaluator(system, gait)          # reference shapes and feasible boxes
    box = ref.scaling_box() or ((0.0, 0.0), (0.0, 0.0))
    u = np.stack([rng.uniform(*box[0], n), rng.uniform(*box[1], n)], -1)
    stars = ref.alpha_star
    gg.TwoBeatGait(gait, u1=u[0], system=system, alpha_star=stars)   # one-off curve build
    t = time.process_time()
    for a, b in u:
        gg.TwoBeatGait(gait, u1=(a, b), system=system, alpha_star=stars).net_displacement()
    return (time.process_time() - t) / n


def one_body(bodies, gaits, n_loop, accuracy: bool, repeat: int):
    rng = np.random.default_rng(12)
    rows = []
    for gait in gaits:
        for b in bodies:
            cnt = Counter()
            times = []
            try:
                for _ in range(repeat):          # the least disturbed of `repeat` runs
                    cnt.n = 0
                    t = time.process_time()
                    mf = mb.metrics(b, gait)
                    times.append(time.process_time() - t)
            except gg.GeogaitError:
                cnt.close()
                continue
            t_fast = min(times)
            cnt.close()
            t = time.process_time()
            ml = mb.metrics(b, gait, method="library")
            t_lib = time.process_time() - t
            per_gait = loop_baseline(b, gait, n_loop, rng)
            diff = 0.0
            if accuracy:
                for k, v in mf.as_dict().items():
                    if k in ("gait", "method", "fallbacks"):
                        continue
                    x, y = np.array(v, float), np.array(ml.as_dict()[k], float)
                    fin = np.isfinite(x) & np.isfinite(y)
                    if k == "anisotropy":          # a ratio of ~400: compare relatively
                        x, y = x / np.maximum(1, np.abs(y)), y / np.maximum(1, np.abs(y))
                    if fin.any():
                        diff = max(diff, float(np.abs(x[fin] - y[fin]).max()))
            rows.append(dict(gait=gait, body=(b.aspect, b.hind_ratio, b.hip_angle),
                             fast=t_fast, library=t_lib, gaits=cnt.n,
                             loop=per_gait * cnt.n, diff=diff))
    return rows


def sweep_throughput(grid, workers, folder):
    stamps = []
    t0 = time.perf_counter()
    rep = sw.sweep(grid, folder / f"w{workers}.json", workers=workers, progress=False,
                   on_cell=lambda c, d, n: stamps.append(time.perf_counter()))
    wall = time.perf_counter() - t0
    steady = (len(stamps) - 1) / (stamps[-1] - stamps[0])
    cpu = [json.loads(p.read_text())["result"]["cpu_s"] for p in rep.cache.glob("*.json")]
    return dict(workers=workers, cells=rep.cells, wall=wall, start=stamps[0] - t0,
                steady=steady, overall=rep.cells / wall, failed=rep.failed,
                cpu_mean=float(np.mean(cpu)), cpu_max=float(np.max(cpu)),
                bytes=(folder / f"w{workers}.json").read_bytes())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer bodies and a smaller sweep")
    ap.add_argument("--gait", default="trot", help="gait of the sweep timing (default trot)")
    ap.add_argument("--json", type=Path, help="also write the numbers to this file")
    ap.add_argument("--repeat", type=int, default=3,
                    help="time each body's fast metrics this often, keep the fastest")
    args = ap.parse_args()
    load0 = os.getloadavg()
    step = 40 if args.quick else 20
    g = sample_grid(step, ("trot", "bound"))
    bodies = [Body(a, h, p) for a in g.aspect for h in g.hind_ratio for p in g.hip_angle[::2]]
    print(f"one body: {len(bodies)} bodies x 2 gaits (fast, library, loop baseline) ...",
          file=sys.stderr)
    rows = one_body(bodies, ("trot", "bound"), 100 if args.quick else 300, True, args.repeat)
    fast = np.array([r["fast"] for r in rows])
    fast_gait = {g: float(np.mean([r["fast"] for r in rows if r["gait"] == g]))
                 for g in ("trot", "bound")}
    lib = np.array([r["library"] for r in rows])
    loop = np.array([r["loop"] for r in rows])
    out = {
        "bodies": len(rows), "fast_median_s": float(np.median(fast)),
        "fast_mean_s": float(fast.mean()), "fast_max_s": float(fast.max()),
        "library_median_s": float(np.median(lib)), "loop_median_s": float(np.median(loop)),
        "ratio_library_over_fast": float(np.median(lib / fast)),
        "ratio_loop_over_fast": float(np.median(loop / fast)),
        "gaits_per_metrics_median": float(np.median([r["gaits"] for r in rows])),
        "max_diff_fast_vs_library": float(max(r["diff"] for r in rows)),
        "fast_mean_trot_s": fast_gait["trot"], "fast_mean_bound_s": fast_gait["bound"],
    }
    sgrid = sample_grid(10 if args.quick else 5, (args.gait,))
    print(f"sweep: {len(sgrid.cells())} cells of the {args.gait} on 1 worker, then 2 ...",
          file=sys.stderr)
    with tempfile.TemporaryDirectory() as d:
        one = sweep_throughput(sgrid, 1, Path(d))
        two = sweep_throughput(sgrid, 2, Path(d))
    out.update(
        sweep_cells=one["cells"], sweep_gait=args.gait,
        sweep_1_worker_cells_per_s=one["steady"], sweep_2_workers_cells_per_s=two["steady"],
        sweep_1_worker_overall_cells_per_s=one["overall"],
        sweep_2_workers_overall_cells_per_s=two["overall"],
        cluster_start_1_s=one["start"], cluster_start_2_s=two["start"],
        parallel_efficiency=two["steady"] / (2 * one["steady"]),
        identical_bytes_1_vs_2=one["bytes"] == two["bytes"],
        full_41x41x5_one_gait_2_workers_min=(FULL_CELLS / two["steady"] + two["start"]) / 60,
        cell_cpu_mean_s=one["cpu_mean"], cell_cpu_max_s=one["cpu_max"],
        cell_cpu_mean_2_workers_s=two["cpu_mean"],
        full_41x41x5_one_gait_cpu_bound_min=(FULL_CELLS * one["cpu_mean"] / 2 + two["start"]) / 60,
        dask_overhead_per_cell_s=max(0.0, 1 / one["steady"] - one["cpu_mean"]),
        full_41x41x5_one_gait_from_one_body_min=(
            FULL_CELLS * (fast_gait[args.gait] + max(0.0, 1 / one["steady"] - one["cpu_mean"]))
            / 2 + two["start"]) / 60,
        load_before=list(load0), load_after=list(os.getloadavg()),
        python=platform.python_version(), cpus=os.cpu_count(),
    )
    w = max(len(k) for k in out)
    for k, v in out.items():
        print(f"{k:<{w}}  {v:.4g}" if isinstance(v, float) else f"{k:<{w}}  {v}")
    if args.json:
        args.json.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
