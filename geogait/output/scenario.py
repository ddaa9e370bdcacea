r"""What a scenario is (:class:`Scenario`, :class:`ScenarioSpec`) and the words of the catalogue.

The builders and the catalogue :data:`~geogait.output.scenarios.SCENARIOS` are in
:mod:`geogait.output.scenarios`; :data:`TEXTS` holds each entry's title, paper panel and
description template, filled by :meth:`ScenarioSpec.scenario`.

>>> spec = ScenarioSpec(None, "A title", "Fig. 0", "One {word}\n    paragraph.")
>>> spec.scenario("x", [], [], [], {}, word="short").description
'One short paragraph.'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from geogait.gaits import Subgait, Trajectory
from geogait.mechanics import se2

__all__ = ["Scenario", "ScenarioSpec", "TEXTS", "FOLLOW_TEXT", "FOLLOW_WORDS", "CUSTOM_WORDS"]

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
        The gaits run in sequence (a :class:`~geogait.gaits.twobeat.TwoBeatGait`, or a
        :class:`~geogait.gaits.subgaits.Subgait` for the four-bar).
    following : FollowResult, optional
        For a path-following run (:func:`~geogait.output.scenarios.path_following`): the planner's result, whose
        reference path, planned and executed cycle ends the recording also shows.
    """

    name: str
    title: str
    description: str
    params: dict
    trajectory: Trajectory
    stances: list
    figure: str
    gaits: list = field(default_factory=list)
    following: object = None

    def displacement(self) -> np.ndarray:
        """Net displacement of the gaits in sequence, ``prod_k z_k^cycles_k``, shape ``(3,)``.

        ``z_k`` is the per-cycle displacement of gait ``k`` (for a two-beat gait the group
        product of its subgaits' stance displacements, which replaces the paper's sum,
        paper eq. 11; conventions C7), so this is where the trajectory ends when it
        starts at the identity.

        >>> from geogait.output.scenarios import forward_trot
        >>> sc = forward_trot(smoke=True)
        >>> (sc.displacement().round(6) + 0.0).tolist()
        [0.0, 8.671421, 0.0]

        A path-following run (``following``, a :class:`~geogait.design.following.FollowResult`)
        slips every cycle, so there it is the executed net displacement, from the first to
        the last cycle-end pose.
        """
        if self.following is not None:
            return se2.relative(self.following.poses[0], self.following.poses[-1])
        g = se2.identity()
        for gait, cycles in self.gaits:
            z = gait.displacement() if isinstance(gait, Subgait) else gait.net_displacement()
            g = se2.compose(g, se2.power(z, cycles))
        return g


def _prose(template: str) -> str:
    """Undo the source line breaks of a text template: paragraphs stay, lines are joined."""
    paragraphs = template.strip().split("\n\n")
    return "\n\n".join(" ".join(p.split()) for p in paragraphs)


@dataclass(frozen=True)
class ScenarioSpec:
    """An entry of the catalogue :data:`~geogait.output.scenarios.SCENARIOS`.

    Attributes
    ----------
    build : callable
        ``build(smoke=False) -> Scenario``.
    title : str
        The title (a template for :data:`~geogait.output.scenarios.CUSTOM`; the named scenarios' have no fields).
    figure : str
        The paper panel, e.g. ``"Fig. 4b"``.
    text : str
        The markdown description as a ``str.format`` template of the facts the builder
        computes; source line breaks inside a paragraph are joined with spaces.
    """

    build: Callable[..., Scenario]
    title: str
    figure: str
    text: str

    def scenario(self, name, trajectory, stances, gaits, params, following=None,
                 **facts) -> Scenario:
        """The :class:`Scenario` of this entry, its title and description filled with ``facts``."""
        return Scenario(name, self.title.format(**facts), _prose(self.text).format(**facts),
                        params, trajectory, list(stances), self.figure, list(gaits), following)


#: The description template of every path-following run.
FOLLOW_TEXT = """
    Receding-horizon path following (no counterpart in the paper): at every cycle end the
    planner aims at the next pose of the {path} reference path, solves the inverse gait
    design for that displacement against the gain schedule (least input effort), and clips
    it to the reachable set. The robot is a {gait} whose every cycle slips: its
    displacement is scaled by a factor in [{lo:g}, {hi:g}] and its heading disturbed by up
    to {heading:g} rad (seed {seed}). The planner {sees}.

    Over {cycles} cycles ({loop} loop) the largest cross-track error is {ct_max:.3f} (rms
    {ct_rms:.3f}) length units and the largest heading error {hd_max:.3f} rad; {clipped}
    cycle targets were out of reach and clipped.

    In the world view the thin blue line is the reference path and the blue dots its target
    poses, one per cycle; orange dots are where the planner expected each cycle to end,
    green dots where the robot really ended. The slip is spread evenly over each cycle, so
    the stance feet slide a little. The tracking errors per cycle are in the time series.
    """

#: The words of the catalogue :data:`~geogait.output.scenarios.SCENARIOS`: scenario name ->
#: ``(title, paper panel, text template)``; a builder fills the template with the facts it
#: computes (``{inputs}`` is the table of the gaits).
TEXTS = {
    "fourbar_gait": (
        "Four-bar S12 subgait on the theta-panel zero contour",
        "Fig. 2g",
        """
        The three-link four-bar of Sec. II of Prasad, Hatton and Jayaram (RA-L 2024) with
        both feet pinned during the stance (S12) and both lifted during the swing.

        The reference shape alpha* = ({a_star[0]:.3f}, {a_star[1]:.3f}) lies on the diagonal
        alpha_1 = alpha_2, the zero contour of the theta-panel, so the stance path is
        symmetric about it and the body has no net turn over a cycle (it turns and turns
        back during the stance). The stance flows clockwise along the level set
        F = {F:.4f} for arc length t0 + tpi = 1.6; the swing retraces it.

        Per cycle the body moves by z = ({z[0]:.4f}, {z[1]:.4f}, {z[2]:.1e}) in its own frame
        (exact, closed form), over {cycles} cycles.
        """,
    ),
    "forward_trot": (
        "Fiducial forward trot, u1 = (1, 1), five cycles",
        "Fig. 4b",
        """
        The fiducial forward trot of Sec. III-B: the diagonal pairs S13 and S24 stand in
        turn, each subgait scaled by u1 = 1 with no slide, reference shape at the origin of
        each reduced shape space.

        Per cycle the body moves by z = ({z[0]:.1e}, {z[1]:.6f}, {z[2]:.1e}): straight ahead
        (+y), without turning. {cycles} cycles.

        {inputs}
        """,
    ),
    "speed_control": (
        "Speed control: labelled gaits 1-3, five cycles each",
        "Fig. 6b",
        """
        Average-speed control along a fixed course (Sec. IV-A, Fig. 6b): the labelled gaits
        1, 2 and 3 scale both trot subgaits equally, u1 = (a, a), which changes the stride
        but not the heading (the theta-panels are skew-symmetric).

        One composite run from the identity, five cycles per gait, each gait starting where
        the last ended. Forward distance per cycle: {steps}.

        {inputs}
        """,
    ),
    "direction_control": (
        "Course control: circular scaling gains a = 0.1, 0.4, 0.7",
        "Fig. 6c",
        """
        Course control without changing heading (Sec. IV-A, paper eq. 15, Fig. 6c). The scaling
        inputs of the forward trot move on circles u1 = a (cos delta, sin delta) for
        a in {{{gains}}}.

        For each a, one cycle of each gait at delta = 0, {step}, ..., {last} degrees, in
        order, all in one composite run from the identity. The per-cycle displacements (the
        points of the paper's closed contours) are laid end to end, so the body traces one
        closed loop per gain and returns to its start with its heading unchanged; the loops
        are wider than tall because the sprawled legs push mostly along y (translational
        anisotropy).
        """,
    ),
    "steering_composite": (
        "Steering composite: labelled gaits 4-15 in sequence",
        "Fig. 6f",
        """
        Heading control with the sliding inputs (Sec. IV-B, Fig. 6f): the labelled gaits
        4-15 run in sequence, three cycles each. Gaits 4-9 slide the forward trot's stance
        windows in opposite directions (u2_13 = -u2_24) to turn; gaits 10-15 do the same
        for the right-displacing trot u1 = (-1, 1), with the sign convention of conventions C7.

        {inputs}
        """,
    ),
    "figure8_closed_loop": (
        "Closed-loop figure-eight against a slipping robot",
        "",
        FOLLOW_TEXT,
    ),
}

#: Title and text of a :func:`~geogait.output.scenarios.path_following` run that is not in the catalogue.
FOLLOW_WORDS = (
    "Path following: {path}, {loop} loop, {cycles} cycles",
    "",
    FOLLOW_TEXT,
)

#: Title and text of a :func:`~geogait.output.scenarios.custom` gait (not in the catalogue: its name is its inputs).
CUSTOM_WORDS = (
    "Custom {g.label}: u1 = ({g.u1[0]:g}, {g.u1[1]:g}), u2 = ({g.u2[0]:g}, {g.u2[1]:g})",
    "",
    """
    A {gait} ({g.label}) of the rigid quadruped with the inputs below, {cycles} cycles.

    Per cycle the body moves by z = ({z[0]:.6f}, {z[1]:.6f}, {z[2]:.6f}) in its own frame
    (turning radius {radius:.4g}).

    {inputs}
    """,
)
