"""Small helpers the book's notebooks share (no math).

:func:`write_numbers` records what a chapter reports; :class:`FigurePublisher` saves,
glues and closes its figures and renders its animations; :func:`run_it_yourself` writes
a chapter's "Run it yourself" section; :func:`audit_table`, :func:`gait_comparison_table` and
:func:`slide_readings` lay out the reproduction audit (chapter 08) from
:mod:`geogait.audit.emulation`; :func:`schedule_error_table`, :func:`extent_table` and
:func:`following_table` lay out the planning chapter's (10) tables.  Importing this module imports neither matplotlib nor myst-nb (the
publisher imports them when it is called).

Recipe for a chapter's animation (shown like a figure; CONTRIBUTING.md, "Light pages")::

    publish = FigurePublisher(out_dir, "04_")        # once, in the hidden setup cell
    publish.animation(scn.trajectory, "forward_trot", "anim-trot", stances=scn.stances)

then a markdown cell with ``{glue:figure} anim-trot``, a ``:name:`` and a caption, exactly
as for a figure: the book (tools/geogait_sphinx.py) shows the glued poster as a
``<video controls preload="none">`` of ``<out_dir>/animations/04_forward_trot.mp4``,
which loads only when the reader presses play.  Figures published with ``publish(fig,
name, key)`` link to their full-size SVG; both get the caption's first sentence as alt text.

>>> import tempfile, json, pathlib
>>> d = tempfile.mkdtemp()
>>> p = write_numbers(d, "00_demo", {"y": 1.5, "ok": True}, smoke=True)
>>> doc = json.loads(pathlib.Path(p).read_text())
>>> doc["numbers"]["y"], doc["smoke"]
(1.5, True)
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from geogait._io import atomic_write
from geogait.errors import ShapeInputError

__all__ = ["write_numbers", "FigurePublisher", "SavedFiles", "compact_png",
           "run_it_yourself",
           "markdown_table", "critical_points_table", "symmetry_table",
           "variants_table", "labelled_gaits_table", "cross_check_table",
           "AUDIT_QUANTITIES", "grid_table", "audit_table", "gait_comparison_table",
           "slide_readings", "unexplained", "unexplained_list",
           "schedule_error_table", "extent_table", "following_table"]


def _plain(v):
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, float) and not np.isfinite(v):
        return None if np.isnan(v) else ("inf" if v > 0 else "-inf")
    return v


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
           "numbers": _plain(numbers)}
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
        Resolution of the raster formats: 120 dpi makes a 7.7 in figure 924 px wide, sharp in
        the 770 px column; the SVG beside it is the full-resolution copy.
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

    def __init__(self, out_dir, prefix: str, formats=("png", "svg"), dpi: int = 120,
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

# ---------------------------------------------------------------------------- audit tables
def _u2_rows(e):
    return [f"$u_2 = {u:g}$" for u in e["u2"]]


#: How the audit table names each published reading:
#: ``id -> (paper panel, quantity, labels(entry))``, ``labels`` giving one label per number of
#: the entry's ``value`` (Markdown, ``$...$`` for math).
AUDIT_QUANTITIES = {
    "s13_slide_zx": ("5", "S13 $z^x$ against $u_2$", _u2_rows),
    "s13_slide_zy": ("5", "S13 $z^y$ against $u_2$", _u2_rows),
    "s13_slide_ztheta": ("5", r"S13 $z^\theta$ against $u_2$", _u2_rows),
    "s13_slide_alpha_start": ("5", "S13 stance start shape at $u_2 = 1$",
                              lambda e: [r"$\alpha_1$", r"$\alpha_3$"]),
    "s24_slide_alpha_start": ("5", "S24 stance start shape at $u_2 = 1$",
                              lambda e: [r"$\alpha_2$", r"$\alpha_4$"]),
    "composite_end_xy": ("6f", "steering composite, end position", lambda e: ["$x$", "$y$"]),
    "speed_boxes_y": ("6b", "speed-control run, body $y$ after each gait",
                      lambda e: [f"gait {k}" for k in range(1, len(e["value"]) + 1)]),
}


def _listed(v):
    return list(v) if isinstance(v, (list, tuple)) else [v]


def _decimals(x) -> int:
    from geogait.audit.emulation import last_digit

    return max(0, int(round(-np.log10(last_digit(float(x))))))


def _num(v, dp: int, sign: bool = False) -> str:
    """``v`` to ``dp`` decimals, rounding noise printed as 0, minus signs as U+2212."""
    if v is None:
        return "-"
    v = float(v)
    v = 0.0 if abs(v) < 0.5 * 10.0 ** -dp else v
    return f"{v:{'+' if sign else ''}.{dp}f}".replace("-", "\u2212")


def _script_figure(source: str) -> str:
    """``"steerable live script, figure 6"`` -> ``"script fig. 6"``."""
    words = source.replace(",", " ").split()
    return f"script fig. {words[-1]}" if len(words) > 1 and words[-2] == "figure" else source


def _quantity(r, e):
    """``(panel, quantity, labels)`` of an audit row (fallbacks for an unknown id)."""
    panel, title, names = AUDIT_QUANTITIES.get(r["id"], (None, r["id"], None))
    n = len(_listed(e["value"]))
    return panel, title, (names(e) if names else [f"[{k}]" for k in range(n)])


def _rst(text: str) -> str:
    """Markdown ``$math$`` as reStructuredText ``:math:`` roles."""
    return re.sub(r"\$([^$]+)\$", r":math:`\1`", text)


def grid_table(header, rows) -> str:
    """A reStructuredText grid table; a row given as a string spans all columns.

    Column widths follow the longest cell (header cells wrap at spaces to fit); spanning
    rows wrap to the table's width.  For tables whose rows need a line across all columns
    (a Markdown pipe table cannot span).

    >>> print(grid_table(["a", "b b"], [["1", "2"], "all of it"]))
    +---+---+
    | a | b |
    |   | b |
    +===+===+
    | 1 | 2 |
    +---+---+
    | all   |
    | of it |
    +---+---+
    """
    import textwrap

    ncol = len(header)
    cells = [r for r in rows if not isinstance(r, str)]
    width = [max([max((len(w) for w in header[k].split()), default=1)]
                 + [len(r[k]) for r in cells]) for k in range(ncol)]
    total = sum(width) + 3 * (ncol - 1)

    def line(ch="-"):
        return "+" + "+".join(ch * (w + 2) for w in width) + "+"

    def row(texts):
        cols = [textwrap.wrap(t, w) or [""] for t, w in zip(texts, width)]
        return [("| " + " | ".join(c[i].ljust(w) if i < len(c) else " " * w
                                   for c, w in zip(cols, width)) + " |")
                for i in range(max(len(c) for c in cols))]

    out = [line(), *row(header), line("=")]
    for r in rows:
        if isinstance(r, str):
            out += [f"| {t.ljust(total)} |" for t in textwrap.wrap(r, total)]
        else:
            out += row(r)
        out.append(line())
    return "\n".join(out)


#: Column heads of :func:`audit_table`.
AUDIT_HEADER = ("", "reading", "emulated", "emulated, ode45 tol.", "exact",
                "exact − reading", "emulated − reading")


def audit_table(rows, published) -> str:
    """The reproduction audit as a table (MyST text holding a reStructuredText grid table).

    Every published reading is a block of rows: a line naming the quantity and the figure
    (the paper's panel and the live script's figure the reading was taken from); one row
    per number with its label, the published reading, the emulated value (the authors'
    bookkeeping, exact integration), the same at ode45's default tolerances, the exact
    value, exact minus the reading and emulated minus the reading; and a line with the
    verdict.  Values carry one decimal more than the reading.

    Parameters
    ----------
    rows : list of dict
        :func:`geogait.audit.emulation.audit_entries`.
    published : list of dict
        :func:`geogait.audit.emulation.load_published` (for ``u2`` and the labels).

    Returns
    -------
    str
        An ``{eval-rst}`` block, for ``glue(key, Markdown(...))`` and ``{glue:md}``.

    Examples
    --------
    >>> from geogait.audit import emulation as audit
    >>> row = {"id": "composite_end_xy", "source": "steerable live script, figure 6",
    ...        "published": [19.74, 15.25], "emulated": [19.7416, 15.2467],
    ...        "emulated_default_tol": [19.7416, 15.2467], "exact": [19.15, 16.8802],
    ...        "exact_minus_published": [-0.59, 1.6302],
    ...        "emulated_minus_published": [0.0016, -0.0033], "verdict": "explained"}
    >>> print("\\n".join(audit_table([row], audit.load_published()).splitlines()[6:13]))
    | steering composite, end position (paper Fig. 6f, script fig. 6)          |
    +-----------+---------+----------+-----------+--------+---------+----------+
    | :math:`x` | 19.74   | 19.742   | 19.742    | 19.150 | −0.590  | +0.002   |
    +-----------+---------+----------+-----------+--------+---------+----------+
    | :math:`y` | 15.25   | 15.247   | 15.247    | 16.880 | +1.630  | −0.003   |
    +-----------+---------+----------+-----------+--------+---------+----------+
    | *Verdict:* explained.                                                    |
    """
    entries = {e["id"]: e for e in published}
    body = []
    for r in rows:
        e = entries.get(r["id"], {"value": r["published"]})
        panel, title, labels = _quantity(r, e)
        where = f"paper Fig. {panel}, " if panel else ""
        body.append(f"{_rst(title)} ({where}{_script_figure(r['source'])})")
        pub = _listed(r["published"])
        cols = [[None] * len(pub) if r[k] is None else _listed(r[k]) for k in
                ("emulated", "emulated_default_tol", "exact", "exact_minus_published",
                 "emulated_minus_published")]
        for k, (label, p) in enumerate(zip(labels, pub)):
            dp = _decimals(p) + 1  # values, signed differences (the last two columns)
            body.append([_rst(label), repr(float(p)).replace("-", "\u2212")]
                        + [_num(c[k], dp, sign=j >= 3) for j, c in enumerate(cols)])
        body.append(f"*Verdict:* {r['verdict']}.")
    return "```{eval-rst}\n" + grid_table(list(AUDIT_HEADER), body) + "\n```"


def unexplained(rows, published) -> list:
    """The published numbers the emulation does not reproduce to their last digit.

    A number is reproduced when the emulated value lies within half a unit of the reading's
    last digit (:func:`geogait.audit.emulation.last_digit`), as in :func:`geogait.audit.emulation.verdict`.

    Parameters
    ----------
    rows : list of dict
        :func:`geogait.audit.emulation.audit_entries`.
    published : list of dict
        :func:`geogait.audit.emulation.load_published`.

    Returns
    -------
    list of dict
        One per such number, in table order: ``id``, ``quantity`` (the table's label),
        ``published``, ``emulated``, ``exact``, ``gap`` (``|emulated - published|``),
        ``units`` (the gap in units of the reading's last digit) and ``emulated_is_exact``
        (the bookkeeping leaves this number unchanged, to 1e-9).

    Examples
    --------
    >>> rows = [{"id": "speed_boxes_y", "published": [1.114, 5.41], "emulated": [1.1193, 5.4117],
    ...          "exact": [1.1284, 5.4645]}]
    >>> [(u["quantity"], round(u["gap"], 4)) for u in unexplained(rows, [])]
    [('speed-control run, body $y$ after each gait (gait 1)', 0.0053)]
    """
    from geogait.audit.emulation import last_digit

    entries = {e["id"]: e for e in published}
    out = []
    for r in rows:
        if r.get("emulated") is None:
            continue
        e = entries.get(r["id"], {"value": r["published"]})
        _, title, labels = _quantity(r, e)
        for name, p, m, x in zip([f"{title} ({lab})" for lab in labels], _listed(r["published"]),
                                 _listed(r["emulated"]), _listed(r["exact"])):
            gap = abs(m - p)
            units = gap / last_digit(p)
            if units > 0.5:
                out.append({"id": r["id"], "quantity": name, "published": p, "emulated": m,
                            "exact": x, "gap": gap, "units": units,
                            "emulated_is_exact": abs(m - x) <= 1e-9})
    return out


def unexplained_list(items) -> str:
    """:func:`unexplained` as a Markdown bullet list, one line per number.

    >>> print(unexplained_list([{"quantity": "$y$ after gait 1", "published": 1.114,
    ...                          "emulated": 1.11929, "exact": 1.12836, "gap": 0.00529,
    ...                          "units": 5.29, "emulated_is_exact": False}]))
    ... # doctest: +NORMALIZE_WHITESPACE
    - $y$ after gait 1: published 1.114, emulated 1.1193, off by 0.0053
      (5.3 units of the last digit); exact 1.1284
    """
    lines = []
    for u in items:
        dp = _decimals(u["published"]) + 1
        same = ("; emulated = exact here, the bookkeeping does not change it"
                if u["emulated_is_exact"] else f"; exact {_num(u['exact'], dp)}")
        lines.append(f"- {u['quantity']}: published {_num(u['published'], dp - 1)}, emulated "
                     f"{_num(u['emulated'], dp)}, off by {u['gap']:.2g} ({u['units']:.2g} units "
                     f"of the last digit){same}")
    return "\n".join(lines)


def gait_comparison_table(rows) -> str:
    """Exact beside emulated per-cycle displacement and turning radius, as a Markdown table.

    Three rows per labelled gait: the exact ``(x, y, theta)`` per cycle and turning radius
    (paper eq. 16; ``∞`` for a gait that does not turn), the emulated ones, and their difference
    (emulated minus exact); the gait's label and inputs ``u1``, ``u2`` head its first two
    rows.

    Parameters
    ----------
    rows : list of dict
        :func:`geogait.audit.emulation.labelled_gait_comparison`.

    Returns
    -------
    str

    Examples
    --------
    >>> row = {"label": 5, "u1": [1.0, 1.0], "u2": [-0.5, 0.5], "exact": [0.1627, 1.6421, -0.1975],
    ...        "emulated": [0.0781, 1.5802, -0.1975], "difference": [-0.0846, -0.0619, 0.0],
    ...        "radius_exact": -8.3678, "radius_emulated": -8.0230, "radius_difference": 0.3448}
    >>> print(gait_comparison_table([row]))
    | gait | inputs | | $x$ | $y$ | $\\theta$ | $r$ |
    |---|---|---|---|---|---|---|
    | **5** | $u_1 = (1, 1)$ | exact | +0.163 | +1.642 | −0.198 | −8.368 |
    | | $u_2 = (-0.5, 0.5)$ | emulated | +0.078 | +1.580 | −0.198 | −8.023 |
    | | | difference | −0.085 | −0.062 | +0.000 | +0.345 |
    """
    head = ("| gait | inputs | | $x$ | $y$ | $\\theta$ | $r$ |\n"
            "|---|---|---|---|---|---|---|\n")

    def radius(v, sign=False):
        return "∞" if np.isinf(v) else _num(v, 3, sign)

    def pair(u):
        return "({:g}, {:g})".format(*u)

    lines = []
    for r in rows:
        d_r = "-" if np.isinf(r["radius_exact"]) else radius(r["radius_difference"], True)
        for first, second, which, z, rad in (
                (f"**{r['label']}**", f"$u_1 = {pair(r['u1'])}$", "exact", r["exact"],
                 radius(r["radius_exact"], True)),
                ("", f"$u_2 = {pair(r['u2'])}$", "emulated", r["emulated"],
                 radius(r["radius_emulated"], True)),
                ("", "", "difference", r["difference"], d_r)):
            cells = [first, second, which, *(_num(v, 3, True) for v in z), rad]
            lines.append("|" + "|".join(f" {c} " if c else " " for c in cells) + "|")
    return head + "\n".join(lines)


def slide_readings(published) -> dict:
    """The published S13 slide readings as points to mark on the slide curves.

    The published curves of ``x`` and ``y`` are even in ``u2`` (the entries say so, and
    the emulation reproduces it), so each of their readings is marked at ``+u2`` and at
    ``-u2``; the rotation's readings are marked where they were read.

    Parameters
    ----------
    published : list of dict
        :func:`geogait.audit.emulation.load_published`.

    Returns
    -------
    dict
        ``{0: (u2, value), 1: ..., 2: ...}``, component index ``(x, y, theta)`` to two
        arrays of shape ``(k,)``.

    Examples
    --------
    >>> from geogait.audit import emulation as audit
    >>> u, v = slide_readings(audit.load_published())[1]
    >>> u.tolist(), v.tolist()
    ([-1.0, -0.5, 0.5, 1.0], [-0.7289, -0.8068, -0.8068, -0.7289])
    """
    e = {x["id"]: x for x in published}
    out = {}
    for k, key, even in ((0, "s13_slide_zx", True), (1, "s13_slide_zy", True),
                         (2, "s13_slide_ztheta", False)):
        u, v = np.asarray(e[key]["u2"], float), np.asarray(e[key]["value"], float)
        if even:  # mirror every reading read off u2 = 0
            off = u != 0
            u, v = np.r_[-u[off], u], np.r_[v[off], v]
        order = np.argsort(u, kind="stable")
        out[k] = (u[order], v[order])
    return out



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


def critical_points_table(points) -> str:
    r"""Markdown table of a stance pair's critical points of ``F`` (singular shapes).

    One row per :class:`~geogait.mechanics.critical.CriticalPoint`: its shape wrapped to
    ``(-pi, pi]`` (rad), ``F``, its kind and whether it lies in the swing window.

    >>> import geogait as gg
    >>> table = critical_points_table(gg.four_bar().stance(1, 2).critical_points())
    >>> print(table.splitlines()[0])
    | shape $(\alpha_1, \alpha_2)$ (rad) | $F$ | kind | in the window |
    >>> len(table.splitlines())
    6
    """
    from geogait.mechanics.se2 import wrap

    rows = []
    for c in points:
        a = wrap(np.asarray(c.alpha, float)) + 0.0
        rows.append([f"({a[0]:.4f}, {a[1]:.4f})", f"{c.F:.6f}", c.kind,
                     "yes" if c.in_window else "no"])
    return markdown_table([r"shape $(\alpha_1, \alpha_2)$ (rad)", "$F$", "kind",
                           "in the window"], rows)


def symmetry_table(findings) -> str:
    r"""Markdown table of panel symmetry findings (chapter 3, paper Sec. II-C).

    ``findings`` maps ``"<panel>_<line>"`` (panel ``x``, ``y`` or ``theta``; line
    ``diag`` for :math:`\alpha_1 = \alpha_2`, ``anti`` for :math:`\alpha_1 = -\alpha_2`)
    to a dict with ``claim`` (the paper's, or None), ``even_violation``,
    ``odd_violation`` and ``finding``.

    >>> f = {"x_diag": {"claim": "symmetric", "even_violation": 1e-16,
    ...                 "odd_violation": 0.5, "finding": "holds as written"}}
    >>> print(symmetry_table(f).splitlines()[-1])
    | $x$ | $\alpha_1 = \alpha_2$ | symmetric | 1.0e-16 | 5.0e-01 | holds as written |
    """
    lines = {"diag": r"$\alpha_1 = \alpha_2$", "anti": r"$\alpha_1 = -\alpha_2$"}
    rows = []
    for key, m in findings.items():
        panel, line = key.rsplit("_", 1)
        rows.append([f"${chr(92) + panel if panel == 'theta' else panel}$", lines[line],
                     m["claim"] or "\u2014", f"{m['even_violation']:.1e}",
                     f"{m['odd_violation']:.1e}", m["finding"]])
    return markdown_table(["panel", "mirror line", "paper's claim", "max violation of symmetry",
                           "max violation of skew-symmetry", "finding"], rows)



# -------------------------------------------------------------- tables of chapters 05-07

def _fmt_num(v, fmt: str, zero: float) -> str:
    """``v`` formatted with ``fmt``; a rounding-level ``|v| < zero`` is written as 0."""
    return format(0.0 if abs(v) < zero else v, fmt)


def _radius(r, fmt: str) -> str:
    r"""A turning radius, ``$\infty$`` when it is infinite (a gait that does not rotate)."""
    return r"$\infty$" if not np.isfinite(r) else format(r, fmt)


def variants_table(scaling, sliding) -> str:
    r"""Markdown table of the ``S13`` variants of chapter 05 (paper Fig. 5).

    ``scaling`` and ``sliding`` are lists of dicts with ``u1``, ``u2`` (``S13``'s inputs),
    ``z`` (the per-cycle displacement, shape (3,)) and ``r`` (the turning radius); the
    variant at ``(u1, u2) = (1, 0)`` is marked as the fiducial.

    >>> row = dict(u1=1.0, u2=0.0, z=[1e-14, 1.734284, 0.0], r=float("inf"))
    >>> print(variants_table([row], []).splitlines()[-1])
    | fiducial | +1 | +0 | +0.000000 | +1.734284 | +0.000000 | $\infty$ |
    """
    header = ["variant", "$u^{13}_1$", "$u^{13}_2$", "$z^x$", "$z^y$", r"$z^\theta$ (rad)",
              "turning radius $r$"]
    rows = []
    for kind, group in (("scaling", scaling), ("sliding", sliding)):
        for r in group:
            tag = "fiducial" if (r["u1"], r["u2"]) == (1.0, 0.0) else kind
            rows.append([tag, f"{r['u1']:+g}", f"{r['u2']:+g}",
                         *(_fmt_num(v, "+.6f", 5e-13) for v in r["z"]), _radius(r["r"], ".3f")])
    return markdown_table(header, rows)


def labelled_gaits_table(rows) -> str:
    r"""Markdown table of labelled gaits (paper Fig. 6g): inputs, per-cycle displacement, radius.

    ``rows`` are dicts with ``label``, ``u1``, ``u2`` (pairs), ``z`` (shape (3,)) and
    ``radius``; displacements below 1e-12 (rounding) are written as 0.  An input pair is
    kept on one line (a no-break space after its comma), so that the table fits the
    book's column.

    >>> row = dict(label=5, u1=(1.0, 1.0), u2=(-0.5, 0.5), z=[0.1627, 1.6421, -0.1975],
    ...            radius=-8.3678)
    >>> print(labelled_gaits_table([row]).splitlines()[-1].replace("\xa0", " "))
    | 5 | (1, 1) | (-0.5, 0.5) | +0.1627 | +1.6421 | -0.1975 | -8.3678 |
    """
    header = ["gait", "$u_1$", "$u_2$", "$z^x$", "$z^y$", r"$z^\theta$ (rad)", r"$r_\phi$"]
    pair = "({:g},\xa0{:g})".format
    body = [[str(w["label"]), pair(*w["u1"]), pair(*w["u2"]),
             *(_fmt_num(v, "+.4f", 1e-12) for v in w["z"]), _radius(w["radius"], "+.4f")]
            for w in rows]
    return markdown_table(header, body)


def cross_check_table(rows) -> str:
    r"""Markdown table of chapter 07's three checks per labelled gait.

    ``rows`` are dicts with ``label``, ``radius`` (paper eq. 16), ``fit`` (radius of the
    circle through the cycle ends, NaN for a gait that does not turn), ``sum_diff``
    (largest ``|z_product - z_sum|``) and ``ode_diff`` (largest ``|z_fast - z_ODE|``).

    >>> row = dict(label=5, radius=-8.3678, fit=8.3678, sum_diff=0.0799, ode_diff=2.7e-13)
    >>> print(cross_check_table([row]).splitlines()[-1])
    | 5 | -8.3678 | 8.3678 | 0.0e+00 | 7.99e-02 | 2.7e-13 |
    """
    header = ["gait", r"$r_\phi$ (paper eq. 16)", "fitted circle", "rel. difference",
              r"max $\lvert z_{product} - z_{sum}\rvert$", r"max $\lvert z_{fast} - z_{ODE}\rvert$"]
    body = []
    for w in rows:
        turns = np.isfinite(w["radius"])
        rel = abs(abs(w["fit"]) - abs(w["radius"])) / abs(w["radius"]) if turns else None
        body.append([str(w["label"]), _radius(w["radius"], "+.4f"),
                     f"{w['fit']:.4f}" if turns else "-", f"{rel:.1e}" if turns else "-",
                     f"{w['sum_diff']:.2e}", f"{w['ode_diff']:.1e}"])
    return markdown_table(header, body)


# ---------------------------------------------------------------------- planning tables
def schedule_error_table(rows, default=(17, 3, "float32")) -> str:
    """Markdown table of gain-schedule variants: resolution, size and error per degree and dtype.

    ``rows`` are dicts with ``resolution``, ``degree``, ``dtype``, ``max``, ``rms`` and
    ``bytes`` (:meth:`geogait.design.schedule.Schedule.error`); one table row per resolution, the
    default in bold.

    >>> r = [{"resolution": 9, "degree": 3, "dtype": "float32", "max": 8e-4, "rms": 1e-4,
    ...       "bytes": 1944}]
    >>> print(schedule_error_table(r, default=(9, 3, "float32")).splitlines()[2])
    | **9 x 9** | **1944** | **8.0e-04** | - | - | - |
    """
    def cell(n, deg, dtype):
        hit = [r for r in rows if (r["resolution"], r["degree"], r["dtype"]) == (n, deg, dtype)]
        return f"{hit[0]['max']:.1e}" if hit else "-"

    out = []
    for n in sorted({r["resolution"] for r in rows}):
        size = [r["bytes"] for r in rows if r["resolution"] == n and r["dtype"] == "float32"]
        cells = [f"{n} x {n}", str(size[0]) if size else "-", cell(n, 3, "float32"),
                 cell(n, 3, "float64"), cell(n, 5, "float32"), cell(n, 5, "float64")]
        if n == default[0]:
            cells = [f"**{c}**" if k < 3 else c for k, c in enumerate(cells)]
        out.append(cells)
    return markdown_table(["tables", "bytes (float32)", "bicubic, float32", "bicubic, float64",
                "quintic, float32", "quintic, float64"], out)


def extent_table(extent) -> str:
    """Markdown table of the reachable set's extremes per cycle (:func:`geogait.design.planning.reachable_extent`).

    One row per direction: the extreme over all inputs and the pure one (the other two
    components zero), each with its inputs.
    """
    names = {"forward": "forward, max $y$", "backward": "backward, min $y$",
             "right": "right, max $x$", "left": "left, min $x$",
             "turn_left": r"turn left, max $\theta$ (rad)",
             "turn_right": r"turn right, min $\theta$ (rad)"}

    def u(v):
        return "(" + ", ".join(f"{0.0 if abs(x) < 5e-7 else x:.3f}" for x in v) + ")"

    rows = []
    for key, title in names.items():
        e = extent[key]
        pure = e["pure"]["value"]
        rows.append([title, f"{e['any']['value']:+.6f}", u(e["any"]["u"]),
                     f"{0.0 if abs(pure) < 1e-12 else pure:+.6f}", u(e["pure"]["u"])])
    return markdown_table(["direction", "any motion", "its inputs $u$", "pure motion",
                "its inputs $u$"], rows)


def following_table(runs) -> str:
    """Markdown table of path-following runs: ``runs`` maps a row title to a FollowResult.

    Largest and rms cross-track error, largest heading and position error, clipped cycles.
    """
    rows = []
    for title, run in runs.items():
        s = run.summary()
        rows.append([title, str(run.path.cycles), f"{s['cross_track']['max']:.4f}",
                     f"{s['cross_track']['rms']:.4f}", f"{s['heading']['max']:.4f}",
                     f"{s['position']['max']:.4f}", str(s["clipped_cycles"])])
    return markdown_table(["run", "cycles", "max cross-track", "rms cross-track", "max heading (rad)",
                "max position error", "clipped cycles"], rows)
