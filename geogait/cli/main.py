"""The geogait command line, ``python -m geogait <command> ...``: :func:`build_parser` and
:func:`main`, the one error path, and the gait commands (``displacement``, ``field``,
``trajectory``, ``gaits``, ``audit``); ``record``/``replay``, ``mobility``/``sweep`` and
``schedule``/``inverse``/``follow`` are in :mod:`.record`, :mod:`.mobility` and
:mod:`.planning`, what they share in :mod:`.common`. Every command has ``--help``; the
book's API page (The command line) describes them, their errors and exit statuses.

>>> main(["displacement", "--scale", "1", "1", "--json"])  # doctest: +ELLIPSIS
{"gait": "trot", ...}
0
>>> main(["displacement", "--slide", "-1e-1", "-.5"])  # doctest: +ELLIPSIS
trot S13 <-> S24   u1 = (1, 1)   u2 = (-0.1, -0.5)
...
0
"""

from __future__ import annotations

import argparse
import json
import re
import sys

import numpy as np

from geogait._version import __version__
from geogait.gaits import control
from geogait.mechanics import se2
from geogait.errors import GeogaitError, InputRangeError
from geogait.gaits import GAIT_PAIRS, MAX_SAMPLES, SIGMA, T0, TwoBeatGait
from geogait.cli.common import (
    API_TO_CLI, EXIT_CODES, PROG, PROGRESS_GAITS, Parser, clean_zero, format_pose, json_float,
    write_csv, add_gait_args, check_out_path, count, parse_labels,
    subcommand, write_output,
)

__all__ = ["main", "build_parser", "displacement_report", "AUDIT_KEYS"]


def displacement_report(gait: TwoBeatGait, cycles: int = 1) -> dict:
    """The ``displacement`` command's result as a JSON-ready dict.

    >>> r = displacement_report(TwoBeatGait("trot"))
    >>> sorted(r)[:3], r["turning_radius"] is None
    (['cycles', 'gait', 'inputs'], True)
    """
    if int(cycles) < 1:
        raise InputRangeError(f"--cycles must be at least 1; got {cycles}")
    za, zb = gait.subgait_displacements()
    z = se2.compose(za, zb)
    names = [f"S{p[0]}{p[1]}" for p in gait.pairs]
    r = gait.turning_radius()
    return {
        "gait": gait.name,
        "inputs": {"u1": [float(v) for v in gait.u1], "u2": [float(v) for v in gait.u2],
                   "t0": gait.subgaits[0].t0, "tpi": gait.subgaits[0].tpi,
                   "sigma": gait.subgaits[0].sigma},
        "net_displacement": [float(v) for v in z],
        "cycles": int(cycles),
        "net_displacement_cycles": [float(v) for v in gait.net_displacement(cycles=int(cycles))],
        "subgaits": {names[0]: [float(v) for v in za], names[1]: [float(v) for v in zb]},
        "sum_approximation": [float(v) for v in gait.sum_approximation()],
        "turning_radius": json_float(r),
    }


def _gait_from_args(args) -> TwoBeatGait:
    return TwoBeatGait(args.gait, u1=tuple(args.scale), u2=tuple(args.slide),
                       allow_out_of_range=getattr(args, "allow_out_of_range", False))


def cmd_displacement(args) -> int:
    rep = displacement_report(_gait_from_args(args), args.cycles)
    if args.json:
        print(json.dumps(rep))
        return 0
    u1, u2 = rep["inputs"]["u1"], rep["inputs"]["u2"]
    (na, za), (nb, zb) = rep["subgaits"].items()
    r = rep["turning_radius"]
    lines = [
        f"{rep['gait']} {na} <-> {nb}   u1 = ({u1[0]:g}, {u1[1]:g})   u2 = ({u2[0]:g}, {u2[1]:g})",
        f"{'net displacement per cycle':33}{format_pose(rep['net_displacement'])}",
        f"{'after %d cycle(s)' % rep['cycles']:33}{format_pose(rep['net_displacement_cycles'])}",
        f"{f'subgait {na}':33}{format_pose(za)}",
        f"{f'subgait {nb}':33}{format_pose(zb)}",
        f"{'sum approximation (paper eq. 11)':33}{format_pose(rep['sum_approximation'])}",
        f"{'turning radius (paper eq. 16)':33}" + ("inf (no rotation)" if r is None else f"{r:+.6f}"),
    ]
    print("\n".join(lines))
    return 0


# --------------------------------------------------------------------------- field
def cmd_field(args) -> int:
    out = check_out_path(args.out, suffixes=(".csv", ".npz"))
    kind = out.suffix.lower()
    # only when asked: without it the fields take the library's default (separable) path,
    # so the command prints what scaling_field(...) returns, bit for bit
    allow = {"allow_out_of_range": True} if args.allow_out_of_range else {}
    if args.grid ** 2 >= PROGRESS_GAITS:
        print(f"computing the {args.subspace} field of the {args.gait} on {args.grid} x "
              f"{args.grid} inputs ...", file=sys.stderr, flush=True)
    if args.subspace == "scaling":
        if args.scale is not None:
            raise InputRangeError(
                "a scaling field varies u1; fix the slides with --slide, not --scale")
        fixed = tuple(args.slide) if args.slide is not None else (0.0, 0.0)
        f = control.scaling_field(args.gait, grid=args.grid, u2=fixed, **allow)
    else:
        if args.slide is not None:
            raise InputRangeError(
                "a sliding field varies u2; fix the scalings with --scale, not --slide")
        fixed = tuple(args.scale) if args.scale is not None else (1.0, 1.0)
        f = control.sliding_field(args.gait, u1=fixed, grid=args.grid, **allow)
    if kind == ".csv":
        rows = np.c_[f.a.ravel(), f.b.ravel(), f.z.reshape(-1, 3)]
        write_csv(out, ["u_a", "u_b", "x", "y", "theta"], rows, "%.17g")
    else:
        meta = {"geogait_version": __version__, "gait": f.gait, "subspace": f.subspace,
                "grid": int(f.a.shape[0]), "fixed": list(f.fixed),
                "fixed_name": "u2" if f.subspace == "scaling" else "u1",
                "pairs": [list(p) for p in GAIT_PAIRS[f.gait]], "t0": T0[0], "tpi": T0[1],
                "sigma": SIGMA, "z": "net displacement per cycle (x, y, theta), exact group product"}
        write_output(out, lambda fh: np.savez(fh, a=f.a, b=f.b, z=f.z, z_sum=f.z_sum,
                                               metadata=np.array(json.dumps(meta))))
    print(f"wrote {out} ({f.subspace} field of the {f.gait}, {f.a.shape[0]} x {f.a.shape[1]})",
          file=sys.stderr)
    return 0


# --------------------------------------------------------------------------- trajectory
def cmd_trajectory(args) -> int:
    if args.out is not None:
        check_out_path(args.out)
    if args.labels is None and args.cycles * args.samples + 1 > MAX_SAMPLES:
        raise InputRangeError(
            f"--cycles {args.cycles} x --samples {args.samples} is more than the limit of "
            f"{MAX_SAMPLES} samples; ask for fewer cycles or samples")
    if args.labels is not None:
        tr, _ = control.labelled_run(args.labels, n_per_cycle=args.samples)
    else:
        tr = _gait_from_args(args).trajectory(cycles=args.cycles, n_per_cycle=args.samples)
    nl = tr.alpha.shape[1]
    header = (["tau", "cycle", "x", "y", "theta"] + [f"alpha_{k + 1}" for k in range(nl)]
              + [f"contact_{k + 1}" for k in range(nl)])
    rows = np.c_[tr.tau, tr.cycle, tr.pose, tr.alpha, tr.contact.astype(int)]
    fmt = ["%.17g", "%d"] + ["%.17g"] * (3 + nl) + ["%d"] * nl
    write_csv(args.out, header, rows, fmt)
    if args.out is not None:
        print(f"wrote {args.out} ({len(tr)} samples)", file=sys.stderr)
    return 0


# --------------------------------------------------------------------------- gaits
def cmd_gaits(args) -> int:
    recs = control.labelled_gaits()
    if args.json:
        print(json.dumps(recs))
        return 0
    print(f"{'label':>5}  {'gait':<5}  {'u1':<14}  {'u2':<14}  {'cycles':>6}  role")
    for r in recs:
        u1 = "({:g}, {:g})".format(*r["u1"])
        u2 = "({:g}, {:g})".format(*r["u2"])
        print(f"{r['label']:>5}  {r['gait']:<5}  {u1:<14}  {u2:<14}  {r['cycles']:>6}  "
              f"{r.get('role', '')}")
    return 0


# --------------------------------------------------------------------------- audit
#: The keys of one ``audit --json`` object, in order.
AUDIT_KEYS = ("id", "published", "emulated", "emulated_default_tol", "exact", "verdict")


def cmd_audit(args) -> int:
    from geogait import audit

    n = len(audit.load_published(args.published))
    print(f"auditing {n} published readings (emulated, at ode45 tolerances, exact) ...",
          file=sys.stderr)
    rows = audit.audit_entries(args.published)
    if args.json:
        print(json.dumps([{k: r[k] for k in AUDIT_KEYS} for r in rows]))
        return 0
    cols = ("published", "emulated", "emulated_default_tol", "exact")
    print(f"{'reading':<22} {'published':>10} {'emulated':>11} {'ode45 tol.':>11} {'exact':>11}")
    for r in rows:
        width = len(r["published"]) if isinstance(r["published"], list) else 1
        vals = [v if isinstance(v, list) else [v] * width for v in (r[c] for c in cols)]
        for k, (p, *rest) in enumerate(zip(*vals)):
            name = r["id"] if k == 0 else ""
            rest = "".join(" " * 11 if v is None else f" {clean_zero(v):11.6f}" for v in rest)
            print(f"{name:<22} {p:>10g}{rest}")
        print(f"{'':<22} verdict: {r['verdict']}")
    return 0


# --------------------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    """The ``geogait`` argument parser with all subcommands."""
    parser = Parser(prog=PROG, description="Exact geometric gait design for sprawled quadrupeds "
                     "(Prasad, Hatton, Jayaram, RA-L 2024).", epilog=EXIT_CODES)
    parser.add_argument("--version", action="version", version=f"geogait {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    with subcommand(sub, "displacement", cmd_displacement,
            help="net displacement, subgaits, turning radius of a gait",
            description="Net displacement per cycle (x, y, theta in the starting body "
            "frame) of a two-beat gait, also over N cycles; each subgait's displacement; "
            "the paper's sum approximation; the turning radius (inf: no rotation).",
            json=True) as p:
        add_gait_args(p)

    with subcommand(sub, "field", cmd_field,
            help="displacement field over the scaling or sliding subspace",
            description="Write the net displacement per cycle over a grid of the "
            "scaling inputs (u1_a, u1_b) with fixed slides (--slide, default 0 0), or "
            "of the sliding inputs (u2_a, u2_b) with fixed scalings (--scale, default "
            "1 1). CSV columns: u_a,u_b,x,y,theta; NPZ arrays a, b (grid, indexing "
            "ij), z, z_sum and a JSON 'metadata' string.") as p:
        add_gait_args(p, scale=None, slide=None, cycles=None)
        p.add_argument("--subspace", choices=["scaling", "sliding"], default="scaling")
        p.add_argument("--grid", type=count(2, control.MAX_GRID, "points per axis"), default=41,
                       help=f"points per axis over [-1, 1], 2 to {control.MAX_GRID} (default 41)")
        p.add_argument("--out", required=True, help="output file, .csv or .npz (written atomically; "
                       "its folder must exist)")

    with subcommand(sub, "trajectory", cmd_trajectory,
            help="sampled trajectory of a gait or the steering composite",
            description="Write a sampled trajectory as CSV with columns tau, cycle, x, "
            "y, theta, alpha_1..4, contact_1..4 (1 = foot pinned). With --labels, the "
            "labelled gaits in order, each for its cycles (Fig. 6f).") as p:
        add_gait_args(p)
        p.add_argument("--samples", type=count(2, MAX_SAMPLES, "samples per cycle"), default=200,
                       help=f"samples per cycle (default 200; at most {MAX_SAMPLES} samples in all)")
        p.add_argument("--labels", type=parse_labels, default=None, metavar="LIST",
                       help="labelled gaits to chain instead, e.g. 4-15")
        p.add_argument("--out", default=None, help="output CSV (default: standard output)")

    with subcommand(sub, "gaits", cmd_gaits,
            help="list the labelled gaits of data/gaits.json",
            description="List the paper's labelled gaits 1-15 (data/gaits.json).",
            json="print the records as JSON") as p:
        pass

    with subcommand(sub, "audit", cmd_audit,
            help="published readings beside the emulated and exact values",
            description="Each reading of the paper's published values (read from the "
            "authors' saved outputs) beside the value the authors' bookkeeping gives "
            "(emulated, exact integration), the same at MATLAB ode45's default "
            "tolerances, the exact value, and a one-line verdict.") as p:
        p.add_argument("--json", action="store_true",
                       help="print a JSON list, one object per reading with the keys "
                       + ", ".join(AUDIT_KEYS))
        p.add_argument("--published", default=None, metavar="FILE",
                       help="a file of published readings laid out like data/published_values.json "
                       "(default: that file, the paper's readings with their provenance)")

    from geogait.cli import mobility as cli_mobility
    from geogait.cli import planning as cli_planning
    from geogait.cli import record as cli_record  # they import this module

    cli_record.add_parsers(sub)
    cli_mobility.add_parsers(sub)
    cli_planning.add_parsers(sub)
    return parser


def _message(e: BaseException, args) -> str:
    """One line of an error for the command line, in the command's own words (API_TO_CLI)."""
    msg = " ".join(str(e).split()) or type(e).__name__
    for api, flag in API_TO_CLI.items():
        if api not in msg:
            continue
        dest = flag.lstrip("-").replace("-", "_")
        if args is not None and hasattr(args, dest):
            msg = msg.replace(api, flag)
        else:  # this command has no such flag: drop the hint that names it
            msg = re.sub(rf"\s*\([^()]*{re.escape(api)}[^()]*\)", "", msg)
    return msg


def main(argv=None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit status.

    The one error path of every command (:data:`EXIT_CODES`): a
    :class:`~geogait.errors.GeogaitError` exits 2, an ``OSError`` 1, Ctrl-C 130, each with
    one line ``geogait: error: ...`` on stderr and no traceback.
    """
    args = None
    try:
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as e:  # --help, --version (0) and argument errors (2)
            return e.code if isinstance(e.code, int) else 2
        return int(args.func(args) or 0)
    except (GeogaitError, OSError) as e:
        print(f"{PROG}: error: {_message(e, args)}", file=sys.stderr)
        return 2 if isinstance(e, GeogaitError) else 1
    except KeyboardInterrupt:
        print(f"{PROG}: error: interrupted (Ctrl-C); no partial file was left", file=sys.stderr)
        return 130
