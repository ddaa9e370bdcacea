r"""Mobility metrics: what one body can do with one two-beat gait (pure).

The definitions, the search and its accuracy: the book's API page (Other bodies).

>>> m = metrics(gait="trot")
>>> round(m.forward, 6), round(m.right, 6), m.forward_u1
(1.734284, 0.488595, (1.0, 1.0))
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from geogait._arrays import finite
from geogait.errors import InputRangeError
from geogait.gaits import SIGMA, T0, turning_radius
from geogait.mechanics.systems import System
from geogait.mobility.body import Body
from geogait.gaits.pairs import check_gait
from geogait.mobility.evaluator import EDGE, METHODS, GaitEvaluator
from geogait.mobility.extremes import Objective, grid_zoom_maximise, square
from geogait.tolerances import ROTATION_ZERO, TRANSLATION_ZERO

__all__ = ["Mobility", "metrics", "check_settings", "plain", "RADII"]

#: Circle radii of the direction gains (paper eq. 15), as in chapter 06.
RADII = (0.1, 0.4, 0.7)


def plain(v, *, strict: bool = True, floats: bool = False):
    """``v`` as JSON-ready Python: dicts, lists (from tuples and arrays) and leaves.

    With ``floats`` every leaf becomes a ``float``; with ``strict`` a non-finite float
    becomes None (NaN) or ``"inf"`` / ``"-inf"``, so that ``json.dumps(...,
    allow_nan=False)`` accepts it.  Other leaves (str, int, None) pass unchanged.

    >>> plain({"a": (1, float("nan")), "b": [float("-inf"), "x"]})
    {'a': [1, None], 'b': ['-inf', 'x']}
    >>> plain((1, np.float64(2.5)), strict=False, floats=True)
    [1.0, 2.5]
    """
    # issue17: adopt _json.plain
    if isinstance(v, dict):
        return {k: plain(x, strict=strict, floats=floats) for k, x in v.items()}
    if isinstance(v, (tuple, list, np.ndarray)):
        return [plain(x, strict=strict, floats=floats) for x in v]
    if floats:
        v = float(v)
    if strict and isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return v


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
        return {k: (v if k in ("gait", "method") else int(v) if k == "fallbacks" else
                    plain(v, strict=strict, floats=True)) for k, v in asdict(self).items()}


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
    good = (t <= hi + EDGE) & (top > 0.05 * t)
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

    An unknown gait raises :class:`~geogait.errors.UnknownNameError`, any other setting
    outside its range :class:`~geogait.errors.InputRangeError` (the message names it).

    Examples
    --------
    >>> check_settings(grid=21)["grid"]
    21
    """
    check_gait(gait)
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

    All inputs lie in ``[-1, 1]``; only inputs whose stance paths fit the swing window
    count.  The definitions of the metrics: the table and the details on the book's API page
    (Other bodies).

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
    LevelSetError, SingularShapeError
        The reference finder fails for this body (no theta-panel zero in the window, ...).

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

    sq_s, sq_l = square(sbox, grid), square(lbox, grid)
    obs, samples = [], []
    for c, sign in ((1, 1.0), (1, -1.0), (0, 1.0), (0, -1.0)):
        lo, hi = box_arrays(sbox) if sbox is not None else (None, None)
        obs.append(Objective(lambda z, c=c, sign=sign: sign * z[:, c], on_scaling, lo, hi))
        samples.append(sq_s)
    delta = np.linspace(0.0, 2 * np.pi, n_delta, endpoint=False)
    circle = (delta[:, None], np.array([2 * np.pi / n_delta]), (n_delta,))
    for a in radii:
        # the whole circle fits iff it lies in the feasible scaling box
        ok = sbox is not None and all(lo <= -a and a <= hi for lo, hi in sbox)
        emb = on_circle(a)
        for c in (1, 0):
            obs.append(Objective(lambda z, c=c: np.abs(z[:, c]), emb,
                                  np.array([-np.inf]), np.array([np.inf])))
            samples.append(circle if ok else (None, None, None))
    lo, hi = box_arrays(lbox) if lbox is not None else (None, None)
    for value in (lambda z: z[:, 2], lambda z: -z[:, 2], neg_radius):
        obs.append(Objective(value, on_sliding, lo, hi))
        samples.append(sq_l)
    grid_zoom_maximise(lambda U: ev.net(U[:, 0], U[:, 1], U[:, 2], U[:, 3])[0], obs, samples)

    (fwd, fwd_u), (bwd, bwd_u), (rgt, rgt_u), (lft, lft_u) = (o.result() for o in obs[:4])
    circ = [o.result()[0] for o in obs[4:4 + 2 * len(radii)]]
    ys, xs = circ[0::2], circ[1::2]
    ratios = [math.nan if math.isnan(x) or math.isnan(y) else
              y / x if x > TRANSLATION_ZERO else math.inf for y, x in zip(ys, xs)]
    (sl, sl_u), (sr, sr_u), (nr, nr_u) = (o.result() for o in obs[-3:])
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
