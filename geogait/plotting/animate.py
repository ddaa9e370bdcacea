"""Animations of gait trajectories (matplotlib only): light H.264 videos for the book.

:func:`render_video` draws a trajectory frame by frame -- the robot with its stance legs
pinned (solid red, filled feet) and its swing legs lifted (dashed blue, open feet), the
body path traced so far and the footholds, a readout of the gait cycle and phase, and
optionally the current shape in each stance pair's shape space -- and encodes the
frames as an H.264 ``.mp4`` with the ffmpeg binary of the pinned ``imageio-ffmpeg``,
beside a poster ``.png`` (the first frame).  Both are written atomically and carry the
geogait version and the drawing parameters (the video's ``comment`` tag, the PNG's
``Description`` text chunk).  The book shows them with
:meth:`geogait.book.chapter.FigurePublisher.animation`.

>>> import tempfile, pathlib
>>> import geogait as gg
>>> tr = gg.TwoBeatGait("trot").trajectory(cycles=1, n_per_cycle=16)
>>> a = render_video(tr, pathlib.Path(tempfile.mkdtemp()) / "trot.mp4", frames_per_cycle=8)
>>> a.frames, a.video.suffix, a.poster.suffix, a.size
(9, '.mp4', '.png', (960, 640))
>>> a.video.read_bytes()[4:8]                  # an ISO media (mp4) file
b'ftyp'
"""

from __future__ import annotations

import json
import subprocess
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from geogait._io import atomic_paths
from geogait.errors import InputRangeError, ShapeInputError
from geogait.plotting import STANCE_COLOR, SWING_COLOR, smallest_text_pt
from geogait.output.geometry import body_outline, stance_paths, world_geometry

__all__ = [
    "Animation",
    "render_video",
    "frame_schedule",
    "MIN_FRAMES_PER_CYCLE",
]

# ------------------------------------------------------------------ light videos (the book)

#: The book's lower bound on frames per gait cycle (CONTRIBUTING.md, "Light pages").
MIN_FRAMES_PER_CYCLE = 12
_TWO_PI = 2.0 * np.pi
_PATH_COLOR = "tab:green"
_FOOTHOLD_COLOR = "darkred"


@dataclass(frozen=True)
class Animation:
    """What :func:`render_video` wrote.

    Attributes
    ----------
    video : Path
        The H.264 ``.mp4``.
    poster : Path
        The poster ``.png`` (the first frame), beside the video.
    frames : int
        Number of frames.
    fps : float
        Frames per second of playback.
    frames_per_cycle : int
        Frames per gait cycle (the sampling in gait phase).
    size : (int, int)
        Frame width and height in pixels.
    seconds : float
        Playing time, ``frames / fps``.
    params : dict
        The drawing parameters, as recorded in both files.

    A notebook displays an ``Animation`` as nothing (no build-machine paths in the book);
    the book shows the video through the glued poster.
    """

    video: Path
    poster: Path
    frames: int
    fps: float
    frames_per_cycle: int
    size: tuple
    seconds: float
    params: dict

    def _ipython_display_(self):
        pass


def frame_schedule(trajectory, frames_per_cycle: int = 16) -> np.ndarray:
    """Sample indices of the frames: ``frames_per_cycle`` per gait cycle, evenly in phase.

    The frames sit at phases ``tau_0 + 2 pi k / frames_per_cycle`` (the sample nearest
    to each), from the first sample to the last, which is always included.

    Parameters
    ----------
    trajectory : Trajectory
    frames_per_cycle : int
        At least 1 and at most the trajectory's samples per cycle.

    Returns
    -------
    array of int, shape (frames,)
        Increasing sample indices.

    Raises
    ------
    InputRangeError
        ``frames_per_cycle`` below 1, or finer than the trajectory's sampling.

    Examples
    --------
    >>> import geogait as gg
    >>> tr = gg.TwoBeatGait("trot").trajectory(cycles=2, n_per_cycle=16)
    >>> frame_schedule(tr, 4).tolist()
    [0, 4, 8, 12, 16, 20, 24, 28, 32]
    """
    k = int(frames_per_cycle)
    tau = np.asarray(trajectory.tau, float)
    cycles = (tau[-1] - tau[0]) / _TWO_PI
    per_cycle = (len(tau) - 1) / cycles if cycles > 0 else np.inf
    if k < 1 or k > per_cycle + 1e-9:
        raise InputRangeError(
            f"frames_per_cycle = {frames_per_cycle} but the trajectory has "
            f"{per_cycle:.4g} samples per gait cycle; choose 1 <= frames_per_cycle <= "
            f"{per_cycle:.4g} or sample the trajectory finer (n_per_cycle)")
    n = int(np.floor(cycles * k + 1e-9)) + 1
    targets = tau[0] + _TWO_PI / k * np.arange(n)
    idx = np.clip(np.searchsorted(tau, targets), 1, len(tau) - 1)
    idx = np.where(np.abs(tau[idx - 1] - targets) <= np.abs(tau[idx] - targets), idx - 1, idx)
    return np.unique(np.append(idx, len(tau) - 1))


def _legs_text(legs) -> str:
    return "legs " + ", ".join(str(k + 1) for k in legs) if len(legs) else "none"


def _readout(trajectory, k: int) -> str:
    """The cycle and phase line(s) of frame sample ``k``."""
    tr = trajectory
    n_cycles = int(tr.cycle[-1]) + 1
    cyc = int(tr.cycle[k])
    phase = float(tr.tau[k] - _TWO_PI * cyc)
    line = f"cycle {cyc + 1} of {n_cycles}   phase \u03c4 = {phase:4.2f} rad"
    n_seg = int(tr.segment.max()) + 1
    if n_seg > 1:
        line = f"gait {int(tr.segment[k]) + 1} of {n_seg}   " + line
    on = np.flatnonzero(tr.contact[k])
    off = np.flatnonzero(~tr.contact[k])
    return line + f"\nstance (pinned): {_legs_text(on)}   swing (lifted): {_legs_text(off)}"


class _World:
    """The world panel: persistent artists updated per frame (no re-creation)."""

    def __init__(self, ax, trajectory, view: str, fontsize: float):
        self.ax, self.tr = ax, trajectory
        self.geom = geom = world_geometry(trajectory)
        one = np.concatenate([geom.body[0], geom.feet[0]])
        self.robot_size = float(np.max(np.ptp(one, axis=0)))
        lim = geom.bounds(margin=0.4 * self.robot_size)
        span = float(np.max(lim[:, 1] - lim[:, 0]))
        if view == "auto":
            view = "whole" if span <= 8.0 * self.robot_size else "follow"
        if view not in ("whole", "follow"):
            raise InputRangeError(f"view = {view!r}; choose 'auto', 'whole' or 'follow'")
        self.view, self.bounds = view, lim
        self.aspect, self.window = 1.0, 3.2 * self.robot_size
        ax.plot(*trajectory.pose[:, :2].T, ":", color="0.7", lw=1.2, zorder=1)
        (self.trace,) = ax.plot([], [], "-", color=_PATH_COLOR, lw=2.0, zorder=2)
        (self.holds,) = ax.plot([], [], "o", color=_FOOTHOLD_COLOR, ms=3.5, zorder=2)
        closed = len(body_outline(trajectory.system)) > 2
        self.body_fill = ax.fill([0], [0], color="0.88", zorder=3)[0] if closed else None
        (self.body,) = ax.plot([], [], "-", color="k", lw=2.5, zorder=4)
        n_legs = trajectory.system.n_legs
        self.legs = [ax.plot([], [], "-", zorder=5)[0] for _ in range(n_legs)]
        self.feet = [ax.plot([], [], "o", ms=9, zorder=6)[0] for _ in range(n_legs)]
        self.text = ax.text(0.015, 0.985, "", transform=ax.transAxes, va="top", ha="left",
                            fontsize=fontsize, zorder=10,
                            bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.6",
                                      alpha=0.9))
        self.moving = [self.trace, self.holds] + ([self.body_fill] if closed else [])
        self.moving += [self.body, *self.legs, *self.feet, self.text]
        for a in self.moving:
            a.set_animated(True)  # drawn per frame over a saved background (blitting)
        ax.set_xlabel("x (length units)")
        ax.set_ylabel("y (length units)")

    def fit(self, fig):
        """Equal scales on both axes, filling the (frozen) axes box."""
        bb = self.ax.get_window_extent(fig.canvas.get_renderer())
        self.aspect = bb.width / bb.height
        if self.view == "whole":
            self._limits(self.bounds.mean(1), self.bounds[:, 1] - self.bounds[:, 0])

    def _limits(self, centre, extent):
        w, h = float(extent[0]), float(extent[1])
        w, h = max(w, h * self.aspect), max(h, w / self.aspect)
        self.ax.set_xlim(centre[0] - w / 2, centre[0] + w / 2)
        self.ax.set_ylim(centre[1] - h / 2, centre[1] + h / 2)

    def update(self, k: int):
        tr, geom = self.tr, self.geom
        if self.view == "follow":
            self._limits(tr.pose[k, :2], (self.window, self.window))
        self.trace.set_data(tr.pose[: k + 1, 0], tr.pose[: k + 1, 1])
        seen = geom.foothold_step <= k
        self.holds.set_data(geom.foothold[seen, 0], geom.foothold[seen, 1])
        self.body.set_data(geom.body[k, :, 0], geom.body[k, :, 1])
        if self.body_fill is not None:
            self.body_fill.set_xy(geom.body[k])
        for leg, foot, hip, p, down in zip(self.legs, self.feet, geom.hips[k], geom.feet[k],
                                           tr.contact[k]):
            leg.set_data([hip[0], p[0]], [hip[1], p[1]])
            foot.set_data([p[0]], [p[1]])
            if down:
                leg.set(color=STANCE_COLOR, lw=3.0, ls="-")
                foot.set(mfc=STANCE_COLOR, mec=_FOOTHOLD_COLOR, mew=1.0)
            else:
                leg.set(color=SWING_COLOR, lw=1.8, ls="--")
                foot.set(mfc="white", mec=SWING_COLOR, mew=2.0)
        self.text.set_text(_readout(tr, k))


class _Shape:
    """One stance pair's shape-space panel: contours, stance paths, the current shape."""

    def __init__(self, ax, stance, trajectory):
        self.tr, self.cols = trajectory, [j - 1 for j in stance.pair]
        lc = stance.level_contours(n_levels=8, n_points=300)
        for c in lc.lines:
            ax.plot(*c.T, "-", color="0.75", lw=0.8)
        for p in stance_paths(trajectory, stance):
            ax.plot(*p.T, "-", color="tab:orange", lw=2.0)
        if len(lc.singular):
            ax.plot(*lc.singular.T, "k*", ms=8)
        ax.set_xlim(*lc.limits[0])
        ax.set_ylim(*lc.limits[1])
        ax.set_aspect("equal")
        i, j = stance.pair
        ax.set_title(f"shape space of $S_{{{i}{j}}}$")
        ax.set_xlabel(rf"$\alpha_{i}$ (rad)")
        ax.set_ylabel(rf"$\alpha_{j}$ (rad)", labelpad=1)
        (self.dot,) = ax.plot([], [], "o", ms=9, zorder=5, animated=True)
        self.moving = [self.dot]

    def update(self, k: int):
        a = self.tr.alpha[k, self.cols]
        self.dot.set_data([a[0]], [a[1]])
        if self.tr.contact[k, self.cols].all():
            self.dot.set(mfc=STANCE_COLOR, mec=_FOOTHOLD_COLOR, mew=1.0)
        else:
            self.dot.set(mfc="white", mec=SWING_COLOR, mew=2.0)


def _legend(ax, fontsize):
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], color=STANCE_COLOR, lw=3, marker="o", ms=8, mfc=STANCE_COLOR,
               mec=_FOOTHOLD_COLOR, label="stance leg, pinned foot"),
        Line2D([], [], color=SWING_COLOR, lw=1.8, ls="--", marker="o", ms=8, mfc="white",
               mec=SWING_COLOR, mew=2, label="swing leg, lifted foot"),
        Line2D([], [], color=_PATH_COLOR, lw=2, label="body path"),
        Line2D([], [], ls="", marker="o", color=_FOOTHOLD_COLOR, ms=4, label="footholds"),
    ]
    # in a row of its own at the top: the browser's play controls cover a video's bottom
    ax.axis("off")
    ax.legend(handles=handles, loc="center", ncol=4, fontsize=fontsize, frameon=False,
              handlelength=2.2, columnspacing=1.4, borderaxespad=0.0)


def _check_size(size):
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError) as exc:
        raise ShapeInputError(f"size = {size!r}; give (width, height) in pixels") from exc
    if w < 320 or h < 240 or w % 2 or h % 2:
        raise InputRangeError(f"size = {size!r}; give even pixel sizes of at least 320 x 240 "
                              "(H.264 with yuv420p needs even sizes)")
    return w, h


def _encode(ffmpeg, frames, size, fps, tmp_video, metadata, crf):
    """Pipe RGBA ``frames`` (an iterator of buffers) through ffmpeg into an H.264 mp4."""
    w, h = size
    cmd = [ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
           "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}", "-r", f"{fps:g}",
           "-i", "-", "-an", "-c:v", "libx264", "-preset", "slow", "-tune", "animation",
           "-crf", str(int(crf)), "-pix_fmt", "yuv420p", "-g", str(max(1, round(2 * fps))),
           "-movflags", "+faststart"]
    for key, value in metadata.items():
        cmd += ["-metadata", f"{key}={value}"]
    cmd += ["-f", "mp4", str(tmp_video)]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for frame in frames:
            proc.stdin.write(frame)
        proc.stdin.close()
    except BrokenPipeError:
        pass
    finally:
        err = proc.stderr.read().decode(errors="replace")
        code = proc.wait()
    if code:
        raise RuntimeError(f"ffmpeg failed (exit {code}) writing {tmp_video}: {err.strip()}")


def render_video(trajectory, path, stances=None, *, frames_per_cycle: int = 16,
                 fps: float = 12.0, title: str = "", size=(960, 640), dpi: int = 125,
                 view: str = "auto", crf: int = 33, progress: bool = False) -> Animation:
    r"""Render ``trajectory`` as an H.264 video ``path`` (``.mp4``) and a poster ``.png`` beside it.

    Each frame shows the robot in the world (stance legs solid red with filled, pinned
    feet; swing legs dashed blue with open, lifted feet), the body path so far (green)
    over the whole path (dotted grey), the footholds so far, a readout of the gait
    cycle, the phase ``tau`` and which legs stand, and, for each of ``stances``, the
    current shape on that pair's contours of ``F`` (filled red while the pair stands).
    Axes carry units.  Text is sized for the book's column: a frame ``size[0]`` pixels
    wide drawn at ``dpi`` shows 10.5-12 pt text when displayed ``size[0] * 100 / dpi``
    pixels wide (768 px by default, the theme's column).  The legend sits at the top,
    where the browser's play controls do not cover it.

    Parameters
    ----------
    trajectory : Trajectory
    path : str or Path
        Where the video goes; must end in ``.mp4``.  The poster is ``path`` with the
        suffix ``.png``.  The folder is created.
    stances : list of StancePair, optional
        Also show these pairs' shape spaces (one panel each, at most two).
    frames_per_cycle : int
        Frames per gait cycle (:func:`frame_schedule`); the book asks for at least
        :data:`MIN_FRAMES_PER_CYCLE`.
    fps : float
        Playback frames per second.
    title : str
        Drawn above the frames.
    size : (int, int)
        Frame size in pixels (even numbers).
    dpi : int
        Pixels per inch of the drawing (sets the text size relative to the frame).
    view : {"auto", "whole", "follow"}
        ``"whole"`` shows the whole path; ``"follow"`` a window of about three robot
        sizes that follows the body; ``"auto"`` follows when the path spans more than
        eight robot sizes.
    crf : int
        x264 constant rate factor (lower: larger and sharper; 33 keeps line drawings
        and text clean at 1.5-3 kB per frame).
    progress : bool
        Print a line per quarter of the frames.

    Returns
    -------
    Animation

    Raises
    ------
    InputRangeError
        ``path`` not ending in ``.mp4``, ``fps`` not positive, ``frames_per_cycle`` out
        of range, more than two ``stances``, an unknown ``view`` or an invalid ``size``.
    RuntimeError
        ffmpeg failed (its message is included).
    """
    import imageio_ffmpeg
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from geogait._version import __version__

    tr = trajectory
    path = Path(path)
    if path.suffix != ".mp4":
        raise InputRangeError(f"path {path.name!r} must end in .mp4 (an H.264 video)")
    if not (np.isfinite(fps) and fps > 0):
        raise InputRangeError(f"fps = {fps!r}; give a positive number of frames per second")
    stances = list(stances or [])
    if len(stances) > 2:
        raise InputRangeError(f"{len(stances)} stance pairs; the frame has room for two")
    w, h = _check_size(size)
    idx = frame_schedule(tr, frames_per_cycle)
    params = {"frames_per_cycle": int(frames_per_cycle), "fps": float(fps),
              "frames": int(len(idx)), "size": [w, h], "dpi": int(dpi), "view": view,
              "crf": int(crf), "stances": [s.name for s in stances], "title": title,
              "samples": int(len(tr))}
    fontsize = 11.5
    rc = {"font.size": fontsize, "axes.titlesize": fontsize + 0.5,
          "axes.labelsize": fontsize, "xtick.labelsize": fontsize - 1,
          "ytick.labelsize": fontsize - 1}
    with matplotlib.rc_context(rc):
        fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi, layout="constrained")
        FigureCanvasAgg(fig)  # no pyplot: a canvas of its own
        rows = max(1, len(stances))
        gs = fig.add_gridspec(rows + 1, 2 if stances else 1,
                              height_ratios=[0.09 * rows] + [1.0] * rows,
                              width_ratios=[1.75, 1.0] if stances else None)
        _legend(fig.add_subplot(gs[0, :]), fontsize - 0.5)
        world = _World(fig.add_subplot(gs[1:, 0]), tr, view, fontsize - 0.5)
        shapes = [_Shape(fig.add_subplot(gs[r + 1, 1]), st, tr) for r, st in enumerate(stances)]
        params["view"] = world.view
        if title:
            fig.suptitle(title, fontsize=fontsize + 1.5)
        for _ in range(2):  # lay out, fit the equal-scale view, lay out again with its ticks
            world.update(int(idx[0]))
            fig.canvas.draw()
            world.fit(fig)
        fig.set_layout_engine("none")  # frozen: the frames do not jitter
        small = smallest_text_pt(fig)  # before the blitting background is taken
        canvas = fig.canvas
        if canvas.get_width_height() != (w, h):  # rounding of inches * dpi
            raise InputRangeError(f"size {w} x {h} is not a whole number of pixels at dpi "
                                  f"{dpi}; choose sizes that are multiples of dpi / 8")
        follow = world.view == "follow"
        world.ax.set_visible(not follow)  # a following view redraws its axes every frame
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
        world.ax.set_visible(True)
        renderer = canvas.get_renderer()
        moving = world.moving + [a for sh in shapes for a in sh.moving]
        first = []

        def frames():
            for n, k in enumerate(idx):
                world.update(int(k))
                for sh in shapes:
                    sh.update(int(k))
                canvas.restore_region(background)
                if follow:
                    world.ax.draw(renderer)
                for a in moving:
                    a.axes.draw_artist(a)
                rgba = canvas.buffer_rgba()
                if n == 0:
                    first.append(np.asarray(rgba)[..., :3].copy())
                if progress and n and n % max(1, len(idx) // 4) == 0:
                    print(f"  frame {n} of {len(idx)}", flush=True)
                yield rgba

        meta = {"geogait_version": __version__, "kind": "geogait animation", **params,
                "min_font_pt": float(small)}  # the book's browser test reads it off the poster
        path.parent.mkdir(parents=True, exist_ok=True)
        poster = path.with_suffix(".png")
        with atomic_paths(path, poster) as (tmp_video, tmp_poster):
            _encode(imageio_ffmpeg.get_ffmpeg_exe(), frames(), (w, h), float(fps), tmp_video,
                    {"title": title or path.stem, "comment": json.dumps(meta, sort_keys=True)},
                    crf)
            _write_poster(tmp_poster, first[0], meta)
    if progress:
        print(f"  wrote {len(idx)} frames ({len(idx) / fps:.1f} s)", flush=True)
    return Animation(path, poster, int(len(idx)), float(fps), int(frames_per_cycle), (w, h),
                     len(idx) / float(fps), params)


def _write_poster(path, rgb, meta):
    """The poster PNG (palette-reduced: a line drawing needs few colours)."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    info.add_text("Software", f"geogait {meta['geogait_version']}")
    info.add_text("Description", json.dumps(meta, sort_keys=True))
    img = Image.fromarray(rgb).quantize(colors=128, method=Image.Quantize.MEDIANCUT,
                                        dither=Image.Dither.NONE)
    with open(path, "xb") as fh:
        img.save(fh, format="PNG", optimize=True, pnginfo=info)
