r"""Gain schedules: two subgait tables of a two-beat gait, interpolated, saved with a checksum.

Each subgait's displacement depends only on its own two inputs, so a :class:`Schedule` stores
``z_a`` over ``(u1_a, u2_a)`` and ``z_b`` over ``(u1_b, u2_b)`` (sampled with the exact
evaluator), interpolates each by a tensor-product spline and composes the two.

>>> sched = Schedule.build("trot", resolution=9)
>>> z = sched.lookup([1.0, 1.0, 0.0, 0.0])           # the fiducial forward trot
>>> bool(abs(z[1] - 1.734284) < 1e-5 and abs(z[0]) < 1e-9)
True
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from pathlib import Path

import numpy as np
from scipy.interpolate import NdBSpline, make_interp_spline

from geogait._io import atomic_write
from geogait.errors import DataFileError, InputRangeError
from geogait.gaits.evaluator import CycleEvaluator
from geogait.gaits.model import INPUT_NAMES, GaitModel, check_u, compose_jacobian, compose_jacobian1, fiducial_model
from geogait.gaits.pairs import GAIT_PAIRS, SIGMA, T0
from geogait.mechanics import se2
from geogait.mechanics.systems import Leg, System, rigid_quadruped
from geogait.gaits.pairs import resolve_gait

__all__ = [
    "Schedule", "checksum", "SCHEDULE_SCHEMA", "SCHEDULE_FORMAT", "DEFAULT_RESOLUTION",
    "DEFAULT_DEGREE", "DEFAULT_DTYPE"
]

#: The schedule file's schema tag and format version (bumped when the layout changes).
SCHEDULE_SCHEMA, SCHEDULE_FORMAT = "geogait.schedule", 1
#: Default grid points per input axis of each subgait table (see ``benchmarks/bench_planning.py``:
#: about 4e-5 per cycle for the trot, 6936 bytes in float32).
DEFAULT_RESOLUTION = 17
#: Default spline degree of the interpolant (bicubic).
DEFAULT_DEGREE = 3
#: Default storage type of the tables.
DEFAULT_DTYPE = "float32"


def _meta_system(system) -> dict:
    return {"name": system.name,
            "legs": [[*leg.hip, leg.length, *leg.limits] for leg in system.legs]}


def _tensor_spline(grid, values, k):
    """Interpolating tensor-product spline of degree ``k`` through ``values (n, n, 3)``.

    Built from two 1-D interpolations (:func:`scipy.interpolate.make_interp_spline`, not-a-knot,
    direct banded solves), one per axis; the result is the same spline as
    ``RegularGridInterpolator(method="cubic", solver=spsolve)`` builds, evaluated in C by
    :class:`scipy.interpolate.NdBSpline`.
    """
    s0 = make_interp_spline(grid, values, k=k, axis=0)
    s1 = make_interp_spline(grid, s0.c, k=k, axis=1)
    return NdBSpline((s0.t, s1.t), np.moveaxis(s1.c, 0, 1), k)  # BSpline puts its axis first


def checksum(meta: dict, tables: np.ndarray) -> str:
    h = hashlib.sha256(json.dumps(meta, sort_keys=True).encode())
    h.update(str(tables.dtype).encode())
    h.update(repr(tables.shape).encode())
    h.update(np.ascontiguousarray(tables).tobytes())
    return h.hexdigest()


class Schedule:
    r"""A gain schedule: the two subgait tables of a two-beat gait and their interpolant.

    Build one with :meth:`build` (or read one with :meth:`load`); look up per-cycle
    displacements with :meth:`lookup`.

    Parameters
    ----------
    tables : array, shape (2, n, n, 3)
        ``tables[k, i, j]`` is the exact displacement of subgait ``k`` at
        ``(u1, u2) = (grid[i], grid[j])``, ``grid = linspace(-1, 1, n)``.
    meta : dict
        The parameters the tables were computed with (see :attr:`meta`).

    Attributes
    ----------
    meta : dict
        ``schema``, ``format``, ``geogait_version``, ``gait``, ``pairs``, ``system`` (name and
        legs ``[h_x, h_y, phi, L, lo, hi]``), ``t0``, ``tpi``, ``sigma``, ``alpha_star``,
        ``resolution``, ``degree``, ``dtype``.
    grid : array, shape (n,)
    nbytes : int
        Size of the tables (the numbers a controller stores).

    Notes
    -----
    The interpolant of each table is the tensor-product spline of degree ``degree``
    (not-a-knot) through its samples, vector-valued over ``(x, y, theta)``.  A lookup
    evaluates both splines and composes the results, ``z = z_a(u1_a, u2_a) * z_b(u1_b,
    u2_b)``; with :math:`(n, k) = (17, 3)` its error is about 4e-5 per cycle for the trot
    (``benchmarks/bench_planning.py``).  The theta tables never wrap: a subgait turns by
    less than pi inside the swing limits.

    Examples
    --------
    >>> sched = Schedule.build("trot", resolution=9)
    >>> sched.resolution, sched.nbytes, sched.tables.dtype.name
    (9, 1944, 'float32')
    """

    def __init__(self, tables, meta):
        self.tables = np.asarray(tables)
        self.meta = dict(meta)
        n, k = int(meta["resolution"]), int(meta["degree"])
        self.grid = np.linspace(-1.0, 1.0, n)
        vals = self.tables.astype(float)
        self._splines = [_tensor_spline(self.grid, vals[p], k) for p in range(2)]
        self._derivs = [[spl.derivative(nu) for nu in ((1, 0), (0, 1))] for spl in self._splines]

    # ------------------------------------------------------------------ construction
    @classmethod
    def build(cls, gait="trot", resolution=DEFAULT_RESOLUTION, dtype=DEFAULT_DTYPE,
              degree=DEFAULT_DEGREE, system=None, t0=T0[0], tpi=T0[1], sigma=SIGMA,
              alpha_star=None):
        """Sample both subgait tables with the exact fast evaluator and build the schedule.

        Parameters
        ----------
        gait : {"trot", "bound", "pace"}
        resolution : int
            Grid points per input axis, ``>= degree + 1``.
        dtype : {"float32", "float64"}
            Storage type of the tables.
        degree : {1, 3, 5}
            Spline degree of the interpolant.
        system, t0, tpi, sigma, alpha_star
            As for :func:`geogait.gaits.evaluator.cycle_displacement`.

        Raises
        ------
        InputRangeError
            For a resolution, degree or dtype out of range.
        """
        if degree not in (1, 3, 5):
            raise InputRangeError(f"degree must be 1, 3 or 5; got {degree!r}")
        if not isinstance(resolution, (int, np.integer)) or resolution < degree + 1:
            raise InputRangeError(
                f"resolution must be an integer >= degree + 1 = {degree + 1}; got {resolution!r}")
        if str(dtype) not in ("float32", "float64"):
            raise InputRangeError(f"dtype must be 'float32' or 'float64'; got {dtype!r}")
        ev = CycleEvaluator(gait, system, t0, tpi, sigma, alpha_star)
        system, refs = ev.system, ev.alpha_star
        grid = np.linspace(-1.0, 1.0, int(resolution))
        U1, U2 = np.meshgrid(grid, grid, indexing="ij")
        tables = np.stack([ev.subgait(k, U1, U2) for k in (0, 1)]).astype(str(dtype))
        from geogait._version import __version__

        meta = {
            "schema": SCHEDULE_SCHEMA, "format": SCHEDULE_FORMAT, "geogait_version": __version__,
            "gait": gait, "pairs": [list(p) for p in GAIT_PAIRS[gait]],
            "system": _meta_system(system), "t0": float(t0), "tpi": float(tpi),
            "sigma": float(sigma), "alpha_star": [list(map(float, a)) for a in refs],
            "resolution": int(resolution), "degree": int(degree), "dtype": str(dtype),
            "input_order": list(INPUT_NAMES),
        }
        return cls(tables, meta)

    # ------------------------------------------------------------------ properties
    gait = property(lambda self: self.meta["gait"])
    resolution = property(lambda self: int(self.meta["resolution"]))
    degree = property(lambda self: int(self.meta["degree"]))
    nbytes = property(lambda self: int(self.tables.nbytes))

    def __repr__(self):
        return (f"Schedule({self.gait!r}, resolution={self.resolution}, degree={self.degree}, "
                f"dtype={self.meta['dtype']!r}, {self.nbytes} bytes)")

    # ------------------------------------------------------------------ lookup
    def subgait(self, k: int, u1, u2, derivatives: bool = False):
        """Interpolated displacement of subgait ``k`` at ``(u1, u2)`` (broadcast), ``(..., 3)``.

        With ``derivatives=True`` also ``dz/d(u1, u2)``, shape ``(..., 3, 2)``.
        """
        u1, u2 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(u2, float))
        pts = np.stack([u1, u2], -1)
        flat = pts.reshape(-1, 2)
        z = self._splines[k](flat).reshape(pts.shape[:-1] + (3,))
        if not derivatives:
            return z
        jac = np.stack([d(flat) for d in self._derivs[k]], -1)
        return z, jac.reshape(pts.shape[:-1] + (3, 2))

    def lookup(self, u) -> np.ndarray:
        """Per-cycle displacement ``z (..., 3)`` at inputs ``u (..., 4)`` in ``[-1, 1]``.

        Two spline evaluations (one per subgait table) and one group product, vectorised.

        >>> sched = Schedule.build("trot", resolution=9)
        >>> sched.lookup(np.zeros((2, 5, 4))).shape
        (2, 5, 3)
        """
        u = check_u(u)
        za = self.subgait(0, u[..., 0], u[..., 2])
        zb = self.subgait(1, u[..., 1], u[..., 3])
        c, s = np.cos(za[..., 2]), np.sin(za[..., 2])
        return np.stack([za[..., 0] + c * zb[..., 0] - s * zb[..., 1],
                         za[..., 1] + s * zb[..., 0] + c * zb[..., 1],
                         se2.wrap(za[..., 2] + zb[..., 2])], -1)

    displacement = lookup
    __call__ = lookup

    def jacobian(self, u):
        """Interpolated displacement and its Jacobian at ``u (..., 4)``: ``(..., 3)``, ``(..., 3, 4)``."""
        u = check_u(u)
        za, ja = self.subgait(0, u[..., 0], u[..., 2], derivatives=True)
        zb, jb = self.subgait(1, u[..., 1], u[..., 3], derivatives=True)
        return compose_jacobian(za, ja, zb, jb)

    def jacobian1(self, u):
        """Interpolated displacement ``(3,)`` and Jacobian ``(3, 4)`` at one input ``u (4,)``.

        The fast path for solvers (not range-checked).
        """
        z, jac = self._jac_lists(u)
        return np.array(z), np.array(jac)

    def _jac_lists(self, u):
        """:meth:`jacobian1` as plain lists (the solver's inner loop)."""
        u1a, u1b, u2a, u2b = u
        out = []
        for k, pt in ((0, [[u1a, u2a]]), (1, [[u1b, u2b]])):
            z = self._splines[k](pt)[0].tolist()
            d1, d2 = (d(pt)[0].tolist() for d in self._derivs[k])
            out += [z, [[a, b] for a, b in zip(d1, d2)]]
        return compose_jacobian1(*out)

    def samples(self, stride: int = 1):
        """The exact grid samples composed over the 4-D grid: every ``stride``-th node per axis.

        Returns
        -------
        u : array, shape (m**4, 4)
            Inputs ``(u1_a, u1_b, u2_a, u2_b)`` on the grid ``grid[::stride]``.
        z : array, shape (m**4, 3)
            Their per-cycle displacements, group products of the stored table entries (no
            interpolation).
        """
        g = self.grid[::stride]
        ta = self.tables[0, ::stride, ::stride].astype(float)  # (m, m, 3) over (u1_a, u2_a)
        tb = self.tables[1, ::stride, ::stride].astype(float)
        z = se2.compose(ta[:, None, :, None, :], tb[None, :, None, :, :])  # (u1a, u1b, u2a, u2b)
        u = np.stack(np.meshgrid(g, g, g, g, indexing="ij"), -1)
        return u.reshape(-1, 4), z.reshape(-1, 3)

    def system(self):
        """The :class:`~geogait.mechanics.systems.System` the tables were computed for (from :attr:`meta`)."""
        legs = tuple(Leg(tuple(v[:3]), v[3], tuple(v[4:])) for v in self.meta["system"]["legs"])
        quad = rigid_quadruped()
        return quad if legs == quad.legs else System(legs, self.meta["system"]["name"])

    def model(self) -> GaitModel:
        """The exact :class:`~geogait.gaits.model.GaitModel` with this schedule's parameters (built once, cached)."""
        if getattr(self, "_model", None) is None:
            m = self.meta
            refs = [np.array(a) for a in m["alpha_star"]]
            system = self.system()
            fiducial = (system is rigid_quadruped() and (m["t0"], m["tpi"], m["sigma"]) ==
                        (*T0, SIGMA) and all(np.array_equal(a, b) for a, b in
                                             zip(refs, resolve_gait(m["gait"]).alpha_star)))
            self._model = (fiducial_model(m["gait"]) if fiducial else
                           GaitModel(m["gait"], system, m["t0"], m["tpi"], m["sigma"], refs))
        return self._model

    def error(self, n: int = 20000, seed: int = 0) -> dict:
        """Lookup error against the exact fast evaluator over ``n`` seeded random inputs.

        Returns ``max``, ``rms`` and ``p99`` of the largest component of ``|lookup - exact|``
        per input (angle wrapped), the ``bytes`` of the tables, and ``n`` and ``seed``.
        """
        u = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(int(n), 4))
        m = self.meta
        z = CycleEvaluator(m["gait"], self.system(), m["t0"], m["tpi"], m["sigma"],
                           [np.array(a) for a in m["alpha_star"]]).cycle(*u.T)
        d = self.lookup(u) - z
        d[:, 2] = se2.wrap(d[:, 2])
        e = np.abs(d).max(-1)
        return {"max": float(e.max()), "rms": float(np.sqrt(np.mean(e * e))),
                "p99": float(np.quantile(e, 0.99)), "bytes": self.nbytes, "n": int(n),
                "seed": int(seed)}

    # ------------------------------------------------------------------ files
    def save(self, path) -> Path:
        """Write the schedule to one ``.npz`` file (atomically), with metadata and checksum.

        Entries: ``metadata`` (a JSON string: :attr:`meta` plus ``sha256``) and ``tables``.
        """
        meta = dict(self.meta)
        meta["sha256"] = checksum(self.meta, self.tables)
        buf = io.BytesIO()
        np.savez(buf, metadata=np.array(json.dumps(meta, sort_keys=True)), tables=self.tables)
        return atomic_write(path, lambda f: f.write(buf.getvalue()))

    @classmethod
    def load(cls, path, gait: str | None = None) -> "Schedule":
        """Read a schedule written by :meth:`save`, checking everything about it.

        Parameters
        ----------
        path : str or Path
        gait : str, optional
            If given, the schedule must be of this gait.

        Raises
        ------
        DataFileError
            If the file is missing, not a readable ``.npz`` (truncated or corrupt), not a
            geogait schedule, of another format or geogait version, of another gait, fails
            its checksum, or holds tables that disagree with its metadata.  The message says
            which, and how to make a new one.
        """
        from geogait._version import __version__

        path = Path(path)
        redo = (f"rebuild it with geogait.design.schedule.Schedule.build(...).save({str(path)!r}) "
                "(or `python -m geogait schedule`)")
        if not path.is_file():
            raise DataFileError(f"schedule file {path} does not exist; {redo}")
        try:
            with np.load(path, allow_pickle=False) as npz:
                keys = sorted(npz.files)
                if "metadata" not in keys or "tables" not in keys:
                    raise DataFileError(
                        f"{path} is not a geogait schedule: it has entries {keys}, not "
                        f"'metadata' and 'tables'; {redo}")
                meta_text = str(npz["metadata"][()])
                tables = npz["tables"]
        except DataFileError:
            raise
        except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
            raise DataFileError(
                f"{path} is not a readable .npz file (truncated or corrupt: {e}); {redo}") from e
        try:
            meta = json.loads(meta_text)
            if not isinstance(meta, dict):
                raise ValueError("metadata is not a JSON object")
        except ValueError as e:
            raise DataFileError(f"{path}: its metadata is not valid JSON ({e}); {redo}") from e
        if meta.get("schema") != SCHEDULE_SCHEMA:
            raise DataFileError(
                f"{path} is not a geogait schedule (schema {meta.get('schema')!r}, expected "
                f"{SCHEDULE_SCHEMA!r}); {redo}")
        if meta.get("format") != SCHEDULE_FORMAT or meta.get("geogait_version") != __version__:
            raise DataFileError(
                f"{path} was written by geogait {meta.get('geogait_version')} (schedule format "
                f"{meta.get('format')}); this is geogait {__version__} (format {SCHEDULE_FORMAT}). "
                f"A schedule holds numbers of one library version; {redo}")
        stored = meta.pop("sha256", None)
        if stored != checksum(meta, tables):
            raise DataFileError(
                f"{path} fails its sha256 checksum (stored {str(stored)[:12]}..., computed "
                f"{checksum(meta, tables)[:12]}...): its tables or metadata were changed or "
                f"damaged after it was written; {redo}")
        try:
            n, k = int(meta["resolution"]), int(meta["degree"])
            want = (2, n, n, 3)
            ok = (tables.shape == want and tables.dtype.name == meta["dtype"]
                  and k in (1, 3, 5) and n >= k + 1 and meta["gait"] in GAIT_PAIRS)
        except (KeyError, TypeError, ValueError) as e:
            raise DataFileError(f"{path}: its metadata lacks {e}; {redo}") from e
        if not ok or not np.all(np.isfinite(tables)):
            raise DataFileError(
                f"{path}: its tables (shape {tables.shape}, {tables.dtype}) do not match its "
                f"metadata (resolution {n}, degree {k}, dtype {meta.get('dtype')}, gait "
                f"{meta.get('gait')!r}) or are not finite; {redo}")
        if gait is not None and meta["gait"] != gait:
            raise DataFileError(
                f"{path} is a schedule of the {meta['gait']}, not the {gait}; pass the {gait}'s "
                f"schedule or {redo}")
        return cls(tables, meta)

