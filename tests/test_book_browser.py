"""Headless-browser check of the built book (slow).

Serves the built book, ``build/book/_build/html`` (tools/layout.py), with ``http.server`` on 127.0.0.1 and a free port, opens EVERY HTML page in headless
Chromium through Playwright and fails, naming the page and the problem, on

* unrendered math: raw TeX (``$$``, ``\\(``, ``\\[``, ``\\begin{``, ``$x^2$``...) left in the
  visible text outside code, a math element that MathJax did not turn into an
  ``mjx-container``, or a MathJax error box (``mjx-merror``),
* a broken image (``naturalWidth == 0``) or an HTTP error response,
* a console error or an uncaught JavaScript exception,
* any request to a host other than 127.0.0.1 (such requests are blocked and reported),
* a page heavier than the page-weight limits set here (the reasons are in CONTRIBUTING.md,
  "Light pages"): its own HTML over
  :data:`PAGE_HTML_MAX`, or its own resources (HTML, images, posters: everything it loads
  outside the shared theme :data:`SHARED`) over :data:`PAGE_OWN_MAX`; images embedded in
  the HTML as base64 (the old animations);
* an image without alt text (none, empty, or a file name, which docutils writes when a
  figure has no ``:alt:``), or a video without an ``aria-label``;
* a path of the build machine in a page (the repository, the home folder, the Python
  prefix, the temporary folder, ``PosixPath(``);
* in a chapter page (``NN_name.html``), a figure whose caption is not numbered
  "Figure NN.k" with the chapter's own number, and (unless the book is the smoke
  book, whose chapters save no SVG) a figure image that does not link to its SVG;
* an animation that does not play: a ``<video>`` without controls, poster or
  ``preload="none"``, one that was loaded before play was pressed, or one whose
  ``currentTime`` does not advance after ``play()``;
* in a chapter page, a table whose caption is not numbered "Table NN.k" (the book's
  Sphinx extension captions a table from the bold-led paragraph before it, else from its
  section title: tools/geogait_sphinx.py);
* in a chapter page, code leftovers in the prose (the visible text outside code blocks,
  inline code and math; tables and captions included), :data:`LEFTOVERS`: numpy's print of
  an array (``[ 0.7419 -0.1927]``), a bare ``True`` or ``False`` (a glued boolean), an exact
  zero in scientific notation (``0.0e+00``), a per-machine timing (``0.6 ms``, "on this
  machine"); and a debug line in a cell's printed output (:data:`DEBUG_LINE`: a line about
  the machinery, workers, caches, elapsed time, progress, a ``name: (9, 9, 3)`` shape dump,
  or anything written to stderr).

Layout, at both reader's screens of :data:`VIEWPORTS`, 1280 x 900 (a laptop: sidebar,
672 px text column) and 768 x 1024 (a tablet: the sidebar hidden behind its toggle), for
every page (:func:`layout_problems`):

* horizontal overflow: the page scrolls sideways, or an element of the article (a table
  or its scroll container, a figure, an image, a video, a cell output, displayed math, a
  paragraph or list) is wider than the text column or hides content behind a horizontal
  scroll bar. Code blocks (``pre``) are exempt: a long code line scrolls by design;
* figure text smaller than :data:`MIN_FIGURE_TEXT_PX` on the screen. A PNG figure is
  drawn at ``dpi`` pixels per inch with its smallest text ``min_font_pt`` points high
  (``save_figure`` writes both into the PNG, ``geogait:dpi`` and ``geogait:min_font_pt``;
  an animation's poster carries them in its ``Description``; the smallest text is
  ``geogait.plotting.smallest_text_pt``, which counts a mathtext sub- or superscript such
  as the 13 of ``u_1^{13}`` at the size matplotlib draws it, 0.7 of its label's). In the
  image that text is
  ``min_font_pt / 72 * dpi`` pixels (an em, the font size), and the browser scales the
  image by ``displayed width / natural width``; so the reader sees
  ``min_font_pt / 72 * dpi * displayed / natural`` CSS px. The font size, not the glyph
  height, is measured (it is what CSS calls a 9 px font); it is exact for every figure,
  raster or vector, and needs no image analysis.

Navigation (:func:`test_sidebar_toggles_reach_the_chapter_list`): at 768 px a click on
the visible sidebar toggle opens the chapter list (and the secondary toggle the page's
contents), at 1280 px it collapses the sidebar and a second click brings it back (the
themes' toggles did nothing with sphinx-book-theme 1.3.0 and pydata-sphinx-theme 0.17.1).
Search (:func:`test_search_snippets_show_no_tex`): the result snippets of a few queries
show math as text, no raw TeX.

:func:`test_site_weight` fails when the whole built site reaches :data:`SITE_MAX`.
Both tests record what they measured: each page's weight and load times go to a table,
printed and written to ``build/page_weights.md`` (:func:`weight_table`).

A full-page screenshot of each page goes to ``build/screenshots/`` (at 1280 px) and
``build/screenshots/768/``. The nox session
``browser`` builds the book first (session ``book``). ``GEOGAIT_BOOK_HTML`` checks another
built book (for example the smoke book, ``build/smoke/book/_build/html``, of
``nox -s book -- smoke``); ``GEOGAIT_PAGE_WEIGHTS`` writes the table elsewhere.

The browser is ``$GEOGAIT_CHROMIUM`` or the first of /usr/bin/chromium, ``chromium``,
``chromium-browser``, ``google-chrome`` on PATH (``.ci/run`` installs Debian's chromium);
Playwright's own browser downloads are never used.
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import sys
import tempfile
import threading
import time
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
import layout  # tools/, put on sys.path by conftest.py

pytestmark = [pytest.mark.slow, pytest.mark.timeout(1800)]

HTML = Path(os.environ.get("GEOGAIT_BOOK_HTML") or layout.HTML).resolve()
SMOKE_BOOK = HTML.is_relative_to(layout.SMOKE.resolve())
SCREENSHOTS = layout.BUILD / "screenshots"
WEIGHTS = Path(os.environ.get("GEOGAIT_PAGE_WEIGHTS") or layout.BUILD / "page_weights.md")

#: The page-weight limits, in bytes (1 kB = 1000 bytes); this is their one home
#: (CONTRIBUTING.md, "Light pages", says why).
PAGE_HTML_MAX = 300_000
PAGE_OWN_MAX = 1_500_000
SITE_MAX = 25_000_000
#: The shared theme: files every page loads and the browser caches after the first visit.
SHARED = ("_static/", "searchindex.js")
#: Paths of the build machine that no page may show.
MACHINE_PATHS = sorted({str(layout.ROOT), str(Path.home()), sys.prefix,
                        tempfile.gettempdir().rstrip("/") + "/", "PosixPath("}, key=len)
CHAPTER = re.compile(r"^(\d\d)_[^/]*\.html$")
FIGURE_NUMBER = re.compile(r"^Figure (\d+)\.(\d+)$")
TABLE_NUMBER = re.compile(r"^Table (\d+)\.(\d+)$")
BASE64_IMAGE = re.compile(r"data:image/(png|jpeg|gif);base64,")
#: The reader's screens every page is laid out at (name: viewport).
VIEWPORTS = {"1280": {"width": 1280, "height": 900}, "768": {"width": 768, "height": 1024}}
#: The smallest figure text (font size, CSS px) a reader may be given.
MIN_FIGURE_TEXT_PX = 9.0
#: Code leftovers in the prose of a chapter page: (what it is, pattern).
LEFTOVERS = [
    ("a raw numpy array", re.compile(r"\[\s*[-+]?\d+\.\d*(?:e[-+]?\d+)?\s+[-+]?\d")),
    ("a bare True or False", re.compile(r"\b(?:True|False)\b")),
    ("an exact zero as 0.0e+00", re.compile(r"(?<![\d.])[-+]?0\.0*e[-+]?0+\b")),
    ("a per-machine timing", re.compile(r"\b\d+(?:\.\d+)?\s?(?:ms|µs|us)\b|\bon this machine\b",
                                       re.I)),
]
#: A debug line in a cell's printed output (stdout; anything on stderr is one too).
DEBUG_LINE = re.compile(r"\bworkers?\b|\bcache[ds]?\b|\belapsed\b|\btook\b|\bprogress\b"
                        r"|\bDEBUG\b|\b\d+ of \d+ (?:frames|cells|tasks)\b"
                        r"|^\s*[\w .-]+:\s*\(\d+(?:,\s*\d+)+\)", re.I | re.M)
#: Text that is still TeX: what a search snippet must not show (a TeX command, a math
#: delimiter, ``$$``, a braced sub- or superscript; ``\n`` in code is no TeX).
TEX_LEFT = re.compile(r"\\[A-Za-z]{2,}|\\[()\[\]{}]|\$\$|[_^]\{")
#: Queries of the search test, each found in pages with math.
SEARCH_QUERIES = ("scaling", "stance", "holonomy")
#: A reader's link for the load-time estimate of a first visit (bits per second).
SLOW_LINK = 4_000_000
CHROMIUM_FLAGS = [
    "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--no-first-run", "--disable-sync", "--disable-quic",
]
SKIP_DIRS = {"_static", "_sources", "_images", "_sphinx_design_static"}
META_REFRESH = re.compile(
    r"""<meta\s+http-equiv=["']refresh["']\s+content=["']\d+;\s*url=([^"']+)["']""", re.I)

WAIT_FOR_MATHJAX = """
async () => {
  if (!document.querySelector('.math, mjx-container, script[src*="mathjax"]')) return 'no math';
  const start = Date.now();
  while (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
    if (Date.now() - start > 20000) return 'MathJax did not load';
    await new Promise(r => setTimeout(r, 100));
  }
  const timeout = new Promise(r => setTimeout(() => r('MathJax did not finish in 30 s'), 30000));
  return await Promise.race([MathJax.startup.promise.then(() => 'ok'), timeout]);
}
"""

BROKEN_IMAGES = """
async () => {
  const imgs = Array.from(document.images);
  imgs.forEach(img => { img.loading = 'eager'; });
  await Promise.all(imgs.map(img => img.complete ? null : new Promise(done => {
    img.addEventListener('load', done); img.addEventListener('error', done);
    setTimeout(done, 15000);
  })));
  return imgs.filter(img => img.naturalWidth === 0)
             .map(img => img.getAttribute('src') || '<img without src>');
}
"""

MATH_STATE = r"""
() => {
  const skip = 'pre, code, kbd, samp, script, style, textarea, mjx-container, .highlight, .sig';
  const tex = /\$\$|\\\(|\\\)|\\\[|\\\]|\\begin\{|\$[^$\s][^$]*[\\^_{][^$]*\$/;
  const raw = [];
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    const el = walker.currentNode.parentElement;
    if (!el || el.closest(skip) || !el.getClientRects().length) continue;
    const text = walker.currentNode.textContent;
    if (tex.test(text)) raw.push(text.trim().slice(0, 80));
  }
  const math = Array.from(document.querySelectorAll('.math'));
  return {
    raw,
    math: math.length,
    mjx: document.querySelectorAll('mjx-container').length,
    unrendered: math.filter(e => !e.querySelector('mjx-container'))
                    .map(e => e.textContent.trim().slice(0, 80)),
    errors: Array.from(document.querySelectorAll('mjx-merror'))
                 .map(e => e.getAttribute('data-mjx-error') || e.textContent),
  };
}
"""


MISSING_ALT = r"""
() => {
  const out = [];
  for (const img of document.images) {
    const alt = img.getAttribute('alt');
    // docutils writes the file name as alt when a figure has none: that is no alt text
    if (alt === null || !alt.trim() || /\.(png|jpe?g|gif|svg)$/i.test(alt.trim()))
      out.push(img.getAttribute('src') || '<img without src>');
  }
  for (const v of document.querySelectorAll('video')) {
    const label = v.getAttribute('aria-label');
    if (!label || !label.trim()) {
      const src = v.querySelector('source');
      out.push('video ' + (src ? src.getAttribute('src') : v.getAttribute('src')));
    }
  }
  return out;
}
"""

FIGURES = """
() => Array.from(document.querySelectorAll('figure')).map(f => {
  const number = f.querySelector('figcaption .caption-number');
  const link = Array.from(f.querySelectorAll('img')).map(img => {
    const a = img.closest('a');
    return a ? a.getAttribute('href') : null;
  });
  return {id: f.id || '(no id)', number: number ? number.textContent.trim() : null,
          images: f.querySelectorAll('img').length, links: link,
          videos: f.querySelectorAll('video').length};
})
"""

PLAY_VIDEOS = """
async () => {
  const out = [];
  for (const v of Array.from(document.querySelectorAll('video'))) {
    const source = v.querySelector('source');
    const info = {src: source ? source.getAttribute('src') : v.getAttribute('src'),
                  preload: v.getAttribute('preload'), poster: v.getAttribute('poster'),
                  controls: v.controls, error: null};
    v.muted = true;  // a muted video may play without a user gesture
    try {
      await v.play();
      const start = Date.now();
      while (v.currentTime < 0.25 && !v.error && Date.now() - start < 15000) {
        await new Promise(r => setTimeout(r, 100));
      }
    } catch (e) {
      info.error = String(e);
    }
    info.currentTime = v.currentTime;
    info.duration = v.duration;
    info.width = v.videoWidth;
    info.mediaError = v.error ? v.error.code : null;
    v.pause();
    out.push(info);
  }
  return out;
}
"""

PROSE = r"""
() => {
  // the visible text of the article outside code and math, one string per block
  const skip = 'pre, code, kbd, samp, script, style, textarea, mjx-container, .highlight, '
             + '.sig, .math';
  const out = [];
  const article = document.querySelector('article') || document.body;
  const walker = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
  let block = null, text = '';
  while (walker.nextNode()) {
    const el = walker.currentNode.parentElement;
    if (!el || el.closest(skip) || !el.getClientRects().length) continue;
    const b = el.closest('p, li, td, th, figcaption, caption, dd, dt, h1, h2, h3, h4, div');
    if (b !== block) { if (text.trim()) out.push(text); block = b; text = ''; }
    text += walker.currentNode.textContent;
  }
  if (text.trim()) out.push(text);
  return out.map(t => t.replace(/\s+/g, ' ').trim());
}
"""

STREAMS = """
() => Array.from(document.querySelectorAll('.cell_output .output.stream, '
                                           + '.cell_output .output.stderr'))
  .map(o => ({stderr: o.classList.contains('stderr'), text: o.textContent}))
"""

TABLES = """
() => Array.from(document.querySelectorAll('article table')).map((t, k) => {
  const number = t.querySelector('caption .caption-number');
  return {id: t.id || `(table ${k + 1}, no id)`,
          number: number ? number.textContent.trim() : null,
          head: t.textContent.trim().replace(/\\s+/g, ' ').slice(0, 60)};
})
"""

LAYOUT = """
() => {
  const doc = document.documentElement;
  const out = {scroll: [doc.scrollWidth, doc.clientWidth], wide: [], figures: []};
  const article = document.querySelector('article.bd-article');
  if (!article) return out;
  const box = article.getBoundingClientRect(), style = getComputedStyle(article);
  const left = box.left + parseFloat(style.paddingLeft) - 1;
  const right = box.right - parseFloat(style.paddingRight) + 1;
  const blocks = 'table, .pst-scrollable-table-container, figure, img, video, .cell_output, '
               + '.output, div.math, mjx-container[display="true"], p, li, dl, blockquote';
  for (const el of article.querySelectorAll(blocks)) {
    if (el.closest('pre')) continue;
    const b = el.getBoundingClientRect();
    if (!b.width) continue;
    const what = el.tagName.toLowerCase() + (el.className ? '.' + String(el.className)
                 .split(' ')[0] : '') + ' "' + el.textContent.trim().replace(/\\s+/g, ' ')
                 .slice(0, 50) + '"';
    const scrolls = getComputedStyle(el).overflowX !== 'visible';
    if (scrolls && el.scrollWidth > el.clientWidth + 1)
      out.wide.push(`${what} hides ${el.scrollWidth - el.clientWidth} px behind a scroll bar`);
    else if (b.right > right || b.left < left)
      out.wide.push(`${what} reaches ${Math.round(b.left)}-${Math.round(b.right)} px, the `
                    + `column is ${Math.round(left)}-${Math.round(right)} px`);
  }
  for (const f of article.querySelectorAll('figure')) {
    for (const img of f.querySelectorAll('img'))
      out.figures.push({id: f.id, src: img.getAttribute('src'), natural: img.naturalWidth,
                        shown: img.getBoundingClientRect().width, video: false});
    for (const v of f.querySelectorAll('video'))
      out.figures.push({id: f.id, src: v.getAttribute('poster'), natural: null,
                        shown: v.getBoundingClientRect().width, video: true});
  }
  return out;
}
"""

LOAD_TIME = """
() => {
  const nav = performance.getEntriesByType('navigation')[0];
  return nav ? nav.loadEventEnd - nav.startTime : null;
}
"""


def chromium_executable() -> str:
    """Path of the system Chromium to drive (see the module docstring)."""
    candidates = [os.environ.get("GEOGAIT_CHROMIUM"), "/usr/bin/chromium"]
    candidates += [shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome")]
    for path in candidates:
        if path and Path(path).exists():
            return path
    pytest.fail("no Chromium found: install it (`apt-get install -y chromium`, as .ci/run "
                "does) or set GEOGAIT_CHROMIUM to its executable")


@pytest.fixture(scope="module")
def html_dir() -> Path:
    """The built book's HTML folder."""
    assert (HTML / "index.html").exists(), (
        f"no book at {HTML}: build it with `python3 dev.py book`")
    return HTML


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - signature of the base class
        pass


@pytest.fixture(scope="module")
def server(html_dir):
    """Base URL of a local HTTP server for ``html_dir`` (127.0.0.1, random free port)."""
    handler = functools.partial(_QuietHandler, directory=str(html_dir))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def html_pages(html_dir: Path) -> list[str]:
    """Every HTML page of the book, as paths relative to ``html_dir``."""
    pages = []
    for path in sorted(html_dir.rglob("*.html")):
        rel = path.relative_to(html_dir)
        if not (set(rel.parts[:-1]) & SKIP_DIRS):
            pages.append(rel.as_posix())
    return pages


def redirect_target(html_dir: Path, rel: str) -> str | None:
    """The target of a ``<meta http-equiv="refresh">`` redirect page, else ``None``."""
    match = META_REFRESH.search((html_dir / rel).read_text(encoding="utf-8", errors="replace"))
    return match.group(1) if match else None


def local_file(html_dir: Path, base: str, url: str) -> Path | None:
    """The file of ``html_dir`` that the local ``url`` (below ``base``) serves, if any."""
    if not url.startswith(base + "/"):
        return None
    path = html_dir / unquote(urlsplit(url).path.lstrip("/"))
    if path.is_dir():
        path = path / "index.html"
    return path if path.is_file() else None


def page_text_problems(html_dir: Path, rel: str) -> list[str]:
    """Problems in the page's HTML text: machine paths, base64-embedded images."""
    text = (html_dir / rel).read_text(encoding="utf-8", errors="replace")
    hits = sorted((i, path) for path in MACHINE_PATHS if (i := text.find(path)) >= 0)
    problems = []
    if hits:
        i, path = hits[0]
        count = sum(text.count(p) for p in MACHINE_PATHS)
        problems.append(f"shows a path of the build machine ({count} time(s)), first: "
                        f"{text[max(0, i - 40):i + 80]!r}")
    n64 = len(BASE64_IMAGE.findall(text))
    if n64:
        problems.append(f"{n64} image(s) embedded as base64 in the HTML (animations and "
                        "figures must be files: CONTRIBUTING.md, Light pages)")
    return problems


def figure_problems(rel: str, figures: list[dict], html_dir: Path) -> list[str]:
    """A chapter's figures: chapter-numbered captions, and links to their SVG."""
    match = CHAPTER.match(rel)
    if not match:
        return []
    chapter, problems = int(match.group(1)), []
    for fig in figures:
        number = FIGURE_NUMBER.match(fig["number"] or "")
        if not number or int(number.group(1)) != chapter:
            problems.append(f"figure {fig['id']}: caption number {fig['number']!r} is not "
                            f"'Figure {chapter}.k' (give it a caption and a :name:)")
        if SMOKE_BOOK:
            continue
        for href in fig["links"]:
            target = (html_dir / rel).parent / (href or "")
            if not href or not href.endswith(".svg") or not target.is_file():
                problems.append(f"figure {fig['id']}: image does not link to its full-size "
                                f"SVG (link {href!r}; publish it with FigurePublisher)")
    return problems


def table_problems(rel: str, tables: list[dict]) -> list[str]:
    """A chapter's tables: captions numbered "Table NN.k" with the chapter's own number."""
    match = CHAPTER.match(rel)
    if not match:
        return []
    chapter, problems = int(match.group(1)), []
    for table in tables:
        number = TABLE_NUMBER.match(table["number"] or "")
        if not number or int(number.group(1)) != chapter:
            problems.append(f"table {table['id']} ({table['head']!r}): caption number "
                            f"{table['number']!r} is not 'Table {chapter}.k' (introduce it "
                            "with a bold-led paragraph, or give it a {table} caption)")
    return problems


def leftover_problems(rel: str, prose: list[str], streams: list[dict]) -> list[str]:
    """Code leftovers in a chapter's prose (:data:`LEFTOVERS`) and debug lines in its
    printed outputs (:data:`DEBUG_LINE`)."""
    if not CHAPTER.match(rel):
        return []
    problems = []
    for text in prose:
        for what, pattern in LEFTOVERS:
            if (m := pattern.search(text)):
                problems.append(f"{what} in the prose: "
                                f"{text[max(0, m.start() - 50):m.end() + 30]!r}")
    for out in streams:
        lines = [ln for ln in out["text"].splitlines() if ln.strip()]
        bad = lines if out["stderr"] else [ln for ln in lines if DEBUG_LINE.search(ln)]
        problems += [f"a debug line in a cell's {'stderr' if out['stderr'] else 'output'}: "
                     f"{ln.strip()[:100]!r}" for ln in bad]
    return problems


def figure_font(html_dir: Path, rel: str, src: str, video: bool) -> tuple | None:
    """``(min_font_pt, dpi, natural width px)`` a figure's PNG (or poster) records, or None."""
    import json

    from PIL import Image

    path = (html_dir / rel).parent / unquote(urlsplit(src or "").path)
    if not path.is_file():
        return None
    with Image.open(path) as img:
        text, width = dict(getattr(img, "text", {})), img.size[0]
    try:
        if video:
            meta = json.loads(text.get("Description", "{}"))
            return float(meta["min_font_pt"]), float(meta["dpi"]), width
        return float(text["geogait:min_font_pt"]), float(text["geogait:dpi"]), width
    except (KeyError, ValueError):
        return None


def layout_problems(rel: str, layout_state: dict, html_dir: Path, view: str,
                    texts: list | None = None) -> list[str]:
    """Horizontal overflow and figure text under :data:`MIN_FIGURE_TEXT_PX` at ``view``.

    ``texts``, if given, collects ``(px, page, figure id, view)`` for every figure.
    """
    problems = []
    width, client = layout_state["scroll"]
    if width > client:
        problems.append(f"at {view} px the page scrolls sideways ({width} px wide)")
    problems += [f"at {view} px, overflow: {w}" for w in layout_state["wide"]]
    for fig in layout_state["figures"]:
        font = figure_font(html_dir, rel, fig["src"], fig["video"])
        if font is None:
            problems.append(f"figure {fig['id']}: {fig['src']} records no font size and dpi "
                            "(publish it with FigurePublisher)")
            continue
        pt, dpi, natural = font
        px = pt / 72 * dpi * fig["shown"] / (fig["natural"] or natural)
        if texts is not None:
            texts.append((px, rel, fig["id"], view))
        if px < MIN_FIGURE_TEXT_PX:
            problems.append(f"at {view} px figure {fig['id']}: its smallest text is {px:.1f} px "
                            f"on screen ({pt:g} pt at {dpi:g} dpi, shown at "
                            f"{fig['shown']:.0f} of {fig['natural'] or natural} px), under "
                            f"{MIN_FIGURE_TEXT_PX:g} px (draw it at the column's size)")
    return problems


def video_problems(videos: list[dict], loaded_before_play: list[str]) -> list[str]:
    """Animations: controls, poster, preload="none", not loaded early, and they play."""
    problems = [f"video loaded before play was pressed: {url}" for url in loaded_before_play]
    for v in videos:
        name = v["src"]
        if not v["controls"] or not v["poster"] or v["preload"] != "none":
            problems.append(f"video {name}: needs controls, a poster and preload=\"none\" "
                            f"(controls {v['controls']}, poster {v['poster']!r}, "
                            f"preload {v['preload']!r})")
        if v["error"] or v["mediaError"] or not v["width"] or not v["currentTime"] > 0:
            problems.append(f"video {name} does not play: error {v['error'] or v['mediaError']}, "
                            f"currentTime {v['currentTime']}, width {v['width']}")
    return problems


def check_page(context, base: str, rel: str, redirect: str | None = None,
               html_dir: Path = HTML, texts: list | None = None) -> tuple[list[str], dict]:
    """Open one page; return its problems (empty if it is fine) and what it weighs.

    Saves a screenshot. For a redirect page (``redirect`` is its target) the checks run on
    the page the browser lands on and no weight is recorded. The weight counts every
    file the page loads once its images are in (all of them, as for a reader who scrolls
    to the end) and before any video is played.
    """
    problems: list[str] = []
    loaded: list[str] = []
    record: dict = {"page": rel}
    page = context.new_page()
    page.on("console", lambda msg: problems.append(f"console error: {msg.text}")
            if msg.type == "error" else None)
    page.on("pageerror", lambda exc: problems.append(f"JavaScript exception: {exc}"))
    page.on("response", lambda r: problems.append(f"HTTP {r.status} for {r.url}")
            if r.status >= 400 else None)
    page.on("requestfinished", lambda request: loaded.append(request.url))

    def route(route):
        url = route.request.url
        if urlsplit(url).scheme in ("http", "https", "ws", "wss") and \
                urlsplit(url).hostname != "127.0.0.1":
            problems.append(f"request to another host (blocked): {url}")
            route.abort()
        else:
            route.continue_()

    page.route("**/*", route)
    try:
        start = time.perf_counter()
        if redirect:
            page.goto(f"{base}/{rel}", wait_until="commit")
            target = urlsplit(f"{base}/{Path(rel).parent.as_posix()}/{redirect}").path
            target = os.path.normpath(target)
            page.wait_for_url(lambda url: os.path.normpath(urlsplit(url).path) == target,
                              wait_until="load")
        else:
            page.goto(f"{base}/{rel}", wait_until="load")
            problems += page_text_problems(html_dir, rel)
        record["load_ms"] = page.evaluate(LOAD_TIME)
        mathjax = page.evaluate(WAIT_FOR_MATHJAX)
        record["ready_ms"] = 1000 * (time.perf_counter() - start)
        if mathjax not in ("ok", "no math"):
            problems.append(mathjax)
        for src in page.evaluate(BROKEN_IMAGES):
            problems.append(f"broken image (naturalWidth 0): {src}")
        math = page.evaluate(MATH_STATE)
        for text in math["raw"]:
            problems.append(f"raw TeX visible (math not rendered): {text!r}")
        if math["math"] and not math["mjx"]:
            problems.append(f"{math['math']} math element(s) but no mjx-container")
        for text in math["unrendered"]:
            problems.append(f"math element not typeset by MathJax: {text!r}")
        for text in math["errors"]:
            problems.append(f"MathJax error: {text!r}")
        for src in page.evaluate(MISSING_ALT):
            problems.append(f"image without alt text: {src}")
        page.wait_for_timeout(100)  # let late requests and console messages arrive
        if not redirect:
            record.update(weigh(html_dir, base, rel, loaded))
            problems += weight_problems(record)
            problems += figure_problems(rel, page.evaluate(FIGURES), html_dir)
            problems += table_problems(rel, page.evaluate(TABLES))
            problems += leftover_problems(rel, page.evaluate(PROSE), page.evaluate(STREAMS))
            problems += layout_problems(rel, page.evaluate(LAYOUT), html_dir, "1280", texts)
        early = [u for u in loaded if urlsplit(u).path.endswith(".mp4")]
        problems += video_problems(page.evaluate(PLAY_VIDEOS), early)
        shot = SCREENSHOTS / (rel.removesuffix(".html").replace("/", "__") + ".png")
        page.screenshot(path=str(shot), full_page=True)
    except Exception as exc:  # a timeout or crash is a problem of this page, not a test error
        problems.append(f"could not check the page: {type(exc).__name__}: {exc}")
    finally:
        page.close()
    return problems, record


def check_layout(context, base: str, rel: str, view: str, html_dir: Path = HTML,
                 texts: list | None = None) -> list[str]:
    """Open one page at another screen (``context``'s viewport, named ``view``): its
    layout problems (:func:`layout_problems`); saves a screenshot."""
    page = context.new_page()
    page.route("**/*", lambda route: route.abort()
               if urlsplit(route.request.url).hostname not in (None, "127.0.0.1")
               else route.continue_())
    try:
        page.goto(f"{base}/{rel}", wait_until="load")
        page.evaluate(WAIT_FOR_MATHJAX)
        page.evaluate(BROKEN_IMAGES)  # every image loaded, so that it has its width
        problems = layout_problems(rel, page.evaluate(LAYOUT), html_dir, view, texts)
        shot = SCREENSHOTS / view / (rel.removesuffix(".html").replace("/", "__") + ".png")
        page.screenshot(path=str(shot), full_page=True)
    except Exception as exc:  # a timeout or crash is a problem of this page, not a test error
        problems = [f"could not check the page at {view} px: {type(exc).__name__}: {exc}"]
    finally:
        page.close()
    return problems


def weigh(html_dir: Path, base: str, rel: str, urls: list[str]) -> dict:
    """Bytes of what a page loaded: its HTML, its own resources, the shared theme."""
    own = shared = 0
    files = {local_file(html_dir, base, u) for u in urls} - {None}
    for path in files:
        size = path.stat().st_size
        if path.relative_to(html_dir).as_posix().startswith(SHARED):
            shared += size
        else:
            own += size
    return {"html": (html_dir / rel).stat().st_size, "own": own, "shared": shared,
            "requests": len(files)}


def weight_problems(record: dict) -> list[str]:
    """Weights over the page-weight limits (:data:`PAGE_HTML_MAX`, :data:`PAGE_OWN_MAX`)."""
    problems = []
    if record["html"] > PAGE_HTML_MAX:
        problems.append(f"page HTML is {record['html'] / 1e3:.0f} kB, over "
                        f"{PAGE_HTML_MAX / 1e3:.0f} kB (split the page or move outputs to files)")
    if record["own"] > PAGE_OWN_MAX:
        problems.append(f"the page loads {record['own'] / 1e6:.2f} MB of its own, over "
                        f"{PAGE_OWN_MAX / 1e6:.1f} MB (smaller figures, fewer or lighter "
                        "images)")
    return problems


def weight_table(records: list[dict], site: dict | None = None) -> str:
    """The page weights and load times as a markdown table (and the site's total)."""
    lines = [f"Page weights of {HTML} (1 kB = 1000 bytes). own: what the page loads "
             f"outside the shared theme ({', '.join(SHARED)}); first visit: with the "
             f"theme, and its time at {SLOW_LINK / 1e6:g} Mbit/s; load: the load event on "
             "127.0.0.1; ready: until MathJax has typeset the page.", "",
             "| page | HTML (kB) | own (MB) | first visit (MB) | at "
             f"{SLOW_LINK / 1e6:g} Mbit/s (s) | requests | load (ms) | ready (ms) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in records:
        if "html" not in r:
            continue
        first = r["own"] + r["shared"]
        lines.append(f"| {r['page']} | {r['html'] / 1e3:.0f} | {r['own'] / 1e6:.2f} | "
                     f"{first / 1e6:.2f} | {8 * first / SLOW_LINK:.1f} | {r['requests']} | "
                     f"{r.get('load_ms') or 0:.0f} | {r.get('ready_ms') or 0:.0f} |")
    if site:
        parts = ", ".join(f"{k} {v / 1e6:.1f} MB" for k, v in site["parts"].items())
        lines += ["", f"Whole site: {site['total'] / 1e6:.1f} MB ({parts})."]
    return "\n".join(lines) + "\n"


def site_weight(html_dir: Path) -> dict:
    """Total bytes of the built site and of its largest top-level folders."""
    parts: dict = {}
    total = 0
    for path in html_dir.rglob("*"):
        if path.is_file():
            size = path.stat().st_size
            total += size
            top = path.relative_to(html_dir).parts[0]
            top = top if (html_dir / top).is_dir() else "pages"
            parts[top] = parts.get(top, 0) + size
    parts = dict(sorted(parts.items(), key=lambda kv: -kv[1])[:6])
    return {"total": total, "parts": parts}


def test_every_page_renders_offline(html_dir, server):
    """Every page renders its math and images, without errors or non-local requests."""
    from playwright.sync_api import sync_playwright

    pages = html_pages(html_dir)
    assert "index.html" in pages, f"no index.html in {html_dir}"
    others = [view for view in VIEWPORTS if view != "1280"]
    for folder in [SCREENSHOTS] + [SCREENSHOTS / view for view in others]:
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.glob("*.png"):
            old.unlink()
    failures, records, texts = [], [], []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_executable(), headless=True,
                                     args=CHROMIUM_FLAGS)
        try:
            context = browser.new_context(viewport=VIEWPORTS["1280"], service_workers="block")
            context.set_default_timeout(60_000)
            checked = []
            for rel in pages:
                redirect = redirect_target(html_dir, rel)
                if redirect and not (html_dir / rel).parent.joinpath(redirect).exists():
                    failures.append(f"{rel}: redirects to missing page {redirect}")
                    continue
                problems, record = check_page(context, server, rel, redirect, html_dir, texts)
                failures += [f"{rel}: {problem}" for problem in problems]
                records.append(record)
                if not redirect:
                    checked.append(rel)
            context.close()
            for view in others:
                context = browser.new_context(viewport=VIEWPORTS[view], service_workers="block")
                context.set_default_timeout(60_000)
                for rel in checked:
                    failures += [f"{rel}: {problem}"
                                 for problem in check_layout(context, server, rel, view,
                                                             html_dir, texts)]
                context.close()
        finally:
            browser.close()
    if texts:
        px, rel, fig, view = min(texts)
        print(f"smallest figure text on screen: {px:.1f} px ({rel}, {fig}, at {view} px); "
              f"{len(texts)} figure views measured")
    table = weight_table(records, site_weight(html_dir))
    WEIGHTS.parent.mkdir(parents=True, exist_ok=True)
    WEIGHTS.write_text(table)
    print(f"checked {len(pages)} page(s); screenshots in {SCREENSHOTS}\n\n{table}")
    print(f"(table written to {WEIGHTS})")
    assert not failures, (f"{len(failures)} problem(s) in the built book ({html_dir}):\n"
                          + "\n".join(failures))


def test_site_weight(html_dir):
    """The whole built site, recordings included, stays under SITE_MAX."""
    site = site_weight(html_dir)
    parts = ", ".join(f"{k} {v / 1e6:.1f} MB" for k, v in site["parts"].items())
    print(f"site {site['total'] / 1e6:.1f} MB: {parts}")
    assert site["total"] < SITE_MAX, (
        f"the built site weighs {site['total'] / 1e6:.1f} MB, over {SITE_MAX / 1e6:.0f} MB "
        f"({parts})")


CHAPTER_LIST = """
() => {
  // the links of the primary sidebar to the chapters, and whether a reader sees them
  const links = Array.from(document.querySelectorAll(
      '#pst-primary-sidebar-modal a.reference, #pst-primary-sidebar a.reference'))
    .filter(a => /^(\\.\\/)?\\d\\d_[^/]*\\.html/.test(a.getAttribute('href') || ''));
  const seen = links.filter(a => {
    const b = a.getBoundingClientRect();
    return a.checkVisibility({checkOpacity: true, checkVisibilityCSS: true}) && b.width > 0
      && b.right > 0 && b.left < innerWidth && b.bottom > 0 && b.top < innerHeight;
  });
  return {links: links.length, seen: seen.length};
}
"""

PAGE_TOC = """
() => {
  const links = Array.from(document.querySelectorAll(
      '#pst-secondary-sidebar-modal a.nav-link, #pst-secondary-sidebar a.nav-link'));
  return links.filter(a => {
    const b = a.getBoundingClientRect();
    return a.checkVisibility({checkOpacity: true, checkVisibilityCSS: true}) && b.width > 0
      && b.right > 0 && b.left < innerWidth;
  }).length;
}
"""


def _visible_toggle(page, kind: str):
    toggles = page.locator(f".{kind}-toggle")
    shown = [toggles.nth(i) for i in range(toggles.count()) if toggles.nth(i).is_visible()]
    assert shown, f"no visible .{kind}-toggle on the page"
    return shown[0]


def test_sidebar_toggles_reach_the_chapter_list(html_dir, server):
    """At 768 px the sidebar toggle opens the chapter list (and the secondary toggle the
    page's contents); at 1280 px it collapses the sidebar and opens it again."""
    from playwright.sync_api import sync_playwright

    chapters = [rel for rel in html_pages(html_dir) if CHAPTER.match(rel)]
    chapter, others = chapters[0], len(chapters) - 1  # the page's own link is "#"
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_executable(), headless=True,
                                     args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page(viewport=VIEWPORTS["768"])
            errors = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(f"{server}/{chapter}", wait_until="load")
            before = page.evaluate(CHAPTER_LIST)
            assert before["links"] >= others and before["seen"] == 0, before
            _visible_toggle(page, "primary").click()
            page.wait_for_timeout(600)  # the dialog's transition
            after = page.evaluate(CHAPTER_LIST)
            assert after["seen"] >= others, (
                f"at 768 px the sidebar toggle does not show the chapter list: {after}")
            page.keyboard.press("Escape")
            page.wait_for_timeout(600)
            assert page.evaluate(CHAPTER_LIST)["seen"] == 0, "Escape does not close the list"
            assert page.evaluate(PAGE_TOC) == 0
            _visible_toggle(page, "secondary").click()
            page.wait_for_timeout(600)
            assert page.evaluate(PAGE_TOC) > 0, (
                "at 768 px the secondary toggle does not show the page's contents")
            page.close()

            page = browser.new_page(viewport=VIEWPORTS["1280"])
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(f"{server}/{chapter}", wait_until="load")
            assert page.evaluate(CHAPTER_LIST)["seen"] >= others
            toggle = _visible_toggle(page, "primary")
            toggle.click()
            page.wait_for_timeout(800)
            assert page.evaluate(CHAPTER_LIST)["seen"] == 0, (
                "at 1280 px the sidebar toggle does not collapse the sidebar")
            toggle.click()
            page.wait_for_timeout(800)
            assert page.evaluate(CHAPTER_LIST)["seen"] >= others, (
                "at 1280 px a second click does not bring the sidebar back")
            page.close()
            assert not errors, errors
        finally:
            browser.close()


SNIPPETS = """
async () => {
  const start = Date.now();
  const status = () => (document.querySelector('#search-results .search-summary, '
                                               + '#search-results p') || {}).textContent || '';
  while (!/finished|did not match/i.test(status()) && Date.now() - start < 30000)
    await new Promise(r => setTimeout(r, 100));
  const items = () => Array.from(document.querySelectorAll('#search-results li'));
  // each summary is fetched on its own: wait until every result without a description
  // has its snippet (or 15 s)
  while (Date.now() - start < 45000 &&
         items().some(li => !li.querySelector('span') && !li.querySelector('p.context')))
    await new Promise(r => setTimeout(r, 100));
  return {status: status(), results: items().length,
          snippets: Array.from(document.querySelectorAll('#search-results p.context'))
                         .map(p => p.textContent)};
}
"""


def test_search_snippets_show_no_tex(html_dir, server):
    """The search results' snippets (Sphinx builds them from each page's text, where math
    is still TeX) show math as plain text: no ``\\(u_1 = 1\\)``, but ``u₁ = 1``."""
    from playwright.sync_api import sync_playwright

    failures, converted = [], 0
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_executable(), headless=True,
                                     args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page(viewport=VIEWPORTS["1280"])
            for query in SEARCH_QUERIES:
                page.goto(f"{server}/search.html?q={query}", wait_until="load")
                found = page.evaluate(SNIPPETS)
                if not found["snippets"]:
                    failures.append(f"query {query!r}: no snippets ({found['status']!r})")
                for text in found["snippets"]:
                    if (m := TEX_LEFT.search(text)):
                        failures.append(f"query {query!r}: raw TeX in a snippet: "
                                        f"{text[max(0, m.start() - 40):m.end() + 40]!r}")
                    converted += bool(re.search(r"[α-ωΑ-Ω₀-₉⁰-⁹]", text))
        finally:
            browser.close()
    assert not failures, "\n".join(failures)
    assert converted, "no snippet shows any math at all: the test's queries miss it"
