"""Small helpers the book's notebooks share (no math, no plotting).

>>> import tempfile, json, pathlib
>>> d = tempfile.mkdtemp()
>>> p = write_numbers(d, "00_demo", {"y": 1.5, "ok": True})
>>> json.loads(pathlib.Path(p).read_text())["numbers"]["y"]
1.5
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["write_numbers", "read_numbers"]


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


def write_numbers(out_dir, chapter: str, numbers: dict) -> Path:
    """Write the numbers a chapter reports to ``<out_dir>/numbers/<chapter>.json``, atomically.

    The file carries the geogait version next to the numbers; NumPy values become
    plain JSON, infinities become the strings ``"inf"``/``"-inf"``.
    """
    from . import __version__

    folder = Path(out_dir) / "numbers"
    folder.mkdir(parents=True, exist_ok=True)
    final = folder / f"{chapter}.json"
    doc = {"chapter": chapter, "geogait_version": __version__, "numbers": _plain(numbers)}
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".json.part")
    with os.fdopen(fd, "w") as fh:
        json.dump(doc, fh, indent=2, sort_keys=True)
    os.replace(tmp, final)
    return final


def read_numbers(out_dir, chapter: str) -> dict:
    """Read back what :func:`write_numbers` wrote (the ``numbers`` mapping)."""
    return json.loads((Path(out_dir) / "numbers" / f"{chapter}.json").read_text())["numbers"]
