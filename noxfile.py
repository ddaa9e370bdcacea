"""nox sessions of geogait; run them through ``python3 dev.py`` (see dev.py).

Every session reuses the ONE shared venv that dev.py creates (``venv_backend="none"``: no
per-session virtualenvs or installs). Run directly with some other ``nox``, this file
still creates/finds that venv through :func:`dev.ensure_venv` and runs everything with
the venv's python. The heavy lifting is in ``tools/run_notebooks.py`` and
``tools/build_book.py``; arguments after ``--`` are passed to the tool of the session.

Sessions:

* ``lint``      ruff check of geogait, tests, tools, noxfile.py, dev.py
* ``tests``     unit tests and doctests (``pytest -m "not slow" -n 2``)
* ``notebooks`` execute every ``book/NN_*.ipynb`` with papermill into ``build/book/``
                (``-- --smoke`` for the quick mode, ``-- 03_panels`` for one notebook)
* ``figures``   run stale notebooks, then print ``build/figures/`` and its files
* ``book``      run stale notebooks, strict jupyter-book build, print index.html
                (``-- --smoke`` accepts smoke-mode executed copies)
* ``browser``   open every page of the built book in headless Chromium (slow test)
* ``slow``      all slow tests (tests/test_notebooks.py, tests/test_book_browser.py)
* ``ci``        what ``.ci/run`` needs, in order: lint, tests, notebooks (smoke), book,
                browser, remaining slow tests
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import nox

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
import dev  # noqa: E402

nox.options.default_venv_backend = "none"
nox.options.sessions = ["lint", "tests"]

VENV = dev.ensure_venv(quiet=True)
os.environ.update(dev.venv_environ(VENV))
PY = str(VENV / "bin" / "python")
BUILD = Path(os.environ.get("GEOGAIT_BUILD_DIR") or ROOT / "build").resolve()
LINT_PATHS = ["geogait", "tests", "tools", "noxfile.py", "dev.py"]


def _existing(paths: list[str]) -> list[str]:
    return [p for p in paths if (ROOT / p).exists()]


def _lint(session: nox.Session) -> None:
    session.run(PY, "-m", "ruff", "check", *_existing(LINT_PATHS))


def _tests(session: nox.Session, args: list[str]) -> None:
    session.run(PY, "-m", "pytest", "-m", "not slow", "-n", "2", *args)


def _notebooks(session: nox.Session, args: list[str]) -> None:
    session.run(PY, "tools/run_notebooks.py", *args)


def _book(session: nox.Session, args: list[str]) -> None:
    session.run(PY, "tools/build_book.py", *args)


def _browser(session: nox.Session, args: list[str]) -> None:
    session.run(PY, "-m", "pytest", "-m", "slow", "tests/test_book_browser.py", *args)


@nox.session(venv_backend="none")
def lint(session: nox.Session) -> None:
    """ruff check (config in pyproject.toml)."""
    _lint(session)


@nox.session(venv_backend="none")
def tests(session: nox.Session) -> None:
    """Unit tests and doctests, without the slow tests; extra pytest args after ``--``."""
    _tests(session, session.posargs)


@nox.session(venv_backend="none")
def notebooks(session: nox.Session) -> None:
    """Execute the chapter notebooks into build/book/ (args go to tools/run_notebooks.py)."""
    _notebooks(session, session.posargs)


@nox.session(venv_backend="none")
def figures(session: nox.Session) -> None:
    """Run the stale notebooks, then list build/figures/ where every figure lands."""
    _notebooks(session, ["--if-stale", *session.posargs])
    folder = BUILD / "figures"
    files = sorted(p.name for p in folder.glob("*")) if folder.is_dir() else []
    session.log(f"{len(files)} figure file(s) in {folder}:")
    for name in files:
        print(f"  {name}")
    print(folder)


@nox.session(venv_backend="none")
def book(session: nox.Session) -> None:
    """Strict book build after running stale notebooks (args go to tools/build_book.py)."""
    _book(session, session.posargs)


@nox.session(venv_backend="none")
def browser(session: nox.Session) -> None:
    """Headless-Chromium check of every page of the built book."""
    _browser(session, session.posargs)


@nox.session(venv_backend="none")
def slow(session: nox.Session) -> None:
    """All slow tests (notebooks in smoke mode, browser); extra pytest args after ``--``."""
    session.run(PY, "-m", "pytest", "-m", "slow", *session.posargs)


@nox.session(venv_backend="none")
def ci(session: nox.Session) -> None:
    """Everything CI checks, in order; stops at the first failing step."""
    steps = [
        ("lint", lambda: _lint(session)),
        ("unit tests + doctests", lambda: _tests(session, [])),
        ("notebooks (smoke)", lambda: _notebooks(session, ["--smoke"])),
        ("strict book build", lambda: _book(session, ["--smoke"])),
        ("browser test", lambda: _browser(session, [])),
        # test_notebooks.py reuses the smoke run above when it is fresh (no second run)
        ("slow tests", lambda: session.run(
            PY, "-m", "pytest", "-m", "slow", "--ignore=tests/test_book_browser.py",
            env={"GEOGAIT_REUSE_NOTEBOOK_RUN": str(BUILD)})),
    ]
    timings = []
    try:
        for name, step in steps:
            session.log(f"ci step: {name}")
            start = time.monotonic()
            step()
            timings.append((name, time.monotonic() - start))
    finally:
        for name, seconds in timings:
            session.log(f"  {name:<24} {seconds:7.1f} s")
