r"""Named, reproducible scenarios for recordings and animations (pure: no rerun, no matplotlib).

A :class:`Scenario` bundles one sampled :class:`~geogait.gaits.Trajectory` with the
stance pairs to show in shape space, a title, a markdown description, its parameters
(JSON-able) and the paper panel it reproduces (paper Figs. 2g, 4b, 6b, 6c, 6f).
:mod:`geogait.recording` turns a scenario into a rerun ``.rrd`` file and
:mod:`geogait.plotting.animate` into a browser-only animation; both only draw what
this module and the library computed.

The module also holds the small pure helpers those two need:

* :func:`shape_space` -- contour polylines of ``F`` inside the swing window, traced
  with the library's own level curves (:class:`~geogait.flows.LevelCurve`), and the
  singular shapes in the window;
* :func:`world_geometry` -- body outline, hips, feet and the pinned footholds in the world;
* :func:`stance_paths` -- the stance path of each pair in shape space;
* :func:`growing` -- a growing polyline or point set as flat arrays plus per-step lengths.

Time convention: the gait phase ``tau`` accumulates over cycles, and a recording's
``gait_time`` timeline is ``tau / (2 pi)`` seconds, so one gait cycle lasts one second.

>>> sc = get("forward_trot", smoke=True)
>>> sc.name, sc.figure, [s.name for s in sc.stances]
('forward_trot', 'Fig. 4b', ['S13', 'S24'])
>>> bool(np.allclose(sc.trajectory.pose[-1], net_displacement(sc), atol=1e-9))
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import control, se2
from .errors import GeogaitError, InputRangeError, UnknownLegError
from .flows import LevelCurve, project_to_level
from .gaits import T0, Subgait, Trajectory, TwoBeatGait, composite, subgait_trajectory
from .systems import GAIT_PAIRS, four_bar

__all__ = [
    "Scenario",
    "ShapeSpace",
    "WorldGeometry",
    "SCENARIOS",
    "TITLES",
    "N_PER_CYCLE",
    "SMOKE_PER_CYCLE",
    "get",
    "custom",
    "custom_name",
    "fourbar_gait",
    "forward_trot",
    "speed_control",
    "direction_control",
    "steering_composite",
    "shape_space",
    "world_geometry",
    "stance_paths",
    "growing",
    "gait_seconds",
    "gait_phase",
    "net_displacement",
]

#: Samples per gait cycle of the full scenarios and of the smoke (test) scenarios.
N_PER_CYCLE = 200
SMOKE_PER_CYCLE = 16

#: Scenario name -> (title, paper panel).  Kept apart from the builders so that a
#: listing needs no computation.
TITLES = {
    "fourbar_gait": ("Four-bar S12 subgait on the theta-panel zero contour", "Fig. 2g"),
    "forward_trot": ("Fiducial forward trot, u1 = (1, 1), five cycles", "Fig. 4b"),
    "speed_control": ("Speed control: labelled gaits 1-3, five cycles each", "Fig. 6b"),
    "direction_control": ("Course control: circular scaling gains a = 0.1, 0.4, 0.7", "Fig. 6c"),
    "steering_composite": ("Steering composite: labelled gaits 4-15 in sequence", "Fig. 6f"),
}


@dataclass(frozen=True)
class Scenario:
    """A named trajectory with everything needed to record or animate it.

    Attributes
    ----------
    name : str
        File-name-safe identifier (the recording is ``<name>.rrd``).
    title : str
    description : str
        Markdown: what is shown and how it was built.
    params : dict
        JSON-able parameters that fully determine the trajectory.
    trajectory : Trajectory
    stances : list of StancePair
        The pairs drawn in shape space (one view each).
    figure : str
        The paper panel, e.g. ``"Fig. 4b"`` (``""`` for a custom gait).
    gaits : list of (gait, cycles)
        The gaits run in sequence (a :class:`~geogait.gaits.TwoBeatGait`, or a
        :class:`~geogait.gaits.Subgait` for the four-bar).
    """

    name: str
    title: str
    description: str
    params: dict
    trajectory: Trajectory
    stances: list
    figure: str
    gaits: list = field(default_factory=list)


def net_displacement(sc: Scenario) -> np.ndarray:
    """Net displacement of the scenario's gaits in sequence, ``prod_k z_k^cycles_k``, ``(3,)``."""
    g = se2.identity()
    for gait, cycles in sc.gaits:
        z = gait.net_displacement() if hasattr(gait, "net_displacement") else gait.displacement()
        g = se2.compose(g, se2.power(z, cycles))
    return g


def _n(smoke: bool, n_per_cycle: int | None) -> int:
    if n_per_cycle is not None:
        return int(n_per_cycle)
    return SMOKE_PER_CYCLE if smoke else N_PER_CYCLE


def _inputs_md(gaits) -> str:
    rows = ["| # | gait | u1 | u2 | cycles |", "|---|---|---|---|---|"]
    for k, (g, c) in enumerate(gaits, 1):
        rows.append(
            f"| {k} | {g.name} | ({g.u1[0]:g}, {g.u1[1]:g}) | ({g.u2[0]:g}, {g.u2[1]:g}) | {c} |"
        )
    return "\n".join(rows)


def _two_beat(name: str, gaits: list, n: int, description: str, params: dict, smoke: bool):
    tr = composite(gaits, n_per_cycle=n)
    system = gaits[0][0].system
    stances = [system.stance(*p) for p in gaits[0][0].pairs]
    title, fig = TITLES[name]
    params = {**params, "n_per_cycle": n, "smoke": bool(smoke), "samples": len(tr)}
    return Scenario(name, title, description, params, tr, stances, fig, list(gaits))


def fourbar_gait(smoke: bool = False, cycles: int = 3, n_per_cycle: int | None = None) -> Scenario:
    """The four-bar's translational ``S12`` subgait (Sec. II-D, Fig. 2g).

    The reference shape is the theta-panel zero on the level set through
    ``(0.5, 0.5)``; there the zero contour is the diagonal ``alpha_1 = alpha_2``
    (the theta-panel is skew-symmetric about it), so ``alpha* = (0.5, 0.5)``.  With
    ``t0 = tpi = 0.8`` the stance path stays inside the window ``[-pi/2, pi/2]^2``
    (its level curve never leaves it).

    >>> sc = fourbar_gait(smoke=True)
    >>> sc.params["alpha_star"], sc.params["F_level"]
    ([0.5, 0.5], 15.020660495123)
    """
    n = _n(smoke, n_per_cycle)
    s12 = four_bar().stance(1, 2)
    a_star = s12.reference_point(near=(0.5, 0.5))
    sg = Subgait(s12, a_star, u1=1.0, u2=0.0, t0=T0[0], tpi=T0[1])
    sg.curve.check_arc(sg.s0, sg.spi)  # raises if the stance leaves the window
    tr = subgait_trajectory(sg, cycles, n)
    z = sg.displacement()
    title, fig = TITLES["fourbar_gait"]
    params = {
        "system": "four-bar",
        "pair": "S12",
        "alpha_star": [round(float(v), 12) for v in a_star],
        "F_level": round(float(s12.F(a_star)), 12),
        "t0": T0[0],
        "tpi": T0[1],
        "u1": 1.0,
        "u2": 0.0,
        "cycles": int(cycles),
        "n_per_cycle": n,
        "smoke": bool(smoke),
        "samples": len(tr),
    }
    desc = (
        "The three-link four-bar of Sec. II of Prasad, Hatton and Jayaram (RA-L 2024) with both "
        "feet pinned during the stance (S12) and both lifted during the swing.\n\n"
        f"The reference shape alpha* = ({a_star[0]:.3f}, {a_star[1]:.3f}) lies on the diagonal "
        "alpha_1 = alpha_2, the zero contour of the theta-panel, so the stance path is "
        "symmetric about it and the body has no net turn over a cycle (it turns and turns "
        "back during the stance). The stance flows clockwise along the "
        f"level set F = {s12.F(a_star):.4f} for arc length t0 + tpi = 1.6; the swing "
        "retraces it.\n\n"
        f"Per cycle the body moves by z = ({z[0]:.4f}, {z[1]:.4f}, {z[2]:.1e}) in its own frame "
        f"(exact, closed form), over {cycles} cycles."
    )
    return Scenario("fourbar_gait", title, desc, params, tr, [s12], fig, [(sg, int(cycles))])


def forward_trot(smoke: bool = False, cycles: int = 5, n_per_cycle: int | None = None) -> Scenario:
    """The fiducial forward trot ``u1 = (1, 1)``, ``u2 = 0`` (Sec. III-B, Fig. 4b).

    >>> sc = forward_trot(smoke=True)
    >>> round(float(sc.trajectory.pose[-1, 1]), 6)
    8.671421
    """
    n = _n(smoke, n_per_cycle)
    gait = TwoBeatGait("trot", u1=(1.0, 1.0), u2=(0.0, 0.0))
    z = gait.net_displacement()
    desc = (
        "The fiducial forward trot of Sec. III-B: the diagonal pairs S13 and S24 stand in "
        "turn, each subgait scaled by u1 = 1 with no slide, reference shape at the origin of "
        "each reduced shape space.\n\n"
        f"Per cycle the body moves by z = ({z[0]:.1e}, {z[1]:.6f}, {z[2]:.1e}): straight "
        f"ahead (+y), without turning. {cycles} cycles.\n\n" + _inputs_md([(gait, cycles)])
    )
    params = {"gait": "trot", "u1": [1.0, 1.0], "u2": [0.0, 0.0], "cycles": int(cycles)}
    return _two_beat("forward_trot", [(gait, int(cycles))], n, desc, params, smoke)


def speed_control(smoke: bool = False, n_per_cycle: int | None = None) -> Scenario:
    """Labelled gaits 1-3 (``u1 = (a, a)``, ``a = 0.1, 0.4, 0.7``), five cycles each (Fig. 6b).

    One composite run from the identity: the body keeps its heading and speeds up
    every five cycles, as in the paper's panel.

    >>> sc = speed_control(smoke=True)
    >>> [[float(u) for u in g.u1] for g, _ in sc.gaits]
    [[0.1, 0.1], [0.4, 0.4], [0.7, 0.7]]
    """
    n = _n(smoke, n_per_cycle)
    recs = control.labelled_gaits([1, 2, 3])
    gaits = [(control.gait_from_record(r), int(r["cycles"])) for r in recs]
    steps = [float(g.net_displacement()[1]) for g, _ in gaits]
    desc = (
        "Average-speed control along a fixed course (Sec. IV-A, Fig. 6b): the labelled gaits "
        "1, 2 and 3 scale both trot subgaits equally, u1 = (a, a), which changes the stride "
        "but not the heading (the theta-panels are skew-symmetric).\n\n"
        "One composite run from the identity, five cycles per gait, each gait starting where "
        "the last ended. Forward distance per cycle: "
        + ", ".join(f"gait {k}: {s:.4f}" for k, s in enumerate(steps, 1))
        + ".\n\n"
        + _inputs_md(gaits)
    )
    params = {
        "labels": [1, 2, 3],
        "gaits": [{"u1": list(g.u1), "u2": list(g.u2), "cycles": c} for g, c in gaits],
    }
    return _two_beat("speed_control", gaits, n, desc, params, smoke)


def direction_control(
    smoke: bool = False, gains=(0.1, 0.4, 0.7), n_dirs: int = 8, n_per_cycle: int | None = None
) -> Scenario:
    r"""Course control with circular gains ``u1 = a (cos delta, sin delta)`` (eq. 15, Fig. 6c).

    For each radius ``a`` the run takes one cycle of each gait at
    ``delta = k * 360 / n_dirs`` degrees, in order, as one composite from the identity.
    Each cycle's displacement is one point of the paper's closed contour for that
    ``a``, here laid end to end, so the body draws a closed loop for each ``a``
    with no net turn: reversing both scalings (``delta -> delta + pi``) reverses
    both stances, so ``z(delta + pi) = z(delta)^{-1} = -z(delta)`` and the loop closes.

    >>> sc = direction_control(smoke=True)
    >>> len(sc.gaits), bool(np.abs(sc.trajectory.pose[-1]).max() < 1e-9)
    (24, True)
    """
    n = _n(smoke, n_per_cycle)
    gaits, table = [], []
    for a in gains:
        delta, u = control.direction_gains(float(a), n_dirs)
        for d, uu in zip(delta, u):
            g = TwoBeatGait("trot", u1=tuple(float(v) for v in uu), u2=(0.0, 0.0))
            gaits.append((g, 1))
            table.append(
                {
                    "a": float(a),
                    "delta_deg": round(float(np.degrees(d)), 9),
                    "u1": [float(v) for v in uu],
                }
            )
    desc = (
        "Course control without changing heading (Sec. IV-A, eq. 15, Fig. 6c). The scaling "
        "inputs of the forward trot move on circles u1 = a (cos delta, sin delta) for "
        f"a in {{{', '.join(f'{a:g}' for a in gains)}}}.\n\n"
        f"For each a, one cycle of each gait at delta = 0, {360 // n_dirs}, ..., "
        f"{360 - 360 // n_dirs} degrees, in order, all in one composite run from the identity. "
        "The per-cycle displacements (the points of the paper's closed contours) are laid end "
        "to end, so the body traces one closed loop per gain and returns to its start with its "
        "heading unchanged; the loops are wider than tall because the sprawled legs push "
        "mostly along y (translational anisotropy)."
    )
    params = {
        "gains": [float(a) for a in gains],
        "n_dirs": int(n_dirs),
        "cycles_each": 1,
        "gaits": table,
    }
    return _two_beat("direction_control", gaits, n, desc, params, smoke)


def steering_composite(smoke: bool = False, n_per_cycle: int | None = None) -> Scenario:
    """The Fig. 6f composite: labelled gaits 4-15, three cycles each.

    Built by :func:`geogait.control.steering_composite`.

    >>> sc = steering_composite(smoke=True)
    >>> len(sc.gaits), sc.params["labels"][0], sc.params["labels"][-1]
    (12, 4, 15)
    """
    n = _n(smoke, n_per_cycle if n_per_cycle is not None or smoke else 100)
    tr, recs = control.steering_composite(n_per_cycle=n)
    gaits = [(control.gait_from_record(r), int(r["cycles"])) for r in recs]
    title, fig = TITLES["steering_composite"]
    desc = (
        "Heading control with the sliding inputs (Sec. IV-B, Fig. 6f): the labelled gaits 4-15 "
        "run in sequence, three cycles each. Gaits 4-9 slide the forward trot's stance windows "
        "in opposite directions (u2_13 = -u2_24) to turn; gaits 10-15 do the same for the "
        "right-displacing trot u1 = (-1, 1), with the sign convention of CONVENTIONS section 8.\n\n"
        + _inputs_md(gaits)
    )
    params = {
        "labels": [int(r["label"]) for r in recs],
        "n_per_cycle": n,
        "smoke": bool(smoke),
        "samples": len(tr),
        "gaits": [
            {
                "label": int(r["label"]),
                "u1": list(r["u1"]),
                "u2": list(r["u2"]),
                "cycles": int(r["cycles"]),
            }
            for r in recs
        ],
    }
    stances = [gaits[0][0].system.stance(*p) for p in GAIT_PAIRS["trot"]]
    return Scenario("steering_composite", title, desc, params, tr, stances, fig, gaits)


def custom_name(gait: str, scale, slide, cycles: int) -> str:
    """File-name-safe name of a custom gait run (``-`` becomes ``m``).

    >>> custom_name("trot", (-1, 1), (0, 0.5), 3)
    'trot_u1_m1_1_u2_0_0.5_x3'
    """
    f = lambda v: f"{float(v):g}".replace("-", "m")  # noqa: E731
    return f"{gait}_u1_{f(scale[0])}_{f(scale[1])}_u2_{f(slide[0])}_{f(slide[1])}_x{int(cycles)}"


def custom(
    gait: str = "trot",
    scale=(1.0, 1.0),
    slide=(0.0, 0.0),
    cycles: int = 3,
    smoke: bool = False,
    n_per_cycle: int | None = None,
) -> Scenario:
    """Any two-beat gait of the rigid quadruped given by its inputs.

    Parameters
    ----------
    gait : {"trot", "bound", "pace"}
    scale, slide : pairs of float
        ``u1`` and ``u2`` of the two subgaits, each in ``[-1, 1]``.
    cycles : int

    Raises
    ------
    UnknownLegError, InputRangeError, SwingLimitError

    >>> sc = custom("trot", (-1, 1), (0, 0), 2, smoke=True)
    >>> sc.name, round(float(sc.trajectory.pose[-1, 0]), 6)
    ('trot_u1_m1_1_u2_0_0_x2', 0.977189)
    """
    if int(cycles) < 1:
        raise InputRangeError(f"cycles must be at least 1; got {cycles}")
    n = _n(smoke, n_per_cycle)
    g = TwoBeatGait(gait, u1=tuple(scale), u2=tuple(slide))
    z = g.net_displacement()
    name = custom_name(gait, scale, slide, cycles)
    title = f"Custom {g.label}: u1 = ({g.u1[0]:g}, {g.u1[1]:g}), u2 = ({g.u2[0]:g}, {g.u2[1]:g})"
    desc = (
        f"A {gait} ({g.label}) of the rigid quadruped with the inputs below, {cycles} cycles.\n\n"
        f"Per cycle the body moves by z = ({z[0]:.6f}, {z[1]:.6f}, {z[2]:.6f}) in its own frame "
        f"(turning radius {g.turning_radius():.4g}).\n\n" + _inputs_md([(g, int(cycles))])
    )
    tr = composite([(g, int(cycles))], n_per_cycle=n)
    params = {
        "gait": gait,
        "u1": list(g.u1),
        "u2": list(g.u2),
        "cycles": int(cycles),
        "n_per_cycle": n,
        "smoke": bool(smoke),
        "samples": len(tr),
    }
    stances = [g.system.stance(*p) for p in g.pairs]
    return Scenario(name, title, desc, params, tr, stances, "", [(g, int(cycles))])


#: Scenario name -> builder ``f(smoke=False) -> Scenario``.
SCENARIOS = {
    "fourbar_gait": fourbar_gait,
    "forward_trot": forward_trot,
    "speed_control": speed_control,
    "direction_control": direction_control,
    "steering_composite": steering_composite,
}


def get(name: str, smoke: bool = False) -> Scenario:
    """Build the scenario ``name``; ``smoke=True`` samples 16 points per cycle instead of 200.

    Raises
    ------
    UnknownLegError
        For an unknown name; the message lists the valid ones.

    >>> get("no_such_thing")
    Traceback (most recent call last):
    ...
    geogait.errors.UnknownLegError: unknown scenario 'no_such_thing'; choose one of \
direction_control, forward_trot, fourbar_gait, speed_control, steering_composite
    """
    if name not in SCENARIOS:
        raise UnknownLegError(
            f"unknown scenario {name!r}; choose one of {', '.join(sorted(SCENARIOS))}"
        )
    return SCENARIOS[name](smoke=smoke)


def gait_seconds(tau) -> np.ndarray:
    """The ``gait_time`` timeline: accumulated phase ``tau (n,)`` in seconds, one cycle = 1 s.

    >>> gait_seconds([0.0, np.pi, 4 * np.pi]).tolist()
    [0.0, 0.5, 2.0]
    """
    return np.asarray(tau, float) / (2 * np.pi)


def gait_phase(tau) -> np.ndarray:
    """The phase in the cycle, ``tau mod 2 pi`` in ``[0, 2 pi)``, of accumulated ``tau (n,)``.

    A phase within 1e-9 of ``2 pi`` (rounding at a cycle boundary of an accumulated
    ``tau``) is returned as 0, the start of the next cycle, where it belongs.

    >>> gait_phase([0.0, 3 * np.pi, 30 * np.pi - 1e-14]).round(12).tolist()
    [0.0, 3.14159265359, 0.0]
    """
    ph = np.mod(np.asarray(tau, float), 2 * np.pi)
    return np.where(ph > 2 * np.pi - 1e-9, 0.0, ph)


# ---------------------------------------------------------------------- shape space


@dataclass(frozen=True)
class ShapeSpace:
    """What a shape-space view of one stance pair draws.

    Attributes
    ----------
    name : str
        ``"S13"`` etc.
    limits : array, shape (2, 2)
        Swing window, rows ``alpha_i``, ``alpha_j``.
    contours : list of array, shape (m, 2)
        Polylines of level sets of ``F`` clipped to the window.
    contour_levels : array, shape (len(contours),)
        The level of each polyline.
    singular : array, shape (p, 2)
        Singular shapes (critical points of ``F``) inside the window.
    """

    name: str
    limits: np.ndarray
    contours: list
    contour_levels: np.ndarray
    singular: np.ndarray


def _clip_runs(pts: np.ndarray, lim: np.ndarray) -> list:
    """Split a polyline ``(m, 2)`` into the runs inside the rectangle ``lim (2, 2)``."""
    inside = np.all((pts >= lim[:, 0]) & (pts <= lim[:, 1]), -1)
    runs, start = [], None
    for k, ok in enumerate(np.append(inside, False)):
        if ok and start is None:
            start = k
        elif not ok and start is not None:
            if k - start >= 2:
                runs.append(pts[start:k])
            start = None
    return runs


def _crossings(F: np.ndarray, A: np.ndarray, level: float) -> np.ndarray:
    """Points where ``F - level`` changes sign along grid edges (both axes), ``(c, 2)``."""
    out = []
    for ax in (0, 1):
        f0 = np.take(F, range(F.shape[ax] - 1), axis=ax) - level
        f1 = np.take(F, range(1, F.shape[ax]), axis=ax) - level
        a0 = np.take(A, range(A.shape[ax] - 1), axis=ax)
        a1 = np.take(A, range(1, A.shape[ax]), axis=ax)
        m = f0 * f1 < 0
        w = (f0[m] / (f0[m] - f1[m]))[:, None]
        out.append(a0[m] + w * (a1[m] - a0[m]))
    return np.concatenate(out)


_SHAPE_CACHE: dict = {}


def shape_space(stance, n_levels: int = 10, n_points: int = 400, grid: int = 41) -> ShapeSpace:
    """Contours of ``F`` in the swing window of ``stance``, traced along the library's level curves.

    The levels are evenly spaced between the smallest and largest ``F`` on a
    ``grid x grid`` sample of the window (ends excluded; levels within 1 % of a saddle's
    are dropped, since their level sets are separatrices).  Every connected piece of
    each level set that crosses the grid is traced with
    :class:`~geogait.flows.LevelCurve` (so the polylines lie on the level set to about
    1e-11) and clipped to the window.

    Parameters
    ----------
    stance : StancePair
    n_levels : int
    n_points : int
        Points per traced level curve (before clipping).
    grid : int
        Samples per axis used to find the range of ``F`` and to seed the pieces.

    Returns
    -------
    ShapeSpace
        Cached per stance object and arguments (stance pairs are cached on their system).

    >>> import geogait as gg
    >>> s = gg.rigid_quadruped().stance(1, 3)
    >>> sp = shape_space(s, n_levels=4)
    >>> bool(np.allclose(s.F(sp.contours[0]), sp.contour_levels[0], atol=1e-9))
    True
    >>> sp.singular.round(6).tolist()    # F's maximum at (pi/4, pi/4)
    [[0.785398, 0.785398]]
    """
    key = (id(stance), int(n_levels), int(n_points), int(grid))
    hit = _SHAPE_CACHE.get(key)
    if hit is not None and hit[0] is stance:
        return hit[1]
    lim = stance.limits()
    g1 = np.linspace(lim[0, 0], lim[0, 1], grid)
    g2 = np.linspace(lim[1, 0], lim[1, 1], grid)
    A = np.stack(np.meshgrid(g1, g2, indexing="ij"), -1)
    F = stance.F(A)
    crit = stance.critical_points()
    singular = np.array([c.alpha for c in crit if c.in_window], float).reshape(-1, 2)
    saddles = np.array([c.F for c in crit if c.kind == "saddle"])
    fmin, fmax = float(F.min()), float(F.max())
    span = fmax - fmin
    h = float(max(g1[1] - g1[0], g2[1] - g2[0]))
    contours, levels = [], []
    for level in np.linspace(fmin, fmax, n_levels + 2)[1:-1]:
        if saddles.size and np.min(np.abs(saddles - level)) < 0.01 * span:
            continue
        todo = _crossings(F, A, level)
        while len(todo):
            seed = project_to_level(stance, todo[0], level, steps=8)
            try:
                pts = se2.wrap(LevelCurve(stance, seed).points(n_points))
            except GeogaitError:  # a separatrix or a singular seed: skip this piece
                todo = todo[1:]
                continue
            tol = max(2 * h, 2 * float(np.max(np.linalg.norm(np.diff(pts, axis=0), axis=-1))))
            d = np.min(np.linalg.norm(todo[:, None, :] - pts[None, :, :], axis=-1), axis=1)
            todo = todo[(d > tol) & (np.arange(len(todo)) > 0)]
            for run in _clip_runs(pts, lim):
                contours.append(run)
                levels.append(float(level))
    out = ShapeSpace(stance.name, lim, contours, np.array(levels), singular)
    _SHAPE_CACHE[key] = (stance, out)
    return out


def stance_paths(trajectory: Trajectory, stance) -> list:
    """The stance path of ``stance`` in its reduced shape space, once per composite segment.

    For each segment, the first run of samples with both legs of the pair in contact,
    followed by the sample that ends it (the shape at lift-off).

    Returns
    -------
    list of array, shape (m, 2)

    >>> sc = get("forward_trot", smoke=True)
    >>> p = stance_paths(sc.trajectory, sc.stances[0])[0]
    >>> bool(np.allclose(p[[0, -1]], [sc.gaits[0][0].subgaits[0].alpha_0,
    ...                               sc.gaits[0][0].subgaits[0].alpha_pi], atol=1e-9))
    True
    """
    cols = [k - 1 for k in stance.pair]
    both = trajectory.contact[:, cols].all(-1)
    out = []
    for seg in np.unique(trajectory.segment):
        idx = np.nonzero((trajectory.segment == seg) & both)[0]
        if idx.size == 0:
            continue
        stop = np.nonzero(np.diff(idx) > 1)[0]
        end = idx[stop[0]] if stop.size else idx[-1]
        sl = slice(idx[0], min(end + 2, len(trajectory)))
        out.append(trajectory.alpha[sl][:, cols])
    return out


# ---------------------------------------------------------------------- world geometry


@dataclass(frozen=True)
class WorldGeometry:
    """World-frame drawing data of a trajectory; first axis of each array is the sample.

    Attributes
    ----------
    body : array, shape (n, m, 2)
        Body outline (closed polygon: the first vertex is repeated at the end).
    hips : array, shape (n, n_legs, 2)
    feet : array, shape (n, n_legs, 2)
    foothold_step : array of int, shape (f,)
        Sample at which each foothold is pinned (touch-down).
    foothold_leg : array of int, shape (f,)
        1-based leg of each foothold.
    foothold : array, shape (f, 2)
        World position of each pinned foot.
    """

    body: np.ndarray
    hips: np.ndarray
    feet: np.ndarray
    foothold_step: np.ndarray
    foothold_leg: np.ndarray
    foothold: np.ndarray

    def bounds(self, margin: float = 0.5) -> np.ndarray:
        """``[[x_min, x_max], [y_min, y_max]]`` of all drawn, widened by ``margin``, ``(2, 2)``."""
        pts = np.concatenate([self.body.reshape(-1, 2), self.feet.reshape(-1, 2)])
        return np.stack([pts.min(0) - margin, pts.max(0) + margin], -1)


def world_geometry(trajectory: Trajectory) -> WorldGeometry:
    """Body outline, hips, feet and footholds of ``trajectory`` in the world frame.

    >>> sc = get("forward_trot", smoke=True)
    >>> w = world_geometry(sc.trajectory)
    >>> w.body.shape, w.hips.shape   # 5 cycles x 16 samples + the final sample
    ((81, 5, 2), (81, 4, 2))
    >>> len(w.foothold)               # 4 per cycle, plus S13 touching down at the final sample
    22
    """
    tr, system = trajectory, trajectory.system
    outline = np.asarray(
        system.body_outline
        if system.body_outline is not None
        else [leg.hip[:2] for leg in system.legs],
        float,
    )
    if len(outline) > 2:
        outline = np.vstack([outline, outline[:1]])
    n = len(tr)
    pose = tr.pose[:, None, :]
    body = se2.act(
        np.broadcast_to(pose, (n, len(outline), 3)), np.broadcast_to(outline, (n,) + outline.shape)
    )
    hip_b = np.array([leg.hip[:2] for leg in system.legs], float)
    hips = se2.act(
        np.broadcast_to(pose, (n, len(hip_b), 3)), np.broadcast_to(hip_b, (n,) + hip_b.shape)
    )
    c = tr.contact.astype(int)
    down = np.diff(np.vstack([np.zeros((1, c.shape[1]), int), c]), axis=0) == 1
    step, leg = np.nonzero(down)
    order = np.lexsort((leg, step))
    step, leg = step[order], leg[order]
    return WorldGeometry(body, hips, tr.feet.copy(), step, leg + 1, tr.feet[step, leg])


def growing(points: np.ndarray, start: np.ndarray, n: int, max_points: int | None = None):
    """A set growing over ``n`` steps, as one flat array and per-step lengths (``send_columns``).

    At step ``i`` the set holds every ``points[k]`` with ``start[k] <= i``, in order.
    With ``max_points``, only every ``stride``-th of them is kept (plus the newest),
    so that no step holds more than about ``max_points`` points.

    Parameters
    ----------
    points : array, shape (m, 2)
    start : array of int, shape (m,)
        Non-decreasing first step of each point.
    n : int
    max_points : int, optional

    Returns
    -------
    flat : array, shape (N, 2)
    lengths : array of int, shape (n,)

    >>> flat, lengths = growing(np.arange(8.0).reshape(4, 2), np.arange(4), 4)
    >>> lengths.tolist(), flat.shape
    ([1, 2, 3, 4], (10, 2))
    """
    points = np.asarray(points, float)
    start = np.asarray(start, int)
    count = np.searchsorted(start, np.arange(n), side="right")
    stride = 1 if not max_points else max(1, int(np.ceil(len(points) / max_points)))
    chunks, lengths = [], []
    for c in count:
        idx = np.arange(0, c, stride)
        if c and idx[-1] != c - 1:
            idx = np.append(idx, c - 1)
        chunks.append(points[idx])
        lengths.append(len(idx))
    flat = np.concatenate(chunks) if chunks else np.zeros((0, 2))
    return flat, np.array(lengths, int)
