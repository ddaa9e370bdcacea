"""Rerun logging of a trajectory: timelines, colours, the blueprint and the ``log_*`` pieces.

:func:`geogait.output.recording.record_trajectory` calls them in turn; the book's API page
(Recordings) says what each entity holds and why the views flip y.

>>> flat, lengths = growing(np.arange(8.0).reshape(4, 2), np.arange(4), 4, max_points=2)
>>> lengths.tolist()
[1, 2, 2, 3]
"""

from __future__ import annotations

import json

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from geogait._version import __version__ as GEOGAIT_VERSION
from geogait.output.geometry import stance_paths

__all__ = [
    "blueprint", "gait_seconds", "gait_phase", "growing", "time_columns", "log_description",
    "log_body", "log_legs", "log_footholds", "log_path", "log_shape_space", "log_plots",
    "log_following", "TIMELINES",
]

#: Timeline name -> meaning (also written to the sidecar).
TIMELINES = {
    "step": "sample index (sequence)",
    "gait_time": "accumulated gait phase tau / (2 pi), in seconds: one gait cycle = 1 s",
    "cycle": "gait cycle index (sequence)",
}

STANCE = (220, 50, 47)
SWING = (38, 139, 210)
BODY = (40, 40, 40)
LEG = (90, 90, 90)
PATH = (150, 150, 150)
TRACE = (60, 120, 60)
FOOTHOLD = (150, 40, 40)
CONTOUR = (175, 175, 175)
WINDOW = (80, 80, 80)
STANCE_PATH = (203, 75, 22)
SERIES = {
    "x": (31, 119, 180),
    "y": (255, 127, 14),
    "theta": (44, 160, 44),
    "phase": (100, 100, 100),
}
LEG_SERIES = [(214, 39, 40), (148, 103, 189), (140, 86, 75), (227, 119, 194)]
FLIP_Y = rr.Transform3D(scale=[1.0, -1.0, 1.0])
MAX_TRACE = 400  # points per step of the growing path


# ---------------------------------------------------------------------- columns


def gait_seconds(tau) -> np.ndarray:
    """The ``gait_time`` timeline: accumulated phase ``tau (n,)`` in seconds, one cycle = 1 s.

    >>> gait_seconds([0.0, np.pi, 4 * np.pi]).tolist()
    [0.0, 0.5, 2.0]
    """
    return np.asarray(tau, float) / (2 * np.pi)


def gait_phase(tau) -> np.ndarray:
    """The phase in the cycle, ``tau mod 2 pi`` in ``[0, 2 pi)``, of accumulated ``tau (n,)``.

    A phase within 1e-9 of ``2 pi`` (rounding at a cycle boundary of an accumulated
    ``tau``) is returned as 0, the start of the next cycle, where it belongs.

    >>> gait_phase([0.0, 3 * np.pi, 30 * np.pi - 1e-14]).round(12).tolist()
    [0.0, 3.14159265359, 0.0]
    """
    ph = np.mod(np.asarray(tau, float), 2 * np.pi)
    return np.where(ph > 2 * np.pi - 1e-9, 0.0, ph)


def growing(points: np.ndarray, start: np.ndarray, n: int, max_points: int | None = None):
    """A set growing over ``n`` steps, as one flat array and per-step lengths (``send_columns``).

    At step ``i`` the set holds every ``points[k]`` with ``start[k] <= i``, in order.
    With ``max_points``, only every ``stride``-th of them is kept (plus the newest),
    so that no step holds more than about ``max_points`` points.

    Parameters
    ----------
    points : array, shape (m, 2)
    start : array of int, shape (m,)
        Non-decreasing first step of each point.
    n : int
    max_points : int, optional

    Returns
    -------
    flat : array, shape (N, 2)
    lengths : array of int, shape (n,)

    Examples
    --------
    >>> flat, lengths = growing(np.arange(8.0).reshape(4, 2), np.arange(4), 4)
    >>> lengths.tolist(), flat.shape
    ([1, 2, 3, 4], (10, 2))
    """
    points = np.asarray(points, float)
    start = np.asarray(start, int)
    count = np.searchsorted(start, np.arange(n), side="right")
    stride = 1 if not max_points else max(1, int(np.ceil(len(points) / max_points)))
    chunks, lengths = [], []
    for c in count:
        idx = np.arange(0, c, stride)
        if c and idx[-1] != c - 1:
            idx = np.append(idx, c - 1)
        chunks.append(points[idx])
        lengths.append(len(idx))
    flat = np.concatenate(chunks) if chunks else np.zeros((0, 2))
    return flat, np.array(lengths, int)


# ---------------------------------------------------------------------- blueprint


def blueprint(stance_names, world_bounds, shape_limits, tracking: bool = False) -> rrb.Blueprint:
    """The recording's layout: world (description below) | shape spaces | time series.

    Parameters
    ----------
    stance_names : list of str
        ``["S13", "S24"]``.
    world_bounds : array, shape (2, 2)
        ``[[x_min, x_max], [y_min, y_max]]`` of the world view.
    shape_limits : list of array, shape (2, 2)
        Swing window of each stance pair.
    tracking : bool
        Add a view of the tracking errors per cycle (``plots/tracking``).
    """

    def bounds(b):  # the views show y flipped (see FLIP_Y)
        b = np.asarray(b, float)
        return rrb.VisualBounds2D(x_range=[b[0, 0], b[0, 1]], y_range=[-b[1, 1], -b[1, 0]])

    world = rrb.Spatial2DView(
        name="World (x right, y forward)",
        origin="/",
        contents="+ /world/**",
        visual_bounds=bounds(world_bounds),
    )
    shapes = [
        rrb.Spatial2DView(
            name=f"{s}: alpha_{s[1]} right, alpha_{s[2]} up",
            origin="/",
            contents=f"+ /shape/{s}/**",
            visual_bounds=bounds(lim),
        )
        for s, lim in zip(stance_names, shape_limits)
    ]
    series = [
        rrb.TimeSeriesView(name="Body pose (x, y, theta)", origin="/plots/pose"),
        rrb.TimeSeriesView(name="Gait phase tau mod 2 pi (rad)", origin="/plots/gait/phase"),
        rrb.TimeSeriesView(name="Contact (1 = foot pinned)", origin="/plots/gait/contact"),
    ]
    if tracking:
        series.append(rrb.TimeSeriesView(
            name="Tracking error per cycle (cross-track, heading)", origin="/plots/tracking"))
    plots = rrb.Vertical(*series, row_shares=[2, 1, 1, 2][: len(series)])
    left = rrb.Vertical(
        world, rrb.TextDocumentView(name="Scenario", origin="/description"), row_shares=[3, 1]
    )
    return rrb.Blueprint(
        rrb.Horizontal(left, rrb.Vertical(*shapes), plots, column_shares=[3, 2, 2]),
        rrb.TimePanel(timeline="gait_time", play_state="playing", loop_mode="all"),
        collapse_panels=False,
    )


# ---------------------------------------------------------------------- logging pieces



def time_columns(tr, steps=None) -> list:
    """The three timelines of ``tr`` (``step`` is ``steps``, default ``0..n-1``) for ``send_columns``."""
    return [
        rr.TimeColumn("step", sequence=np.arange(len(tr)) if steps is None else steps),
        rr.TimeColumn("gait_time", duration=gait_seconds(tr.tau)),
        rr.TimeColumn("cycle", sequence=tr.cycle),
    ]


def _rgb(c, n):
    return np.tile(np.array([*c, 255], np.uint8), (n, 1))


def log_description(rec, name, title, figure, description, params) -> None:
    """Static markdown at ``description``."""
    md = "\n".join(
        [
            f"# {title or name}",
            "",
            f"*{figure} of Prasad, Hatton and Jayaram, RA-L 2024.*" if figure else "",
            "",
            description,
            "",
            "## Reading the views",
            "",
            "- **World**: body (dark outline), legs, stance feet large red, swing feet small blue; "
            "dark red dots are the pinned footholds so far; grey is the whole body path, green the "
            "path so far.",
            "- **Shape space**: grey level sets of F (the squared distance of the pinned feet); "
            "the "
            "orange line is the stance path; the dot is the current shape (red in stance, blue in "
            "swing); the black star marks a singular shape.",
            "- **Timelines**: `step` (sample), `gait_time` (one gait cycle = 1 s) and `cycle`.",
            "",
            "## Parameters",
            "",
            "```json",
            json.dumps(params, indent=1),
            "```",
            "",
            f"geogait {GEOGAIT_VERSION}, rerun-sdk {rr.__version__}.",
        ]
    )
    rec.log("description", rr.TextDocument(md, media_type=rr.MediaType.MARKDOWN), static=True)


def log_body(rec, tr, geom, idx) -> None:
    """Body outline, hips and body centre at every step."""
    n = len(tr)
    rec.log("world", FLIP_Y, static=True)
    rec.log(
        "world/robot/body", rr.LineStrips2D.from_fields(colors=[BODY], radii=[0.04]), static=True
    )
    rec.send_columns("world/robot/body", idx, rr.LineStrips2D.columns(strips=geom.body))
    n_legs = geom.hips.shape[1]
    rec.log("world/robot/hips", rr.Points2D.from_fields(colors=[BODY], radii=[0.06]), static=True)
    rec.send_columns(
        "world/robot/hips",
        idx,
        rr.Points2D.columns(positions=geom.hips.reshape(-1, 2)).partition([n_legs] * n),
    )
    rec.log("world/robot/centre", rr.Points2D.from_fields(colors=[BODY], radii=[0.05]), static=True)
    rec.send_columns("world/robot/centre", idx, rr.Points2D.columns(positions=tr.pose[:, :2]))


def log_legs(rec, tr, geom, idx) -> None:
    """Each leg (hip to foot) and its foot, coloured and sized by contact."""
    for k in range(geom.feet.shape[1]):
        base = f"world/robot/legs/{k + 1}"
        strips = np.stack([geom.hips[:, k], geom.feet[:, k]], 1)
        rec.log(base, rr.LineStrips2D.from_fields(colors=[LEG], radii=[0.025]), static=True)
        rec.send_columns(base, idx, rr.LineStrips2D.columns(strips=strips))
        c = tr.contact[:, k]
        colors = np.where(c[:, None], _rgb(STANCE, len(c)), _rgb(SWING, len(c)))
        rec.log(
            f"{base}/foot",
            rr.Points2D.from_fields(labels=[str(k + 1)], show_labels=[True]),
            static=True,
        )
        rec.send_columns(
            f"{base}/foot",
            idx,
            rr.Points2D.columns(
                positions=geom.feet[:, k], colors=colors, radii=np.where(c, 0.12, 0.07)
            ),
        )


def log_footholds(rec, tr, geom, idx) -> None:
    """The pinned foot positions so far (one dot per touch-down)."""
    flat, lengths = growing(geom.foothold, geom.foothold_step, len(tr))
    rec.log(
        "world/footholds", rr.Points2D.from_fields(colors=[FOOTHOLD], radii=[0.05]), static=True
    )
    rec.send_columns("world/footholds", idx, rr.Points2D.columns(positions=flat).partition(lengths))


def log_path(rec, tr, idx) -> None:
    """The body's whole path (static) and the path so far (growing, at most MAX_TRACE points)."""
    xy = tr.pose[:, :2]
    rec.log("world/path/full", rr.LineStrips2D([xy], colors=[PATH], radii=[0.015]), static=True)
    flat, lengths = growing(xy, np.arange(len(xy)), len(xy), MAX_TRACE)
    strips = np.split(flat, np.cumsum(lengths)[:-1])
    rec.log(
        "world/path/trace", rr.LineStrips2D.from_fields(colors=[TRACE], radii=[0.03]), static=True
    )
    rec.send_columns("world/path/trace", idx, rr.LineStrips2D.columns(strips=strips))


def log_shape_space(rec, tr, stance, idx, smoke: bool = False) -> None:
    """One pair's shape space: contours, window, singular shapes, stance paths, current shape."""
    lc = stance.level_contours(n_levels=6 if smoke else 10, n_points=200 if smoke else 400)
    base = f"shape/{lc.name}"
    rec.log(base, FLIP_Y, static=True)
    if lc.lines:
        rec.log(
            f"{base}/contours",
            rr.LineStrips2D(
                lc.lines,
                colors=[CONTOUR],
                radii=[0.006],
                labels=[f"F = {v:.2f}" for v in lc.levels],
                show_labels=[False],
            ),
            static=True,
        )
    lim = lc.limits
    box = [
        [lim[0, 0], lim[1, 0]],
        [lim[0, 1], lim[1, 0]],
        [lim[0, 1], lim[1, 1]],
        [lim[0, 0], lim[1, 1]],
        [lim[0, 0], lim[1, 0]],
    ]
    rec.log(f"{base}/window", rr.LineStrips2D([box], colors=[WINDOW], radii=[0.008]), static=True)
    if len(lc.singular):
        rec.log(
            f"{base}/singular",
            rr.Points2D(
                lc.singular,
                colors=[(0, 0, 0)],
                radii=[0.05],
                labels=["singular"] * len(lc.singular),
            ),
            static=True,
        )
    paths = stance_paths(tr, stance)
    if paths:
        rec.log(
            f"{base}/path", rr.LineStrips2D(paths, colors=[STANCE_PATH], radii=[0.015]), static=True
        )
    cols = [k - 1 for k in stance.pair]
    both = tr.contact[:, cols].all(-1)
    colors = np.where(both[:, None], _rgb(STANCE, len(tr)), _rgb(SWING, len(tr)))
    rec.log(f"{base}/current", rr.Points2D.from_fields(radii=[0.05]), static=True)
    rec.send_columns(
        f"{base}/current", idx, rr.Points2D.columns(positions=tr.alpha[:, cols], colors=colors)
    )


def log_plots(rec, tr, idx) -> None:
    """Body pose, gait phase and contact states as float64 scalar series."""
    for k, key in enumerate(("x", "y", "theta")):
        rec.log(f"plots/pose/{key}", rr.SeriesLines(colors=[SERIES[key]], names=[key]), static=True)
        rec.send_columns(f"plots/pose/{key}", idx, rr.Scalars.columns(scalars=tr.pose[:, k]))
    rec.log(
        "plots/gait/phase",
        rr.SeriesLines(colors=[SERIES["phase"]], names=["phase tau (rad)"]),
        static=True,
    )
    rec.send_columns("plots/gait/phase", idx, rr.Scalars.columns(scalars=gait_phase(tr.tau)))
    for k in range(tr.contact.shape[1]):
        path = f"plots/gait/contact/{k + 1}"
        rec.log(
            path,
            rr.SeriesLines(colors=[LEG_SERIES[k % 4]], names=[f"leg {k + 1} in contact"]),
            static=True,
        )
        rec.send_columns(path, idx, rr.Scalars.columns(scalars=tr.contact[:, k].astype(float)))


REFERENCE = (38, 100, 200)
PLANNED = (230, 140, 20)
EXECUTED = (40, 150, 60)
TRACKING = {"cross_track": (214, 39, 40), "heading": (31, 119, 180)}


def log_following(rec, following, n_per_cycle: int) -> None:
    """A path-following run: the reference path and targets, planned and executed cycle ends.

    ``following`` is a :class:`~geogait.design.following.FollowResult` whose cycle ``k`` spans the
    samples ``k * n_per_cycle ... (k + 1) * n_per_cycle``.  Everything temporal is logged at
    the cycle ends only (step ``k * n_per_cycle``, cycle ``k``): the plan for cycle ``k`` is
    made at its start, so its planned end appears then; the executed pose ``k`` when the
    robot gets there; and the tracking errors of pose ``k``.
    """
    ref = following.path
    n_cycles = len(following.u)
    rec.log("world/reference/path",
            rr.LineStrips2D([ref.dense[:, :2]], colors=[REFERENCE], radii=[0.02]), static=True)
    rec.log("world/reference/targets",
            rr.Points2D(ref.poses[:, :2], colors=[REFERENCE], radii=[0.045]), static=True)
    # the sets change only at cycle ends: log them there (the viewer holds the latest)
    ends = np.arange(n_cycles + 1) * n_per_cycle
    cyc = [rr.TimeColumn("step", sequence=ends),
           rr.TimeColumn("gait_time", duration=ends / float(n_per_cycle)),
           rr.TimeColumn("cycle", sequence=np.arange(n_cycles + 1))]
    for name, pts, color in (("planned", following.planned_ends, PLANNED),
                             ("executed", following.poses, EXECUTED)):
        flat, lengths = growing(pts[:, :2], np.arange(len(pts)), n_cycles + 1)
        rec.log(f"world/plan/{name}", rr.Points2D.from_fields(colors=[color], radii=[0.06]),
                static=True)
        rec.send_columns(f"world/plan/{name}", cyc,
                         rr.Points2D.columns(positions=flat).partition(lengths))
    for key, label, values in (
            ("cross_track", "cross-track error (length units)", following.cross_track),
            ("heading", "heading error (rad)", following.heading_error)):
        path = f"plots/tracking/{key}"
        rec.log(path, rr.SeriesPoints(colors=[TRACKING[key]], names=[label], marker_sizes=[3.0]),
                static=True)
        rec.send_columns(path, cyc, rr.Scalars.columns(scalars=np.asarray(values, float)))
