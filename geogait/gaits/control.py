r"""Displacement fields over the input subspaces and the paper's control families (Sec. IV).

* :func:`scaling_field` -- net displacement per cycle over ``(u1_a, u1_b)`` with fixed
  slides (Fig. 6a);
* :func:`sliding_field` -- over ``(u2_a, u2_b)`` with fixed scalings (Fig. 6d, 6e);
* :func:`direction_gains` -- circular gains ``a (cos delta, sin delta)``, paper eq. 15 (Fig. 6c);
* :func:`labelled_gaits` / :func:`load_gaits` -- the paper's labelled gaits 1-15 from
  ``data/gaits.json`` (the speed-control gaits of Fig. 6b are labels 1-3);
  :func:`labelled_run` runs them in sequence (labels 4-15: the Fig. 6f run).

All fields use the exact fast evaluator of :mod:`geogait.gaits.subgaits`
(:func:`~geogait.gaits.subgaits.cycle_displacement`).

>>> f = scaling_field(grid=5)
>>> f.z.shape, float(np.abs(f.z[..., 2]).max()) < 1e-10
((5, 5, 3), True)
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from geogait.mechanics import se2
from geogait._arrays import as_count, as_last, as_pair, finite
from geogait.errors import DataFileError, InputRangeError, ShapeInputError, UnknownNameError
from geogait.gaits.subgaits import GAIT_PAIRS, TwoBeatGait, subgait_pair, composite, cycle_displacement

__all__ = [
    "Field",
    "scaling_field",
    "sliding_field",
    "direction_gains",
    "anisotropy",
    "load_gaits",
    "labelled_gaits",
    "gait_from_record",
    "labelled_run",
    "diagonal_profile",
    "fit_circle",
    "DATA_DIR",
    "MAX_GRID",
    "MAX_DIRECTIONS",
    "MAX_LABELLED_CYCLES",
]

#: The repository's data folder, ``<repo>/data`` (``data/gaits.json`` lives there).
#:
#: :meta hide-value:
DATA_DIR = Path(__file__).resolve().parents[2] / "data"
GAITS_SCHEMA, GAITS_VERSION = "geogait.gaits", 1
#: :func:`fit_circle` calls points collinear when the smallest singular value of its
#: least-squares matrix is below this fraction of the largest.
COLLINEAR_RTOL = 1e-12
#: Most grid points per axis of a field: 1001 x 1001 = 10^6 gaits (about 10 s and 0.5 GB on
#: the benchmark machine); larger grids are refused before any work is done.
MAX_GRID = 1001
#: Most directions on a circle of gains (:func:`direction_gains`, :func:`anisotropy`).
MAX_DIRECTIONS = 100_000
#: Most cycles one record of the labelled-gaits file may ask for (the paper's use 3 or 5).
MAX_LABELLED_CYCLES = 100
#: Options a field passes on to :func:`geogait.gaits.subgaits.cycle_displacement`.
_FIELD_OPTIONS = ("system", "t0", "tpi", "sigma", "alpha_star", "allow_out_of_range")


@dataclass(frozen=True)
class Field:
    """A displacement field on a grid of two inputs.

    Attributes
    ----------
    subspace : {"scaling", "sliding"}
    gait : str
    a, b : array, shape (n, n)
        The two inputs (``indexing="ij"``: ``a`` varies along axis 0).
    z : array, shape (n, n, 3)
        Net displacement per cycle, exact group product.
    z_sum : array, shape (n, n, 3)
        The paper's sum reading ``z_a + z_b``, for comparison.
    fixed : tuple of float
        The inputs held fixed (slides for a scaling field, scalings for a sliding field).
    """

    subspace: str
    gait: str
    a: np.ndarray
    b: np.ndarray
    z: np.ndarray
    z_sum: np.ndarray
    fixed: tuple


def input_grid(grid):
    """The values of one input axis: ``grid`` points on [-1, 1] (an int), or the checked values
    given (1-D, finite).

    >>> input_grid(3).tolist()
    [-1.0, 0.0, 1.0]
    """
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, (bool, np.bool_)):
        return np.linspace(-1.0, 1.0, as_count(grid, "grid (points per axis)", lo=2, hi=MAX_GRID))
    g = finite(grid, "grid")
    if g.ndim != 1:
        raise ShapeInputError(
            f"grid must be an int or a 1-D array of input values; got shape {g.shape}"
        )
    if not 2 <= g.size <= MAX_GRID:
        raise InputRangeError(
            f"grid must have between 2 and {MAX_GRID} input values; got {g.size}")
    return g


def _check_options(kw) -> None:
    unknown = sorted(set(kw) - set(_FIELD_OPTIONS))
    if unknown:
        raise UnknownNameError(
            f"unknown option {unknown[0]!r}; choose among {', '.join(_FIELD_OPTIONS)}")


def scaling_field(gait: str = "trot", grid=41, u2=(0.0, 0.0), **kw) -> Field:
    """Net displacement over the scaling subspace ``(u1_a, u1_b)`` in ``[-1, 1]^2`` (Fig. 6a).

    Parameters
    ----------
    gait : str
    grid : int or array, shape (n,)
        Points per axis, or the input values themselves.
    u2 : pair of float
        Fixed slides.
    **kw
        Passed to :func:`geogait.gaits.subgaits.cycle_displacement` (``system``, ``t0``, ...).

    Notes
    -----
    Over this subspace subgait ``a`` depends only on ``u1_a`` and subgait ``b`` only on
    ``u1_b``, so with the fiducial parameters (no ``**kw``) and inputs in ``[-1, 1]`` the
    field is computed separably (:func:`geogait.design.schedule.separable_field`: ``2 n`` subgait
    evaluations and one group product per point, the same numbers to about 1e-15);
    otherwise every grid point's two subgaits are evaluated.
    """
    _check_options(kw)
    u2 = as_pair(u2, "u2")
    g = input_grid(grid)
    slides = finite(u2, "u2")
    if not kw and slides.shape == (2,) and max(np.abs(g).max(), np.abs(slides).max()) <= 1.0:
        from geogait.design.schedule import separable_field

        return separable_field(gait, "scaling", g, fixed=tuple(map(float, slides)))
    A, B = np.meshgrid(g, g, indexing="ij")
    za, zb = subgait_pair(gait, A, B, u2[0], u2[1], **kw)
    return Field("scaling", gait, A, B, se2.compose(za, zb), za + zb, tuple(map(float, u2)))


def sliding_field(gait: str = "trot", u1=(1.0, 1.0), grid=41, **kw) -> Field:
    """Net displacement over the sliding subspace ``(u2_a, u2_b)`` for fixed scalings (Fig. 6d/6e).

    Parameters as in :func:`scaling_field`, with ``u1`` the fixed scalings.
    """
    _check_options(kw)
    u1 = as_pair(u1, "u1")
    g = input_grid(grid)
    A, B = np.meshgrid(g, g, indexing="ij")
    za, zb = subgait_pair(gait, u1[0], u1[1], A, B, **kw)
    return Field("sliding", gait, A, B, se2.compose(za, zb), za + zb, tuple(map(float, u1)))


def diagonal_profile(field: Field, sign: int = 1):
    """Net rotation per cycle along a diagonal of a field's input square (Fig. 6d/6e).

    Picks the grid points with ``a = sign * b`` (``sign=+1``: the diagonal, equal inputs;
    ``sign=-1``: the anti-diagonal, opposite inputs) and orders them by ``a``.

    Parameters
    ----------
    field : Field
        A field on a square grid, ``a`` and ``b`` shaped ``(n, n)``.
    sign : {1, -1}

    Returns
    -------
    u : array, shape (m,)
        The first input ``a`` on the diagonal, increasing (``m = n`` on a symmetric grid).
    theta : array, shape (m,)
        Net rotation per cycle there, ``field.z[..., 2]``.

    Examples
    --------
    >>> f = sliding_field(grid=5)
    >>> u, th = diagonal_profile(f, -1)
    >>> u.tolist(), bool(th[0] * th[-1] < 0)  # opposite slides turn the body, left vs right
    ([-1.0, -0.5, 0.0, 0.5, 1.0], True)
    """
    if not isinstance(field, Field):
        raise ShapeInputError(f"field must be a Field; got {type(field).__name__}")
    if isinstance(sign, (bool, np.bool_)) or not isinstance(sign, (int, float, np.number)) \
            or sign not in (1, -1):
        raise InputRangeError(f"sign must be +1 or -1; got {sign!r}")
    m = np.isclose(field.a, sign * field.b)
    order = np.argsort(field.a[m])
    return field.a[m][order], field.z[..., 2][m][order]


def fit_circle(xy):
    r"""Least-squares circle through planar points: ``(center (2,), radius)``.

    An algebraic (Kasa) fit, used to cross-check a steering gait's turning radius
    against the points its body reaches at the end of each cycle.  Exact for points on
    one circle (three or more, not all on a line).

    Parameters
    ----------
    xy : array, shape (k, 2)
        At least three points, not collinear.

    Returns
    -------
    center : array, shape (2,)
    radius : float

    Raises
    ------
    ShapeInputError
        Points not shaped ``(k, 2)``, or NaN/inf among them.
    InputRangeError
        Fewer than three points, or collinear points (no finite circle).

    Notes
    -----
    A circle with center :math:`c` and radius :math:`r` satisfies
    :math:`|p|^2 = 2\, c \cdot p + (r^2 - |c|^2)`, which is linear in
    :math:`(c, r^2 - |c|^2)`; the fit solves it in the least-squares sense, on the points
    centred on their bounding box and scaled to it (so that neither huge nor tiny
    coordinates overflow or lose the fit to rounding).

    Examples
    --------
    >>> t = np.linspace(0.0, 2.0, 5)
    >>> c, r = fit_circle(np.c_[1.0 + 2.0 * np.cos(t), -3.0 + 2.0 * np.sin(t)])
    >>> c.round(10) + 0.0, round(r, 10)
    (array([ 1., -3.]), 2.0)
    """
    p = as_last(xy, 2, "xy")
    if p.ndim != 2:
        raise ShapeInputError(f"xy must be points shaped (k, 2); got shape {p.shape}")
    if len(p) < 3:
        raise InputRangeError(f"a circle needs at least 3 points; got {len(p)}")
    lo, hi = p.min(0), p.max(0)
    mid = lo / 2 + hi / 2
    scale = float(np.max(hi / 2 - lo / 2))
    collinear = InputRangeError("the points are collinear (or coincide): no circle through them")
    if not scale > 0:
        raise collinear
    q = (p - mid) / scale
    A = np.c_[2 * q, np.ones(len(q))]
    try:
        sol, _, rank, sv = np.linalg.lstsq(A, (q ** 2).sum(1), rcond=None)
    except np.linalg.LinAlgError:  # pragma: no cover - q is finite and of order 1
        raise collinear from None
    r2 = sol[2] + sol[:2] @ sol[:2]
    if rank < 3 or sv[-1] <= COLLINEAR_RTOL * sv[0] or not r2 > 0:
        raise collinear
    center, radius = mid + scale * sol[:2], scale * float(np.sqrt(r2))
    if not (np.all(np.isfinite(center)) and np.isfinite(radius)):
        raise InputRangeError(
            "the circle through these points is too large to represent in floating point")
    return center, radius


def direction_gains(a: float, n: int = 72) -> np.ndarray:
    r"""Circular scaling gains of paper eq. 15, :math:`a(\cos\delta, \sin\delta)`.

    The gains are :math:`(u_1^{13}, u_1^{24})` of a trot.

    Returns
    -------
    delta : array, shape (n,)
    u1 : array, shape (n, 2)

    Examples
    --------
    >>> d, u = direction_gains(0.4, 4)
    >>> np.abs(u.round(12)).tolist()
    [[0.4, 0.0], [0.0, 0.4], [0.4, 0.0], [0.0, 0.4]]
    """
    a = _radius(a)
    if not 0 <= a <= 1:
        raise InputRangeError(
            f"the gain radius a = {a:g} must be in [0, 1] so that the inputs stay in [-1, 1]"
        )
    n = as_count(n, "n (directions)", lo=1, hi=MAX_DIRECTIONS)
    delta = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return delta, a * np.stack([np.cos(delta), np.sin(delta)], -1)


def _radius(a) -> float:
    v = finite(a, "a")
    if v.shape != ():
        raise ShapeInputError(f"the gain radius a must be one number; got {a!r}")
    return float(v)


def anisotropy(gait: str = "trot", a: float = 1.0, n: int = 360, **kw) -> dict:
    """Translational anisotropy on the circle of gains of radius ``a``.

    Returns the largest ``|z_y|`` and ``|z_x|`` reached, their ratio, and the
    displacement around the circle.  ``n >= 4`` directions, so that the circle is
    sampled on both axes of the gain plane.

    >>> r = anisotropy(a=0.7, n=36)
    >>> bool(r["ratio"] > 1)
    True
    """
    a = _radius(a)
    if not 0 < a <= 1:
        raise InputRangeError(
            f"the gain radius a = {a:g} must be in (0, 1] for an anisotropy ratio"
        )
    n = as_count(n, "n (directions)", lo=4, hi=MAX_DIRECTIONS)
    _check_options(kw)
    delta, u = direction_gains(a, n)
    z = cycle_displacement(gait, u[:, 0], u[:, 1], **kw)
    ymax, xmax = float(np.abs(z[:, 1]).max()), float(np.abs(z[:, 0]).max())
    if not xmax > 0:
        raise InputRangeError(
            f"the {gait} moves no sideways distance on this circle of gains, so the anisotropy "
            "ratio is undefined; choose another gait or radius")
    return {"a": a, "delta": delta, "z": z, "max_abs_x": xmax, "max_abs_y": ymax,
            "ratio": ymax / xmax}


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
    """The :class:`~geogait.gaits.subgaits.TwoBeatGait` of one labelled-gait record (see :func:`load_gaits`).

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
        See :func:`geogait.gaits.subgaits.composite`; ``segment`` is the position in ``records``.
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
