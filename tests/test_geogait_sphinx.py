"""Tests of the book's Sphinx extension (tools/geogait_sphinx.py) on a tiny Sphinx project.

The project mimics the book's layout: sources in ``<tmp>/build/book/``, the published
figures and animations in ``<tmp>/build/figures/`` and ``<tmp>/build/animations/``.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from PIL import Image

import geogait_sphinx as ext  # tools/, put on sys.path by conftest.py

INDEX = """\
Test
====

Some math: :math:`x^2`.

.. figure:: ../figures/01_demo.png

   A demo figure of a line (paper Fig. 2a). More text here.

.. figure:: ../animations/01_walk.png
   :name: anim-walk

   The walk, animated over :math:`\\tau \\in [0, 2\\pi]`. Press play.

.. figure:: ../figures/01_alt.png
   :alt: given alt text

   A caption that is not used as alt text.

.. image:: ../figures/01_plain.png
"""


def png(path, colour):
    arr = np.zeros((40, 60, 3), np.uint8) + np.array(colour, np.uint8)
    Image.fromarray(arr).save(path)


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    from sphinx.cmd.build import build_main

    root = tmp_path_factory.mktemp("site")
    src, figs, anims = root / "build" / "book", root / "build" / "figures", root / "build" / "animations"
    for d in (src, figs, anims):
        d.mkdir(parents=True)
    (src / "conf.py").write_text("extensions = ['sphinx.ext.mathjax', 'geogait_sphinx']\n"
                                 "html_theme = 'basic'\n")
    (src / "index.rst").write_text(INDEX)
    png(figs / "01_demo.png", (200, 0, 0))
    (figs / "01_demo.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg'/>")
    png(figs / "01_alt.png", (0, 200, 0))
    (figs / "01_alt.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg'/>")
    png(figs / "01_plain.png", (0, 0, 200))  # no SVG beside it: not a published figure
    png(anims / "01_walk.png", (90, 90, 90))
    (anims / "01_walk.mp4").write_bytes(b"\x00\x00\x00\x18ftypmp42 not really a video")
    out = root / "html"
    (out / "_sources").mkdir(parents=True)  # stale from an earlier build
    assert build_main(["-q", "-W", "-b", "html", str(src), str(out)]) == 0
    return out


def test_animation_poster_becomes_a_video_loaded_on_play(site):
    html = (site / "index.html").read_text()
    video = re.search(r"<video[^>]*>.*?</video>", html, re.S).group(0)
    assert 'preload="none"' in video and "controls" in video
    assert 'poster="_videos/01_walk.png"' in video
    assert '<source src="_videos/01_walk.mp4" type="video/mp4">' in video
    assert 'width="60" height="40"' in video
    # the caption's first sentence, its math without TeX markup, is the accessible name
    assert 'aria-label="The walk, animated over tau in [0, 2pi]."' in video
    assert (site / "_videos" / "01_walk.mp4").read_bytes().startswith(b"\x00\x00\x00\x18ftyp")
    assert (site / "_videos" / "01_walk.png").is_file()
    assert html.count("<video") == 1


def test_published_figures_link_to_their_svg_with_alt_text(site):
    html = (site / "index.html").read_text()
    link = re.search(r'<a [^>]*href="_figures/01_demo\.svg"[^>]*>\s*<img [^>]*>', html)
    assert link, "the demo figure is not wrapped in a link to its SVG"
    assert 'alt="A demo figure of a line (paper Fig. 2a)."' in link.group(0)
    assert (site / "_figures" / "01_demo.svg").is_file()
    given = re.search(r'<a [^>]*href="_figures/01_alt\.svg"[^>]*>\s*<img [^>]*>', html)
    assert given and 'alt="given alt text"' in given.group(0)
    plain = re.search(r'<img [^>]*src="[^"]*01_plain[^"]*"[^>]*>', html).group(0)
    assert re.search(r'alt="[^"]*01_plain\.png"', plain)  # the writer's default: its file name
    assert "01_plain" not in "".join(p.name for p in (site / "_figures").iterdir())


def test_only_the_mathjax_subset_is_copied_and_mathjax_path_points_to_it(site):
    mj = site / "_static" / "mathjax"
    assert (mj / "tex-chtml.js").is_file()
    assert list((mj / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    assert (mj / "input" / "tex" / "extensions" / "ams.js").is_file()
    assert not (mj / "sre").exists() and not (mj / "tex-svg.js").exists()
    size = sum(p.stat().st_size for p in mj.rglob("*") if p.is_file())
    assert size < 4e6
    assert 'src="_static/mathjax/tex-chtml.js"' in (site / "index.html").read_text()
    assert not (site / "_sources").exists()


def test_lighten_drops_fontawesome_and_source_maps(tmp_path):
    (tmp_path / "_static" / "scripts").mkdir(parents=True)
    for name in ("fontawesome.js", "fontawesome.js.map", "bootstrap.js", "bootstrap.js.map"):
        (tmp_path / "_static" / "scripts" / name).write_text("x")
    page = tmp_path / "a.html"
    page.write_text('<head>\n  <script defer src="_static/scripts/fontawesome.js?digest=1">'
                    '</script>\n<script src="_static/scripts/bootstrap.js"></script></head>')
    fonts = tmp_path / "_static" / "vendor" / "fontawesome" / "webfonts"
    fonts.mkdir(parents=True)
    for name in ("fa-solid-900.woff2", "fa-solid-900.ttf"):
        (fonts / name).write_text("x")
    (tmp_path / "_static" / "locales" / "de" / "LC_MESSAGES").mkdir(parents=True)
    ext.lighten(tmp_path)
    assert "fontawesome" not in page.read_text() and "bootstrap.js" in page.read_text()
    assert sorted(p.name for p in (tmp_path / "_static" / "scripts").iterdir()) == [
        "bootstrap.js"]
    assert [p.name for p in fonts.iterdir()] == ["fa-solid-900.woff2"]
    assert not (tmp_path / "_static" / "locales").exists()


@pytest.mark.parametrize("text, first", [
    ("The trot (paper Fig. 4b). Arrows: frames.", "The trot (paper Fig. 4b)."),
    ("Gains, e.g. Fig. 6c. Then more.", "Gains, e.g. Fig. 6c."),
    ("As in eq. 14 of the paper. More.", "As in eq. 14 of the paper."),
    ("No full stop at all", "No full stop at all"),
    ("Why? Because.", "Why?"),
])
def test_first_sentence(text, first):
    assert ext.first_sentence(text) == first


def test_first_sentence_is_bounded():
    long = "word " * 200
    out = ext.first_sentence(long, limit=50)
    assert len(out) <= 50 and out.endswith("\u2026")


def test_run_it_yourself_renders_download_links_under_myst_nb(tmp_path):
    """The section a chapter shows (a text/markdown output of booktools.run_it_yourself)
    becomes real download links to the recording and its sidecar, as in the book."""
    import nbformat
    from sphinx.cmd.build import build_main

    from geogait.book import run_it_yourself

    src, rec = tmp_path / "build" / "book", tmp_path / "build" / "recordings"
    src.mkdir(parents=True)
    rec.mkdir()
    (rec / "walk.rrd").write_bytes(b"RRF2 recording")
    (rec / "walk.json").write_text('{"name": "walk"}')
    (src / "conf.py").write_text(
        "extensions = ['myst_nb']\nhtml_theme = 'basic'\nnb_execution_mode = 'off'\n"
        "nb_render_markdown_format = 'myst'\n")
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    cell = nbformat.v4.new_code_cell("booktools.run_it_yourself(['walk'])")
    cell.outputs = [nbformat.v4.new_output(
        "execute_result", {"text/markdown": run_it_yourself(["walk"], markdown=False),
                           "text/plain": "<IPython.core.display.Markdown object>"},
        execution_count=1)]
    nb.cells = [nbformat.v4.new_markdown_cell("# Chapter\n\n## Run it yourself"), cell]
    nbformat.write(nb, src / "index.ipynb")
    out = tmp_path / "html"
    assert build_main(["-q", "-W", "-b", "html", str(src), str(out)]) == 0
    html = (out / "index.html").read_text()
    for name in ("walk.rrd", "walk.json"):
        link = re.search(rf'href="(_downloads/[0-9a-f]+/{re.escape(name)})"', html)
        assert link, f"no download link to {name}"
        assert (out / link.group(1)).is_file()
    text = " ".join(re.sub(r"<[^>]+>", "", html).split())
    assert "python -m geogait replay walk" in text and "python3 dev.py book" in text


TABLES = """\
Tables
======

**Speeds per gait**: forward speed per cycle.

==== =====
gait speed
==== =====
trot 1.73
==== =====

A paragraph that does not open with bold text.

==== =====
gait turn
==== =====
trot 0.00
==== =====
"""


def test_chapter_tables_are_captioned_and_numbered_and_the_static_files_ship(tmp_path):
    """In a chapter page (``NN_name``) every table gets a caption (the bold-led paragraph
    before it, else its section title) and so a number; every page loads geogait.js/css."""
    from sphinx.cmd.build import build_main

    src = tmp_path / "src"
    src.mkdir()
    (src / "conf.py").write_text("extensions = ['geogait_sphinx']\nhtml_theme = 'basic'\n"
                                 "numfig = True\n")
    (src / "index.rst").write_text("Book\n====\n\n.. toctree::\n   :numbered:\n\n   01_tables\n")
    (src / "01_tables.rst").write_text(TABLES)
    out = tmp_path / "html"
    assert build_main(["-q", "-W", "-b", "html", str(src), str(out)]) == 0
    html = (out / "01_tables.html").read_text()
    captions = [" ".join(re.sub(r"<[^>]+>|\u00b6", " ", c).split())
                for c in re.findall(r"<caption>(.*?)</caption>", html, re.S)]
    assert captions == ["Table 1.1 Speeds per gait : forward speed per cycle.",
                        "Table 1.2 Tables"], captions
    assert html.count("Speeds per gait") == 1  # the lead moved into the caption
    for name in ("geogait.js", "geogait.css"):
        assert (out / "_static" / name).is_file() and f"_static/{name}" in html
    assert "primary-toggle" in (out / "_static" / "geogait.js").read_text()
