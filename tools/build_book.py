#!/usr/bin/env python3
"""Build the geogait Jupyter Book strictly (zero warnings) from the executed notebooks.

Usage (normally through ``python3 dev.py book`` / nox, which provide the venv)::

    python tools/build_book.py            # run stale notebooks (full mode), then build
    python tools/build_book.py --smoke    # smoke-mode executed copies are good enough
    python tools/build_book.py --no-run   # build from whatever executed copies exist
    python tools/build_book.py --book-dir /tmp/mybook --build-dir /tmp/b

Steps:

1. Copy the book sources (``book/`` without notebooks) to ``<build>/book/`` and execute
   every chapter notebook whose executed copy is missing or stale (see
   ``tools/run_notebooks.py`` for the contract and the staleness rules).
2. ``jupyter-book build <build>/book -W -n --keep-going --all``: nitpicky, every warning
   is an error, all pages rebuilt so that no warning hides in an unchanged page. The
   notebooks are not executed again (``execute_notebooks: "off"`` in ``_config.yml``).
3. Check that no HTML page loads a script, stylesheet, image or frame from another host
   and that no CSS file imports one (the book must work offline).
4. Print the absolute path of ``<build>/book/_build/html/index.html``.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlsplit

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_notebooks  # noqa: E402  (sibling script)

LOCAL_HOSTS = {"127.0.0.1", "localhost"}
#: (tag, attribute) pairs that make the browser fetch something
_LOADING_ATTRS = {
    ("script", "src"), ("img", "src"), ("img", "srcset"), ("iframe", "src"),
    ("source", "src"), ("source", "srcset"), ("video", "src"), ("video", "poster"),
    ("audio", "src"), ("embed", "src"), ("object", "data"), ("input", "src"),
}
_LOADING_RELS = {"stylesheet", "preload", "modulepreload", "prefetch", "icon",
                 "shortcut", "apple-touch-icon", "manifest", "preconnect", "dns-prefetch"}
_CSS_URL = re.compile(r"""(?:url\(\s*['"]?|@import\s+['"])((?:https?:)?//[^'")\s]+)""")


def is_remote(url: str) -> bool:
    """True if ``url`` points to a host other than 127.0.0.1/localhost."""
    url = url.strip()
    if not (url.startswith("//") or re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*://", url)):
        return False  # relative, data:, blob:, javascript:, mailto: ...
    parts = urlsplit(url)
    return parts.scheme not in ("file",) and (parts.hostname or "") not in LOCAL_HOSTS


class _LoadCollector(HTMLParser):
    """Collects the URLs an HTML page makes the browser load."""

    def __init__(self) -> None:
        super().__init__()
        self.urls: list[str] = []

    def handle_starttag(self, tag, attrs):
        attrs = {k: (v or "") for k, v in attrs}
        for (t, a) in _LOADING_ATTRS:
            if t == tag and attrs.get(a):
                value = attrs[a]
                if a == "srcset":
                    self.urls += [part.split()[0] for part in value.split(",") if part.strip()]
                else:
                    self.urls.append(value)
        if tag == "link" and attrs.get("href"):
            rels = set(attrs.get("rel", "").lower().split())
            if rels & _LOADING_RELS:
                self.urls.append(attrs["href"])
        for url in _CSS_URL.findall(attrs.get("style", "")):
            self.urls.append(url)

    def handle_data(self, data):
        if self.lasttag == "style":
            self.urls += _CSS_URL.findall(data)


def remote_resources(html_dir: Path) -> list[str]:
    """List ``page: url`` for every remote resource referenced by the built HTML/CSS."""
    problems = []
    for page in sorted(html_dir.rglob("*.html")):
        collector = _LoadCollector()
        collector.feed(page.read_text(encoding="utf-8", errors="replace"))
        for url in collector.urls:
            if is_remote(url):
                problems.append(f"{page.relative_to(html_dir)}: loads {url}")
    for css in sorted(html_dir.rglob("*.css")):
        for url in _CSS_URL.findall(css.read_text(encoding="utf-8", errors="replace")):
            if is_remote(url):
                problems.append(f"{css.relative_to(html_dir)}: imports {url}")
    return problems


def build(book_build: Path) -> int:
    """Run the strict jupyter-book build of ``book_build``; return its exit status."""
    cmd = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main; "
           "sys.argv[0] = 'jupyter-book'; sys.exit(main())",
           "build", str(book_build), "-W", "-n", "--keep-going", "--all"]
    print(f"$ jupyter-book build {book_build} -W -n --keep-going --all", flush=True)
    env = dict(os.environ)
    tools = str(Path(__file__).resolve().parent)  # for the geogait_sphinx extension
    env["PYTHONPATH"] = os.pathsep.join(p for p in [tools, env.get("PYTHONPATH", "")] if p)
    return subprocess.call(cmd, env=env, stdin=subprocess.DEVNULL)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--smoke", action="store_true",
                        help="run stale notebooks in smoke mode; smoke copies count as fresh")
    parser.add_argument("--no-run", action="store_true",
                        help="do not execute notebooks, build from the existing executed copies")
    parser.add_argument("--book-dir", type=Path, default=run_notebooks.default_book_dir(),
                        help="book source folder (default: $GEOGAIT_BOOK_DIR or book/)")
    parser.add_argument("--build-dir", type=Path, default=run_notebooks.default_build_dir(),
                        help="build folder (default: $GEOGAIT_BUILD_DIR or build/)")
    parser.add_argument("--jobs", type=int, default=2, help="notebooks at a time (default 2)")
    args = parser.parse_args(argv)
    book_dir, build_dir = args.book_dir.resolve(), args.build_dir.resolve()
    book_build = build_dir / "book"

    if args.no_run:
        run_notebooks.sync_sources(book_dir, book_build)
    else:
        results = run_notebooks.run_notebooks(book_dir, build_dir, smoke=args.smoke,
                                              if_stale=True, jobs=args.jobs)
        if run_notebooks.report(results):
            print("build_book: not building the book because notebooks failed", flush=True)
            return 1
    missing = [nb.name for nb in run_notebooks.chapter_notebooks(book_dir)
               if not (book_build / nb.name).exists()]
    if missing:
        print(f"build_book: no executed copy of {', '.join(missing)}; run without --no-run",
              flush=True)
        return 1

    start = time.monotonic()
    status = build(book_build)
    print(f"build_book: jupyter-book build took {time.monotonic() - start:.1f} s", flush=True)
    if status:
        print("build_book: the strict book build failed (warnings above are errors)",
              flush=True)
        return status
    html_dir = book_build / "_build" / "html"
    remote = remote_resources(html_dir)
    if remote:
        print("build_book: the book loads resources from other hosts (must work offline):")
        for line in remote:
            print("  " + line)
        return 1
    index = html_dir / "index.html"
    if not index.exists():
        print(f"build_book: {index} was not written", flush=True)
        return 1
    print(f"build_book: book ready: {index}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
