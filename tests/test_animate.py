"""Tests of the book's light animations (geogait.plotting.animate.render_video) and of the
publisher entry point (geogait.book.chapter.FigurePublisher.animation).

The videos are decoded again with ffmpeg (through imageio-ffmpeg's reader, independent of
the writer's pipe) to check what a reader's browser gets: the frame count, the size, the
codec, the phase sampling and the tags the file carries.
"""

from __future__ import annotations

import json
import subprocess

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

import geogait as gg
from geogait.book import chapter as booktools
from geogait.errors import InputRangeError, ShapeInputError
from geogait.plotting import STANCE_COLOR, SWING_COLOR, animate

TWO_PI = 2 * np.pi


@pytest.fixture(scope="module")
def trot():
    """Two cycles of the forward trot, 16 samples per cycle."""
    return gg.TwoBeatGait("trot").trajectory(cycles=2, n_per_cycle=16)


@pytest.fixture(scope="module")
def video(trot, tmp_path_factory):
    path = tmp_path_factory.mktemp("anim") / "trot.mp4"
    pair = gg.rigid_quadruped().stance(1, 3)
    return animate.render_video(trot, path, [pair], frames_per_cycle=16, fps=12,
                                title="trot test")


def decoded(path):
    """(metadata, frames as arrays (h, w, 3)) of a video, decoded by ffmpeg."""
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = reader.__next__()
    w, h = meta["size"]
    frames = [np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in reader]
    return meta, frames


def tags(path) -> dict:
    """The container's metadata tags, read back with ffmpeg's ffmetadata muxer."""
    out = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(path),
                          "-f", "ffmetadata", "-"], capture_output=True, text=True, check=True)
    found = {}
    for line in out.stdout.splitlines():
        if "=" in line and not line.startswith(";"):
            key, value = line.split("=", 1)
            found[key] = value.replace("\\=", "=").replace("\\;", ";").replace("\\#", "#")
    return found


# ------------------------------------------------------------------ frame schedule


def test_frame_schedule_samples_each_cycle_evenly_in_phase(trot):
    for k in (1, 2, 4, 8, 16):
        idx = animate.frame_schedule(trot, k)
        phases = trot.tau[idx] - trot.tau[0]
        # k frames per cycle at the phases 2 pi j / k, plus the final sample (tau = 4 pi)
        np.testing.assert_allclose(phases, TWO_PI / k * np.arange(2 * k + 1), atol=1e-12)
        assert idx[-1] == len(trot) - 1 and np.all(np.diff(idx) > 0)


def test_frame_schedule_refuses_more_frames_than_samples(trot):
    with pytest.raises(InputRangeError, match="samples per gait cycle"):
        animate.frame_schedule(trot, 17)
    with pytest.raises(InputRangeError):
        animate.frame_schedule(trot, 0)


def test_frame_schedule_counts_whole_cycles_of_a_composite():
    sc = gg.output.scenarios.get("speed_control", smoke=True)  # 3 gaits x 5 cycles
    idx = animate.frame_schedule(sc.trajectory, 12)
    assert len(idx) == 15 * 12 + 1
    assert animate.MIN_FRAMES_PER_CYCLE == 12


# ------------------------------------------------------------------ the video


def test_video_is_h264_with_one_frame_per_scheduled_sample(video, trot):
    meta, frames = decoded(video.video)
    assert meta["codec"].startswith("h264")
    assert tuple(meta["size"]) == video.size == (960, 640)
    assert meta["fps"] == pytest.approx(12)
    assert len(frames) == video.frames == 2 * 16 + 1
    assert video.seconds == pytest.approx(video.frames / 12)
    # the robot moves: consecutive frames differ, and the last differs from the first
    diffs = [np.abs(a.astype(int) - b).mean() for a, b in zip(frames, frames[1:])]
    assert min(diffs) > 0.05 and np.abs(frames[-1].astype(int) - frames[0]).mean() > 0.5


def test_files_carry_version_and_parameters(video):
    meta = json.loads(tags(video.video)["comment"])
    assert meta["geogait_version"] == gg.__version__
    assert meta["frames"] == video.frames and meta["frames_per_cycle"] == 16
    assert meta["stances"] == ["S13"]
    info = Image.open(video.poster).text
    assert json.loads(info["Description"]) == meta
    assert info["Software"] == f"geogait {gg.__version__}"


def test_poster_is_the_first_frame(video):
    _, frames = decoded(video.video)
    poster = np.asarray(Image.open(video.poster).convert("RGB")).astype(int)
    assert poster.shape == frames[0].shape
    first, later = (np.abs(poster - f).mean() for f in (frames[0], frames[len(frames) // 2]))
    assert first < 3.0 and first < later / 2  # lossy video and a palette poster: close, not equal


def _colour_pixels(img, colour, tol=40):
    """(row, column) of the pixels of ``img`` within ``tol`` of ``colour``."""
    from matplotlib.colors import to_rgb

    ref = np.array(to_rgb(colour)) * 255
    return np.argwhere(np.abs(img.astype(int) - ref).max(-1) < tol)


def _diagonal(points, centre) -> float:
    """Mean of (x - cx) (y - cy): positive when points lie on the x = y diagonal."""
    d = np.asarray(points, float) - centre
    return float(np.mean(d[:, 0] * d[:, 1]))


def test_stance_legs_red_swing_legs_blue_where_the_feet_are(video, trot):
    """In the world panel, the red (pinned) legs sit on the diagonal of the feet in contact.

    The trot's diagonal pairs: which diagonal is pinned comes from the trajectory's
    contacts and foot positions; the drawing must put the red pixels there and the blue
    ones on the other diagonal, at a frame of each stance.
    """
    _, frames = decoded(video.video)
    idx = animate.frame_schedule(trot, 16)
    h, w = frames[0].shape[:2]
    for n in (2, 10, 18, 26):  # stances of S13, S24, S13, S24
        k = idx[n]
        feet, down = trot.feet[k], trot.contact[k]
        expected = np.sign(_diagonal(feet[down], trot.pose[k, :2]))
        assert expected == -np.sign(_diagonal(feet[~down], trot.pose[k, :2])) != 0
        world = frames[n][int(0.12 * h):int(0.92 * h), :int(0.6 * w)]
        red, blue = _colour_pixels(world, STANCE_COLOR), _colour_pixels(world, SWING_COLOR)
        assert len(red) > 200 and len(blue) > 100
        both = np.vstack([red, blue])[:, ::-1] * [1, -1]  # (x, y) with y up
        centre = both.mean(0)
        assert np.sign(_diagonal(red[:, ::-1] * [1, -1], centre)) == expected
        assert np.sign(_diagonal(blue[:, ::-1] * [1, -1], centre)) == -expected


def test_readout_names_cycle_phase_and_contacts(trot):
    k = 16 + 4  # cycle 2, a quarter of the way round: S13 stands
    text = animate._readout(trot, k)
    assert "cycle 2 of 2" in text and f"\u03c4 = {np.pi / 2:4.2f} rad" in text
    legs = [j + 1 for j in np.flatnonzero(trot.contact[k])]
    assert legs == [1, 3] and "stance (pinned): legs 1, 3" in text
    assert "swing (lifted): legs 2, 4" in text
    k = 16 + 12  # three quarters: S24 stands
    assert "stance (pinned): legs 2, 4" in animate._readout(trot, k)


def test_long_paths_are_followed_short_ones_shown_whole(tmp_path):
    long = gg.TwoBeatGait("trot").trajectory(cycles=20, n_per_cycle=4)
    a = animate.render_video(long, tmp_path / "long.mp4", frames_per_cycle=1)
    short = gg.TwoBeatGait("trot").trajectory(cycles=1, n_per_cycle=4)
    b = animate.render_video(short, tmp_path / "short.mp4", frames_per_cycle=4)
    assert (a.params["view"], b.params["view"]) == ("follow", "whole")


@pytest.mark.parametrize("kw, error", [
    ({"path": "x.gif"}, InputRangeError),
    ({"fps": 0}, InputRangeError),
    ({"fps": float("nan")}, InputRangeError),
    ({"size": (961, 640)}, InputRangeError),
    ({"size": "big"}, ShapeInputError),
    ({"view": "sideways"}, InputRangeError),
    ({"stances": [gg.rigid_quadruped().stance(1, 3)] * 3}, InputRangeError),
])
def test_bad_arguments_raise_named_errors(trot, tmp_path, kw, error):
    kw = {"path": "x.mp4", **kw}
    path = tmp_path / kw.pop("path")
    with pytest.raises(error):
        animate.render_video(trot, path, frames_per_cycle=2, **kw)
    assert list(tmp_path.iterdir()) == []


def test_a_failing_encoder_leaves_no_files(trot, tmp_path, monkeypatch):
    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", lambda: "false")
    with pytest.raises(RuntimeError, match="ffmpeg failed"):
        animate.render_video(trot, tmp_path / "t.mp4", frames_per_cycle=2)
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ the publisher


def test_publisher_writes_animation_files_and_remembers_them(trot, tmp_path):
    publish = booktools.FigurePublisher(tmp_path, "04_", glue=False)
    a = publish.animation(trot, "trot", "anim-trot", frames_per_cycle=2)
    assert a.video == tmp_path / "animations" / "04_trot.mp4"
    assert a.poster == tmp_path / "animations" / "04_trot.png"
    assert a.video.is_file() and a.poster.is_file()
    assert publish.animations == ["04_trot"] and publish.names == []


def test_publisher_returns_nothing_a_notebook_would_print(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    publish = booktools.FigurePublisher(tmp_path, "00_", formats=("png",), dpi=20, glue=False)
    fig, _ = plt.subplots()
    paths = publish(fig, "x", "k")
    assert isinstance(paths, list) and paths[0].name == "00_x.png"
    assert hasattr(paths, "_ipython_display_") and paths._ipython_display_() is None


def test_run_it_yourself_lists_commands_and_both_files():
    text = booktools.run_it_yourself(["speed_control", "direction_control"], markdown=False)
    assert "python3 dev.py book" in text and "python3 dev.py test" in text
    for name in ("speed_control", "direction_control"):
        assert f"python -m geogait replay {name}" in text
        assert f"{{download}}`{name}.rrd <../recordings/{name}.rrd>`" in text
        assert f"{{download}}`{name}.json <../recordings/{name}.json>`" in text
    plain = booktools.run_it_yourself([], markdown=False)
    assert "python3 dev.py book" in plain and "{download}" not in plain


def test_compact_png_keeps_every_pixel_and_shrinks(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4, 3))
    x = np.linspace(0, 1, 200)
    ax.imshow(np.sin(10 * x[:, None]) * np.cos(7 * x[None]), cmap="RdBu_r")
    ax.plot(x * 199, x * 199, "y*")
    path = tmp_path / "f.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    before, size = np.asarray(Image.open(path).convert("RGB")), path.stat().st_size
    booktools.compact_png(path)
    assert np.array_equal(np.asarray(Image.open(path).convert("RGB")), before)
    assert path.stat().st_size < size
    assert "Software" in Image.open(path).text  # matplotlib's text chunk survives
