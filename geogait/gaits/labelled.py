"""The paper's labelled gaits 1-15 (``data/gaits.json``): reading, checking and running them.

The speed-control gaits of Fig. 6b are labels 1-3; :func:`labelled_run` runs labels 4-15
in sequence (the Fig. 6f steering run).

>>> [r["label"] for r in labelled_gaits(range(1, 4))]
[1, 2, 3]
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from geogait._arrays import as_count
from geogait.errors import DataFileError, ShapeInputError, UnknownNameError
from geogait.gaits.pairs import GAIT_PAIRS
from geogait.gaits.twobeat import TwoBeatGait, composite

__all__ = [
    "DATA_DIR", "GAITS_SCHEMA", "GAITS_VERSION", "MAX_LABELLED_CYCLES", "load_gaits",
    "labelled_gaits", "gait_from_record", "labelled_run"
]

#: The repository's data folder, ``<repo>/data`` (``data/gaits.json`` lives there).
#:
#: :meta hide-value:
DATA_DIR = Path(__file__).resolve().parents[2] / "data"
GAITS_SCHEMA, GAITS_VERSION = "geogait.gaits", 1
#: Most cycles one record of the labelled-gaits file may ask for (the paper's use 3 or 5).
MAX_LABELLED_CYCLES = 100


def load_gaits(path=None) -> dict:
    """Read and validate the labelled-gaits file (``data/gaits.json`` by default).

    The whole file is checked once, here, so that every command that uses it (listing,
    steering runs) sees only valid records: UTF-8 JSON of this schema and version, and
    every record with a unique positive integer ``label``, a known ``gait`` name, ``u1``
    and ``u2`` as pairs of finite numbers in ``[-1, 1]``, an integer ``cycles`` in
    ``[1, MAX_LABELLED_CYCLES]``, and optional text ``role`` and ``figure``.

    Raises
    ------
    DataFileError
        If the file is missing, unreadable (a folder, binary, not JSON, NaN or infinite
        numbers), of another schema or version, or a record is malformed; the message
        names the record and what is wrong with it.
    ShapeInputError
        If ``path`` is not a path.

    Examples
    --------
    >>> [r["label"] for r in load_gaits()["gaits"]][:3]
    [1, 2, 3]
    """
    if path is None:
        path = DATA_DIR / "gaits.json"
    elif not isinstance(path, (str, os.PathLike)):
        raise ShapeInputError(f"path must be a file path; got {path!r}")
    path = Path(path)
    restore = "restore data/gaits.json from the repository"
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise DataFileError(f"gait file {path} does not exist; {restore}") from None
    except IsADirectoryError:
        raise DataFileError(f"gait file {path} is a folder, not a file; {restore}") from None
    except UnicodeDecodeError as e:
        raise DataFileError(
            f"gait file {path} is not UTF-8 text (byte {e.start} cannot be decoded: a binary "
            f"file?); {restore}") from None
    except OSError as e:
        raise DataFileError(f"gait file {path} cannot be read ({e.strerror}); {restore}") from None

    def no_constants(name):
        raise DataFileError(
            f"gait file {path} contains {name}, which is not a number JSON allows; {restore}")

    try:
        doc = json.loads(text, parse_constant=no_constants)
    except json.JSONDecodeError as e:
        raise DataFileError(f"gait file {path} is not valid JSON ({e}); {restore}") from None
    except RecursionError:
        raise DataFileError(f"gait file {path} is nested too deeply to be a gait file; "
                            f"{restore}") from None
    if (not isinstance(doc, dict) or doc.get("schema") != GAITS_SCHEMA
            or doc.get("version") != GAITS_VERSION):
        raise DataFileError(
            f"gait file {path} is not a {GAITS_SCHEMA} version {GAITS_VERSION} file; "
            "regenerate or restore it"
        )
    if not isinstance(doc.get("gaits"), list):
        raise DataFileError(
            f"gait file {path} has no list of gaits under the key 'gaits'; restore it"
        )
    seen = set()
    for k, rec in enumerate(doc["gaits"]):
        problem = _record_problem(rec)
        if problem is None and rec["label"] in seen:
            problem = f"label {rec['label']} appears twice; labels must be unique"
        if problem is not None:
            raise DataFileError(
                f"gait record {k + 1} in {path} is malformed: {problem}; fix it or {restore}")
        seen.add(rec["label"])
    return doc


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is_pair(v) -> bool:
    return isinstance(v, list) and len(v) == 2 and all(_is_number(x) for x in v)


def _is_count(v, lo, hi) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and lo <= v <= hi


def _record_problem(rec):
    """What is wrong with one labelled-gait record, or None."""
    if not isinstance(rec, dict):
        return f"it must be an object with label, gait, u1, u2 and cycles; got {_short(rec)}"
    label, gait = rec.get("label"), rec.get("gait")
    if not _is_count(label, 1, 10**9):
        return f"label must be a positive integer; got {_short(label)}"
    if not isinstance(gait, str) or gait not in GAIT_PAIRS:
        return f"gait must be one of {', '.join(sorted(GAIT_PAIRS))}; got {_short(gait)}"
    for key in ("u1", "u2"):
        v = rec.get(key)
        if not _is_pair(v):
            return f"{key} must be a pair of finite numbers; got {_short(v)}"
        if not all(-1.0 <= x <= 1.0 for x in v):
            return f"{key} = {v} is outside the input range [-1, 1]"
    if not _is_count(rec.get("cycles"), 1, MAX_LABELLED_CYCLES):
        return (f"cycles must be an integer between 1 and {MAX_LABELLED_CYCLES}; got "
                f"{_short(rec.get('cycles'))}")
    for key in ("role", "figure"):
        if key in rec and not isinstance(rec[key], str):
            return f"{key} must be text; got {_short(rec[key])}"
    return None


def _short(v, width: int = 40) -> str:
    r = repr(v)
    return r if len(r) <= width else r[: width - 3] + "..."


def gait_from_record(rec: dict, **kw) -> TwoBeatGait:
    """The :class:`~geogait.gaits.twobeat.TwoBeatGait` of one labelled-gait record (see :func:`load_gaits`).

    Raises :class:`~geogait.errors.DataFileError` for a malformed record.
    """
    problem = _record_problem(rec)
    if problem is not None:
        raise DataFileError(f"gait record is malformed: {problem}")
    return TwoBeatGait(rec["gait"], u1=rec["u1"], u2=rec["u2"], **kw)


def labelled_gaits(labels=None, path=None) -> list:
    """Records of the labelled gaits (all, or those whose label is in ``labels``), in file order.

    Raises
    ------
    UnknownNameError
        A label the file does not have; the message lists the labels it has.
    DataFileError
        See :func:`load_gaits`.

    Examples
    --------
    >>> [r["label"] for r in labelled_gaits(range(1, 4))]
    [1, 2, 3]
    """
    recs = load_gaits(path)["gaits"]
    if labels is None:
        return recs
    if isinstance(labels, (str, bytes)) or not hasattr(labels, "__iter__"):
        raise ShapeInputError(f"labels must be a list of integer labels; got {labels!r}")
    want = {as_count(v, "label", lo=None) for v in labels}
    out = [r for r in recs if r["label"] in want]
    missing = want - {r["label"] for r in out}
    if missing:
        have = ", ".join(str(r["label"]) for r in recs)
        raise UnknownNameError(
            f"unknown labelled gait {sorted(missing)[0]!r}; the gait file has labels {have}"
        )
    return out


def labelled_run(labels=range(4, 16), n_per_cycle: int = 100, g0=None, path=None):
    """The labelled gaits in file order, each for its cycles, as one run from ``g0``.

    With the default labels 4-15 this is the Fig. 6f steering run.

    Parameters
    ----------
    labels : iterable of int
    n_per_cycle : int
    g0 : array, shape (3,), optional
        Start pose (identity by default).
    path : path, optional
        The labelled-gaits file (``data/gaits.json`` by default).

    Returns
    -------
    trajectory : Trajectory
        See :func:`geogait.gaits.twobeat.composite`; ``segment`` is the position in ``records``.
    records : list of dict

    Examples
    --------
    >>> tr, recs = labelled_run([1, 2], n_per_cycle=8)
    >>> [r["label"] for r in recs], sorted(set(tr.segment.tolist()))
    ([1, 2], [0, 1])
    """
    recs = labelled_gaits(labels, path)
    steps = [(gait_from_record(r), int(r["cycles"])) for r in recs]
    return composite(steps, n_per_cycle, g0), recs
