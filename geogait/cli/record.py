"""The ``record`` (a scenario or any gait, to ``build/recordings/NAME.rrd``) and ``replay``
(rerun's native viewer, or its web viewer on 127.0.0.1) sub-commands; each handler returns
the exit status or raises, and :func:`geogait.cli.main.main` reports the error.

>>> import argparse
>>> p = argparse.ArgumentParser(prog="geogait"); sub = p.add_subparsers()
>>> add_parsers(sub)
>>> p.parse_args(["record", "forward_trot", "--smoke"]).smoke
True
"""

from __future__ import annotations

import os
import shutil
import socket
import sys
from pathlib import Path
from urllib.parse import quote

from geogait.output import scenarios as scn
from geogait.cli.common import (DEFAULT_DIR, add_gait_args, check_out_path, count, human_size,
                                 recording_path, subcommand)
from geogait.errors import GeogaitError, InputRangeError

__all__ = ["add_parsers", "cmd_record", "cmd_replay", "resolve_recording", "rerun_binary",
           "has_display"]


def add_parsers(subparsers) -> None:
    """Add the ``record`` and ``replay`` sub-commands to an ``argparse`` sub-parsers object."""
    with subcommand(subparsers, "record", cmd_record,
            help="write a rerun recording (.rrd) of a scenario or of any gait",
            description="Write a rerun recording of a named scenario (see --list) or of any "
            "two-beat gait given by its inputs (--gait/--scale/--slide/--cycles).") as rec:
        rec.add_argument("name", nargs="?", help="scenario name (see --list)")
        rec.add_argument("--list", action="store_true", help="list the scenarios and exit")
        rec.add_argument("--out", help=f"output .rrd file or folder (default {DEFAULT_DIR}/)")
        rec.add_argument("--smoke", action="store_true", help="few samples per cycle (quick check)")
        add_gait_args(rec, gait=None, cycles=3, allow_out_of_range=False,
                      gait_help="record this gait, given by its inputs, instead of a scenario")

    with subcommand(subparsers, "replay", cmd_replay,
            help="open a recording in rerun's viewer (native, or --web in a browser)",
            description="Check a recording and open it in rerun's native viewer, or serve rerun's "
            "bundled web viewer on 127.0.0.1 with --web (until Ctrl-C).") as rep:
        rep.add_argument(
            "target", help=f"scenario name (resolved to {DEFAULT_DIR}/NAME.rrd) or .rrd path"
        )
        rep.add_argument("--web", action="store_true", help="serve the web viewer on 127.0.0.1")
        rep.add_argument("--port", type=count(0, 65535), default=9090,
                         help="web viewer HTTP port (default 9090; 0 picks a free one)")


def cmd_record(args) -> int:
    """Handler of ``record``."""
    from geogait.output.recording import record  # rerun is imported only when recording

    if args.list:
        width = max(map(len, scn.SCENARIOS))
        for name, spec in scn.SCENARIOS.items():
            print(f"{name:<{width}}  {spec.figure:<8} {spec.title}")
        return 0
    if args.gait and args.name:
        raise InputRangeError("give either a scenario NAME or --gait, not both")
    if args.gait:
        name = scn.custom_name(args.gait, args.scale, args.slide, args.cycles)
    elif args.name:
        if args.name not in scn.SCENARIOS:
            scn.get(args.name)  # raises UnknownNameError listing the scenarios
        name = args.name
    else:
        raise InputRangeError("give a scenario NAME, --gait ..., or --list")
    # the destination first, so that a bad --out costs nothing (its folders are created)
    target = check_out_path(recording_path(args.out, name), suffixes=(".rrd",), make_parents=True)
    if args.gait:
        sc = scn.custom(args.gait, tuple(args.scale), tuple(args.slide), args.cycles,
                        smoke=args.smoke)
    else:
        sc = scn.get(args.name, smoke=args.smoke)
    path = record(sc, target)
    print(f"wrote {path} ({human_size(path.stat().st_size)})")
    return 0


def resolve_recording(target) -> Path:
    """``NAME`` -> ``build/recordings/NAME.rrd``; a path (with a ``/`` or ``.rrd``) as is."""
    t = str(target)
    if t.endswith(".rrd") or os.sep in t or "/" in t:
        return Path(t)
    return DEFAULT_DIR / f"{t}.rrd"


def has_display(environ=None) -> bool:
    """Whether a native window can open (``DISPLAY`` or ``WAYLAND_DISPLAY`` set)."""
    env = os.environ if environ is None else environ
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


def rerun_binary() -> str:
    """The real rerun viewer binary shipped in the wheel (not the Python wrapper script)."""
    try:
        import rerun_cli

        exe = Path(rerun_cli.__file__).parent / (
            "rerun.exe" if sys.platform.startswith("win") else "rerun"
        )
        if exe.is_file():
            return str(exe)
    except ImportError:
        pass
    found = shutil.which("rerun")
    if not found:
        raise GeogaitError("the rerun viewer was not found; install rerun-sdk (requirements.txt)")
    return found


def _local_port(port: int) -> int:
    """``port`` (0: a free one) after checking that 127.0.0.1 has it free."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            raise GeogaitError(f"port {port} on 127.0.0.1 is in use; try --port N") from None
        return s.getsockname()[1]


def cmd_replay(args) -> int:
    """Handler of ``replay``: checks the recording, then this process becomes rerun's viewer.

    With ``--web``, rerun serves its web viewer and a gRPC server on 127.0.0.1 until it is
    stopped (Ctrl-C or SIGTERM reach rerun itself: nothing is left running).
    """
    from geogait.output.recording import check_recording

    path = resolve_recording(args.target)
    info = check_recording(path)
    print(f"{path}: rerun {info['rerun_version']} recording, {human_size(info['bytes'])}, "
          f"{len(info['entities'])} entities")
    exe = rerun_binary()
    if not args.web:
        if not has_display():
            raise GeogaitError(
                "no display (neither DISPLAY nor WAYLAND_DISPLAY is set), so the native viewer "
                f"cannot open; serve the web viewer instead: replay {args.target} --web")
        sys.stdout.flush()
        os.execv(exe, [exe, str(path)])
    port, grpc = _local_port(args.port), _local_port(0)
    proxy = quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
    print(f"web viewer: http://127.0.0.1:{port}/?url={proxy}\n"
          "(serving on 127.0.0.1 only; press Ctrl-C to stop)", flush=True)
    # --serve-web serves without opening a browser; BROWSER=true in case a version does
    os.execve(exe, [exe, "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", str(port),
                    "--port", str(grpc), str(path)], dict(os.environ, BROWSER="true"))
