"""The ``schedule`` (:class:`geogait.design.schedule.Schedule`), ``inverse``
(:func:`geogait.design.inverse.design_gait`) and ``follow`` (:func:`geogait.design.following.follow`)
sub-commands; each handler returns the exit status or raises, and
:func:`geogait.cli.main.main` reports the error.

>>> import argparse
>>> p = argparse.ArgumentParser(prog="geogait"); sub = p.add_subparsers()
>>> add_parsers(sub)
>>> p.parse_args(["inverse", "--to", "0", "1", "0.1"]).to
[0.0, 1.0, 0.1]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from geogait.cli.common import positive_int, subcommand
from geogait.errors import GeogaitError
from geogait.gaits import GAIT_PAIRS

__all__ = ["add_parsers", "cmd_schedule", "cmd_inverse", "cmd_follow", "inverse_report"]


def _gait_arg(p):
    p.add_argument("--gait", default="trot", choices=sorted(GAIT_PAIRS),
                   help="two-beat gait (default: trot = S13 <-> S24)")


def add_parsers(subparsers) -> None:
    """Add ``schedule``, ``inverse`` and ``follow`` to an ``argparse`` sub-parsers object."""
    from geogait.design.schedule import DEFAULT_DEGREE, DEFAULT_DTYPE, DEFAULT_RESOLUTION

    with subcommand(subparsers, "schedule", cmd_schedule,
            help="build and save a gain schedule (two subgait tables, .npz)",
            description="Sample the exact displacement of each subgait on a grid of its two "
            "inputs, check the interpolated per-cycle displacement against the exact evaluator "
            "over 20000 seeded random inputs, and save both tables with their metadata and a "
            "sha256 checksum as one .npz file (geogait.design.schedule.Schedule).",
            json="print the metadata and error as JSON") as p:
        _gait_arg(p)
        p.add_argument("--out", required=True, help="output .npz file (written atomically)")
        p.add_argument("--resolution", type=positive_int, default=DEFAULT_RESOLUTION,
                       help=f"grid points per input axis (default {DEFAULT_RESOLUTION})")
        p.add_argument("--degree", type=int, choices=(1, 3, 5), default=DEFAULT_DEGREE,
                       help=f"spline degree of the interpolant (default {DEFAULT_DEGREE})")
        p.add_argument("--dtype", choices=("float32", "float64"), default=DEFAULT_DTYPE,
                       help=f"storage type of the tables (default {DEFAULT_DTYPE})")

    with subcommand(subparsers, "inverse", cmd_inverse,
            help="inputs that give a displacement per cycle (least effort)",
            description="Inverse gait design: of the inputs u = (u1_a, u1_b, u2_a, u2_b) in "
            "[-1, 1]^4 whose exact displacement per cycle is the target (x, y, theta in the "
            "starting body frame), the one of least effort |u|^2. An unreachable target is an "
            "error that names the nearest reachable displacement, unless --clip.",
            json="print one JSON object: u1, u2 (pairs), z (exact), residual, ...") as p:
        p.add_argument("--to", nargs=3, type=float, required=True, metavar=("X", "Y", "THETA"),
                       help="target displacement per cycle (length units, length units, rad)")
        _gait_arg(p)
        p.add_argument("--clip", action="store_true",
                       help="if the target is unreachable, return the nearest reachable one")
        p.add_argument("--model", choices=("exact", "schedule"), default="exact",
                       help="solve against the exact model (default) or the gain schedule")
        p.add_argument("--schedule", default=None, metavar="FILE",
                       help="a schedule saved by `geogait schedule` (default: built in memory)")

    with subcommand(subparsers, "follow", cmd_follow,
            help="follow a reference path, one gait per cycle, against a slipping robot",
            description="Receding-horizon path following: at every cycle aim at the next pose of "
            "the reference path, solve the inverse design against the gain schedule and clip it "
            "to the reachable set. The robot slips every cycle (scale in [0.9, 1.1], heading "
            "error up to 0.02 rad, seeded). Open loop (the plan executed blind) unless "
            "--closed-loop (the planner sees the measured pose). Prints the cross-track and "
            "heading error of every cycle.") as p:
        p.add_argument("--path", default="figure8",
                       help="circle, figure8, lane_change or parallel_park (default figure8)")
        p.add_argument("--cycles", type=positive_int, default=None,
                       help="cycles to traverse the path in (default: the path's own)")
        _gait_arg(p)
        p.add_argument("--closed-loop", action="store_true", help="plan from the measured pose")
        p.add_argument("--seed", type=int, default=0, help="seed of the slip (default 0)")
        p.add_argument("--no-slip", action="store_true", help="a robot that does not slip")
        p.add_argument("--json", action="store_true",
                       help="print the run as one JSON object (per-cycle arrays and a summary)")
        p.add_argument("--record", action="store_true",
                       help="also write a rerun recording of the run (build/recordings/NAME.rrd)")
        p.add_argument("--out", default=None, help="with --record: the .rrd file or folder")
        p.add_argument("--smoke", action="store_true",
                       help="with --record: few samples per cycle (quick check)")


# --------------------------------------------------------------------------- schedule
def cmd_schedule(args) -> int:
    """Handler of ``schedule``."""
    from geogait.design.schedule import Schedule

    out = Path(args.out)
    if out.suffix.lower() != ".npz":
        raise GeogaitError(f"--out must end in .npz; got {str(out)!r}")
    sched = Schedule.build(args.gait, resolution=args.resolution, degree=args.degree,
                           dtype=args.dtype)
    err = sched.error()
    sched.save(out)
    if args.json:
        print(json.dumps({"path": str(out), "file_bytes": out.stat().st_size,
                          "table_bytes": sched.nbytes, "metadata": sched.meta, "error": err}))
        return 0
    kind = {1: "bilinear", 3: "bicubic", 5: "biquintic"}[sched.degree]
    n = sched.resolution
    print(f"wrote {out}: {args.gait} schedule, two {n} x {n} subgait tables, {kind}, "
          f"{args.dtype}, {sched.nbytes} bytes of tables ({out.stat().st_size} bytes on disk)\n"
          f"max error per cycle {err['max']:.2e} (rms {err['rms']:.1e}) against the exact "
          f"evaluator over {err['n']} random inputs (seed {err['seed']})")
    return 0


# --------------------------------------------------------------------------- inverse
def inverse_report(design) -> dict:
    """The ``inverse`` command's JSON object from an :class:`~geogait.design.inverse.GaitDesign`.

    ``u1``, ``u2`` (each a pair: the first and the second subgait's input, 13 and 24 for
    the trot), ``z`` -- the *exact* displacement per cycle of those inputs (the fast
    evaluator, whatever model was solved against) -- and ``residual`` = max ``|z - target|``
    (angle wrapped); then the solver's own fields (``clipped``, ``distance``, ``effort``...).

    >>> from geogait.design import planning
    >>> r = inverse_report(planning.design_gait([0.0, 1.0, 0.0]))
    >>> r["residual"] < 1e-10, len(r["u1"]), len(r["u2"])
    (True, 2, 2)
    """
    from geogait.mechanics import se2
    from geogait.gaits import cycle_displacement

    u = design.u
    z = cycle_displacement(design.gait, u[0], u[1], u[2], u[3])
    d = z - design.target
    d[2] = se2.wrap(d[2])
    rep = design.to_dict()
    rep.update({"u1": list(design.u1), "u2": list(design.u2), "z": [float(v) for v in z],
                "residual": float(abs(d).max()), "model_residual": float(design.residual),
                "pairs": [f"S{a}{b}" for a, b in GAIT_PAIRS[design.gait]]})
    return rep


def cmd_inverse(args) -> int:
    """Handler of ``inverse``."""
    from geogait.design import planning
    from geogait.design.schedule import Schedule

    if not all(math.isfinite(v) for v in args.to):
        raise GeogaitError(f"--to must be three finite numbers X Y THETA; got {args.to}")
    sched = None if args.schedule is None else Schedule.load(args.schedule, gait=args.gait)
    d = planning.design_gait(args.to, args.gait, clip=args.clip, model=args.model,
                         schedule=sched)
    rep = inverse_report(d)
    if args.json:
        print(json.dumps(rep))
        return 0
    (na, nb) = rep["pairs"]
    x, y, th = rep["z"]
    lines = [f"{args.gait}: target x = {args.to[0]:+.6f}  y = {args.to[1]:+.6f}  "
             f"theta = {args.to[2]:+.6f} rad per cycle"]
    if rep["clipped"]:
        lines.append(f"unreachable: clipped to the nearest reachable displacement, at "
                     f"distance {rep['distance']:.6g}")
    lines += [f"u1 ({na}, {nb}) = ({rep['u1'][0]:+.9f}, {rep['u1'][1]:+.9f})",
              f"u2 ({na}, {nb}) = ({rep['u2'][0]:+.9f}, {rep['u2'][1]:+.9f})",
              f"exact z = ({x:+.9f}, {y:+.9f}, {th:+.9f})   residual {rep['residual']:.1e}   "
              f"effort |u|^2 = {rep['effort']:.6f}"]
    print("\n".join(lines))
    return 0


# --------------------------------------------------------------------------- follow
def cmd_follow(args) -> int:
    """Handler of ``follow``."""
    from geogait.design import planning
    from geogait.output import scenarios as scn

    if args.record:
        sc = scn.path_following(smoke=args.smoke, path=args.path, closed_loop=args.closed_loop,
                                cycles=args.cycles, gait=args.gait, seed=args.seed,
                                slip=not args.no_slip)
        res = sc.following
    else:
        if args.out is not None or args.smoke:
            raise GeogaitError("--out and --smoke go with --record")
        slip = (planning.SlipModel(seed=args.seed) if not args.no_slip else
                planning.SlipModel(scale=(1.0, 1.0), heading=0.0, seed=args.seed))
        res = planning.follow(args.path, args.gait, cycles=args.cycles,
                              closed_loop=args.closed_loop, slip=slip)
    if args.json:
        print(json.dumps(res.to_dict()))
    else:
        _print_run(res)
    if args.record:
        from geogait.cli.common import recording_path, human_size
        from geogait.output.recording import record

        path = record(sc, recording_path(args.out, sc.name))
        print(f"wrote {path} ({human_size(path.stat().st_size)})",
              file=sys.stderr if args.json else sys.stdout)
    return 0


def _print_run(res) -> None:
    s = res.summary()
    loop = "closed loop" if res.closed_loop else "open loop"
    print(f"{res.gait} following {res.path.name} over {res.path.cycles} cycles, {loop}, "
          f"slip scale [{res.slip_scale.min():.3f}, {res.slip_scale.max():.3f}], heading "
          f"error up to {abs(res.slip_heading).max():.4f} rad")
    print(f"{'cycle':>5}  {'u1_a':>7} {'u1_b':>7} {'u2_a':>7} {'u2_b':>7}  "
          f"{'cross-track':>11}  {'heading (rad)':>13}  clipped")
    for k, u in enumerate(res.u):
        print(f"{k + 1:>5}  {u[0]:+7.4f} {u[1]:+7.4f} {u[2]:+7.4f} {u[3]:+7.4f}  "
              f"{res.cross_track[k + 1]:+11.5f}  {res.heading_error[k + 1]:+13.5f}  "
              f"{'yes' if res.clipped[k] else ''}")
    print(f"cross-track max {s['cross_track']['max']:.4f} rms {s['cross_track']['rms']:.4f}; "
          f"heading max {s['heading']['max']:.4f} rad; position max "
          f"{s['position']['max']:.4f}; {s['clipped_cycles']} cycle(s) clipped")
