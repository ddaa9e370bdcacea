"""Atomic file writes shared by the CLI, the book helpers and the plotting (private, stdlib only)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def atomic_write(path, write) -> Path:
    """Write a file atomically: ``write(fileobj)`` into a temporary file, then ``os.replace``.

    The temporary file sits beside ``path`` and is removed if ``write`` fails, so an
    interrupted write never leaves a partial file under the final name.

    Parameters
    ----------
    path : str or Path
    write : callable
        Called with a binary file object open for writing.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write(d / "a.txt", lambda f: f.write(b"hi")).read_text()
    'hi'
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
