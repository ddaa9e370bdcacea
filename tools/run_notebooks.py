#!/usr/bin/env python3
"""Execute the book's chapter notebooks with papermill into a build copy of the book.

Usage (normally through ``python3 dev.py`` / nox, which provide the venv)::

    python tools/run_notebooks.py                 # run every chapter notebook (full resolution)
    python tools/run_notebooks.py --smoke         # quick, coarse run (what the tests use)
    python tools/run_notebooks.py --if-stale      # run only missing or stale executed copies
    python tools/run_notebooks.py 03_panels       # run a subset (names, with or without .ipynb)
    python tools/run_notebooks.py --build-dir /tmp/b --book-dir /tmp/mybook

Notebook execution contract
---------------------------
Chapter notebooks are the files ``book/NN_name.ipynb`` (two digits, underscore, name).

* Each has exactly one code cell tagged ``parameters`` (papermill's convention) that
  defines at least::

      smoke = False          # True: coarse grids / few samples, must finish in well under a minute
      out_dir = "../build"   # where outputs go; relative to the notebook's own folder (book/)

  plus any chapter-specific resolution parameters (grid sizes, sample counts, ...),
  whose values may depend on ``smoke`` in a later cell. Opening ``book/NN_name.ipynb`` in
  Jupyter and running it as is therefore writes into ``<repo>/build``.
* This runner copies the book's other sources (md, bib, yml, images, ...) to
  ``<build>/book/``, then executes every notebook with the working directory
  ``<build>/book/`` and writes the executed copy to ``<build>/book/NN_name.ipynb``,
  passing ``-p out_dir <absolute path of <build>>`` and ``-p smoke True|False``.
  The book is built from ``<build>/book/`` (HTML in ``<build>/book/_build/html/``), so a
  notebook must not rely on its working directory for anything but relative image links
  in markdown cells; data files are found by the library itself (``data/`` at the repo root).
* Outputs of notebook ``NN_name`` (``out_dir`` below is the parameter, a ``pathlib.Path(out_dir)``):

  - figures:    ``<out_dir>/figures/NN_<anything>.png`` (at least one PNG; the prefix is the
    notebook's two digits plus ``_``; PDF/SVG copies are welcome),
  - numbers:    ``<out_dir>/numbers/NN_name.json``, one JSON object of the quantitative
    results that the tests (tests/test_notebooks.py) check,
  - recordings: ``<out_dir>/recordings/NN_<anything>.rrd`` (optional).

  Create the folders with ``mkdir(parents=True, exist_ok=True)``. Before running notebook
  ``NN_name`` the runner deletes its previous outputs (``figures/NN_*``,
  ``recordings/NN_*``, ``numbers/NN_name.json``) so nothing stale survives.
* Figures must also be displayed in the notebook (that is what the book shows), and the
  notebook must not print absolute paths of the machine into its outputs if avoidable.
* Limits: each cell has ``--cell-timeout`` seconds (papermill ``--execution-timeout``),
  each notebook ``--notebook-timeout`` seconds of wall time; at most ``--jobs`` (default 2)
  notebooks run at a time. A failure names the notebook, the failing cell (its position
  ``k/n`` in the source notebook, counted from 1 with markdown cells, its ``[In N]`` and its
  first line) and the exception; the full log is in
  ``<build>/logs/NN_name.log`` and the partially executed notebook stays in place.

Staleness (``--if-stale``, also used by tools/build_book.py)
-------------------------------------------------------------
An executed copy ``<build>/book/NN_name.ipynb`` is stale, and is re-run, when

* it is missing, or older than the source notebook ``book/NN_name.ipynb``,
* it is older than any file under ``geogait/`` or ``data/`` (``__pycache__``, ``*.pyc``
  and dot-files ignored),
* its papermill metadata records an exception or an unfinished run,
* it was executed with a different ``out_dir``, or in smoke mode while a full run is
  wanted (a full run also satisfies a smoke request),
* its numbers file ``<build>/numbers/NN_name.json`` is missing.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import fnmatch
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHAPTER_GLOB = "[0-9][0-9]_*.ipynb"
#: folders whose files the notebooks depend on (see "Staleness" above)
DEPENDENCY_DIRS = (ROOT / "geogait", ROOT / "data")
#: never copied from the book source folder into the build copy
_SKIP_NAMES = {"_build", "__pycache__", ".ipynb_checkpoints"}
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")

DEFAULT_TIMEOUTS = {  # (cell seconds, notebook seconds)
    False: (1800, 3600),
    True: (300, 900),
}

_print_lock = threading.Lock()


def say(*parts: object) -> None:
    """Print one line at once (notebooks run in threads) and flush it."""
    with _print_lock:
        print(*parts, flush=True)


def default_book_dir() -> Path:
    """Book source folder: ``$GEOGAIT_BOOK_DIR`` or ``<repo>/book``."""
    return Path(os.environ.get("GEOGAIT_BOOK_DIR") or ROOT / "book").resolve()


def default_build_dir() -> Path:
    """Build folder: ``$GEOGAIT_BUILD_DIR`` or ``<repo>/build``."""
    return Path(os.environ.get("GEOGAIT_BUILD_DIR") or ROOT / "build").resolve()


def chapter_notebooks(book_dir: Path) -> list[Path]:
    """The chapter notebooks ``NN_name.ipynb`` of ``book_dir``, sorted by name."""
    return sorted(p for p in book_dir.glob(CHAPTER_GLOB) if p.is_file())


def _skipped(path: Path) -> bool:
    return path.name in _SKIP_NAMES or path.name.startswith(".")


def sync_sources(book_dir: Path, book_build: Path) -> None:
    """Mirror the book's non-notebook sources into ``book_build``.

    Copies every file of ``book_dir`` except notebooks (``*.ipynb``), ``_build`` and
    dot-files, and deletes files of ``book_build`` that no longer exist in the source
    (again except notebooks and ``_build``), so the build copy never serves a stale page.
    """
    book_build.mkdir(parents=True, exist_ok=True)
    wanted: set[Path] = set()
    for src in book_dir.rglob("*"):
        rel = src.relative_to(book_dir)
        if any(_skipped(Path(part)) for part in rel.parts) or src.suffix == ".ipynb":
            continue
        dst = book_build / rel
        if src.is_dir():
            dst.mkdir(parents=True, exist_ok=True)
            continue
        wanted.add(rel)
        st = src.stat()
        if dst.exists() and dst.stat().st_size == st.st_size and dst.stat().st_mtime == st.st_mtime:
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)
    for dst in sorted(book_build.rglob("*"), reverse=True):
        rel = dst.relative_to(book_build)
        if any(_skipped(Path(part)) for part in rel.parts) or dst.suffix == ".ipynb":
            continue
        if dst.is_file() and rel not in wanted:
            dst.unlink()
        elif dst.is_dir() and not any(dst.iterdir()):
            dst.rmdir()


def newest_dependency() -> tuple[float, Path | None]:
    """Modification time and path of the newest file under ``geogait/`` and ``data/``."""
    newest: tuple[float, Path | None] = (0.0, None)
    for folder in DEPENDENCY_DIRS:
        if not folder.is_dir():
            continue
        for dirpath, dirnames, filenames in os.walk(folder):
            dirnames[:] = [d for d in dirnames if not _skipped(Path(d))]
            for name in filenames:
                if name.startswith(".") or name.endswith((".pyc", ".pyo")):
                    continue
                path = Path(dirpath, name)
                mtime = path.stat().st_mtime
                if mtime > newest[0]:
                    newest = (mtime, path)
    return newest


def _load(path: Path) -> dict:
    with path.open(encoding="utf-8") as fh:
        return json.load(fh)


def staleness(source: Path, build_dir: Path, smoke: bool, dependency=None) -> str | None:
    """Why the executed copy of ``source`` must be re-run, or ``None`` if it is fresh.

    See the module docstring ("Staleness") for the rules. ``dependency`` is the result of
    :func:`newest_dependency` (computed once by callers that check many notebooks).
    """
    executed = build_dir / "book" / source.name
    if not executed.exists():
        return "no executed copy"
    mtime = executed.stat().st_mtime
    if mtime < source.stat().st_mtime:
        return "source notebook changed"
    dep_mtime, dep_path = dependency or newest_dependency()
    if mtime < dep_mtime:
        return f"{dep_path.relative_to(ROOT)} changed"
    try:
        meta = _load(executed).get("metadata", {}).get("papermill", {})
    except (OSError, ValueError):
        return "executed copy unreadable"
    if meta.get("exception"):
        return "last run failed"
    if not meta.get("end_time"):
        return "last run did not finish"
    params = meta.get("parameters", {})
    if str(params.get("out_dir")) != str(build_dir):
        return "executed for another out_dir"
    if params.get("smoke") and not smoke:
        return "executed copy is a smoke run"
    if not (build_dir / "numbers" / f"{source.stem}.json").exists():
        return f"numbers/{source.stem}.json missing"
    return None


def check_parameters_cell(source: Path) -> str | None:
    """Return a problem description if ``source`` violates the parameters-cell contract."""
    try:
        cells = _load(source).get("cells", [])
    except (OSError, ValueError) as exc:
        return f"cannot read notebook: {exc}"
    tagged = [c for c in cells if "parameters" in c.get("metadata", {}).get("tags", [])]
    if len(tagged) != 1:
        return f"needs exactly one cell tagged 'parameters', found {len(tagged)}"
    text = "".join(tagged[0].get("source", ""))
    missing = [n for n in ("smoke", "out_dir") if not re.search(rf"^{n}\s*[:=]", text, re.M)]
    if missing:
        return "the 'parameters' cell does not define " + " and ".join(missing)
    return None


def _first_line(cell: dict) -> str:
    src = "".join(cell.get("source", "")).strip().splitlines()
    return src[0][:100] if src else "<empty cell>"


def describe_failure(source: Path, executed: Path, timed_out: bool) -> str:
    """Name the failing (or, after a wall-time kill, the running) cell of ``executed``."""
    try:
        cells = _load(executed).get("cells", [])
    except (OSError, ValueError):
        return "no executed notebook was written (kernel or papermill failure, see the log)"
    try:
        source_ids = [c.get("id") for c in _load(source).get("cells", [])]
    except (OSError, ValueError):
        source_ids = []

    def where(index: int, cell: dict) -> str:
        cid = cell.get("id")
        if cid in source_ids:  # position in the source notebook, from 1, markdown included
            pos = f"cell {source_ids.index(cid) + 1}/{len(source_ids)}"
        else:
            pos = f"executed cell {index + 1}"
        count = cell.get("execution_count")
        label = f" [In {count}]" if count is not None else ""
        return f"{pos}{label} `{_first_line(cell)}`"

    for index, cell in enumerate(cells):
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                tb = _ANSI.sub("", "\n".join(out.get("traceback", [])))
                tail = "\n".join("    " + line for line in tb.strip().splitlines()[-12:])
                error = f"{out.get('ename')}: {out.get('evalue')}"
                return f"{where(index, cell)} raised {error}\n{tail}"
    for index, cell in enumerate(cells):
        status = cell.get("metadata", {}).get("papermill", {}).get("status")
        if status == "running":
            verb = "was still running at the wall-time limit" if timed_out else "was running"
            return f"{where(index, cell)} {verb}"
    return "no failing cell recorded (see the log)"


@dataclass
class Result:
    """Outcome of one notebook run."""

    name: str
    ok: bool
    seconds: float
    message: str = ""


def _kill_tree(pid: int) -> None:
    """Terminate a process and all its descendants (the papermill process and its kernel)."""
    try:
        import psutil
    except ImportError:  # pragma: no cover - psutil is pinned in requirements.txt
        os.killpg(pid, signal.SIGKILL)
        return
    try:
        parent = psutil.Process(pid)
    except psutil.NoSuchProcess:
        return
    procs = parent.children(recursive=True) + [parent]
    for proc in procs:
        try:
            proc.terminate()
        except psutil.NoSuchProcess:
            pass
    _, alive = psutil.wait_procs(procs, timeout=5)
    for proc in alive:
        try:
            proc.kill()
        except psutil.NoSuchProcess:
            pass


def _remove_previous_outputs(source: Path, build_dir: Path) -> None:
    prefix = source.name[:3]  # "NN_"
    for sub in ("figures", "recordings"):
        folder = build_dir / sub
        if folder.is_dir():
            for path in folder.glob(prefix + "*"):
                if path.is_file():
                    path.unlink()
    (build_dir / "numbers" / f"{source.stem}.json").unlink(missing_ok=True)


def hide_injected_parameters(executed: Path) -> None:
    """Tag papermill's injected-parameters cell ``remove-cell`` so the book does not show it.

    That cell holds the machine's absolute ``out_dir``; the book shows the notebook's own
    ``parameters`` cell instead. The executed notebook is rewritten atomically.
    """
    nb = _load(executed)
    changed = False
    for cell in nb.get("cells", []):
        tags = cell.setdefault("metadata", {}).setdefault("tags", [])
        if "injected-parameters" in tags and "remove-cell" not in tags:
            tags.append("remove-cell")
            changed = True
    if changed:
        tmp = executed.with_suffix(".ipynb.part")
        tmp.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        os.replace(tmp, executed)


def run_one(source: Path, build_dir: Path, smoke: bool, cell_timeout: float,
            notebook_timeout: float, kernel: str) -> Result:
    """Execute one notebook with papermill in a subprocess under a wall-time limit."""
    book_build = build_dir / "book"
    executed = book_build / source.name
    log_path = build_dir / "logs" / f"{source.stem}.log"
    log_path.parent.mkdir(parents=True, exist_ok=True)
    _remove_previous_outputs(source, build_dir)
    cmd = [
        sys.executable, "-m", "papermill", str(source), str(executed),
        "-p", "smoke", str(bool(smoke)), "-p", "out_dir", str(build_dir),
        "--cwd", str(book_build), "-k", kernel,
        "--execution-timeout", str(int(cell_timeout)),
        # kernel start-up can take long on a loaded 2-core machine (papermill's default: 60 s)
        "--start-timeout", "300",
        "--log-output", "--no-progress-bar",
    ]
    env = dict(os.environ, PYTHONHASHSEED="0", JUPYTER_PLATFORM_DIRS="1")
    env.pop("MPLBACKEND", None)  # the kernel must use its inline backend (figures in the book)
    say(f"  start {source.stem}")
    start = time.monotonic()
    timed_out = False
    with log_path.open("w", encoding="utf-8") as log:
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env=env, start_new_session=True)
        try:
            rc = proc.wait(timeout=notebook_timeout)
        except subprocess.TimeoutExpired:
            timed_out = True
            _kill_tree(proc.pid)
            rc = proc.wait()
    seconds = time.monotonic() - start
    if rc == 0 and not timed_out:
        hide_injected_parameters(executed)
        return Result(source.stem, True, seconds)
    what = (f"exceeded the {notebook_timeout:.0f} s wall-time limit" if timed_out
            else f"failed (papermill exit {rc})")
    detail = describe_failure(source, executed, timed_out)
    if " raised KeyboardInterrupt" in detail:  # how nbclient stops a cell that ran too long
        detail = detail.replace(" raised KeyboardInterrupt", " was interrupted (most likely the "
                                f"{cell_timeout:.0f} s per-cell limit, --cell-timeout)", 1)
    if detail.startswith("no failing cell") or detail.startswith("no executed notebook"):
        lines = [ln.strip() for ln in log_path.read_text(encoding="utf-8", errors="replace")
                 .splitlines() if ln.strip()]
        if lines:
            detail += f"; last log line: {_ANSI.sub('', lines[-1])[:300]}"
    return Result(source.stem, False, seconds,
                  f"notebook {source.name} {what}: {detail}\n    log: {log_path}")


def select(notebooks: list[Path], names: list[str]) -> list[Path]:
    """Restrict ``notebooks`` to those matching ``names`` (stem, file name or glob)."""
    if not names:
        return notebooks
    chosen = []
    for nb in notebooks:
        if any(fnmatch.fnmatch(nb.stem, n.removesuffix(".ipynb")) for n in names):
            chosen.append(nb)
    unknown = [n for n in names
               if not any(fnmatch.fnmatch(nb.stem, n.removesuffix(".ipynb")) for nb in notebooks)]
    if unknown:
        raise SystemExit(f"run_notebooks: no chapter notebook matches {', '.join(unknown)}")
    return chosen


def run_notebooks(book_dir: Path, build_dir: Path, *, smoke: bool = False,
                  if_stale: bool = False, names: list[str] | None = None,
                  cell_timeout: float | None = None, notebook_timeout: float | None = None,
                  jobs: int = 2, kernel: str = "python3") -> list[Result]:
    """Sync the sources and execute the (stale) chapter notebooks; return their results."""
    book_dir, build_dir = book_dir.resolve(), build_dir.resolve()
    default_cell, default_nb = DEFAULT_TIMEOUTS[bool(smoke)]
    cell_timeout = cell_timeout or default_cell
    notebook_timeout = notebook_timeout or default_nb
    book_build = build_dir / "book"
    sync_sources(book_dir, book_build)
    notebooks = select(chapter_notebooks(book_dir), names or [])
    mode = "smoke" if smoke else "full"
    if not notebooks:
        say(f"run_notebooks: no chapter notebooks ({CHAPTER_GLOB}) in {book_dir}")
        return []
    problems = [(nb, check_parameters_cell(nb)) for nb in notebooks]
    problems = [(nb, p) for nb, p in problems if p]
    if problems:
        return [Result(nb.stem, False, 0.0, f"notebook {nb.name}: {p}") for nb, p in problems]
    if if_stale:
        dependency = newest_dependency()
        todo = []
        for nb in notebooks:
            reason = staleness(nb, build_dir, smoke, dependency)
            if reason:
                say(f"  stale {nb.stem}: {reason}")
                todo.append(nb)
            else:
                say(f"  fresh {nb.stem}")
        notebooks = todo
        if not notebooks:
            say("run_notebooks: all executed notebooks are up to date")
            return []
    say(f"run_notebooks: executing {len(notebooks)} notebook(s), {mode} mode, "
        f"{jobs} at a time, cell limit {cell_timeout:.0f} s, notebook limit "
        f"{notebook_timeout:.0f} s, into {book_build}")
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(run_one, nb, build_dir, smoke, cell_timeout, notebook_timeout,
                               kernel) for nb in notebooks]
        for future in concurrent.futures.as_completed(futures):
            res = future.result()
            results.append(res)
            say(f"  {'ok  ' if res.ok else 'FAIL'}  {res.name:<28} {res.seconds:7.1f} s")
    results.sort(key=lambda r: r.name)
    return results


def report(results: list[Result]) -> int:
    """Print the timing table and the failures; return the process exit status."""
    if not results:
        return 0
    say("notebook timings:")
    for res in results:
        say(f"  {res.name:<32} {res.seconds:7.1f} s  {'ok' if res.ok else 'FAILED'}")
    say(f"  {'total (sum)':<32} {sum(r.seconds for r in results):7.1f} s")
    failed = [r for r in results if not r.ok]
    for res in failed:
        say("ERROR: " + res.message)
    if failed:
        say(f"run_notebooks: {len(failed)} of {len(results)} notebook(s) failed")
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="notebooks to run (stems or globs; default all)")
    parser.add_argument("--smoke", action="store_true", help="pass smoke=True (quick run)")
    parser.add_argument("--if-stale", action="store_true",
                        help="only run notebooks whose executed copy is missing or stale")
    parser.add_argument("--book-dir", type=Path, default=default_book_dir(),
                        help="book source folder (default: $GEOGAIT_BOOK_DIR or book/)")
    parser.add_argument("--build-dir", type=Path, default=default_build_dir(),
                        help="build folder (default: $GEOGAIT_BUILD_DIR or build/)")
    parser.add_argument("--cell-timeout", type=float,
                        help="seconds per cell (default 1800, smoke 300)")
    parser.add_argument("--notebook-timeout", type=float,
                        help="wall seconds per notebook (default 3600, smoke 900)")
    parser.add_argument("--jobs", type=int, default=2, help="notebooks at a time (default 2)")
    parser.add_argument("--kernel", default="python3", help="Jupyter kernel name")
    args = parser.parse_args(argv)
    start = time.monotonic()
    results = run_notebooks(args.book_dir, args.build_dir, smoke=args.smoke,
                            if_stale=args.if_stale, names=args.names,
                            cell_timeout=args.cell_timeout,
                            notebook_timeout=args.notebook_timeout, jobs=args.jobs,
                            kernel=args.kernel)
    status = report(results)
    if results:
        say(f"run_notebooks: wall time {time.monotonic() - start:.1f} s")
    return status


if __name__ == "__main__":
    sys.exit(main())
