"""A chapter notebook's publisher and number recorder (no math): :class:`Chapter`.

``ch = Chapter(out_dir, "04_trot", smoke=smoke)`` once, in the hidden setup cell; then
``ch.figure(fig, name, key)`` and ``ch.animation(...)`` publish (:class:`FigurePublisher`),
``ch.put``, ``ch.record`` and ``ch.glue`` record and glue numbers, ``ch.write()`` writes
the numbers JSON (:func:`write_numbers`). :func:`run_it_yourself` writes a chapter's last
section. Importing this module imports neither matplotlib nor myst-nb. How a glued
animation becomes a video is on the book's API page (Recordings and the book's helpers).

>>> import tempfile, json, pathlib
>>> d = tempfile.mkdtemp()
>>> p = write_numbers(d, "00_demo", {"y": 1.5, "ok": True}, smoke=True)
>>> doc = json.loads(pathlib.Path(p).read_text())
>>> doc["numbers"]["y"], doc["smoke"]
(1.5, True)
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from geogait._io import atomic_write
from geogait._json import plain
from geogait.errors import ShapeInputError

__all__ = ["Chapter", "write_numbers", "FigurePublisher", "SavedFiles", "compact_png",
           "run_it_yourself", "markdown_table", "fmt_zero", "fmt_radius"]

def write_numbers(out_dir, chapter: str, numbers: dict, *, smoke: bool) -> Path:
    """Write the numbers a chapter reports to ``<out_dir>/numbers/<chapter>.json``, atomically.

    The file carries the geogait version and whether the chapter ran in smoke mode
    (``"smoke"``, as the recordings' sidecars do) next to the numbers, so that no one
    compares a smoke run's grid-dependent values with a full run's; NumPy values become
    plain JSON, infinities become the strings ``"inf"``/``"-inf"``.

    Parameters
    ----------
    out_dir : str or Path
    chapter : str
        The notebook's name, ``"NN_name"``.
    numbers : dict
    smoke : bool
        The chapter's ``smoke`` parameter; required (every chapter passes ``smoke=smoke``).

    Raises
    ------
    ShapeInputError
        If ``smoke`` is not a bool.
    """
    from geogait._version import __version__

    if not isinstance(smoke, (bool, np.bool_)):
        raise ShapeInputError(f"smoke must be True or False (the chapter's smoke parameter); "
                              f"got {smoke!r}")
    folder = Path(out_dir) / "numbers"
    folder.mkdir(parents=True, exist_ok=True)
    final = folder / f"{chapter}.json"
    doc = {"chapter": chapter, "geogait_version": __version__, "smoke": bool(smoke),
           "numbers": plain(numbers)}
    text = json.dumps(doc, indent=2, sort_keys=True)
    return atomic_write(final, lambda fh: fh.write(text.encode()))


def compact_png(path) -> Path:
    """Re-encode the PNG ``path`` losslessly and smaller, in place (atomically).

    An opaque RGBA image (what matplotlib writes on a white background) becomes RGB, and
    the encoder searches its filters (``optimize``); text chunks are kept.  The pixels do
    not change, so the book's pages load less for the same figure.

    >>> import tempfile, pathlib
    >>> from PIL import Image
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "a.png"
    >>> Image.new("RGBA", (40, 30), (255, 0, 0, 255)).save(p)
    >>> Image.open(compact_png(p)).mode
    'RGB'
    """
    from PIL import Image, PngImagePlugin

    path = Path(path)
    with Image.open(path) as img:
        img.load()
        info = PngImagePlugin.PngInfo()
        for key, value in img.text.items():
            info.add_text(key, value)
        if img.mode == "RGBA" and img.getchannel("A").getextrema() == (255, 255):
            img = img.convert("RGB")
        return atomic_write(path, lambda fh: img.save(fh, format="PNG", optimize=True,
                                                      pnginfo=info))


class SavedFiles(list):
    """The paths a publisher wrote (a list); shown as nothing in a notebook.

    A cell that ends with ``publish(fig, ...)`` therefore prints no build-machine path
    into the book (CONTRIBUTING.md, "Light pages").
    """

    def _ipython_display_(self):
        pass


class FigurePublisher:
    """Save a chapter's figures, glue them for the book and close them.

    ``publish = FigurePublisher(out_dir, "04_")`` then ``publish(fig, name, key)`` for each
    figure:

    1. if the figure has a layout engine (constrained or tight layout), lays it out once
       and freezes it, so that the PNG, the SVG and the book show the same layout;
    2. writes ``<out_dir>/figures/<prefix><name>.<fmt>`` for each format with
       :func:`geogait.plotting.save_figure` (``bbox_inches="tight"``), the PNG made
       smaller without changing a pixel (:func:`compact_png`);
    3. appends ``prefix + name`` to :attr:`names` (the chapter's ``figures`` number);
    4. glues the saved PNG under ``key`` as an ``IPython.display.Image`` for a
       ``{glue:figure}`` directive (the same pixels as the file; no second render);
    5. closes the figure.

    Parameters
    ----------
    out_dir : str or Path
        The build folder; figures go to ``<out_dir>/figures/``.
    prefix : str
        Put in front of every name, the chapter's ``"NN_"`` (the book build and
        tests/test_notebooks.py look for ``figures/NN_*.png``).
    formats : sequence of str
        File formats; must contain ``"png"`` when gluing.
    dpi : int
        Resolution of the raster formats: 96 dpi makes a 7.0 in figure (``MAX_WIDTH_IN``)
        672 px wide, the text column at a 1280 px screen, so that it is shown pixel for
        pixel and a point of text is 4/3 px; the SVG beside it is the full-resolution copy.
    glue : bool
        Glue each figure with :func:`myst_nb.glue` (needs myst-nb, inside a notebook).
        ``False`` only saves and closes.

    Attributes
    ----------
    names : list of str
        The saved figure names, in order.
    animations : list of str
        The saved animation names (:meth:`animation`), in order.

    Examples
    --------
    >>> import tempfile, matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> publish = FigurePublisher(tempfile.mkdtemp(), "00_", formats=("png",), dpi=30, glue=False)
    >>> fig, ax = plt.subplots(layout="constrained")
    >>> _ = ax.plot([0, 1], [1, 0])
    >>> [p.name for p in publish(fig, "demo", "fig-demo")]
    ['00_demo.png']
    >>> publish.names, plt.fignum_exists(fig.number)
    (['00_demo'], False)
    """

    def __init__(self, out_dir, prefix: str, formats=("png", "svg"), dpi: int = 96,
                 glue: bool = True):
        self.out_dir = Path(out_dir)
        self.prefix = prefix
        self.formats = tuple(formats)
        self.dpi = dpi
        self.glue = glue
        self.names: list = []
        self.animations: list = []

    def __call__(self, fig, name: str, key: str) -> list:
        """Save ``fig`` as ``prefix + name``, glue it under ``key``, close it; return the paths.

        The paths come as :class:`SavedFiles`, which a notebook does not display.
        """
        import matplotlib.pyplot as plt

        from geogait.plotting import save_figure

        full = self.prefix + name
        eng = fig.get_layout_engine()
        if eng is not None:  # lay out once, then freeze it for every render
            eng.execute(fig)
            fig.set_layout_engine("none")
        paths = save_figure(fig, self.out_dir, full, self.formats, dpi=self.dpi)
        for png in (p for p in paths if p.suffix == ".png"):
            compact_png(png)
        self.names.append(full)
        if self.glue:
            from IPython.display import Image
            from myst_nb import glue

            png = next(p for p in paths if p.suffix == ".png")
            glue(key, Image(filename=str(png)), display=False)
        plt.close(fig)
        return SavedFiles(paths)

    def animation(self, trajectory, name: str, key: str, stances=None, **options):
        """Render ``trajectory`` as a light video, glue its poster under ``key``; return it.

        Writes ``<out_dir>/animations/<prefix><name>.mp4`` and its poster ``.png`` with
        :func:`geogait.plotting.animate.render_video` (``stances`` and ``options`` are
        passed on: ``frames_per_cycle``, ``fps``, ``title``, ``view``, ...), appends
        ``prefix + name`` to :attr:`animations` and glues the poster as an
        ``IPython.display.Image``.  In the book a ``{glue:figure}`` of ``key`` becomes a
        ``<video controls preload="none">`` with that poster (tools/geogait_sphinx.py
        recognises the poster's bytes), numbered and captioned like a figure.

        Returns
        -------
        geogait.plotting.animate.Animation
        """
        from geogait.plotting.animate import render_video

        full = self.prefix + name
        anim = render_video(trajectory, self.out_dir / "animations" / f"{full}.mp4", stances,
                            **options)
        self.animations.append(full)
        if self.glue:
            from IPython.display import Image
            from myst_nb import glue

            glue(key, Image(filename=str(anim.poster)), display=False)
        return anim


def _rerun_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rerun-sdk")
    except PackageNotFoundError:  # pragma: no cover - rerun-sdk is pinned in requirements.txt
        return "(see requirements.txt)"


def run_it_yourself(recordings=(), *, folder: str = "../recordings", markdown: bool = True):
    """The body of a chapter's "Run it yourself" section, as Markdown.

    The repository's two commands and, for each recording ``NAME`` of ``recordings``,
    how to replay it (``python -m geogait replay NAME``, or the rerun viewer on the
    downloaded file) and download links to ``NAME.rrd`` and its JSON sidecar.  Use it as
    the last expression of a ``remove-input`` cell under the chapter's
    ``## Run it yourself`` heading (or glue it and show it with ``{glue:md}``).

    Parameters
    ----------
    recordings : sequence of str
        The chapter's scenario names, e.g. ``["forward_trot"]``.
    folder : str
        The recordings folder relative to the chapter's page source (the book is built
        in ``build/book/``, the recordings are in ``build/recordings/``).
    markdown : bool
        Return an ``IPython.display.Markdown`` (for a notebook cell); ``False`` returns
        the text.

    Examples
    --------
    >>> text = run_it_yourself(["forward_trot"], markdown=False)
    >>> "python -m geogait replay forward_trot" in text
    True
    >>> "{download}`forward_trot.json <../recordings/forward_trot.json>`" in text
    True
    >>> "replay" in run_it_yourself([], markdown=False)
    False
    """
    names = [str(n) for n in recordings]
    lines = [
        "From a clone of the repository, with Python 3.11 and pip, two commands rebuild and "
        "check everything, this chapter included:",
        "",
        "```bash",
        "python3 dev.py book   # run every notebook and build this book",
        "python3 dev.py test   # every test, this chapter's numbers included",
        "```",
    ]
    if names:
        first = names[0]
        lines += [
            "",
            f"The trajectories shown here are also [rerun](https://rerun.io) recordings "
            f"(rerun-sdk {_rerun_version()}). In the repository, "
            f"`python -m geogait replay {first}` opens one in the rerun viewer (add `--web` "
            f"for the viewer in your browser); a downloaded file opens with "
            f"`rerun {first}.rrd`. The JSON file beside each recording lists the parameters "
            "and the versions that wrote it.",
            "",
            "**The chapter's recordings**, each with the command that replays it and its "
            "two files:",
            "",
            "| recording | replay | download | parameters and versions |",
            "|---|---|---|---|",
        ]
        for n in names:
            lines.append(f"| {n} | `python -m geogait replay {n}` "
                         f"| {{download}}`{n}.rrd <{folder}/{n}.rrd>` "
                         f"| {{download}}`{n}.json <{folder}/{n}.json>` |")
    text = "\n".join(lines) + "\n"
    if not markdown:
        return text
    from IPython.display import Markdown

    return Markdown(text)


class Chapter:
    """One chapter's figures and numbers: publishes, records, glues and writes them.

    Parameters
    ----------
    out_dir : str or Path
        The build folder (figures, animations and numbers go below it).
    name : str
        The notebook's name, ``"NN_name"``; its ``"NN_"`` prefixes every figure and its
        ``"cNN_"`` every number :meth:`put` glues.
    formats, dpi
        As :class:`FigurePublisher`.
    smoke : bool
        The chapter's ``smoke`` parameter (written to the numbers JSON).
    glue : bool
        Glue figures and numbers with :func:`myst_nb.glue` (inside a notebook).

    Examples
    --------
    >>> import tempfile, json
    >>> ch = Chapter(tempfile.mkdtemp(), "00_demo", smoke=True, glue=False)
    >>> ch.put("y", 1.5); ch.record("n", 3); ch.record(ok=True)
    >>> json.loads(ch.write().read_text())["numbers"]
    {'figures': [], 'n': 3, 'ok': True, 'y': 1.5}
    """

    def __init__(self, out_dir, name: str, formats=("png", "svg"), dpi: int = 96, *,
                 smoke: bool, glue: bool = True):
        self.out_dir, self.name, self.smoke = Path(out_dir), name, smoke
        self.publisher = FigurePublisher(out_dir, name[:3], formats, dpi, glue)
        self.numbers: dict = {}

    @property
    def names(self) -> list:
        """The published figure names, in order (the numbers' ``figures``)."""
        return self.publisher.names

    @property
    def animations(self) -> list:
        """The published animation names, in order."""
        return self.publisher.animations

    def figure(self, fig, name: str, key: str) -> list:
        """Publish ``fig`` with the :class:`FigurePublisher` (saved, glued under ``key``, closed)."""
        return self.publisher(fig, name, key)

    def animation(self, trajectory, name: str, key: str, stances=None, **options):
        """Publish an animation (:meth:`FigurePublisher.animation`)."""
        return self.publisher.animation(trajectory, name, key, stances, **options)

    def glue(self, key: str, value) -> None:
        """Glue ``value`` under ``key`` as it is, for the prose (not displayed here)."""
        if self.publisher.glue:
            from myst_nb import glue

            glue(key, value, display=False)

    def record(self, *item, **more) -> None:
        """Record numbers for the JSON: ``record(key, value)`` or ``record(name=value, ...)``."""
        if item:
            key, value = item
            self.numbers[key] = value
        self.numbers.update(more)

    def put(self, key: str, value) -> None:
        """Record ``value`` under ``key`` and glue it as ``cNN_key``."""
        self.record(key, value)
        self.glue(f"c{self.name[:2]}_{key}", value)

    def write(self, numbers=None) -> Path:
        """Write the recorded numbers, ``numbers`` and ``figures`` (:func:`write_numbers`)."""
        doc = {**self.numbers, **(numbers or {}), "figures": self.names}
        return write_numbers(self.out_dir, self.name, doc, smoke=self.smoke)


def markdown_table(header, rows) -> str:
    """A Markdown (MyST) table of ``header`` (column titles) and ``rows`` (lists of cells).

    Cells are written with ``str``; format numbers before passing them.  Glue the result
    as ``IPython.display.Markdown`` (a ``{glue:md}`` or the cell's output).

    >>> print(markdown_table(["a", "b"], [[1, "x"], [2, "y"]]))
    | a | b |
    |---|---|
    | 1 | x |
    | 2 | y |
    """
    lines = ["| " + " | ".join(map(str, header)) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(map(str, r)) + " |" for r in rows]
    return "\n".join(lines)


def fmt_zero(v, fmt: str, zero: float) -> str:
    """``v`` formatted with ``fmt``; a rounding-level ``|v| < zero`` is written as 0.

    >>> fmt_zero(3e-14, "+.4f", 1e-12), fmt_zero(-0.25, "+.4f", 1e-12)
    ('+0.0000', '-0.2500')
    """
    return format(0.0 if abs(v) < zero else v, fmt)


def fmt_radius(r, fmt: str) -> str:
    r"""A turning radius, ``$\infty$`` when it is infinite (a gait that does not rotate).

    >>> fmt_radius(float("inf"), ".3f"), fmt_radius(-8.36781, "+.4f")
    ('$\\infty$', '-8.3678')
    """
    return r"$\infty$" if not np.isfinite(r) else format(r, fmt)
