"""Rerun recordings of gait scenarios, their sidecars and their check (rerun only).

:func:`record` writes one :class:`~geogait.output.scenario.Scenario` to an ``.rrd`` file,
headless (each call uses its own :class:`rerun.RecordingStream`), with the pieces of
:mod:`geogait.output.rerun_log`; next to it a sidecar ``<name>.json`` records the versions
and the parameters. Both are renamed into place only when complete. :func:`check_recording`
validates a file. What a recording holds is on the book's API page (Recordings).

>>> import tempfile, geogait.output.scenarios as scn
>>> with tempfile.TemporaryDirectory() as d:
...     p = record(scn.get("forward_trot", smoke=True), Path(d) / "trot.rrd")
...     info = check_recording(p)
>>> info["rerun_version"] == rr.__version__, p.name
(True, 'trot.rrd')
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

import numpy as np
import rerun as rr

from geogait._version import __version__ as GEOGAIT_VERSION
from geogait._io import atomic_paths
from geogait.errors import RecordingError, ShapeInputError
from geogait.output.geometry import world_geometry
from geogait.output.rerun_log import (
    TIMELINES, blueprint, log_body, log_description, log_following, log_footholds, log_legs,
    log_path, log_plots, log_shape_space, time_columns)

__all__ = ["record", "record_trajectory", "check_recording", "sidecar_path", "record_stride",
           "SIDECAR_SCHEMA", "RECORD_PER_CYCLE"]

SIDECAR_SCHEMA, SIDECAR_VERSION = "geogait.recording", 1
#: Samples per gait cycle a recording keeps at most (about; see :func:`record_stride`): the
#: viewer replays 40 poses per cycle smoothly, and a book build's trajectories (200 per
#: cycle) would otherwise make the recordings five times heavier.
RECORD_PER_CYCLE = 40


def sidecar_path(path) -> Path:
    """The sidecar JSON next to a recording: ``<name>.rrd`` -> ``<name>.json``."""
    return Path(path).with_suffix(".json")


def record_stride(n_per_cycle: int, max_per_cycle: int = RECORD_PER_CYCLE) -> int:
    """Every how many samples a recording logs one, for a trajectory of ``n_per_cycle``.

    The largest divisor ``d`` of ``n_per_cycle / 2`` (so that every stance change, at the
    half and the end of a cycle, is a logged sample) that still leaves at least
    ``max_per_cycle`` samples per cycle; 1 when ``n_per_cycle`` is odd or already small.

    >>> record_stride(200), record_stride(100), record_stride(24), record_stride(201)
    (5, 2, 1, 1)
    """
    n = int(n_per_cycle)
    if n % 2 or n <= max_per_cycle:
        return 1
    return max(d for d in range(1, n // 2 + 1) if (n // 2) % d == 0 and n // d >= max_per_cycle)


def _every(tr, stride: int):
    """``tr`` at every ``stride``-th sample (the last one included) and those sample indices."""
    from dataclasses import replace

    keep = np.arange(0, len(tr), stride)
    if keep[-1] != len(tr) - 1:
        keep = np.r_[keep, len(tr) - 1]
    if stride == 1:
        return tr, keep
    arrays = {k: np.asarray(getattr(tr, k))[keep]
              for k in ("tau", "cycle", "alpha", "contact", "pose", "feet", "segment")}
    return replace(tr, **arrays), keep



# ---------------------------------------------------------------------- writing


def _sidecar(name, title, figure, params, n, rrd_name) -> dict:
    return {
        "schema": SIDECAR_SCHEMA,
        "version": SIDECAR_VERSION,
        "name": name,
        "title": title,
        "figure": figure,
        "rrd": rrd_name,
        "rerun_sdk": rr.__version__,
        "geogait": GEOGAIT_VERSION,
        "samples": int(n),
        "timelines": TIMELINES,
        "params": params,
    }


def record_trajectory(
    trajectory,
    path,
    name: str,
    description: str = "",
    params=None,
    stances=(),
    title: str = "",
    figure: str = "",
    smoke: bool = False,
    following=None,
    max_per_cycle: int = RECORD_PER_CYCLE,
) -> Path:
    """Write ``trajectory`` as a rerun recording at ``path`` (and the sidecar ``<name>.json``).

    Parameters
    ----------
    trajectory : Trajectory
    path : path-like
        The ``.rrd`` to write; its folder is created.
    name, title, figure, description : str
    params : dict, optional
        JSON-able parameters, copied to the description and the sidecar.
    stances : list of StancePair
        One shape-space view each.
    smoke : bool
        Coarser contours (for tests).
    following : FollowResult, optional
        A path-following run to show over the world (:func:`log_following`); its cycles
        must be the trajectory's, ``params["n_per_cycle"]`` samples each.
    max_per_cycle : int
        With ``params["n_per_cycle"]`` given (and no ``following``), log only every
        :func:`record_stride`-th sample, about ``max_per_cycle`` per cycle; the ``step``
        timeline keeps the trajectory's sample indices, and the sidecar's ``samples`` says
        how many were logged (``stride``: every how many).

    Returns
    -------
    Path
        The written recording.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    params = dict(params or {})
    tr = trajectory
    if following is not None:
        n_follow = int(params.get("n_per_cycle", 0))
        if len(tr) != len(following.u) * n_follow + 1:
            raise RecordingError(
                f"the trajectory has {len(tr)} samples, not {len(following.u)} cycles of "
                f"params['n_per_cycle'] = {n_follow} (plus one): record the trajectory of "
                "the path-following run (FollowResult.trajectory(n_per_cycle))")
    stride = 1
    if following is None and params.get("n_per_cycle"):
        stride = record_stride(params["n_per_cycle"], max_per_cycle)
    tr, steps = _every(tr, stride)
    with atomic_paths(path, sidecar_path(path)) as (tmp, side_tmp):
        geom = world_geometry(tr)
        rec = rr.RecordingStream(f"geogait_{name}", recording_id=f"geogait_{name}")
        bp = blueprint([s.name for s in stances], geom.bounds(), [s.limits() for s in stances],
                       tracking=following is not None)
        try:
            rec.save(tmp, default_blueprint=bp)
        except RuntimeError as e:  # rerun reports a file it cannot create this way
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            reason = first.split(":")[1].split("(")[0].strip() if ":" in first else first
            raise OSError(f"cannot write {path}: {reason}") from None
        rec.send_recording_name(title or name)
        idx = time_columns(tr, steps)
        log_description(rec, name, title, figure, description, params)
        log_body(rec, tr, geom, idx)
        log_legs(rec, tr, geom, idx)
        log_footholds(rec, tr, geom, idx)
        log_path(rec, tr, idx)
        for st in stances:
            log_shape_space(rec, tr, st, idx, smoke)
        log_plots(rec, tr, idx)
        if following is not None:
            log_following(rec, following, n_follow)
        rec.flush()
        rec.disconnect()
        doc = _sidecar(name, title, figure, params, len(tr), path.name)
        doc["stride"] = int(stride)
        side_tmp.write_text(json.dumps(doc, indent=1) + "\n")
    return path


def record(scenario, path=None, out_dir="build/recordings") -> Path:
    """Record a :class:`~geogait.output.scenario.Scenario` (default path ``<out_dir>/<name>.rrd``)."""
    path = Path(out_dir) / f"{scenario.name}.rrd" if path is None else Path(path)
    return record_trajectory(
        scenario.trajectory,
        path,
        scenario.name,
        scenario.description,
        scenario.params,
        scenario.stances,
        scenario.title,
        scenario.figure,
        smoke=bool(scenario.params.get("smoke", False)),
        following=getattr(scenario, "following", None),
    )


# ---------------------------------------------------------------------- checking


def _version_tuple(v: str) -> tuple:
    return tuple(int(p) for p in v.split("+")[0].split("-")[0].split(".")[:3])


def check_recording(path) -> dict:
    """Check that ``path`` is a complete recording readable by this rerun version.

    Checks, in order: the file exists; it starts with rerun's ``RRF2`` header; the
    rerun version in the header (bytes 4-6: major, minor, patch) has this
    environment's major.minor; it ends with the ``RRF2FOOT`` footer (a truncated file
    does not); the sidecar JSON, if present, is valid and names the same rerun
    major.minor; and rerun's own reader decodes every chunk without error or warning.

    Returns
    -------
    dict
        ``path``, ``bytes``, ``rerun_version`` (from the header), ``application_id``,
        ``chunks``, ``entities``, ``sidecar`` (the parsed sidecar or None).

    Raises
    ------
    RecordingError
        With a one-line message saying what is wrong and what to do.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise ShapeInputError(f"path must be the path of an .rrd file; got {path!r}")
    p = Path(path)
    redo = "record it again (python -m geogait record NAME)"
    try:
        if not p.is_file():
            raise RecordingError(f"recording {p} does not exist; {redo}")
        size = p.stat().st_size
        with open(p, "rb") as f:
            head = f.read(12)
            f.seek(max(0, size - 12))
            tail = f.read(12)
    except OSError as e:  # a name too long, a folder without read permission, ...
        if isinstance(e, RecordingError):
            raise
        raise RecordingError(f"recording {p} cannot be read ({e.strerror}); {redo}") from None
    if size < 24 or head[:4] != b"RRF2":
        raise RecordingError(f"{p} is not a rerun recording (no RRF2 header); {redo}")
    ver = tuple(head[4:7])
    ours = _version_tuple(rr.__version__)
    ver_s = ".".join(map(str, ver))
    if ver[:2] != ours[:2]:
        raise RecordingError(
            f"{p} was written by rerun {ver_s} but this environment has rerun-sdk "
            f"{rr.__version__}; "
            f"{redo}, or open it with rerun {ver_s}"
        )
    if tail[:8] != b"RRF2FOOT":
        raise RecordingError(
            f"{p} is truncated (no end-of-file footer; the write was interrupted); {redo}"
        )
    side, sidecar = sidecar_path(p), None
    if side.is_file():
        try:
            sidecar = json.loads(side.read_text())
            side_ver = _version_tuple(str(sidecar["rerun_sdk"]))
        except (ValueError, KeyError, TypeError) as e:
            raise RecordingError(f"sidecar {side} is malformed ({type(e).__name__}); {redo}") from e
        if side_ver[:2] != ours[:2]:
            raise RecordingError(
                f"{p} was written by rerun-sdk {sidecar['rerun_sdk']} (per {side.name}) but this "
                f"environment has {rr.__version__}; {redo}"
            )
    from rerun.chunk import RrdReader

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            reader = RrdReader(p)
            recs = reader.recordings()
            chunks = reader.stream().to_chunks()
    except (RuntimeError, ValueError, OSError, Warning) as e:
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise RecordingError(f"{p} is corrupt ({first}); {redo}") from e
    if not recs:
        raise RecordingError(f"{p} holds no recording; {redo}")
    return {
        "path": str(p),
        "bytes": size,
        "rerun_version": ver_s,
        "application_id": recs[0].application_id,
        "chunks": len(chunks),
        "entities": sorted({str(c.entity_path) for c in chunks}),
        "sidecar": sidecar,
    }
