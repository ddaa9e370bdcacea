r"""The mobility metrics over a grid of bodies, on Dask: resumable, one deterministic file.

How cells, the cache and the result file work: the book's API page (Other bodies).

>>> g = Grid(aspect=(1.0,), hind_ratio=(1.0, 1.5), hip_angle=(0.0,), gaits=("trot",))
>>> g.shape, [c.name for c in g.cells()]
((1, 2, 1), ['trot-000-000-000', 'trot-000-001-000'])
>>> run_cell("trot", 1.0, 1.0, 0.0)["metrics"]["forward"]   # doctest: +ELLIPSIS
1.73428426687...
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from geogait._io import atomic_write
from geogait.errors import DataFileError, GeogaitError, InputRangeError
from geogait.mobility.body import RANGES, Body
from geogait.gaits.pairs import check_gait
from geogait.mobility.metrics import RADII, check_settings, metrics, plain

__all__ = [
    "Grid", "Cell", "SweepReport", "SchedulerError", "default_grid", "smoke_grid",
    "DEFAULT_SETTINGS", "run_cell", "sweep", "load_result", "sweep_key",
]

SCHEMA, VERSION = "geogait.sweep", 1
CELL_SCHEMA = "geogait.mobility.sweep-cell"
#: Settings passed to :func:`geogait.mobility.metrics.metrics` for every cell.
DEFAULT_SETTINGS = {
    "t0": 0.8, "tpi": 0.8, "sigma": 0.4, "grid": 41, "radii": list(RADII), "n_delta": 360,
    "u1_steer": [1.0, 1.0], "method": "fast",
}
_DIGITS = 12  # significant digits of the values in the result file
#: How long to wait for an existing scheduler (``scheduler=ADDRESS``).
CONNECT_TIMEOUT = "10s"


class SchedulerError(GeogaitError, ConnectionError):
    """The Dask scheduler cannot be reached, or its workers run another geogait version."""


@dataclass(frozen=True)
class Cell:
    """One task of a sweep: gait ``gait`` of the body at grid index ``(i, j, k)``."""

    gait: str
    index: tuple
    body: tuple

    @property
    def name(self) -> str:
        """File-name stem, e.g. ``trot-003-017-002``."""
        return f"{self.gait}-" + "-".join(f"{v:03d}" for v in self.index)


def _axis(name, values, lo, hi, closed):
    try:
        v = tuple(float(x) for x in np.atleast_1d(np.asarray(values, dtype=float)))
    except (TypeError, ValueError):
        raise InputRangeError(f"grid axis {name} must be numbers; got {values!r}") from None
    if not v:
        raise InputRangeError(f"grid axis {name} is empty; give it at least one value")
    ok = all(math.isfinite(x) and ((lo <= x <= hi) if closed else (lo < x < hi)) for x in v)
    if not ok:
        raise InputRangeError(
            f"grid axis {name} has a value outside the body's range {RANGES[name][2]}; "
            f"got {v}"
        )
    if any(b <= a for a, b in zip(v, v[1:])):
        raise InputRangeError(f"grid axis {name} must be strictly increasing; got {v}")
    return v


@dataclass(frozen=True)
class Grid:
    """The sweep grid: three body axes and the gaits, cells in C order per gait.

    Parameters
    ----------
    aspect, hind_ratio, hip_angle : sequences of float
        Strictly increasing values inside :class:`~geogait.mobility.body.Body`'s ranges.
    gaits : sequence of {"trot", "bound", "pace"}
    """

    aspect: tuple
    hind_ratio: tuple
    hip_angle: tuple
    gaits: tuple = ("trot", "bound")

    def __post_init__(self):
        for name in ("aspect", "hind_ratio", "hip_angle"):
            lo, hi, _ = RANGES[name]
            object.__setattr__(self, name, _axis(name, getattr(self, name), lo, hi,
                                                 name != "hip_angle"))
        gaits = tuple(self.gaits) if not isinstance(self.gaits, str) else (self.gaits,)
        for g in gaits:
            check_gait(g, " in the grid")
        if not gaits or len(set(gaits)) != len(gaits):
            raise InputRangeError(f"grid gaits must be one or more distinct names; got {self.gaits!r}")
        object.__setattr__(self, "gaits", gaits)

    @property
    def shape(self) -> tuple:
        """``(n_aspect, n_hind_ratio, n_hip_angle)``."""
        return (len(self.aspect), len(self.hind_ratio), len(self.hip_angle))

    def cells(self) -> list:
        """Every :class:`Cell`, gait by gait, then in C order over the three axes."""
        out = []
        for g in self.gaits:
            for idx in np.ndindex(*self.shape):
                i, j, k = (int(v) for v in idx)
                out.append(Cell(g, (i, j, k), (self.aspect[i], self.hind_ratio[j],
                                                self.hip_angle[k])))
        return out

    def as_dict(self) -> dict:
        return {"aspect": list(self.aspect), "hind_ratio": list(self.hind_ratio),
                "hip_angle": list(self.hip_angle), "gaits": list(self.gaits)}


def default_grid(n: int = 41, n_angle: int = 5, gaits=("trot", "bound")) -> Grid:
    """The sweep's grid: ratios ``2^linspace(-1, 1, n)``, angles ``linspace(-pi/6, pi/6, n_angle)``.

    >>> g = default_grid(3, 3)
    >>> g.aspect, g.hind_ratio, [round(v, 4) for v in g.hip_angle]
    ((0.5, 1.0, 2.0), (0.5, 1.0, 2.0), [-0.5236, 0.0, 0.5236])
    """
    for name, v in (("n", n), ("n_angle", n_angle)):
        if not isinstance(v, (int, np.integer)) or v < 1:
            raise InputRangeError(f"{name} must be a positive integer; got {v!r}")
    ratios = 2.0 ** np.linspace(-1.0, 1.0, n) if n > 1 else np.array([1.0])
    angles = np.linspace(-np.pi / 6, np.pi / 6, n_angle) if n_angle > 1 else np.array([0.0])
    return Grid(tuple(ratios), tuple(ratios), tuple(angles), tuple(gaits))


def smoke_grid() -> Grid:
    """A small grid for smoke runs: 3 x 3 x 2 bodies, trot and bound (36 cells)."""
    return default_grid(3, 2)


def run_cell(gait: str, aspect: float, hind_ratio: float, hip_angle: float, settings=None) -> dict:
    """Metrics of one sweep cell, or the reason it failed.

    Parameters
    ----------
    gait : str
    aspect, hind_ratio, hip_angle : float
        The :class:`~geogait.mobility.body.Body` parameters (the other body parameters at their
        defaults).
    settings : dict, optional
        Keyword arguments of :func:`~geogait.mobility.metrics.metrics` (:data:`DEFAULT_SETTINGS`).

    Returns
    -------
    dict
        ``{"status": "ok", "metrics": {name: float or nested list}}`` or
        ``{"status": "failed", "error": "<ErrorClass>: <message>"}`` when the body or the
        gait raises a :class:`~geogait.errors.GeogaitError`; both with ``"cpu_s"``, the
        CPU seconds the cell took (kept in the cell file for benchmarks, not in the result).
    """
    kw = dict(DEFAULT_SETTINGS if settings is None else settings)
    kw["radii"] = tuple(kw["radii"])
    kw["u1_steer"] = tuple(kw["u1_steer"])
    t = time.process_time()
    try:
        m = metrics(Body(aspect, hind_ratio, hip_angle), gait, **kw).as_dict()
    except GeogaitError as e:
        return {"status": "failed", "error": f"{type(e).__name__}: {e}",
                "cpu_s": time.process_time() - t}
    for k in ("gait", "method"):
        m.pop(k)
    values = {k: plain(v, strict=False, floats=True) for k, v in m.items()}
    return {"status": "ok", "metrics": values, "cpu_s": time.process_time() - t}


def _versions() -> dict:
    import dask
    import distributed
    import scipy

    from geogait._version import __version__

    return {"geogait": __version__, "numpy": np.__version__, "scipy": scipy.__version__,
            "dask": dask.__version__, "distributed": distributed.__version__,
            "python": platform.python_version()}


def _settings(settings) -> dict:
    s = dict(DEFAULT_SETTINGS)
    if settings:
        unknown = sorted(set(settings) - set(s))
        if unknown:
            raise InputRangeError(
                f"unknown sweep settings {unknown}; the settings are {sorted(DEFAULT_SETTINGS)}"
            )
        s.update(settings)
    s = check_settings(**s)
    s["radii"], s["u1_steer"] = list(s["radii"]), list(s["u1_steer"])
    return s


def _canonical(obj) -> bytes:
    return json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()


def sweep_key(grid: Grid, settings=None) -> str:
    """The sweep's key: a hash of the grid, the settings, the body defaults and the versions.

    >>> len(sweep_key(smoke_grid()))
    16
    """
    doc = {"grid": grid.as_dict(), "settings": _settings(settings), "body": _body_defaults(),
           "versions": _versions(), "schema": [SCHEMA, VERSION]}
    return hashlib.sha256(_canonical(doc)).hexdigest()[:16]


def _body_defaults() -> dict:
    b = Body()
    return {"half_length": b.half_length, "front_length": b.front_length, "swing": b.swing}


@dataclass
class SweepReport:
    """What a :func:`sweep` call did.

    Attributes
    ----------
    path : Path
        The result file.
    key : str
    cache : Path
        The folder of the cell files.
    cells, computed, reused, failed : int
        Cells in the grid, computed by this call, taken from the cache, and failed (of all).
    seconds : float
        Wall time of this call.
    """

    path: Path
    key: str
    cache: Path
    cells: int
    computed: int
    reused: int
    failed: int
    seconds: float = field(default=0.0)


def _read_cell(path: Path, key: str, cell: Cell) -> dict:
    try:
        doc = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise DataFileError(
            f"sweep cell file {path} is unreadable ({e}); delete it and rerun to recompute it"
        ) from None
    ok = (isinstance(doc, dict) and doc.get("schema") == CELL_SCHEMA
          and doc.get("version") == VERSION and doc.get("key") == key
          and doc.get("cell") == [cell.gait, *cell.index] and isinstance(doc.get("result"), dict)
          and doc["result"].get("status") in ("ok", "failed"))
    if not ok:
        raise DataFileError(
            f"sweep cell file {path} belongs to another sweep or is malformed; delete it and "
            "rerun to recompute it"
        )
    return doc["result"]


def _write_cell(path: Path, key: str, cell: Cell, result: dict) -> None:
    doc = {"schema": CELL_SCHEMA, "version": VERSION, "key": key,
           "cell": [cell.gait, *cell.index], "body": list(cell.body), "result": result}
    atomic_write(path, lambda f: f.write(_canonical(plain(doc))))


def _round(v):
    if isinstance(v, list):
        return [_round(x) for x in v]
    if isinstance(v, float) and math.isfinite(v):
        return float(f"{v:.{_DIGITS}g}") + 0.0
    return v


def _assemble(grid: Grid, key: str, settings: dict, results: dict) -> dict:
    """The result document from the cell results, in grid order."""
    out = {"schema": SCHEMA, "version": VERSION, "key": key, "versions": _versions(),
           "grid": grid.as_dict(), "settings": settings, "body": _body_defaults(),
           "gaits": {}}
    shape = grid.shape
    for g in grid.gaits:
        cells = [c for c in grid.cells() if c.gait == g]
        ok = [c for c in cells if results[c.name]["status"] == "ok"]
        names = sorted({k for c in ok for k in results[c.name]["metrics"]})
        template = {k: results[ok[0].name]["metrics"][k] for k in names} if ok else {}
        status = np.empty(shape, dtype=object)
        errors = {}
        per = {k: np.empty(shape, dtype=object) for k in names}
        for c in cells:
            r = results[c.name]
            status[c.index] = r["status"]
            if r["status"] == "failed":
                errors[",".join(str(v) for v in c.index)] = r["error"]
            for k in names:
                per[k][c.index] = (r["metrics"][k] if r["status"] == "ok"
                                   else _nones(template[k]))
        out["gaits"][g] = {
            "status": status.tolist(), "errors": errors,
            "failed": int(sum(v == "failed" for v in status.ravel())),
            "metrics": {k: _round(per[k].tolist()) for k in names},
        }
    return out


def _nones(template):
    """``template``'s nesting filled with None (the value of a failed cell)."""
    return [_nones(t) for t in template] if isinstance(template, list) else None


def _write_result(path: Path, doc: dict) -> None:
    body = json.dumps(plain(doc), sort_keys=True, separators=(",", ":"))
    atomic_write(path, lambda f: f.write(body.encode() + b"\n"))


def _connect(workers, scheduler):
    """A ``(client, cluster)`` pair: a new LocalCluster, or a client of ``scheduler``."""
    import logging

    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as e:
            raise SchedulerError(
                f"cannot reach the Dask scheduler at {scheduler!r} ({type(e).__name__}: {e}); "
                "start one (`dask scheduler`, then `dask worker ADDRESS`) or drop --scheduler "
                "to run on this machine"
            ) from None
        mine = _versions()
        theirs = client.run(_versions)
        bad = {w: v for w, v in theirs.items() if v["geogait"] != mine["geogait"]}
        if bad:
            client.close()
            raise SchedulerError(
                f"workers {sorted(bad)} run geogait {sorted({v['geogait'] for v in bad.values()})}"
                f", this process {mine['geogait']}; install the same geogait on every worker"
            )
        return client, None
    n = (os.cpu_count() or 1) if workers is None else workers
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    return Client(cluster), cluster


def sweep(grid: Grid, out, *, settings=None, workers=None, scheduler=None, cache=None,
          progress: bool = True, on_cell=None) -> SweepReport:
    """Run (or resume) the mobility sweep over ``grid`` and write the result file ``out``.

    Parameters
    ----------
    grid : Grid
    out : str or Path
        The result JSON file (its folder is created if needed).
    settings : dict, optional
        Overrides of :data:`DEFAULT_SETTINGS`.
    workers : int, optional
        Worker processes of the LocalCluster (one per core by default; one thread each).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``) instead of a
        LocalCluster; its workers need this geogait version installed.  The cell files are
        written by this process, so the workers need no shared folder.
    cache : str or Path, optional
        Folder of the cell files; ``<out>.cells`` by default.  Cells live in the
        sub-folder named by the sweep's key, so sweeps with other parameters never mix.
    progress : bool
        Show a progress bar (tqdm, on stderr).
    on_cell : callable, optional
        Called as ``on_cell(cell, done, todo)`` after each computed cell is saved.

    Returns
    -------
    SweepReport

    Raises
    ------
    InputRangeError
        ``workers`` not a positive integer, or both ``workers`` and ``scheduler``.
    SchedulerError
        ``scheduler`` cannot be reached or its workers run another geogait.
    DataFileError
        A cell file in the cache is malformed or belongs to another sweep.
    KeyboardInterrupt
        Re-raised after the finished cells are saved; rerun the same call to resume.
    """
    t_start = time.perf_counter()
    if not isinstance(grid, Grid):
        raise InputRangeError(f"grid must be a Grid; got {type(grid).__name__}")
    if workers is not None and scheduler is not None:
        raise InputRangeError("give either workers (a LocalCluster) or scheduler, not both")
    if workers is not None and (not isinstance(workers, (int, np.integer)) or workers < 1):
        raise InputRangeError(f"workers must be a positive integer; got {workers!r}")
    settings = _settings(settings)
    key = sweep_key(grid, settings)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    root = Path(cache) if cache is not None else out.with_name(out.name + ".cells")
    folder = root / key
    folder.mkdir(parents=True, exist_ok=True)
    cells = grid.cells()
    results, todo = {}, []
    for c in cells:
        p = folder / f"{c.name}.json"
        if p.exists():
            results[c.name] = _read_cell(p, key, c)
        else:
            todo.append(c)
    reused = len(results)
    if todo:
        _compute(todo, settings, key, folder, results, workers, scheduler, progress, on_cell)
    doc = _assemble(grid, key, settings, results)
    _write_result(out, doc)
    failed = sum(v["failed"] for v in doc["gaits"].values())
    return SweepReport(out, key, folder, len(cells), len(todo), reused, failed,
                       time.perf_counter() - t_start)


def _compute(todo, settings, key, folder, results, workers, scheduler, progress, on_cell):
    from dask.distributed import as_completed
    from tqdm import tqdm

    client, cluster = _connect(workers, scheduler)
    done, futures = 0, []
    try:
        # one batched graph update for all cells (not one message per cell)
        futures = client.map(run_cell, [c.gait for c in todo], *zip(*[c.body for c in todo]),
                             settings=settings, pure=False)
        by_key = {f.key: c for f, c in zip(futures, todo)}
        with tqdm(total=len(todo), desc="mobility sweep", unit="cell", disable=not progress,
                  file=sys.stderr) as bar:
            for f in as_completed(futures):
                c = by_key[f.key]
                r = plain(f.result())
                _write_cell(folder / f"{c.name}.json", key, c, r)
                results[c.name] = r
                done += 1
                bar.update(1)
                if on_cell is not None:
                    on_cell(c, done, len(todo))
    except KeyboardInterrupt:
        print(f"sweep interrupted: {done} of {len(todo)} cells saved in {folder}; rerun the "
              "same command to resume", file=sys.stderr)
        raise
    finally:
        for f in futures:
            f.cancel()
        client.close()
        if cluster is not None:
            cluster.close()


def load_result(path) -> dict:
    """Read a sweep result file; metrics become float arrays (failed cells NaN).

    Returns
    -------
    dict
        The document, with ``doc["gaits"][g]["metrics"][name]`` a float array shaped
        ``grid.shape + value shape``, and ``doc["gaits"][g]["ok"]`` a boolean array.

    Raises
    ------
    DataFileError
        Missing, not JSON, or another schema or version.
    """
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except FileNotFoundError:
        raise DataFileError(f"sweep result {path} does not exist; run the sweep first") from None
    except (OSError, json.JSONDecodeError) as e:
        raise DataFileError(f"sweep result {path} is unreadable ({e}); rerun the sweep") from None
    if not (isinstance(doc, dict) and doc.get("schema") == SCHEMA
            and doc.get("version") == VERSION and isinstance(doc.get("gaits"), dict)):
        raise DataFileError(f"{path} is not a {SCHEMA} version {VERSION} file; rerun the sweep")
    for g in doc["gaits"].values():
        g["metrics"] = {k: np.array(v, dtype=float) for k, v in g["metrics"].items()}
        g["ok"] = np.array(g["status"]) == "ok"
    return doc
