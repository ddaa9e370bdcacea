"""Atomic file writes shared by the CLI, the book helpers, the plotting and the recordings.

Private; the standard library and :mod:`geogait.errors` only.  Every file geogait writes goes through
:func:`atomic_paths` (directly, for writers that need a path, such as rerun's
``save``; or through :func:`atomic_write`, for writers that take a file object), so an
interrupted write never leaves a partial file under a final name:

* the data go to a temporary file beside the target, named
  ``.<name>.<pid>.<8 hex>.geogait-partial`` (hidden, and saying what it is), created with
  the user's umask (so the final file has the same permissions as any other file the user
  makes, e.g. 0644), and renamed over the target only when complete;
* on an exception (``KeyboardInterrupt`` included) the temporary files are removed;
* a process killed outright (``kill -9``, a power cut) cannot clean up, so the next write
  to the same target first removes that target's partial files whose writing process no
  longer exists (:func:`remove_stale_partials`);
* :func:`check_out_path` checks a destination before any work is done.
"""

from __future__ import annotations

import errno
import os
import re
import secrets
from contextlib import contextmanager
from pathlib import Path

from geogait.errors import OutputPathError

__all__ = ["atomic_paths", "atomic_write", "check_out_path", "partial_name",
           "remove_stale_partials", "PARTIAL_SUFFIX"]

#: The suffix of every temporary file geogait writes.
PARTIAL_SUFFIX = ".geogait-partial"


def partial_name(path, pid: int, tag: str) -> Path:
    """The temporary file for ``path`` written by process ``pid``: ``.<name>.<pid>.<tag>.geogait-partial``.

    >>> partial_name("out/field.csv", 123, "0a1b2c3d").as_posix()
    'out/.field.csv.123.0a1b2c3d.geogait-partial'
    """
    p = Path(path)
    return p.with_name(f".{p.name}.{pid}.{tag}{PARTIAL_SUFFIX}")


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)  # pragma: no mutate (a mutated signal would hit a live process)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):  # another user's, or not a pid
        return pid > 0
    return True


def remove_stale_partials(path) -> list:
    """Remove the partial files of ``path`` left by processes that no longer exist.

    Only files named exactly like :func:`partial_name` of this ``path`` are considered;
    those of a process that is still running (another writer of the same file) are kept.
    Returns the removed paths.

    >>> import tempfile, pathlib, subprocess, sys
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
    ...                       capture_output=True, text=True).stdout.strip()
    >>> _ = partial_name(d / "a.csv", int(dead), "0a1b2c3d").write_text("half")
    >>> [p.name.startswith(f".a.csv.{dead}.") for p in remove_stale_partials(d / "a.csv")]
    [True]
    >>> list(d.iterdir())
    []
    """
    p = Path(path)
    pattern = re.compile(rf"\.{re.escape(p.name)}\.(\d+)\.[0-9a-f]{{8}}{re.escape(PARTIAL_SUFFIX)}")
    removed = []
    try:
        entries = list(p.parent.iterdir())
    except OSError:
        return removed
    for entry in entries:
        m = pattern.fullmatch(entry.name)
        if m is None:
            continue
        pid = int(m.group(1))
        if pid == os.getpid() or _pid_alive(pid):
            continue
        try:
            entry.unlink()
        except FileNotFoundError:
            continue
        except OSError:  # not ours to remove after all; leave it
            continue
        removed.append(entry)
    return removed


@contextmanager
def atomic_paths(*paths):
    """Yield one temporary path beside each of ``paths``; replace them all when the block ends.

    The temporary files are not created, so the writer creates them (with the usual
    permissions: the user's umask).  When the block completes, each target is replaced by
    its temporary file (``os.replace``, in the order given); when it raises, every
    temporary file is removed and the targets stay as they were.  Stale partial files of
    the targets (from a killed earlier write) are removed first.  An ``OSError`` about a
    temporary file (or, for one target, about no file) is re-raised naming the target.

    Parameters
    ----------
    *paths : str or Path
        The final names; their folders must exist.

    Yields
    ------
    list of Path
        The temporary paths, in the order of ``paths``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_paths(d / "a.rrd", d / "a.json") as (rrd, side):
    ...     _ = rrd.write_bytes(b"data"), side.write_text("{}")
    >>> sorted(p.name for p in d.iterdir())
    ['a.json', 'a.rrd']
    >>> with atomic_paths(d / "a.rrd") as (rrd,):
    ...     _ = rrd.write_bytes(b"half")
    ...     raise RuntimeError("interrupted")
    Traceback (most recent call last):
    ...
    RuntimeError: interrupted
    >>> (d / "a.rrd").read_bytes(), len(list(d.iterdir()))
    (b'data', 2)
    """
    targets = [Path(p) for p in paths]
    for target in targets:
        remove_stale_partials(target)
    pid, tag = os.getpid(), secrets.token_hex(4)
    tmps = [partial_name(p, pid, tag) for p in targets]
    try:
        yield tmps
        for tmp, target in zip(tmps, targets):
            os.replace(tmp, target)
    except BaseException as exc:
        for tmp in tmps:
            try:
                tmp.unlink(missing_ok=True)
            except OSError:
                pass
        if isinstance(exc, OSError) and exc.errno is not None:
            named = {str(t): str(p) for t, p in zip(tmps, targets)}
            if exc.filename is not None and str(exc.filename) in named:
                raise OSError(exc.errno, exc.strerror, named[str(exc.filename)]) from exc
            if exc.filename is None and len(targets) == 1:
                raise OSError(exc.errno, exc.strerror, str(targets[0])) from exc
        raise


def atomic_write(path, write) -> Path:
    """Write a file atomically: ``write(fileobj)`` into a temporary file, then ``os.replace``.

    The temporary file sits beside ``path`` and is removed if ``write`` fails, so an
    interrupted write never leaves a partial file under the final name
    (:func:`atomic_paths`).  The file gets the permissions of any new file
    (``0o666`` masked by the umask).

    Parameters
    ----------
    path : str or Path
    write : callable
        Called with a binary file object open for writing.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write(d / "a.txt", lambda f: f.write(b"hi")).read_text()
    'hi'
    """
    path = Path(path)
    with atomic_paths(path) as (tmp,):
        with open(tmp, "xb") as f:
            write(f)
    return path


def check_out_path(path, *, suffixes=None, make_parents: bool = False, what: str = "output"):
    """Check, before any work, that a file can be written at ``path``; return it as a Path.

    The path must not name a folder; its folder must exist (or, with ``make_parents``,
    its nearest existing ancestor, under which the writer creates the rest) and take a
    new file, which is tried by creating and removing an empty hidden probe file (so a
    read-only folder is found even where permission bits do not tell, e.g. for root).

    Parameters
    ----------
    path : str or Path
    suffixes : sequence of str, optional
        Allowed file name endings, e.g. ``(".csv", ".npz")`` (case-insensitive).
    make_parents : bool
        Missing folders are allowed (the writer creates them).
    what : str
        How the message names the path (``"--out"``).

    Raises
    ------
    OutputPathError
        Saying which folder is missing or not writable, with the user's path.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> check_out_path(d / "f.csv", suffixes=(".csv",)) == d / "f.csv"
    True
    >>> check_out_path(d / "nope" / "f.csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geogait.errors.OutputPathError: cannot write .../nope/f.csv: the folder .../nope does not exist; ...
    """
    if not isinstance(path, (str, os.PathLike)) or str(path) == "" or "\0" in str(path):
        raise OutputPathError(f"{what} must be a file path; got {path!r}")
    p = Path(path)
    if suffixes and p.suffix.lower() not in tuple(s.lower() for s in suffixes):
        raise OutputPathError(
            f"{what} must end in {' or '.join(suffixes)}; got {str(p)!r}"
        )
    if p.is_dir():
        raise OutputPathError(f"cannot write {p}: it is a folder; give a file name inside it")
    folder = p.parent
    if not folder.exists():
        if not make_parents:
            raise OutputPathError(
                f"cannot write {p}: the folder {folder} does not exist; create it first or "
                f"choose another {what}"
            )
        while not folder.exists() and folder != folder.parent:
            folder = folder.parent
    if not folder.is_dir():
        raise OutputPathError(f"cannot write {p}: {folder} is not a folder; choose another {what}")
    probe = folder / f".{p.name}.{os.getpid()}.{secrets.token_hex(4)}.geogait-probe"
    try:
        fd = os.open(probe, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600)
    except OSError as e:
        why = ("is not writable" if e.errno in (errno.EACCES, errno.EPERM, errno.EROFS)
               else "takes no new file")
        raise OutputPathError(
            f"cannot write {p}: the folder {folder} {why} ({e.strerror}); choose another {what}"
        ) from None
    os.close(fd)
    try:
        os.unlink(probe)
    except OSError:
        pass
    return p
