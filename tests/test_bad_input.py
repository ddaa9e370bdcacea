"""Bad input gets a named error: the public API and the command line, case by case and as a
property (issue 11).

The first half pins each case the audit found (a bare ``ValueError``, ``IndexError``,
``TypeError``, ``LinAlgError`` or ``IsADirectoryError``, a silent rounding of 2.5 cycles to 2,
a stance pair returned from the cache without the leg check).  The second half is a
hypothesis property over the whole public API and the command line: for arbitrary bad
values (NaN, inf, wrong shapes and types, out-of-range numbers), every failure is a
:class:`~geogait.errors.GeogaitError` subclass (or exit 2 with one line), never another
exception and never a hang (each example has a deadline, each test a timeout).
"""

from __future__ import annotations

from datetime import timedelta

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import geogait as gg
from geogait.cli import main as cli
from geogait.gaits import control
from geogait.mechanics import flows
from geogait import gaits
from geogait.mechanics import se2

NAN, INF = float("nan"), float("inf")
QUAD = gg.rigid_quadruped()
S13 = QUAD.stance(1, 3)
TROT = gg.TwoBeatGait("trot")


# ---------------------------------------------------------------------- the audit's cases
CASES = {
    "u1='ab'": (lambda: gg.TwoBeatGait("trot", u1="ab"), gg.ShapeInputError),
    "u1=(None, 1)": (lambda: gg.TwoBeatGait("trot", u1=(None, 1.0)), gg.ShapeInputError),
    "u1=((1, 2), 3)": (lambda: gg.TwoBeatGait("trot", u1=((1, 2), 3)), gg.ShapeInputError),
    "u1=(1j, 1)": (lambda: gg.TwoBeatGait("trot", u1=(1j, 1.0)), gg.ShapeInputError),
    "turning_radius([1, 2])": (lambda: gg.turning_radius([1, 2]), gg.ShapeInputError),
    "turning_radius([nan, 0, 0])": (lambda: gg.turning_radius([NAN, 0, 0]), gg.ShapeInputError),
    "sprawled_quadruped(lengths=(1, 1))": (lambda: gg.sprawled_quadruped(lengths=(1, 1)),
                                           gg.ShapeInputError),
    "sprawled_quadruped(lengths='1')": (lambda: gg.sprawled_quadruped(lengths="1"),
                                        gg.ShapeInputError),
    "four_bar(limits=[-1, 1, 2])": (lambda: gg.four_bar(limits=[-1, 1, 2]), gg.ShapeInputError),
    "Leg(limits=(0, 1, 2))": (lambda: gg.Leg((1, 0, 0), 1.0, (0, 1, 2)), gg.ShapeInputError),
    "scaling_field(u2=(1,))": (lambda: control.scaling_field(u2=(1,), grid=3), gg.ShapeInputError),
    "direction_gains(n=-3)": (lambda: control.direction_gains(0.5, n=-3), gg.InputRangeError),
    "anisotropy(n=0)": (lambda: control.anisotropy(n=0), gg.InputRangeError),
    "fit_circle with NaN": (lambda: control.fit_circle([[0, 0], [1, NAN], [0, 1]]),
                            gg.ShapeInputError),
    "LevelCurve with two start shapes": (lambda: gg.LevelCurve(S13, [[0.1, 0.2], [0.3, 0.1]]),
                                         gg.ShapeInputError),
    "level_set with two start shapes": (lambda: S13.level_set([[0.1, 0.2], [0.3, 0.1]]),
                                        gg.ShapeInputError),
    "load_gaits on a folder": (lambda: control.load_gaits(control.DATA_DIR), gg.DataFileError),
    "check_recording(None)": (lambda: gg.output.recording.check_recording(None), gg.ShapeInputError),
    "net_displacement(cycles=2.5)": (lambda: TROT.net_displacement(cycles=2.5),
                                     gg.ShapeInputError),
    "se2.power(g, 2.5)": (lambda: se2.power([1.0, 0.0, 0.0], 2.5), gg.ShapeInputError),
    "se2.power(g, True)": (lambda: se2.power([1.0, 0.0, 0.0], True), gg.ShapeInputError),
    "stance(1.0, 3)": (lambda: QUAD.stance(1.0, 3), gg.UnknownLegError),
    "stance(True, 3)": (lambda: QUAD.stance(True, 3), gg.UnknownLegError),
    "stance(1, np.True_)": (lambda: QUAD.stance(1, np.True_), gg.UnknownLegError),
    "trajectory(10**9 cycles)": (lambda: TROT.trajectory(cycles=10**9), gg.InputRangeError),
    "flow for 1e308": (lambda: S13.flow([0.0, 0.0], 1e308), gg.InputRangeError),
    "integrate_stance for 1e308": (lambda: gg.integrate_stance(S13, [0.0, 0.0], 1e308,
                                                               check_window=False),
                                   gg.InputRangeError),
    "identity(10**9)": (lambda: se2.identity(10**9), gg.InputRangeError),
    "integrate with 2 dt for 3 twists": (lambda: se2.integrate(np.zeros((3, 3)), [1.0, 2.0]),
                                         gg.ShapeInputError),
    "gait name ['trot']": (lambda: gg.TwoBeatGait(["trot"]), gg.UnknownNameError),
    "system='rigid'": (lambda: gg.TwoBeatGait("trot", system="rigid"), gg.ShapeInputError),
    "four-bar trot": (lambda: gg.TwoBeatGait("trot", system=gg.four_bar()), gg.InputRangeError),
    "alpha_star of one shape": (lambda: gg.TwoBeatGait("trot", alpha_star=[0.0, 0.0]),
                                gg.ShapeInputError),
    "t0=(0.8, 0.8)": (lambda: gg.TwoBeatGait("trot", t0=(0.8, 0.8)), gg.ShapeInputError),
    "composite([trot])": (lambda: gg.composite([TROT]), gg.ShapeInputError),
    "composite of 2 x 600000 samples": (lambda: gg.composite([(TROT, 3000), (TROT, 3000)], 200),
                                        gg.InputRangeError),
    "critical_points(seeds=10**6)": (lambda: S13.critical_points(seeds=10**6),
                                     gg.InputRangeError),
    "level_contours(n_points=2.5)": (lambda: S13.level_contours(n_points=2.5),
                                     gg.ShapeInputError),
    "gauss_legendre_phase(10**7)": (lambda: gaits.gauss_legendre_phase(10**7),
                                    gg.InputRangeError),
}


@pytest.mark.parametrize("case", CASES)
def test_each_bad_argument_the_audit_found_raises_its_named_error(case):
    call, cls = CASES[case]
    with pytest.raises(cls) as e:
        call()
    msg = str(e.value)
    assert msg and "\n" not in msg.strip() or len(msg) < 400


def test_cycles_and_powers_are_never_rounded():
    z = TROT.net_displacement()
    np.testing.assert_allclose(TROT.net_displacement(cycles=np.int64(2)), se2.compose(z, z),
                               atol=1e-12)
    with pytest.raises(gg.ShapeInputError, match="2.0"):
        TROT.net_displacement(cycles=2.0)


def test_a_cached_stance_pair_is_still_leg_checked():
    QUAD.stance(1, 3)  # in the cache now
    with pytest.raises(gg.UnknownLegError, match="1.0"):
        QUAD.stance(1.0, 3)
    assert QUAD.stance(np.int64(1), 3) is QUAD.stance(1, 3)


def test_fit_circle_near_the_float_limit_is_right_and_quiet(capfd):
    """|p|^2 of these points overflows; fitting them centred and scaled does not."""
    c, r = control.fit_circle([[1e308, 0.0], [-1e308, 0.0], [0.0, 1e308]])
    np.testing.assert_allclose(c, 0.0, atol=1e293)
    assert r == pytest.approx(1e308, rel=1e-12)
    with pytest.raises(gg.InputRangeError):  # nearly on a line: no circle worth the name
        control.fit_circle([[-1e308, 0.0], [0.0, 1e-300], [1e308, 0.0]])
    assert capfd.readouterr().err == ""  # and no LAPACK chatter


# ---------------------------------------------------------------------- property: the API
BAD = st.one_of(
    st.sampled_from([NAN, INF, -INF, 1e308, -1e308, 1e-320, -1.0, 0.0, 2.5, -7, 0, 1, 3,
                     10**20, -10**20, True, None, "", "ab", "1", b"1", 1j, {}, set(),
                     (), [], [[]], [NAN], [1.0], [1.0, 2.0, 3.0], [[1.0, 2.0], [3.0]],
                     [[0.1, 0.2], [0.3, 0.4]], ["a", "b"], [None, 1.0], [INF, 0.0],
                     np.zeros((0, 2)), np.zeros((2, 2, 2)), np.array(["x"]), object()]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-8, 8),  # bad, not big: large valid counts are bounded work, tested elsewhere
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=5),
    st.text(max_size=5),
)

A0 = [0.0, 0.0]
CURVE = S13.level_set([0.2, 0.1])
FIELD = control.sliding_field(grid=3)
G = [0.1, 0.2, 0.3]

#: name -> a call with one argument replaced by the bad value ``b``
API = {
    "se2.compose(b, g)": lambda b: se2.compose(b, G),
    "se2.compose(g, b)": lambda b: se2.compose(G, b),
    "se2.inverse": lambda b: se2.inverse(b),
    "se2.relative": lambda b: se2.relative(G, b),
    "se2.act(g, b)": lambda b: se2.act(G, b),
    "se2.exp": lambda b: se2.exp(b),
    "se2.log": lambda b: se2.log(b),
    "se2.adjoint": lambda b: se2.adjoint(b),
    "se2.power(b, 3)": lambda b: se2.power(b, 3),
    "se2.power(g, b)": lambda b: se2.power(G, b),
    "se2.integrate(b, 1)": lambda b: se2.integrate(b, 1.0),
    "se2.integrate(xi, b)": lambda b: se2.integrate([G, G], b),
    "se2.integrate(xi, 1, b)": lambda b: se2.integrate([G], 1.0, g0=b),
    "se2.wrap": lambda b: se2.wrap(b),
    "se2.rot": lambda b: se2.rot(b),
    "se2.identity": lambda b: se2.identity(b),
    "Leg(hip=b)": lambda b: gg.Leg(b),
    "Leg(length=b)": lambda b: gg.Leg((1.0, 0.0, 0.0), b),
    "Leg(limits=b)": lambda b: gg.Leg((1.0, 0.0, 0.0), 1.0, b),
    "Leg.foot": lambda b: QUAD.leg(1).foot(b),
    "Leg.jacobian": lambda b: QUAD.leg(1).jacobian(b),
    "sprawled_quadruped(hips=b)": lambda b: gg.sprawled_quadruped(hips=b),
    "sprawled_quadruped(lengths=b)": lambda b: gg.sprawled_quadruped(lengths=b),
    "sprawled_quadruped(limits=b)": lambda b: gg.sprawled_quadruped(limits=b),
    "four_bar(length=b)": lambda b: gg.four_bar(length=b),
    "four_bar(limits=b)": lambda b: gg.four_bar(limits=b),
    "System.leg": lambda b: QUAD.leg(b),
    "System.stance(b, 3)": lambda b: QUAD.stance(b, 3),
    "System.stance(1, b)": lambda b: QUAD.stance(1, b),
    "System.foot_positions": lambda b: QUAD.foot_positions(b),
    "StancePair(b, 1, 3)": lambda b: gg.StancePair(b, 1, 3),
    "StancePair.F": lambda b: S13.F(b),
    "StancePair.grad_F": lambda b: S13.grad_F(b),
    "StancePair.hess_F": lambda b: S13.hess_F(b),
    "StancePair.connection": lambda b: S13.connection(b),
    "StancePair.panel": lambda b: S13.panel(b),
    "StancePair.flow_field": lambda b: S13.flow_field(b),
    "StancePair.in_window": lambda b: S13.in_window(b),
    "StancePair.check_window": lambda b: S13.check_window(b),
    "StancePair.stance_displacement(b, a)": lambda b: S13.stance_displacement(b, A0),
    "StancePair.stance_displacement(a, b)": lambda b: S13.stance_displacement(A0, b),
    "StancePair.level_set": lambda b: S13.level_set(b),
    "StancePair.critical_points(seeds=b)": lambda b: S13.critical_points(seeds=b),
    "StancePair.critical_points(tol=b)": lambda b: S13.critical_points(tol=b),
    "StancePair.reference_point(F_level=b)": lambda b: S13.reference_point(F_level=b),
    "StancePair.reference_point(near=b)": lambda b: S13.reference_point(near=b),
    "StancePair.level_contours(b)": lambda b: S13.level_contours(b),
    "StancePair.level_contours(grid=b)": lambda b: S13.level_contours(4, 50, b),
    "flow(s, b, t)": lambda b: gg.flow(S13, b, 0.1),
    "flow(s, a, b)": lambda b: gg.flow(S13, A0, b),
    "flow(b, a, t)": lambda b: gg.flow(b, A0, 0.1),
    "LevelCurve(s, b)": lambda b: gg.LevelCurve(S13, b),
    "LevelCurve.__call__": lambda b: CURVE(b),
    "LevelCurve.points": lambda b: CURVE.points(b),
    "LevelCurve.check_arc": lambda b: CURVE.check_arc(b, 0.1),
    "project_to_level(s, b, F)": lambda b: flows.project_to_level(S13, b, 20.0),
    "project_to_level(s, a, b)": lambda b: flows.project_to_level(S13, A0, b),
    "integrate_stance(s, b, t)": lambda b: gg.integrate_stance(S13, b, 0.1),
    "integrate_stance(s, a, b)": lambda b: gg.integrate_stance(S13, A0, b),
    "integrate_stance(g0=b)": lambda b: gg.integrate_stance(S13, A0, 0.1, g0=b),
    "integrate_stance(n_eval=b)": lambda b: gg.integrate_stance(S13, A0, 0.1, n_eval=b),
    "reference_point(s, near=b)": lambda b: gg.reference_point(S13, near=b),
    "TwoBeatGait(b)": lambda b: gg.TwoBeatGait(b),
    "TwoBeatGait(u1=b)": lambda b: gg.TwoBeatGait("trot", u1=b),
    "TwoBeatGait(u2=b)": lambda b: gg.TwoBeatGait("trot", u2=b),
    "TwoBeatGait(u1=(b, 1))": lambda b: gg.TwoBeatGait("trot", u1=(b, 1.0)),
    "TwoBeatGait(t0=b)": lambda b: gg.TwoBeatGait("trot", t0=b),
    "TwoBeatGait(tpi=b)": lambda b: gg.TwoBeatGait("trot", tpi=b),
    "TwoBeatGait(sigma=b)": lambda b: gg.TwoBeatGait("trot", sigma=b),
    "TwoBeatGait(system=b)": lambda b: gg.TwoBeatGait("trot", system=b),
    "TwoBeatGait(alpha_star=b)": lambda b: gg.TwoBeatGait("trot", alpha_star=b),
    "TwoBeatGait(allow_out_of_range, u1=b)": lambda b: gg.TwoBeatGait(
        "trot", u1=(b, 1.0), allow_out_of_range=True),
    "Subgait(s, u1=b)": lambda b: gg.Subgait(S13, u1=b),
    "Subgait(s, u2=b)": lambda b: gg.Subgait(S13, u2=b),
    "Subgait(s, alpha_star=b)": lambda b: gg.Subgait(S13, alpha_star=b),
    "Subgait(b)": lambda b: gg.Subgait(b),
    "Subgait.shape": lambda b: TROT.subgaits[0].shape(b),
    "Subgait.stance_pose": lambda b: TROT.subgaits[0].stance_pose(b),
    "Subgait.displacement(method=b)": lambda b: TROT.subgaits[0].displacement(b),
    "TwoBeatGait.net_displacement(cycles=b)": lambda b: TROT.net_displacement(cycles=b),
    "TwoBeatGait.trajectory(cycles=b)": lambda b: TROT.trajectory(cycles=b, n_per_cycle=4),
    "TwoBeatGait.trajectory(n_per_cycle=b)": lambda b: TROT.trajectory(1, n_per_cycle=b),
    "TwoBeatGait.trajectory(g0=b)": lambda b: TROT.trajectory(1, 4, g0=b),
    "TwoBeatGait.two_beat_panel": lambda b: TROT.two_beat_panel(b),
    "subgait_trajectory(b)": lambda b: gg.subgait_trajectory(b),
    "composite(b)": lambda b: gg.composite(b, 4),
    "composite([(trot, b)])": lambda b: gg.composite([(TROT, b)], 4),
    "composite(g0=b)": lambda b: gg.composite([(TROT, 1)], 4, g0=b),
    "stance_ends(s, a, b, 0)": lambda b: gg.stance_ends(S13, A0, b, 0.0),
    "stance_ends(s, b, 1, 0)": lambda b: gg.stance_ends(S13, b, 1.0, 0.0),
    "stance_ends(t0=b)": lambda b: gg.stance_ends(S13, A0, 1.0, 0.0, t0=b),
    "subgait_displacement(s, a, 1, b)": lambda b: gg.subgait_displacement(S13, A0, 1.0, b),
    "subgait_displacement(b, ...)": lambda b: gg.subgait_displacement(b, A0, 1.0, 0.0),
    "cycle_displacement(b)": lambda b: gg.cycle_displacement(b),
    "cycle_displacement(u1a=b)": lambda b: gg.cycle_displacement("trot", b),
    "cycle_displacement(u2b=b)": lambda b: gg.cycle_displacement("trot", 1.0, 1.0, 0.0, b),
    "turning_radius": lambda b: gg.turning_radius(b),
    "check_inputs": lambda b: gaits.check_inputs("u1", b),
    "default_reference(trot, b)": lambda b: gaits.default_reference("trot", b),
    "gauss_legendre_phase": lambda b: gaits.gauss_legendre_phase(b),
    "panel_integral(b)": lambda b: gaits.panel_integral(b),
    "panel_integral(trot, b)": lambda b: gaits.panel_integral(TROT, b),
    "scaling_field(b)": lambda b: control.scaling_field(b, grid=3),
    "scaling_field(grid=b)": lambda b: control.scaling_field(grid=b),
    "scaling_field(u2=b)": lambda b: control.scaling_field(grid=3, u2=b),
    "sliding_field(u1=b)": lambda b: control.sliding_field(u1=b, grid=3),
    "diagonal_profile(b)": lambda b: control.diagonal_profile(b),
    "diagonal_profile(f, b)": lambda b: control.diagonal_profile(FIELD, b),
    "direction_gains(b)": lambda b: control.direction_gains(b, 8),
    "direction_gains(a, b)": lambda b: control.direction_gains(0.5, b),
    "anisotropy(a=b)": lambda b: control.anisotropy(a=b, n=8),
    "anisotropy(n=b)": lambda b: control.anisotropy(a=0.5, n=b),
    "fit_circle": lambda b: control.fit_circle(b),
    "labelled_gaits(b)": lambda b: control.labelled_gaits(b),
    "labelled_run(b)": lambda b: control.labelled_run(b, n_per_cycle=4),
    "labelled_run(n_per_cycle=b)": lambda b: control.labelled_run([1], n_per_cycle=b),
    "gait_from_record(b)": lambda b: control.gait_from_record(b),
    "load_gaits(b)": lambda b: control.load_gaits(b),
}


@pytest.mark.timeout(900)
@settings(max_examples=400, deadline=timedelta(seconds=30), derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(sorted(API)), bad=BAD)
def test_bad_values_anywhere_in_the_api_raise_only_named_errors(name, bad):
    try:
        API[name](bad)
    except gg.GeogaitError as e:
        assert type(e) is not gg.GeogaitError or "rerun" in str(e), (name, bad, e)
        assert str(e), (name, bad)


# ---------------------------------------------------------------------- property: the CLI
TOKEN = st.one_of(
    st.sampled_from(["-inf", "inf", "nan", "-nan", "1e999", "-1e-1", "-.5", "0", "-0", "1",
                     "-1", "2", "2.5", "1e3", "0x10", "1_0", "", " ", "-", "--", "-x", "abc",
                     "4-6", "1-1000000000", "99", "trot", "gallop", "\u0663", "1e-400"]),
    st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=6),
)
COMMANDS = [
    lambda x, y: ["displacement", "--scale", x, y],
    lambda x, y: ["displacement", "--slide", x, y, "--json"],
    lambda x, y: ["displacement", "--gait", x, "--cycles", y],
    lambda x, y: ["field", "--grid", x, "--slide", y, "0", "--out", "{tmp}/f.csv"],
    lambda x, y: ["field", "--subspace", x, "--grid", "3", "--out", "{tmp}/" + y],
    lambda x, y: ["trajectory", "--cycles", x, "--samples", y],
    lambda x, y: ["trajectory", "--labels", x, "--samples", "4"],
    lambda x, y: ["gaits", x],
    lambda x, y: ["record", x, "--out", "{tmp}/" + y],
    lambda x, y: ["replay", x, "--port", y],
    lambda x, y: [x, y],
]


@pytest.mark.timeout(900)
@settings(max_examples=150, deadline=timedelta(seconds=30), derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(k=st.integers(0, len(COMMANDS) - 1), x=TOKEN, y=TOKEN)
def test_bad_arguments_on_the_command_line_exit_2_with_one_line(capsys, tmp_path, monkeypatch,
                                                                  k, x, y):
    monkeypatch.chdir(tmp_path)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in COMMANDS[k](x, y)]
    code = cli.main(argv)
    out = capsys.readouterr()
    assert code in (0, 2), (argv, code, out.err)
    if code == 2:
        assert out.err.count("\n") == 1 and out.err.startswith("geogait: error:"), (argv, out.err)
    assert "Traceback" not in out.err
