r"""Mobility metrics: what one body can do with one two-beat gait (pure).

The paper's discussion asks for a "comprehensive mobility framework" connecting a robot's
geometry to what it can do.  This module measures, for one planar sprawled quadruped and one
two-beat gait (trot, bound or pace), with the fiducial path lengths ``(t0, tpi) = (0.8, 0.8)``
and slide unit ``sigma = 0.4`` (conventions C6) and every input in ``[-1, 1]``:

========================  ===================================================================
metric                    definition (per gait cycle, exact group product ``z = z_a * z_b``)
========================  ===================================================================
``forward``               largest ``z_y`` over the scaling square ``(u1_a, u1_b)``, slides 0
``backward``              largest ``-z_y`` there
``right``, ``left``       largest ``z_x`` and ``-z_x`` there (sideways)
``anisotropy``            on each circle of gains ``u1 = a (cos delta, sin delta)`` (paper eq. 15),
                          ``max |z_y| / max |z_x|`` over ``delta`` (chapter 06's ratio)
``steer_left/right``      largest ``z_theta`` and ``-z_theta`` over the sliding square
                          ``(u2_a, u2_b)`` at the forward scaling ``u1 = (1, 1)``
``steering_authority``    the larger of the two: the largest turn per cycle
``turning_radius``        the signed paper eq. 16 radius of smallest magnitude over that square
``z_forward``             ``z`` of the forward gait ``u1 = (1, 1)``, slides 0
``theta_equal``           per subgait, its turn at ``u1 = 1, u2 = 0`` with the given
                          ``(t0, tpi)``
``pure_tpi``              per subgait, the ``tpi`` that makes that turn exactly 0 with ``t0``
                          fixed; ``pure_ratio = t0 / pure_tpi`` (``pure_ratio_half``: the same
                          at half the stride)
``limb_ratio``            per subgait ``S_ij``, ``L_j / L_i`` (hind over front for the trot)
``theta_claim``           per subgait, its turn with the paper's ``t0 / tpi = limb_ratio``
``z_forward_pure``        ``z_forward`` with each subgait's ``pure_tpi``
========================  ===================================================================

The paper (Sec. V) says that for longer hind limbs the scaling input should scale
``(t0, tpi)`` by the limb-length ratio to keep a pure translation; ``pure_ratio`` against
``limb_ratio`` tests that (:func:`geogait.mobility.sweep.hind_limb_claim` over a sweep).  The reference
shapes are the library's (:data:`geogait.gaits.subgaits.REFERENCE_NEAR`, the finder
:func:`geogait.mechanics.contours.reference_point`); a body for which the finder fails raises its named
error.

How the optima are found: the feasible inputs (stance paths inside the swing window, see
below) form a box in each searched square, because each stance end is a linear function of
the inputs (paper eq. 13-14).  A ``grid x grid`` search over that box (41 x 41 by default; 360
samples on a circle) picks the best point (and any other sampled local maximum within 1 % of
the samples' range of it), and five levels of zooming (a 17 x 17 grid spanning one previous
grid step each side, eight-fold finer each level, clipped to the box) refine it to an input
step of about ``1.5e-6`` (41-point grid): a smooth interior optimum is then exact to about
``1e-12``, an optimum on the box boundary exactly.  A separate local optimum that the grid
under-samples by more than that 1 % could still be missed.  The flow times are roots found
by Newton's method inside a sign-change bracket, to about ``1e-13`` in arc length (the
rounding of the rotation).

Every displacement comes from the exact closed-form stance holonomy; the level curves are
built by ``geogait.mechanics.walk`` (``method="fast"``, the default, 10-40 times faster to
build) or by the library's :class:`~geogait.mechanics.levelcurve.LevelCurve` (``method="library"``); both
agree to about ``1e-11``.

A stance path that leaves the swing window is infeasible: inputs are searched only where both
stance paths fit.  When no input of a square (or no full circle) fits, its metrics are NaN.

>>> m = metrics(gait="trot")
>>> round(m.forward, 6), round(m.right, 6), m.forward_u1
(1.734284, 0.488595, (1.0, 1.0))
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np

from geogait.mechanics import walk as _fastcurve
from geogait.mechanics import se2
from geogait._arrays import finite
from geogait.errors import InputRangeError, UnknownNameError
from geogait.gaits.subgaits import GAIT_PAIRS, REFERENCE_NEAR, SIGMA, T0, stance_arc, turning_radius
from geogait.mechanics.systems import System, sprawled_quadruped
from geogait.tolerances import ROTATION_ZERO, TRANSLATION_ZERO

__all__ = ["Body", "GaitEvaluator", "Mobility", "metrics", "check_settings", "METHODS", "RADII"]

#: Circle radii of the direction gains (paper eq. 15), as in chapter 06.
RADII = (0.1, 0.4, 0.7)
#: Level-curve builders: the fast walk, or the library's LevelCurve / reference_point.
METHODS = ("fast", "library")
#: Zoom refinement: (points per axis, levels, shrink per level).  A level's grid spans
#: ``x +- width``, i.e. 8 of its steps each side, and the next level's width is one step.
_ZOOM = (17, 5, 8.0)
#: At most this many of the largest sampled local maxima of each objective are refined, those
#: within ``_NEAR_TIE`` of the best sampled value (as a fraction of the samples' range).
_CANDIDATES, _NEAR_TIE = 3, 0.01
#: Refined optima whose values differ by at most ``_TIE * max(1, |value|)`` are a tie (for
#: example the two mirror images of a left-right symmetric body's backward trot): the
#: lexicographically smallest input wins, so both level-curve methods pick the same one.
_TIE = 1e-9
_EDGE = 1e-12  # tolerance on the window edges, as LevelCurve.check_arc


@dataclass(frozen=True)
class Body:
    r"""A left-right symmetric sprawled quadruped described by a few ratios.

    Hips sit at ``(+-h_x, +-h_y)`` with ``h_y = half_length`` and ``h_x = aspect * h_y``
    (aspect: hip spacing across the body over hip spacing along it).  Front legs are
    ``front_length`` long, hind legs ``hind_ratio * front_length``.  Each hip frame is turned
    by ``hip_angle`` towards its own end of the body: the front-right hip frame is at angle
    ``+hip_angle``, front-left ``pi - hip_angle``, rear-left ``pi + hip_angle``, rear-right
    ``-hip_angle``, so ``alpha = 0`` points the front legs forward-outward (for
    ``hip_angle > 0``) and the hind legs backward-outward.  Swing limits are ``+-swing``.
    The defaults are the fiducial rigid quadruped (Sec. III-A, conventions C2).

    Parameters
    ----------
    aspect : float
        ``h_x / h_y`` in ``[0.05, 20]``.
    hind_ratio : float
        ``L_hind / L_front`` in ``[0.05, 20]``.
    hip_angle : float
        Radians, ``|hip_angle| < pi / 2``.
    half_length : float
        ``h_y > 0``.
    front_length : float
        ``L_front > 0``.
    swing : float
        Swing limit in ``(0, pi)``.

    Raises
    ------
    InputRangeError
        A parameter outside its range (the message names it).

    Examples
    --------
    >>> b = Body(hind_ratio=1.5)
    >>> b.system().leg(3).length, b.system().leg(3).hip
    (1.5, (-1.0, -1.0, 3.141592653589793))
    """

    aspect: float = 1.0
    hind_ratio: float = 1.0
    hip_angle: float = 0.0
    half_length: float = 1.0
    front_length: float = 1.0
    swing: float = math.pi / 2

    _RANGES = {
        "aspect": (0.05, 20.0, "[0.05, 20]"),
        "hind_ratio": (0.05, 20.0, "[0.05, 20]"),
        "hip_angle": (-math.pi / 2, math.pi / 2, "(-pi/2, pi/2)"),
        "half_length": (0.0, math.inf, "(0, inf)"),
        "front_length": (0.0, math.inf, "(0, inf)"),
        "swing": (0.0, math.pi, "(0, pi)"),
    }

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            try:
                x = float(v)
            except (TypeError, ValueError):
                raise InputRangeError(f"Body.{f.name} must be a number; got {v!r}") from None
            lo, hi, text = self._RANGES[f.name]
            closed = f.name in ("aspect", "hind_ratio")
            inside = (lo <= x <= hi) if closed else (lo < x < hi)
            if not (math.isfinite(x) and inside):
                raise InputRangeError(
                    f"Body.{f.name} = {v!r} is outside its range {text}; choose a value inside it."
                )
            object.__setattr__(self, f.name, x)

    def hips(self) -> tuple:
        """The hip frames ``(h_x, h_y, phi)``: front-right, front-left, rear-left, rear-right."""
        hy = self.half_length
        hx, p = self.aspect * hy, self.hip_angle
        return ((hx, hy, p), (-hx, hy, math.pi - p), (-hx, -hy, math.pi + p), (hx, -hy, -p))

    def lengths(self) -> tuple:
        """Leg lengths ``(L_1, L_2, L_3, L_4)``."""
        f, h = self.front_length, self.front_length * self.hind_ratio
        return (f, f, h, h)

    def system(self) -> System:
        """This body as a :func:`~geogait.mechanics.systems.sprawled_quadruped` (a new system each call)."""
        name = (f"body(aspect={self.aspect:g}, hind_ratio={self.hind_ratio:g}, "
                f"hip_angle={self.hip_angle:g})")
        return sprawled_quadruped(self.hips(), self.lengths(), (-self.swing, self.swing), name)


def _box(window, t0, tpi, sigma, u1=None, u2=None):
    """Feasible interval of one subgait's free input, the other held fixed (or None if empty).

    With ``u2`` fixed the free input is ``u1``; with ``u1`` fixed it is ``u2``.  The stance
    ends ``s0 = u1 t0 + sigma u2`` and ``spi = -u1 tpi + sigma u2`` must lie in ``window``.
    """
    lo, hi = window
    if u1 is None:
        b = sigma * u2
        cand = [((lo - b) / t0, (hi - b) / t0), ((b - hi) / tpi, (b - lo) / tpi)]
    else:
        cand = [((lo - u1 * t0) / sigma, (hi - u1 * t0) / sigma),
                ((lo + u1 * tpi) / sigma, (hi + u1 * tpi) / sigma)]
    a = max([-1.0] + [c[0] for c in cand])
    b = min([1.0] + [c[1] for c in cand])
    return (a, b) if a <= b else None


class GaitEvaluator:
    """Exact per-cycle displacements of one gait of one system, over arrays of inputs.

    Builds the two reference shapes and level curves once (the library's reference finder
    :data:`~geogait.gaits.subgaits.REFERENCE_NEAR`, or the same search done by
    ``geogait.mechanics.walk``), then evaluates the stance ends of paper eq. 13-14 on the level
    curves and the closed-form holonomy, vectorised, and composes the two subgaits on SE(2).

    Parameters
    ----------
    system : System
    gait : {"trot", "bound", "pace"}
    t0, tpi, sigma : float
        Path lengths (``> 0``) and slide unit.
    alpha_star : pair of arrays shaped (2,), optional
        Reference shapes; found by the library's rule by default.
    method : {"fast", "library"}

    Attributes
    ----------
    alpha_star : tuple of two arrays, shape (2,)
    windows : tuple of two (lo, hi)
        Arc lengths from ``alpha_star`` within which each stance path must stay, clipped to
        ``+-reach``.
    reach : float
        The longest arc from ``alpha_star`` that any metric evaluates,
        ``max(max(t0, tpi) + sigma, 2 t0)``.
    fallbacks : int
        How many level curves the fast method handed to the library.

    Raises
    ------
    UnknownNameError, InputRangeError, LevelSetError, SingularShapeError

    Examples
    --------
    >>> ev = GaitEvaluator(Body().system(), "trot")
    >>> z, ok = ev.net([1.0, -1.0], [1.0, 1.0], 0.0, 0.0)
    >>> (z.round(6) + 0.0).tolist(), ok.tolist()   # forward and right-displacing trots
    ([[0.0, 1.734284, 0.0], [0.488595, 0.0, 0.0]], [True, True])
    """

    def __init__(self, system, gait="trot", t0=T0[0], tpi=T0[1], sigma=SIGMA, alpha_star=None,
                 method="fast"):
        if gait not in GAIT_PAIRS:
            raise UnknownNameError(f"unknown gait {gait!r}; choose one of {sorted(GAIT_PAIRS)}")
        if method not in METHODS:
            raise InputRangeError(f"method must be one of {METHODS}; got {method!r}")
        self.t0, self.tpi, self.sigma = (float(finite(v, n)) for v, n in
                                         ((t0, "t0"), (tpi, "tpi"), (sigma, "sigma")))
        if not (self.t0 > 0 and self.tpi > 0 and self.sigma > 0):
            raise InputRangeError(
                f"t0, tpi and sigma must be positive; got {self.t0:g}, {self.tpi:g}, "
                f"{self.sigma:g}"
            )
        self.system, self.gait, self.method, self.fallbacks = system, gait, method, 0
        # Longest arc from alpha* any metric evaluates: the inputs' reach and twice t0
        # (the flow-time search); windows are clipped to it.
        self.reach = max(max(self.t0, self.tpi) + self.sigma, 2.0 * self.t0)
        self.stances = tuple(system.stance(*p) for p in GAIT_PAIRS[gait])
        refs, curves = [], []
        for k, st in enumerate(self.stances):
            _, near, level_of = REFERENCE_NEAR[gait][k]
            # the bound's finder starts off the zero set, on the level through ``level_of``;
            # the shape it finds there is ``level_of`` itself (gaits.default_reference)
            near = near if level_of is None else level_of
            fixed = alpha_star[k] if alpha_star is not None else None
            a, c = self._curve(st, near, fixed)
            refs.append(np.asarray(a, dtype=float))
            curves.append(c)
        self.alpha_star, self.curves = tuple(refs), tuple(curves)
        self.windows = tuple((max(float(c.window[0]), -self.reach),
                              min(float(c.window[1]), self.reach)) for c in curves)

    def _curve(self, st, near, fixed):
        if self.method == "fast":
            try:
                if fixed is not None:
                    a = np.asarray(finite(fixed, "alpha_star"), dtype=float)
                    return a, _fastcurve.FastLevelCurve(st, a, self.reach)
                return _fastcurve.reference_and_curve(st, near, reach=self.reach)
            except _fastcurve.NeedsLibrary:
                self.fallbacks += 1
        a = (np.asarray(finite(fixed, "alpha_star"), dtype=float) if fixed is not None
             else st.reference_point(near=near))
        return a, st.level_set(a)

    def subgait(self, k: int, u1, u2, t0=None, tpi=None):
        """Displacements of subgait ``k`` (0 or 1) over inputs ``u1, u2`` (broadcast).

        Returns
        -------
        z : array, shape (..., 3)
            NaN where the stance path leaves the window.
        ok : array of bool, shape (...)
        """
        t0 = self.t0 if t0 is None else t0
        tpi = self.tpi if tpi is None else tpi
        u1, u2 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(u2, float))
        s0, spi = np.broadcast_arrays(*stance_arc(u1, u2, t0, tpi, self.sigma))
        lo, hi = self.windows[k]
        ok = (np.minimum(s0, spi) >= lo - _EDGE) & (np.maximum(s0, spi) <= hi + _EDGE)
        c = self.curves[k]
        if isinstance(c, _fastcurve.FastLevelCurve):
            z = c.displacement(s0, spi)
        else:
            ends = c(np.stack([s0, spi]))
            z = self.stances[k].stance_displacement(ends[0], ends[1], check=False)
        return np.where(ok[..., None], z, np.nan), ok

    def net(self, u1a, u1b, u2a, u2b, tpi=(None, None)):
        """Net displacement per cycle ``z_a * z_b`` over broadcast inputs.

        Parameters
        ----------
        u1a, u1b, u2a, u2b : arrays, broadcastable
        tpi : pair
            Per-subgait ``tpi`` (None: the evaluator's).

        Returns
        -------
        z : array, shape (..., 3)
            NaN where either stance path leaves its window.
        ok : array of bool, shape (...)
        """
        u1a, u1b, u2a, u2b = np.broadcast_arrays(*(np.asarray(v, float)
                                                   for v in (u1a, u1b, u2a, u2b)))
        za, oka = self._distinct(0, u1a, u2a, tpi[0])
        zb, okb = self._distinct(1, u1b, u2b, tpi[1])
        ok = oka & okb
        z = se2.compose(np.where(ok[..., None], za, 0.0), np.where(ok[..., None], zb, 0.0))
        return np.where(ok[..., None], z, np.nan), ok

    def _distinct(self, k, u1, u2, tpi):
        """:meth:`subgait` over the distinct input pairs only, then spread back.

        On a grid over a square each subgait sees one input per row or column, so this
        evaluates ``n`` stance paths instead of ``n^2``.
        """
        if u1.size <= 1:
            return self.subgait(k, u1, u2, tpi=tpi)
        key = u1.ravel() + 1j * u2.ravel()  # one complex key per pair: a fast 1-D unique
        uniq, inv = np.unique(key, return_inverse=True)
        if uniq.size > 0.7 * key.size:
            return self.subgait(k, u1, u2, tpi=tpi)
        z, ok = self.subgait(k, uniq.real, uniq.imag, tpi=tpi)
        inv = inv.ravel()
        return z[inv].reshape(u1.shape + (3,)), ok[inv].reshape(u1.shape)

    def scaling_box(self, u2=(0.0, 0.0)):
        """Feasible ``(u1_a, u1_b)`` at fixed slides: ``((lo_a, hi_a), (lo_b, hi_b))`` or None."""
        b = [_box(w, self.t0, self.tpi, self.sigma, u2=v) for w, v in zip(self.windows, u2)]
        return None if None in b else tuple(b)

    def sliding_box(self, u1=(1.0, 1.0)):
        """Feasible ``(u2_a, u2_b)`` at fixed scalings: ``((lo_a, hi_a), (lo_b, hi_b))`` or None."""
        b = [_box(w, self.t0, self.tpi, self.sigma, u1=v) for w, v in zip(self.windows, u1)]
        return None if None in b else tuple(b)


@dataclass
class _Objective:
    """One maximisation: ``value(z)`` over parameters ``p (m, d)`` mapped to inputs ``embed(p)``.

    ``lo, hi``: the parameter box; ``x, best``: the best point so far; ``width``: the
    current zoom half-width per parameter.
    """

    value: object
    embed: object
    lo: np.ndarray
    hi: np.ndarray
    x: np.ndarray = None
    best: float = -math.inf
    width: np.ndarray = None


def _local_maxima(v, shape, k):
    """Indices of up to ``k`` largest local maxima of samples ``v`` (ties: lowest index first).

    ``shape`` is ``(n, n)`` for a grid (8 neighbours, none beyond the edges) or ``(n,)`` for
    samples round a circle (2 neighbours, periodic).
    """
    w = np.where(np.isfinite(v), v, -np.inf).reshape(shape)
    peak = np.isfinite(w)
    if len(shape) == 1:
        peak &= (w >= np.roll(w, 1)) & (w >= np.roll(w, -1))
    else:
        pad = np.pad(w, 1, constant_values=-np.inf)
        n0, n1 = shape
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                if i or j:
                    peak &= w >= pad[1 + i:1 + i + n0, 1 + j:1 + j + n1]
    idx = np.flatnonzero(peak.ravel())
    if idx.size == 0:
        finite = np.flatnonzero(np.isfinite(v))
        return finite[np.argsort(-v[finite], kind="stable")][:1]
    return idx[np.argsort(-w.ravel()[idx], kind="stable")][:k]


def _search(ev, objectives, samples):
    """Maximise every objective: its best sampled local maxima, then batched zoom levels.

    ``samples[i]`` is the objective's ``(P, h, shape)``: starting parameters ``(m_i, d)``,
    their spacing ``(d,)`` and the sampling's shape (see :func:`_local_maxima`);
    ``(None, None, None)``: nothing feasible.  Objectives that share one ``P`` and one
    ``embed`` share its evaluation.  Up to :data:`_CANDIDATES` largest local maxima of the
    samples whose value is within 1 % of the samples' range of the best are refined (so that
    two separate maxima of nearly equal sampled value cannot hide the better one), each by
    zoom levels: the grid of ``n`` points per axis spanning
    ``x +- width`` (clipped to the box, repeated points dropped), keeping its best point if
    better, then ``width / shrink`` (:data:`_ZOOM`).  Each stage (the samples, then each
    zoom level of every candidate) is one vectorised call of :meth:`GaitEvaluator.net`.
    Within a stage ties go to the first point; between the refined candidates, values
    within :data:`_TIE` are a tie won by the lexicographically smallest input.  So the search
    is deterministic, and the fast and the library level curves (whose values differ by
    about 1e-11) choose the same one of two mirror-image optima.
    """
    def run(blocks):
        U = np.concatenate([embed(P) for embed, P in blocks])
        Z = ev.net(U[:, 0], U[:, 1], U[:, 2], U[:, 3])[0]
        return np.split(Z, np.cumsum([len(P) for _, P in blocks])[:-1])

    unique = {}
    for ob, (P, h, shape) in zip(objectives, samples):
        if P is not None:
            unique.setdefault((id(ob.embed), id(P)), (ob.embed, P))
    keys = list(unique)
    Zs = dict(zip(keys, run([unique[k] for k in keys]))) if keys else {}
    cands = []  # [objective, x, best, width]
    for ob, (P, h, shape) in zip(objectives, samples):
        if P is None:
            continue
        v = ob.value(Zs[(id(ob.embed), id(P))])
        if np.any(np.isfinite(v)):
            top = _local_maxima(v, shape, _CANDIDATES)
            spread = np.nanmax(v) - np.nanmin(v)
            for k in top[v[top] >= v[top[0]] - _NEAR_TIE * spread]:
                cands.append([ob, P[k].astype(float), float(v[k]), np.asarray(h, float)])
    n, levels, shrink = _ZOOM
    base = np.linspace(-1.0, 1.0, n)
    for _ in range(levels):
        if not cands:
            break
        blocks = []
        for ob, x, _, width in cands:
            ax = np.clip(x[:, None] + width[:, None] * base, ob.lo[:, None], ob.hi[:, None])
            axes = [a[np.r_[True, a[1:] > a[:-1]]] for a in ax]   # drop clipped repeats
            blocks.append((ob.embed, np.stack(np.meshgrid(*axes, indexing="ij"), -1)
                           .reshape(-1, x.size)))
        for c, (_, P), Z in zip(cands, blocks, run(blocks)):
            v = c[0].value(Z)
            if np.any(np.isfinite(v)):
                k = int(np.nanargmax(v))
                if v[k] > c[2]:
                    c[1], c[2] = P[k], float(v[k])
            c[3] = c[3] / shrink
    for ob, x, best, _ in cands:
        tie = _TIE * max(1.0, abs(best))
        if best > ob.best + tie or (best >= ob.best - tie and tuple(x) < tuple(ob.x)):
            ob.x, ob.best = x, best


def _square(box, n):
    """``n x n`` grid over ``box``, its spacing and shape, or Nones for an empty box."""
    if box is None:
        return None, None, None
    ax = [np.linspace(lo, hi, n) for lo, hi in box]
    P = np.stack(np.meshgrid(*ax, indexing="ij"), -1).reshape(-1, 2)
    return P, np.array([hi - lo for lo, hi in box]) / (n - 1), (n, n)


def _result(ob):
    """``(value, point)`` of a finished objective (NaN when it had no feasible input)."""
    if ob.x is None:
        return math.nan, (math.nan,) * 2
    return ob.best, tuple(float(v) for v in ob.x)


@dataclass(frozen=True)
class Mobility:
    """Mobility metrics of one body and one gait; see :func:`metrics` for the definitions.

    Every length is in the body's length unit per gait cycle, every angle in radians per
    cycle.  ``*_u1`` / ``*_u2`` give the inputs where each optimum is reached.  NaN marks a
    metric with no feasible input.  Pairs ``(a, b)`` refer to the gait's first and second
    subgait (e.g. S13 and S24 for the trot).
    """

    gait: str
    method: str
    fallbacks: int
    t0: float
    tpi: float
    sigma: float
    alpha_star: tuple
    windows: tuple
    scaling_box: tuple
    sliding_box: tuple
    forward: float
    forward_u1: tuple
    backward: float
    backward_u1: tuple
    right: float
    right_u1: tuple
    left: float
    left_u1: tuple
    radii: tuple
    max_abs_y: tuple
    max_abs_x: tuple
    anisotropy: tuple
    u1_steer: tuple
    steer_left: float
    steer_left_u2: tuple
    steer_right: float
    steer_right_u2: tuple
    steering_authority: float
    turning_radius: float
    turning_radius_u2: tuple
    z_forward: tuple
    limb_ratio: tuple
    theta_equal: tuple
    pure_tpi: tuple
    pure_ratio: tuple
    pure_ratio_half: tuple
    theta_claim: tuple
    z_forward_pure: tuple

    def as_dict(self, strict: bool = False) -> dict:
        """Plain nested lists and floats (tuples become lists), for JSON.

        With ``strict``, NaN becomes None and +-inf the strings ``"inf"`` / ``"-inf"``, so
        that ``json.dumps(..., allow_nan=False)`` accepts the result.

        >>> d = metrics(gait="trot", grid=5, n_delta=8).as_dict(strict=True)
        >>> d["gait"], d["forward_u1"], d["turning_radius"] < 0
        ('trot', [1.0, 1.0], True)
        """
        def plain(v):
            if isinstance(v, (tuple, list, np.ndarray)):
                return [plain(x) for x in v]
            x = float(v)
            if strict and not math.isfinite(x):
                return None if math.isnan(x) else ("inf" if x > 0 else "-inf")
            return x
        return {k: (v if k in ("gait", "method") else
                    int(v) if k == "fallbacks" else plain(v)) for k, v in asdict(self).items()}


def _pure_tpi(ev, k, strides):
    """Per stride ``t`` in ``strides``: the ``tpi`` that makes subgait ``k`` turn by 0, or NaN.

    The stance runs from ``s0 = t`` to ``spi = -tpi`` (``u2 = 0``); its rotation is
    ``psi(alpha_0) - psi(alpha_pi)`` (``psi`` the direction of the inter-foot vector), with
    derivative ``d theta / d tpi = -theta_panel(alpha_pi)``.  ``tpi`` is sampled at 41
    points of ``(0.05 t, min(2 t, -lo)]`` (``lo`` the window's lower edge), the sign change
    closest to ``tpi = t`` is kept, and Newton's method safeguarded by bisection inside that
    bracket converges to the rounding of the rotation (about ``1e-13`` in arc length).  A
    subgait that does not turn at any sampled ``tpi`` (``|theta| <=``
    :data:`~geogait.tolerances.ROTATION_ZERO`, the pace's) has no such ``tpi``: NaN.
    """
    lo, hi = ev.windows[k]
    t = np.asarray(strides, dtype=float)
    pair = ev.stances[k].kernel

    def theta(tpi):
        return ev.subgait(k, 1.0, 0.0, t0=t[:, None], tpi=tpi)[0][..., 2]

    top = np.minimum(2.0 * t, -lo)
    good = (t <= hi + _EDGE) & (top > 0.05 * t)
    g = np.linspace(0.05 * t, np.where(good, top, t), 41, axis=-1)
    th = theta(g)
    a, b, fa = np.full(t.shape, np.nan), np.full(t.shape, np.nan), np.full(t.shape, np.nan)
    for i in range(t.size):
        ch = np.nonzero(np.sign(th[i, :-1]) * np.sign(th[i, 1:]) <= 0)[0]
        turns = np.max(np.abs(th[i])) > ROTATION_ZERO   # else every tpi is pure: no ratio
        if good[i] and ch.size and turns:
            j = ch[np.argmin(np.abs(g[i, ch] - t[i]))]
            a[i], b[i], fa[i] = g[i, j], g[i, j + 1], th[i, j]
    found = np.isfinite(a)
    if not np.any(found):
        return tuple(np.full(t.shape, np.nan))
    a, b, fa = np.where(found, a, 1.0), np.where(found, b, 1.0), np.where(found, fa, 1.0)
    x, active = 0.5 * (a + b), found.copy()
    for _ in range(60):
        f = theta(x[:, None])[:, 0]
        same = np.sign(f) == np.sign(fa)
        a, fa = np.where(same, x, a), np.where(same, f, fa)
        b = np.where(same, b, x)
        with np.errstate(divide="ignore", invalid="ignore"):  # a zero panel: bisect
            step = f / -pair.theta_panel(ev.curves[k](-x))
        new = x - step
        conv = (np.abs(step) <= 4e-15 * np.maximum(1.0, np.abs(x))) | (f == 0)
        ok = conv | (np.isfinite(new) & (new >= np.minimum(a, b)) & (new <= np.maximum(a, b)))
        new = np.where(ok, new, 0.5 * (a + b))
        x = np.where(active, np.where(f == 0, x, new), x)
        active &= ~conv
        if not np.any(active):
            break
    return tuple(float(v) if ok else math.nan for v, ok in zip(x, found))


def check_settings(gait: str = "trot", *, t0: float = T0[0], tpi: float = T0[1],
                   sigma: float = SIGMA, grid: int = 41, radii=RADII, n_delta: int = 360,
                   u1_steer=(1.0, 1.0), method: str = "fast") -> dict:
    """Check the settings of :func:`metrics` and return them as plain Python values.

    Raises
    ------
    UnknownNameError
        ``gait`` is not a two-beat gait.
    InputRangeError
        Any other setting outside its range (the message names it).

    Examples
    --------
    >>> check_settings(grid=21)["grid"]
    21
    """
    if gait not in GAIT_PAIRS:
        raise UnknownNameError(f"unknown gait {gait!r}; choose one of {sorted(GAIT_PAIRS)}")
    if method not in METHODS:
        raise InputRangeError(f"method must be one of {METHODS}; got {method!r}")
    try:
        t0, tpi, sigma = (float(v) for v in (t0, tpi, sigma))
    except (TypeError, ValueError):
        raise InputRangeError(f"t0, tpi and sigma must be numbers; got {t0!r}, {tpi!r}, "
                              f"{sigma!r}") from None
    if not all(math.isfinite(v) and v > 0 for v in (t0, tpi, sigma)):
        raise InputRangeError(
            f"t0, tpi and sigma must be positive; got {t0:g}, {tpi:g}, {sigma:g}"
        )
    if not isinstance(grid, (int, np.integer)) or grid < 3:
        raise InputRangeError(f"grid must be an integer >= 3; got {grid!r}")
    if not isinstance(n_delta, (int, np.integer)) or n_delta < 8:
        raise InputRangeError(f"n_delta must be an integer >= 8; got {n_delta!r}")
    radii = tuple(float(a) for a in np.atleast_1d(finite(radii, "radii")))
    if not radii or not all(0 < a <= 1 for a in radii):
        raise InputRangeError(f"radii must lie in (0, 1]; got {radii}")
    u1s = finite(u1_steer, "u1_steer").astype(float)
    if u1s.shape != (2,) or np.any(np.abs(u1s) > 1):
        raise InputRangeError(f"u1_steer must be a pair in [-1, 1]; got {u1_steer!r}")
    return {"t0": t0, "tpi": tpi, "sigma": sigma, "grid": int(grid), "radii": radii,
            "n_delta": int(n_delta), "u1_steer": tuple(float(v) for v in u1s),
            "method": method}


def metrics(system=None, gait: str = "trot", *, t0: float = T0[0], tpi: float = T0[1],
            sigma: float = SIGMA, grid: int = 41, radii=RADII, n_delta: int = 360,
            u1_steer=(1.0, 1.0), alpha_star=None, method: str = "fast") -> Mobility:
    r"""Mobility metrics of one body and one gait.

    All inputs lie in ``[-1, 1]`` and only inputs whose stance paths fit the swing window
    count.  The per-cycle displacement is the exact SE(2) product ``z = z_a * z_b`` of the
    two subgaits (conventions C7), in the body frame at the start of the cycle; each
    subgait's stance runs from ``Phi^(u1 t0 + sigma u2)(alpha*)`` to
    ``Phi^(-u1 tpi + sigma u2)(alpha*)`` (paper eq. 13-14).

    * ``forward``, ``backward``, ``right``, ``left``: the largest ``z_y``, ``-z_y``, ``z_x``,
      ``-z_x`` over the scaling square ``(u1_a, u1_b)`` with both slides 0 (the paper's
      speed and course control, Fig. 6a).
    * ``anisotropy[i]``: on the circle of direction gains of radius ``radii[i]`` (paper eq. 15,
      slides 0), ``max_delta |z_y| / max_delta |z_x|`` (``max_abs_y[i] / max_abs_x[i]``);
      ``n_delta`` samples then zoom.  NaN unless the whole circle is feasible; ``inf`` when
      the gait does not move sideways at all (``max |z_x| <=``
      :data:`~geogait.tolerances.TRANSLATION_ZERO`, the pace).
    * ``steer_left``, ``steer_right``: the largest ``z_theta`` and ``-z_theta`` over the
      sliding square ``(u2_a, u2_b)`` at the scalings ``u1_steer`` (the forward gait
      ``(1, 1)`` by default, Fig. 6d); ``steering_authority`` is the larger.
    * ``turning_radius``: the signed paper eq. 16 radius of smallest magnitude over that square
      (``inf`` if no input turns).
    * ``z_forward``: the displacement of the gait at ``u1 = (1, 1)``, slides 0.
    * Pure translation: for each subgait ``k``, ``theta_equal[k]`` is its rotation at
      ``u1 = 1, u2 = 0`` with the given ``(t0, tpi)``; ``pure_tpi[k]`` is the ``tpi`` that
      makes that rotation exactly 0 with ``t0`` fixed (root closest to ``tpi = t0``; NaN for a
      subgait that turns at no ``tpi``, as the pace's), and
      ``pure_ratio[k] = t0 / pure_tpi[k]``; ``pure_ratio_half[k]`` is the same ratio at half
      the stride (``t0 / 2``).  ``limb_ratio[k] = L_j / L_i`` for the pair ``S_ij``; the
      paper's reading "scale ``(t0, tpi)`` by the limb-length ratio" is
      ``t0 / tpi = limb_ratio``, and ``theta_claim[k]`` is the subgait rotation with that
      ``tpi = t0 / limb_ratio``.  ``z_forward_pure`` is the forward gait with the pure flow
      times of both subgaits.

    Parameters
    ----------
    system : System or Body, optional
        The fiducial rigid quadruped by default.
    gait : {"trot", "bound", "pace"}
    t0, tpi, sigma : float
        Path lengths and slide unit (positive).
    grid : int
        Grid points per axis of each searched square (>= 3).
    radii : sequence of float
        Circle radii in ``(0, 1]``.
    n_delta : int
        Samples per circle (>= 8).
    u1_steer : pair of float
        Scalings of the sliding square, in ``[-1, 1]``.
    alpha_star : pair of arrays shaped (2,), optional
    method : {"fast", "library"}

    Returns
    -------
    Mobility

    Raises
    ------
    InputRangeError, UnknownNameError
        Bad arguments.
    LevelSetError, SingularShapeError
        The reference finder fails for this body (no theta-panel zero in the window, ...).

    Notes
    -----
    Accuracy: each optimum to about ``1e-12`` (grid, then zoom to an input step of about
    ``1.5e-6``); the flow times to about ``1e-13`` in arc length; the displacements
    themselves to about ``1e-11`` (level curves) -- see the module docstring.

    Examples
    --------
    >>> m = metrics(Body(hind_ratio=1.5), "trot")
    >>> round(m.pure_ratio[0], 4), m.limb_ratio[0]     # needed t0/tpi vs the limb ratio
    (1.1703, 1.5)
    """
    if isinstance(system, Body):
        system = system.system()
    elif system is None:
        system = Body().system()
    elif not isinstance(system, System):
        raise InputRangeError(f"system must be a System or a Body; got {type(system).__name__}")
    kw = check_settings(gait, t0=t0, tpi=tpi, sigma=sigma, grid=grid, radii=radii,
                        n_delta=n_delta, u1_steer=u1_steer, method=method)
    grid, n_delta, radii = kw["grid"], kw["n_delta"], kw["radii"]
    u1s = np.array(kw["u1_steer"])
    ev = GaitEvaluator(system, gait, t0, tpi, sigma, alpha_star, method)
    t0, tpi = ev.t0, ev.tpi

    # one batched search: the scaling square (slides 0), the circles of gains, the sliding
    # square at u1_steer; objectives are maximised, minima as maxima of the negative
    sbox, lbox = ev.scaling_box(), ev.sliding_box(tuple(u1s))

    def zero(P):
        return np.zeros(len(P))

    def on_scaling(P):
        return np.stack([P[:, 0], P[:, 1], zero(P), zero(P)], -1)

    def on_sliding(P):
        return np.stack([np.full(len(P), u1s[0]), np.full(len(P), u1s[1]), P[:, 0], P[:, 1]], -1)

    def on_circle(a):
        return lambda P: np.stack([a * np.cos(P[:, 0]), a * np.sin(P[:, 0]),
                                   zero(P), zero(P)], -1)

    def neg_radius(z):
        ok = np.all(np.isfinite(z), -1)
        return np.where(ok, -np.abs(turning_radius(np.where(ok[:, None], z, 0.0))), np.nan)

    def box_arrays(b):
        return np.array([v[0] for v in b]), np.array([v[1] for v in b])

    sq_s, sq_l = _square(sbox, grid), _square(lbox, grid)
    obs, samples = [], []
    for c, sign in ((1, 1.0), (1, -1.0), (0, 1.0), (0, -1.0)):
        lo, hi = box_arrays(sbox) if sbox is not None else (None, None)
        obs.append(_Objective(lambda z, c=c, sign=sign: sign * z[:, c], on_scaling, lo, hi))
        samples.append(sq_s)
    delta = np.linspace(0.0, 2 * np.pi, n_delta, endpoint=False)
    circle = (delta[:, None], np.array([2 * np.pi / n_delta]), (n_delta,))
    for a in radii:
        # the whole circle fits iff it lies in the feasible scaling box
        ok = sbox is not None and all(lo <= -a and a <= hi for lo, hi in sbox)
        emb = on_circle(a)
        for c in (1, 0):
            obs.append(_Objective(lambda z, c=c: np.abs(z[:, c]), emb,
                                  np.array([-np.inf]), np.array([np.inf])))
            samples.append(circle if ok else (None, None, None))
    lo, hi = box_arrays(lbox) if lbox is not None else (None, None)
    for value in (lambda z: z[:, 2], lambda z: -z[:, 2], neg_radius):
        obs.append(_Objective(value, on_sliding, lo, hi))
        samples.append(sq_l)
    _search(ev, obs, samples)

    (fwd, fwd_u), (bwd, bwd_u), (rgt, rgt_u), (lft, lft_u) = (_result(o) for o in obs[:4])
    circ = [_result(o)[0] for o in obs[4:4 + 2 * len(radii)]]
    ys, xs = circ[0::2], circ[1::2]
    ratios = [math.nan if math.isnan(x) or math.isnan(y) else
              y / x if x > TRANSLATION_ZERO else math.inf for y, x in zip(ys, xs)]
    (sl, sl_u), (sr, sr_u), (nr, nr_u) = (_result(o) for o in obs[-3:])
    authority = max(sl, sr) if not (math.isnan(sl) or math.isnan(sr)) else math.nan
    if math.isnan(nr):   # no finite radius on a feasible square: no input turns at all
        radius = math.nan if math.isnan(authority) else math.inf
    elif not math.isfinite(nr):
        radius = math.inf
    else:
        radius = float(turning_radius(ev.net(u1s[0], u1s[1], nr_u[0], nr_u[1])[0]))

    z_fwd = ev.net(1.0, 1.0, 0.0, 0.0)[0]

    # pure translation: flow times with zero subgait rotation
    limb = tuple(st.legs[1].length / st.legs[0].length for st in ev.stances)
    th_eq = tuple(float(ev.subgait(k, 1.0, 0.0)[0][2]) for k in range(2))
    roots = [_pure_tpi(ev, k, (t0, 0.5 * t0)) for k in range(2)]
    p_tpi, half = tuple(r[0] for r in roots), tuple(r[1] for r in roots)
    p_ratio = tuple(t0 / v if v > 0 else math.nan for v in p_tpi)
    p_half = tuple(0.5 * t0 / v if v > 0 else math.nan for v in half)
    th_claim = tuple(float(ev.subgait(k, 1.0, 0.0, tpi=t0 / limb[k])[0][2]) for k in range(2))
    if all(math.isfinite(v) for v in p_tpi):
        z_pure = ev.net(1.0, 1.0, 0.0, 0.0, tpi=p_tpi)[0]
    else:
        z_pure = np.full(3, np.nan)

    def tup(v):
        return tuple(float(x) for x in np.ravel(v))

    return Mobility(
        gait=gait, method=method, fallbacks=ev.fallbacks, t0=t0, tpi=tpi, sigma=ev.sigma,
        alpha_star=tuple(tup(a) for a in ev.alpha_star), windows=ev.windows,
        scaling_box=sbox if sbox is not None else ((math.nan,) * 2,) * 2,
        sliding_box=lbox if lbox is not None else ((math.nan,) * 2,) * 2,
        forward=fwd, forward_u1=tup(fwd_u), backward=bwd, backward_u1=tup(bwd_u),
        right=rgt, right_u1=tup(rgt_u), left=lft, left_u1=tup(lft_u),
        radii=radii, max_abs_y=tup(ys), max_abs_x=tup(xs), anisotropy=tup(ratios),
        u1_steer=tup(u1s), steer_left=sl, steer_left_u2=tup(sl_u), steer_right=sr,
        steer_right_u2=tup(sr_u), steering_authority=authority, turning_radius=radius,
        turning_radius_u2=tup(nr_u), z_forward=tup(z_fwd), limb_ratio=tup(limb),
        theta_equal=th_eq, pure_tpi=p_tpi, pure_ratio=p_ratio, pure_ratio_half=p_half,
        theta_claim=th_claim, z_forward_pure=tup(z_pure),
    )
