r"""The named scenarios that the book shows and records: their builders and the catalogue.

A :class:`~geogait.output.scenario.Scenario` is one sampled trajectory with its stance
pairs, title, description, parameters and paper panel (Figs. 2g, 4b, 6b, 6c, 6f).
:data:`SCENARIOS` maps a name to its :class:`~geogait.output.scenario.ScenarioSpec`
(builder, and the words of :data:`~geogait.output.scenario.TEXTS`).
:mod:`geogait.output.recording` turns a scenario into an ``.rrd`` file and
:mod:`geogait.plotting.animate` into an animation.

>>> sc = get("forward_trot", smoke=True)
>>> sc.name, sc.figure, [s.name for s in sc.stances]
('forward_trot', 'Fig. 4b', ['S13', 'S24'])
>>> bool(np.allclose(sc.trajectory.pose[-1], sc.displacement(), atol=1e-9))
True
"""

from __future__ import annotations

import numpy as np

from geogait.gaits import control
from geogait.errors import InputRangeError, UnknownNameError
from geogait.gaits import T0, Subgait, TwoBeatGait, composite, subgait_trajectory
from geogait.mechanics.systems import four_bar
from geogait.output.scenario import CUSTOM_WORDS, FOLLOW_WORDS, TEXTS, Scenario, ScenarioSpec

__all__ = [
    "SCENARIOS",
    "CUSTOM",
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
    "path_following",
    "figure8_closed_loop",
    "following_name",
    "FOLLOW",
    "FOLLOW_PER_CYCLE",
]

#: Samples per gait cycle of the full scenarios and of the smoke (test) scenarios.
N_PER_CYCLE = 200
SMOKE_PER_CYCLE = 16

#: One row of the markdown table of a scenario's gaits (``k``: position, ``c``: cycles).
INPUT_ROW = "| {k} | {g.name} | ({g.u1[0]:g}, {g.u1[1]:g}) | ({g.u2[0]:g}, {g.u2[1]:g}) | {c} |"



def _n(smoke: bool, n_per_cycle: int | None, full: int = N_PER_CYCLE) -> int:
    if n_per_cycle is not None:
        return int(n_per_cycle)
    return SMOKE_PER_CYCLE if smoke else full


def _sampling(n: int, smoke: bool, trajectory) -> dict:
    return {"n_per_cycle": n, "smoke": bool(smoke), "samples": len(trajectory)}


def _inputs_md(gaits) -> str:
    rows = ["| # | gait | u1 | u2 | cycles |", "|---|---|---|---|---|"]
    rows += [INPUT_ROW.format(k=k, g=g, c=c) for k, (g, c) in enumerate(gaits, 1)]
    return "\n".join(rows)


def _stances(gaits) -> list:
    """The stance pairs of the first two-beat gait (all gaits of a scenario share them)."""
    first = gaits[0][0]
    return [first.system.stance(*p) for p in first.pairs]


def _two_beat(name: str, gaits: list, n: int, params: dict, smoke: bool, **facts) -> Scenario:
    tr = composite(gaits, n_per_cycle=n)
    params = {**params, **_sampling(n, smoke, tr)}
    return SCENARIOS[name].scenario(name, tr, _stances(gaits), gaits, params,
                                    inputs=_inputs_md(gaits), **facts)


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
        **_sampling(n, smoke, tr),
    }
    return SCENARIOS["fourbar_gait"].scenario(
        "fourbar_gait", tr, [s12], [(sg, int(cycles))], params,
        a_star=a_star, F=float(s12.F(a_star)), z=sg.displacement(), cycles=cycles)


def forward_trot(smoke: bool = False, cycles: int = 5, n_per_cycle: int | None = None) -> Scenario:
    """The fiducial forward trot ``u1 = (1, 1)``, ``u2 = 0`` (Sec. III-B, Fig. 4b).

    >>> sc = forward_trot(smoke=True)
    >>> round(float(sc.trajectory.pose[-1, 1]), 6)
    8.671421
    """
    gait = TwoBeatGait("trot", u1=(1.0, 1.0), u2=(0.0, 0.0))
    params = {"gait": "trot", "u1": [1.0, 1.0], "u2": [0.0, 0.0], "cycles": int(cycles)}
    return _two_beat("forward_trot", [(gait, int(cycles))], _n(smoke, n_per_cycle), params,
                     smoke, z=gait.net_displacement(), cycles=cycles)


def speed_control(smoke: bool = False, n_per_cycle: int | None = None) -> Scenario:
    """Labelled gaits 1-3 (``u1 = (a, a)``, ``a = 0.1, 0.4, 0.7``), five cycles each (Fig. 6b).

    One composite run from the identity: the body keeps its heading and speeds up
    every five cycles, as in the paper's panel.

    >>> sc = speed_control(smoke=True)
    >>> [[float(u) for u in g.u1] for g, _ in sc.gaits]
    [[0.1, 0.1], [0.4, 0.4], [0.7, 0.7]]
    """
    recs = control.labelled_gaits([1, 2, 3])
    gaits = [(control.gait_from_record(r), int(r["cycles"])) for r in recs]
    steps = [float(g.net_displacement()[1]) for g, _ in gaits]
    params = {
        "labels": [1, 2, 3],
        "gaits": [{"u1": list(g.u1), "u2": list(g.u2), "cycles": c} for g, c in gaits],
    }
    return _two_beat("speed_control", gaits, _n(smoke, n_per_cycle), params, smoke,
                     steps=", ".join(f"gait {k}: {s:.4f}" for k, s in enumerate(steps, 1)))


def direction_control(
    smoke: bool = False, gains=(0.1, 0.4, 0.7), n_dirs: int = 8, n_per_cycle: int | None = None
) -> Scenario:
    r"""Course control with circular gains ``u1 = a (cos delta, sin delta)`` (paper eq. 15, Fig. 6c).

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
    params = {
        "gains": [float(a) for a in gains],
        "n_dirs": int(n_dirs),
        "cycles_each": 1,
        "gaits": table,
    }
    step = 360 // n_dirs
    return _two_beat("direction_control", gaits, _n(smoke, n_per_cycle), params, smoke,
                     gains=", ".join(f"{a:g}" for a in gains), step=step, last=360 - step)


def steering_composite(smoke: bool = False, n_per_cycle: int | None = None) -> Scenario:
    """The Fig. 6f composite: labelled gaits 4-15, three cycles each (100 samples per cycle).

    Built by :func:`geogait.gaits.labelled.labelled_run`.

    >>> sc = steering_composite(smoke=True)
    >>> len(sc.gaits), sc.params["labels"][0], sc.params["labels"][-1]
    (12, 4, 15)
    """
    n = _n(smoke, n_per_cycle, full=100)
    tr, recs = control.labelled_run(n_per_cycle=n)
    gaits = [(control.gait_from_record(r), int(r["cycles"])) for r in recs]
    params = {
        "labels": [int(r["label"]) for r in recs],
        **_sampling(n, smoke, tr),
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
    return SCENARIOS["steering_composite"].scenario(
        "steering_composite", tr, _stances(gaits), gaits, params, inputs=_inputs_md(gaits))


#: Samples per cycle of a path-following recording (it runs for tens of cycles).
FOLLOW_PER_CYCLE = 24


def following_name(path: str = "figure8", closed_loop: bool = True, cycles=None,
                   gait: str = "trot", seed: int = 0, slip: bool = True,
                   model: str = "schedule") -> str:
    """File-name-safe name of a path-following run; only non-default settings are spelled out.

    >>> following_name(), following_name("circle", False, cycles=50, seed=3)
    ('figure8_closed_loop', 'circle_open_loop_x50_seed3')
    """
    name = f"{path}_{'closed' if closed_loop else 'open'}_loop"
    name += f"_x{int(cycles)}" if cycles is not None else ""
    name += f"_{gait}" if gait != "trot" else ""
    name += f"_seed{int(seed)}" if seed != 0 else ""
    name += "" if slip else "_noslip"
    return name + ("" if model == "schedule" else f"_{model}")


def path_following(smoke: bool = False, path: str = "figure8", closed_loop: bool = True,
                   cycles=None, gait: str = "trot", seed: int = 0, slip: bool = True,
                   model: str = "schedule", n_per_cycle: int | None = None) -> Scenario:
    """A receding-horizon path-following run against a slipping robot (issue 13).

    :func:`geogait.design.following.follow` plans one gait per cycle towards the next reference pose
    of the named path (``figure8`` by default), in closed loop (the planner sees the measured
    pose) or open loop, against a robot whose every cycle slips (seeded
    :class:`~geogait.design.following.SlipModel`; ``slip=False`` for none).  The trajectory is
    :meth:`~geogait.design.following.FollowResult.trajectory` (the planned gaits, slipped); the
    result rides along as ``following``.  ``smoke`` only lowers the samples per cycle: the
    plan is the same.

    >>> sc = path_following(smoke=True, path="lane_change", cycles=16)
    >>> sc.name, len(sc.gaits), bool(np.allclose(sc.trajectory.pose[-1],
    ...                                          sc.following.poses[-1], atol=1e-12))
    ('lane_change_closed_loop_x16', 16, True)
    """
    from geogait.design import planning

    n = _n(smoke, n_per_cycle, full=FOLLOW_PER_CYCLE)
    slip_model = planning.SlipModel(seed=int(seed)) if slip else planning.SlipModel(
        scale=(1.0, 1.0), heading=0.0, seed=int(seed))
    res = planning.follow(path, gait, cycles=cycles, closed_loop=closed_loop, slip=slip_model,
                          model=model)
    tr = res.trajectory(n)
    gaits = [(TwoBeatGait(gait, u1=(u[0], u[1]), u2=(u[2], u[3])), 1) for u in res.u]
    summ = res.summary()
    name = following_name(path, closed_loop, cycles, gait, seed, slip, model)
    params = {"path": path, "cycles": res.path.cycles, "closed_loop": bool(closed_loop),
              "gait": gait, "model": model,
              "slip": {"scale": list(slip_model.scale), "heading": slip_model.heading,
                       "seed": slip_model.seed},
              "summary": summ, **_sampling(n, smoke, tr)}
    spec = SCENARIOS[name] if name in SCENARIOS else FOLLOW
    facts = dict(path=path, loop="closed" if closed_loop else "open", cycles=res.path.cycles,
                 gait=gait, model=model, lo=slip_model.scale[0], hi=slip_model.scale[1],
                 heading=slip_model.heading, seed=slip_model.seed,
                 ct_max=summ["cross_track"]["max"], ct_rms=summ["cross_track"]["rms"],
                 hd_max=summ["heading"]["max"], clipped=summ["clipped_cycles"],
                 sees=("sees the measured pose at every cycle end" if closed_loop else
                       "makes the whole plan first and the robot executes it blind"))
    return spec.scenario(name, tr, _stances(gaits), gaits, params, following=res, **facts)


def figure8_closed_loop(smoke: bool = False) -> Scenario:
    """The seeded closed-loop figure-eight of chapter 10 (:func:`path_following` defaults).

    >>> figure8_closed_loop(smoke=True).params["cycles"]
    64
    """
    return path_following(smoke=smoke)


def _name_number(v) -> str:
    return f"{float(v):g}".replace("-", "m")


def custom_name(gait: str, scale, slide, cycles: int) -> str:
    """File-name-safe name of a custom gait run (``-`` becomes ``m``).

    >>> custom_name("trot", (-1, 1), (0, 0.5), 3)
    'trot_u1_m1_1_u2_0_0.5_x3'
    """
    u1, u2 = "_".join(map(_name_number, scale)), "_".join(map(_name_number, slide))
    return f"{gait}_u1_{u1}_u2_{u2}_x{int(cycles)}"


def custom(
    gait: str = "trot",
    scale=(1.0, 1.0),
    slide=(0.0, 0.0),
    cycles: int = 3,
    smoke: bool = False,
    n_per_cycle: int | None = None,
) -> Scenario:
    """Any two-beat gait of the rigid quadruped given by its inputs (text: :data:`CUSTOM`).

    Parameters
    ----------
    gait : {"trot", "bound", "pace"}
    scale, slide : pairs of float
        ``u1`` and ``u2`` of the two subgaits, each in ``[-1, 1]``.
    cycles : int

    Raises
    ------
    UnknownNameError, InputRangeError, SwingLimitError

    Examples
    --------
    >>> sc = custom("trot", (-1, 1), (0, 0), 2, smoke=True)
    >>> sc.name, round(float(sc.trajectory.pose[-1, 0]), 6)
    ('trot_u1_m1_1_u2_0_0_x2', 0.977189)
    """
    if int(cycles) < 1:
        raise InputRangeError(f"cycles must be at least 1; got {cycles}")
    n = _n(smoke, n_per_cycle)
    g = TwoBeatGait(gait, u1=tuple(scale), u2=tuple(slide))
    gaits = [(g, int(cycles))]
    tr = composite(gaits, n_per_cycle=n)
    params = {"gait": gait, "u1": list(g.u1), "u2": list(g.u2), "cycles": int(cycles),
              **_sampling(n, smoke, tr)}
    return CUSTOM.scenario(custom_name(gait, scale, slide, cycles), tr, _stances(gaits), gaits,
                           params, g=g, gait=gait, cycles=cycles, z=g.net_displacement(),
                           radius=g.turning_radius(), inputs=_inputs_md(gaits))


#: The catalogue: scenario name -> :class:`~geogait.output.scenario.ScenarioSpec`.
SCENARIOS = {b.__name__: ScenarioSpec(b, *TEXTS[b.__name__]) for b in (
    fourbar_gait, forward_trot, speed_control, direction_control, steering_composite,
    figure8_closed_loop)}

#: Title and text of a :func:`path_following` run that is not in the catalogue.
FOLLOW = ScenarioSpec(path_following, *FOLLOW_WORDS)

#: Title and text of a :func:`custom` gait (not in the catalogue: its name is its inputs).
CUSTOM = ScenarioSpec(custom, *CUSTOM_WORDS)


def get(name: str, smoke: bool = False) -> Scenario:
    """Build the scenario ``name``; ``smoke=True`` samples 16 points per cycle instead of 200.

    Raises
    ------
    UnknownNameError
        For an unknown name; the message lists the valid ones.

    Examples
    --------
    >>> get("no_such_thing")
    Traceback (most recent call last):
    ...
    geogait.errors.UnknownNameError: unknown scenario 'no_such_thing'; choose one of \
direction_control, figure8_closed_loop, forward_trot, fourbar_gait, speed_control, \
steering_composite
    """
    if name not in SCENARIOS:
        raise UnknownNameError(
            f"unknown scenario {name!r}; choose one of {', '.join(sorted(SCENARIOS))}"
        )
    return SCENARIOS[name].build(smoke=smoke)
