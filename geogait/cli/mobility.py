"""The ``mobility`` (:func:`geogait.mobility.metrics.metrics`) and ``sweep``
(:func:`geogait.mobility.sweep.sweep`; rerun it to resume) sub-commands; each handler
returns the exit status or raises, and :func:`geogait.cli.main.main` reports the error.

>>> import argparse
>>> p = argparse.ArgumentParser(prog="geogait"); sub = p.add_subparsers()
>>> add_parsers(sub)
>>> p.parse_args(["sweep", "--grid", "3", "--out", "s.json"]).grid
3
>>> parse_body("aspect=2,hind_ratio=1.5")
{'aspect': 2.0, 'hind_ratio': 1.5}
"""

from __future__ import annotations

import json
import math

from geogait.cli.common import count, subcommand
from geogait.errors import InputRangeError, UnknownNameError
from geogait.gaits import GAIT_PAIRS

__all__ = ["add_parsers", "cmd_mobility", "cmd_sweep", "parse_body"]

_BODY_KEYS = ("aspect", "hind_ratio", "hip_angle", "half_length", "front_length", "swing")


def parse_body(text: str) -> dict:
    """``"aspect=2,hind_ratio=1.5"`` -> ``{"aspect": 2.0, "hind_ratio": 1.5}``.

    Raises
    ------
    UnknownNameError
        A key that is not a :class:`~geogait.mobility.body.Body` parameter.
    InputRangeError
        An item not of the form ``key=number``.
    """
    out = {}
    for item in filter(None, (s.strip() for s in text.split(","))):
        key, sep, value = item.partition("=")
        key = key.strip().replace("-", "_")
        if not sep:
            raise InputRangeError(f"--body items must be key=value; got {item!r}")
        if key not in _BODY_KEYS:
            raise UnknownNameError(f"unknown body parameter {key!r} in --body; choose from "
                                   f"{', '.join(_BODY_KEYS)}")
        try:
            out[key] = float(value)
        except ValueError:
            raise InputRangeError(f"--body {key} must be a number; got {value!r}") from None
    return out


def _gait_list(text: str) -> tuple:
    gaits = tuple(s.strip() for s in text.split(",") if s.strip())
    bad = [g for g in gaits if g not in GAIT_PAIRS]
    if bad or not gaits:
        raise UnknownNameError(f"unknown gait {bad[0] if bad else text!r} in --gaits; choose "
                               f"from {', '.join(sorted(GAIT_PAIRS))}")
    return gaits


def _json_value(v):
    if isinstance(v, list):
        return [_json_value(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return v


def cmd_mobility(args) -> int:
    from geogait.mobility import metrics as mobility

    body = mobility.Body(**parse_body(args.body))
    m = mobility.metrics(body, gait=args.gait)
    t = m.as_dict()   # plain floats for reading: inf and nan as Python prints them
    if args.json:
        d = {k: _json_value(v) for k, v in t.items()}
        d["body"] = {k: getattr(body, k) for k in _BODY_KEYS}
        print(json.dumps(d, sort_keys=True))
        return 0
    print(f"{args.gait}, body {body.system().name}")
    for key in ("forward", "backward", "right", "left", "steering_authority",
                "turning_radius"):
        print(f"  {key:20s} {t[key]}")
    print(f"  {'anisotropy':20s} {t['anisotropy']} (circle radii {t['radii']})")
    print(f"  {'pure_ratio':20s} {t['pure_ratio']} (limb ratio {t['limb_ratio']})")
    return 0


def cmd_sweep(args) -> int:
    from geogait.mobility import sweep

    grid = sweep.default_grid(args.grid, args.angles, _gait_list(args.gaits))
    try:
        rep = sweep.sweep(grid, args.out, workers=args.workers, scheduler=args.scheduler,
                          progress=not args.no_progress)
    except KeyboardInterrupt:  # the finished cells are saved; the sweep said how to resume
        return 130
    print(f"sweep: {rep.cells} cells ({rep.computed} computed, {rep.reused} reused, "
          f"{rep.failed} failed) in {rep.seconds:.1f} s -> {rep.path}")
    return 0


def add_parsers(subparsers) -> None:
    """Add the ``mobility`` and ``sweep`` sub-commands to an ``argparse`` sub-parsers object."""
    with subcommand(subparsers, "mobility", cmd_mobility,
            help="mobility metrics of one body and one gait",
            description="Mobility metrics (geogait.mobility.metrics) of one sprawled quadruped "
            "and one two-beat gait: fastest forward, backward and sideways motion per cycle, "
            "anisotropy, steering authority, turning radius at full stride, pure-translation flow "
            "times. The body is the fiducial one unless --body changes its parameters.",
            json=True) as p:
        p.add_argument("--body", default="", metavar="KEY=VALUE,...",
                       help=f"body parameters, e.g. aspect=1,hind_ratio=1.5,hip_angle=0 (keys: "
                       f"{', '.join(_BODY_KEYS)})")
        p.add_argument("--gait", default="trot", choices=sorted(GAIT_PAIRS))

    with subcommand(subparsers, "sweep", cmd_sweep,
            help="the mobility sweep over body shapes, on Dask",
            description="Sweep the mobility metrics over aspect ratio and hind/front leg ratio "
            "(2^linspace(-1, 1, N) each) and hip angle (linspace(-pi/6, pi/6, M)) on a Dask "
            "LocalCluster (one worker per core by default) or an existing scheduler. Finished "
            "cells are cached beside --out; rerun the same command to resume.") as p:
        p.add_argument("--grid", type=count(1), default=41,
                       help="values per ratio axis (default 41)")
        p.add_argument("--angles", type=count(1), default=5,
                       help="hip angles (default 5)")
        p.add_argument("--gaits", default="trot,bound", help="comma-separated (default trot,bound)")
        w = p.add_mutually_exclusive_group()
        w.add_argument("--workers", type=count(1), default=None,
                       help="LocalCluster worker processes (default: one per core)")
        w.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="address of an existing Dask scheduler, e.g. tcp://host:8786")
        p.add_argument("--out", required=True, help="result JSON file (written atomically)")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")
