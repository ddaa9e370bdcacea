"""nox sessions of geogait, its one task runner; start them with ``python3 dev.py`` (dev.py).

dev.py puts the shared venv first on ``PATH``, so every session runs the venv's tools
(``venv_backend="none"``); arguments after ``--`` go to the session's pytest.

* ``lint``       ruff check
* ``tests``      unit tests and doctests (``pytest -m "not slow" -n 2``)
* ``notebooks``  every chapter notebook through papermill in smoke mode into build/smoke/,
                 then the checks of their numbers (tests/test_notebooks.py)
* ``book``       executes the stale notebooks (:func:`copy_book`, :func:`execute`), builds
                 the book strictly from the cache, prints where index.html is; ``-- smoke``:
                 the same book from smoke runs in build/smoke/book/ (for the machinery)
* ``browser``    every page of the book in headless Chromium (tests/test_book_browser.py);
                 ``-- smoke`` checks the smoke book
* ``checks``     all of them, in that order, stopping at the first failure, on this checkout
* ``ci``         ``checks`` on a fresh clone of HEAD in an empty temporary folder (dev.py test)
* ``mutation``   (not part of ``ci``) mutation testing of the pure modules with mutmut
                 ([tool.mutmut] in pyproject.toml) at ``nice -n 19``: ``python3 dev.py nox
                 -- -s mutation -- [MODULE ...] [--sample N] [--seed S] [--jobs J]``
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import random
import shutil
import subprocess
import sys
from pathlib import Path

import nox

TOOLS = Path(__file__).resolve().parent / "tools"
sys.path.insert(0, str(TOOLS))
import layout  # noqa: E402

nox.options.default_venv_backend = "none"
nox.options.sessions = ["lint", "tests"]
nox.options.stop_on_first_error = True
# the notebooks' kernels inherit this: fixed str hashes, no Jupyter path warning, inline plots
os.environ.update(PYTHONHASHSEED="0", JUPYTER_PLATFORM_DIRS="1")
os.environ.pop("MPLBACKEND", None)


@nox.session
def lint(session: nox.Session) -> None:
    """ruff check (config in pyproject.toml)."""
    session.run("python", "-m", "ruff", "check", "geogait", "tests", "tools", "benchmarks",
                "noxfile.py", "dev.py")


@nox.session
def tests(session: nox.Session) -> None:
    """Unit tests and doctests, without the slow tests."""
    session.run("python", "-m", "pytest", "-m", "not slow", "-n", "2", *session.posargs)


@nox.session
def notebooks(session: nox.Session) -> None:
    """Every chapter notebook through papermill (smoke mode), then its numbers' checks.

    ``GEOGAIT_REQUIRE_NOTEBOOKS=1``: a notebook test that cannot run fails, never skips.
    """
    session.run("python", "-m", "pytest", "-m", "slow", "tests/test_notebooks.py",
                *session.posargs, env={"GEOGAIT_REQUIRE_NOTEBOOKS": "1"})


def inputs_sha256() -> str:
    """sha256 of every file of geogait/ and data/, which the notebooks' results depend on."""
    files = sorted(p for folder in ("geogait", "data") for p in (layout.ROOT / folder).rglob("*")
                   if p.is_file() and "__pycache__" not in p.parts and p.name[0] != ".")
    digest = hashlib.sha256()
    for path in files:
        digest.update(f"{path.relative_to(layout.ROOT)}\0".encode() + path.read_bytes())
    return digest.hexdigest()


def copy_book(session: nox.Session, smoke: bool = False) -> list[Path]:
    """Copy book/ to build/book/ (``smoke``: build/smoke/book/), each notebook with papermill's
    parameters cell; return the copies whose outputs jupyter-cache does not hold.

    The injected cell (hidden) carries :func:`inputs_sha256` in its metadata, and
    jupyter-cache keys a notebook on its code cells and their metadata: a notebook is stale
    when its code, the library or the data change, or its numbers JSON is missing. A stale
    notebook loses its old figures and numbers here.
    """
    import nbformat
    from jupyter_cache import get_cache
    from papermill.iorw import load_notebook_node
    from papermill.parameterize import parameterize_notebook

    logging.getLogger("papermill").setLevel(logging.ERROR)  # "Black is not installed"
    book_build, out = book_paths(smoke)
    shutil.copytree(layout.BOOK, book_build, dirs_exist_ok=True,
                    ignore=shutil.ignore_patterns("_build", ".*", "*.ipynb"))
    cache, digest, stale = get_cache(cache_dir(book_build)), inputs_sha256(), []
    for source in layout.chapter_notebooks():
        nb = parameterize_notebook(load_notebook_node(str(source)),
                                   {"smoke": smoke, "out_dir": str(out)})
        injected = next(c for c in nb.cells if "injected-parameters" in c.metadata.tags)
        injected.metadata.tags.append("remove-cell")
        injected.metadata["geogait_inputs_sha256"] = digest
        nbformat.write(nb, book_build / source.name)
        numbers = out / "numbers" / f"{source.stem}.json"
        try:
            record = cache.match_cache_notebook(nb)
        except KeyError:
            record = None
        if record and numbers.exists():
            continue
        if record:
            cache.remove_cache(record.pk)
        session.log(f"{source.stem} will be executed")
        for old in [numbers, *out.glob(f"figures/{source.name[:3]}*"),
                    *out.glob(f"animations/{source.name[:3]}*")]:
            old.unlink(missing_ok=True)
        stale.append(book_build / source.name)
    return stale


def book_paths(smoke: bool = False) -> tuple[Path, Path]:
    """Where the book is built and where its notebooks write: (build/book, build), or
    (build/smoke/book, build/smoke) for the smoke book."""
    if smoke:
        return layout.SMOKE_BOOK_BUILD, layout.SMOKE
    return layout.BOOK_BUILD, layout.BUILD


def cache_dir(book_build: Path) -> Path:
    """jupyter-cache's folder of the book built in ``book_build``."""
    return book_build / "_build" / ".jupyter_cache"


def execute(session: nox.Session, copies: list[Path]) -> None:
    """Run ``copies`` with jupyter-cache's parallel executor (a notebook per core) and
    cache their outputs, which jupyter-book then renders."""
    from jupyter_cache import get_cache
    from jupyter_cache.executors import load_executor

    logging.getLogger("traitlets").setLevel(logging.WARNING)  # kernel start-up chatter
    logging.getLogger("jcache").setLevel(logging.INFO)  # a line per notebook
    cache = get_cache(cache_dir(copies[0].parent))
    uris = [cache.add_nb_to_project(str(copy)).uri for copy in copies]
    run = load_executor("temp-parallel", cache, logging.getLogger("jcache")).run_and_cache(
        filter_uris=uris, timeout=1800)
    for record in sorted(cache.list_cache_records(), key=lambda r: r.created):
        if record.uri in run.succeeded:
            session.log(f"{Path(record.uri).stem}: {record.data['execution_seconds']:.1f} s")
    if run.excepted or run.errored:
        failed = ", ".join(Path(uri).stem for uri in run.excepted + run.errored)
        session.error(f"notebook(s) {failed} failed; the traceback is above")


@nox.session
def book(session: nox.Session) -> None:
    """Strict jupyter-book build (``-W -n --keep-going``) of build/book/; prints index.html.

    ``nox -s book -- smoke`` builds the smoke book in build/smoke/book/ instead.
    """
    smoke = "smoke" in session.posargs
    stale = copy_book(session, smoke)
    if stale:
        execute(session, stale)
    book_build = book_paths(smoke)[0]
    pythonpath = os.pathsep.join([str(TOOLS), os.environ.get("PYTHONPATH", "")])  # extension
    session.run("jupyter-book", "build", str(book_build), "-W", "-n", "--keep-going",
                "--all", env={"PYTHONPATH": pythonpath})
    session.log(f"book ready: {book_build / '_build' / 'html' / 'index.html'}")


@nox.session(requires=["book"])
def browser(session: nox.Session) -> None:
    """Headless-Chromium check of every page of the book (``-- smoke``: of the smoke book)."""
    env = {}
    if "smoke" in session.posargs:
        env["GEOGAIT_BOOK_HTML"] = str(book_paths(True)[0] / "_build" / "html")
    session.run("python", "-m", "pytest", "-m", "slow", "tests/test_book_browser.py",
                *[a for a in session.posargs if a != "smoke"], env=env)


@nox.session(requires=["lint", "tests", "notebooks", "book", "browser"])
def checks(session: nox.Session) -> None:
    """Every check, on this checkout as it is; nox runs the required sessions in order."""


@nox.session
def ci(session: nox.Session) -> None:
    """:func:`checks` on a fresh clone of HEAD in an empty temporary folder (``dev.py test``).

    A user's clone has nothing beside it, so CI must not either: a file the book or the
    tests read from outside the repository, or one that is not committed, fails here.
    Uncommitted changes are not tested (a line says so). The clone is removed after a
    green run and kept, with its path printed, after a red one.
    """
    import tempfile

    git = ["git", "-C", str(layout.ROOT)]
    head = subprocess.run(git + ["rev-parse", "HEAD"], capture_output=True, text=True,
                          check=True).stdout.strip()
    dirty = subprocess.run(git + ["status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True, check=True).stdout.splitlines()
    if dirty:
        session.warn(f"{len(dirty)} uncommitted change(s) are not tested: ci tests HEAD "
                     f"{head[:12]}, as CI would; commit them first")
    folder = Path(tempfile.mkdtemp(prefix="geogait-ci-"))
    clone = folder / "geogait"
    session.log(f"fresh clone of HEAD {head[:12]} into {clone} (nothing beside it)")
    subprocess.run(["git", "clone", "--quiet", "--no-checkout", str(layout.ROOT), str(clone)],
                   check=True)
    subprocess.run(["git", "-C", str(clone), "checkout", "--quiet", "--detach", head],
                   check=True)
    try:
        session.run(sys.executable, str(clone / "dev.py"), "nox", "--", "-s", "checks",
                    external=True, env={"PYTHONPATH": ""})
    except BaseException:
        session.log(f"the failed run's clone is kept for a look: {clone}")
        raise
    shutil.rmtree(folder, ignore_errors=True)


#: mutmut exit codes counted as killed: a failing test (1, 3) or a timeout (24, 36, 152, 255, -24)
MUTANT_KILLED = {1, 3, 24, 36, 152, 255, -24}


@nox.session
def mutation(session: nox.Session) -> None:
    """Mutation testing with mutmut at nice 19, configured by [tool.mutmut] in pyproject.toml.

    Arguments after ``--``: dotted module names under geogait/ (default: every file of
    ``only_mutate``, such as ``mechanics.se2``), ``--sample N`` to test a seeded random
    sample of N of each module's mutants (``--seed S``, default 11), ``--jobs J`` parallel
    mutants (default 2). PYTHONPATH is unset, so that the mutated copy is imported. Kill rate
    and survivors' diffs go to build/mutation/<module>.md, a summary to summary.json there.
    """
    import tomllib

    args, opts = list(session.posargs), {"--sample": None, "--seed": "11", "--jobs": "2"}
    for key in [k for k in opts if k in args]:
        opts[key] = args.pop(args.index(key) + 1)
        args.remove(key)
    config = tomllib.loads((layout.ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]
    paths = {p.removeprefix("geogait/").removesuffix(".py").replace("/", "."): p
             for p in config["only_mutate"]}
    unknown = [m for m in args if m not in paths]
    if unknown:
        session.error(f"unknown module {unknown[0]!r}; choose among {', '.join(paths)}")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["GEOGAIT_HYPOTHESIS_EXAMPLES"] = "10"  # examples per property test (50 in the suite)
    mutants = layout.ROOT / config["mutants_dir"]
    summary_path = mutants.parent / "summary.json"
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    mutmut = ["nice", "-n", "19", sys.executable, "-m", "mutmut", "run", "--max-children",
              opts["--jobs"]]
    for module in args or list(paths):
        meta, names = mutants / f"{paths[module]}.meta", []
        if opts["--sample"] is not None:  # make the mutants and the test map first
            subprocess.run(mutmut + [f"geogait.{module}.*__mutmut_1"], cwd=layout.ROOT,
                           env=env, check=True)
            every = sorted(json.loads(meta.read_text())["exit_code_by_key"])
            names = sorted(random.Random(int(opts["--seed"])).sample(
                every, min(int(opts["--sample"]), len(every))))
        subprocess.run(mutmut + (names or [f"geogait.{module}.*"]), cwd=layout.ROOT, env=env,
                       check=True)
        results = json.loads(meta.read_text())["exit_code_by_key"]
        tested = {n: results[n] for n in (names or results)}
        killed = sorted(n for n, c in tested.items() if c in MUTANT_KILLED)
        survived = sorted(n for n, c in tested.items() if c == 0)
        other = sorted(set(tested) - set(killed) - set(survived))
        rate = len(killed) / max(1, len(killed) + len(survived))
        show = "import sys\nfrom mutmut.__main__ import show\nfor n in sys.argv[1:]: show.callback(n)"
        diffs = subprocess.run([sys.executable, "-c", show, *survived], cwd=layout.ROOT, env=env,
                               capture_output=True, text=True).stdout
        summary[module] = {"mutants": len(results), "tested": len(tested),
                           "sample_seed": int(opts["--seed"]) if names else None,
                           "killed": len(killed), "survived": len(survived),
                           "other": len(other), "kill_rate": round(rate, 4), "survivors": survived}
        summary_path.write_text(json.dumps(summary, indent=1) + "\n")
        report = mutants.parent / f"{module}.md"
        report.write_text(f"# mutmut on {paths[module]}\n\n```json\n"
                          f"{json.dumps(summary[module] | {'other': other}, indent=1)}\n```\n\n"
                          f"## survivors\n\n```diff\n{diffs}```\n")
        session.log(f"{module}: {len(killed)} of {len(killed) + len(survived)} killed "
                    f"({100 * rate:.1f} %); report: {report}")
