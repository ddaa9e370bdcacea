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
  ``currentTime`` does not advance after ``play()``.

:func:`test_site_weight` fails when the whole built site reaches :data:`SITE_MAX`.
Both tests record what they measured: each page's weight and load times go to a table,
printed and written to ``build/page_weights.md`` (:func:`weight_table`).

A full-page screenshot of each page goes to ``build/screenshots/``. The nox session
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
BASE64_IMAGE = re.compile(r"data:image/(png|jpeg|gif);base64,")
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
               html_dir: Path = HTML) -> tuple[list[str], dict]:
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
        early = [u for u in loaded if urlsplit(u).path.endswith(".mp4")]
        problems += video_problems(page.evaluate(PLAY_VIDEOS), early)
        shot = SCREENSHOTS / (rel.removesuffix(".html").replace("/", "__") + ".png")
        page.screenshot(path=str(shot), full_page=True)
    except Exception as exc:  # a timeout or crash is a problem of this page, not a test error
        problems.append(f"could not check the page: {type(exc).__name__}: {exc}")
    finally:
        page.close()
    return problems, record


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
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    for old in SCREENSHOTS.glob("*.png"):
        old.unlink()
    failures, records = [], []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_executable(), headless=True,
                                     args=CHROMIUM_FLAGS)
        try:
            context = browser.new_context(viewport={"width": 1280, "height": 900},
                                          service_workers="block")
            context.set_default_timeout(60_000)
            for rel in pages:
                redirect = redirect_target(html_dir, rel)
                if redirect and not (html_dir / rel).parent.joinpath(redirect).exists():
                    failures.append(f"{rel}: redirects to missing page {redirect}")
                    continue
                problems, record = check_page(context, server, rel, redirect, html_dir)
                failures += [f"{rel}: {problem}" for problem in problems]
                records.append(record)
            context.close()
        finally:
            browser.close()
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
