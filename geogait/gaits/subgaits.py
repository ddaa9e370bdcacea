r"""Subgaits with scaling and sliding inputs, and two-beat gaits (trot, bound, pace).

A **subgait** of the stance pair ``S_ij`` (paper eqs. 6, 10, 13, 14; conventions C6)
is fixed by a reference shape :math:`\alpha_*`, path lengths ``(t0, tpi)``, a
scaling input ``u1`` and a sliding input ``u2``.  With :math:`\Phi^s` the unit-speed
flow along ``DeltaAlpha_F`` and the slide unit :math:`\sigma` (0.4),

.. math::
    \alpha_0 = \Phi^{u_1 t_0 + \sigma u_2}(\alpha_*), \qquad
    \alpha_\pi = \Phi^{-u_1 t_\pi + \sigma u_2}(\alpha_*).

The stance (phase ``tau`` in ``[0, pi]``, both feet pinned) follows the level set
from ``alpha_0`` to ``alpha_pi``; the swing (``[pi, 2 pi]``, no contact, no body
motion) retraces it.  Because each stance is holonomic, the subgait's displacement
``z`` depends only on its two end shapes, and it is computed in closed form
(:meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`).

A **two-beat gait** (trot ``S13 <-> S24``, bound ``S12 <-> S34``, pace
``S23 <-> S14``) stands its first pair during ``[0, pi]`` and its second during
``[pi, 2 pi]``.  Its net displacement per cycle is the group product
``z = z_a * z_b``; N cycles give ``z^N`` (conventions C7).

The fast evaluator works on arrays of inputs at once: :func:`stance_ends` gives the end
shapes ``(alpha_0, alpha_pi)``, :func:`subgait_displacement` a subgait's ``z`` and
:func:`cycle_displacement` a two-beat gait's ``z_a * z_b`` per cycle.

>>> import geogait as gg
>>> z = gg.TwoBeatGait("trot", u1=(1, 1)).net_displacement()
>>> bool(abs(z[0]) < 1e-10 and abs(z[2]) < 1e-10 and z[1] > 1.7)
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geogait.mechanics import se2
from geogait._arrays import as_count, as_float, as_last, as_scalar, finite
from geogait.errors import InputRangeError, ShapeInputError, UnknownNameError
from geogait.mechanics.flows import flow, integrate_stance
from geogait.mechanics.systems import rigid_quadruped
from geogait.tolerances import ROTATION_ZERO

__all__ = [
    "GAIT_PAIRS",
    "SIGMA",
    "T0",
    "REFERENCE_NEAR",
    "default_reference",
    "Subgait",
    "TwoBeatGait",
    "Trajectory",
    "stance_arc",
    "stance_ends",
    "subgait_displacement",
    "cycle_displacement",
    "turning_radius",
    "composite",
    "subgait_trajectory",
    "check_inputs",
    "gauss_legendre_phase",
    "panel_integral",
    "MAX_SAMPLES",
    "MAX_QUADRATURE",
]

#: The stance pairs of each two-beat gait, first and second (conventions C3).
GAIT_PAIRS = {"trot": ((1, 3), (2, 4)), "bound": ((1, 2), (3, 4)), "pace": ((2, 3), (1, 4))}
#: The slide unit: ``u2 = 1`` shifts the stance window by ``SIGMA`` in arc length.
SIGMA = 0.4
#: The fiducial path lengths ``(t0, tpi)``.
T0 = (0.8, 0.8)
#: Most samples a trajectory may hold (``cycles * n_per_cycle + 1``, summed over the steps
#: of a composite): about 400 MB at its peak, so that a request for 10^9 cycles is refused
#: up front instead of exhausting the memory.
MAX_SAMPLES = 1_000_000
#: Most Gauss-Legendre points of :func:`gauss_legendre_phase` (its companion matrix is
#: ``n x n``; 24-48 points already integrate the panels to 1e-10).
MAX_QUADRATURE = 1000
#: Default reference shapes of each gait's two pairs (the paper fixes only the trot's).
#: ``("zero_theta", start, level_of)``: the theta-panel zero nearest ``start`` on a level set
#: of F, the level through ``level_of`` (through ``start`` when None), found by
#: :func:`geogait.mechanics.contours.reference_point` (every gait's pairs use this rule).
#:
#: * trot: the origin of each ``B_ij`` (on the zero contour, as in the paper).
#: * bound: the origin is the singular maximum of F, so we choose the level through
#:   ``(-0.5, -0.5)`` for S12 (its mirror image ``(0.5, 0.5)`` for S34), so that
#:   ``u1 = (1, 1)`` bounds forward.  The search starts at ``(-0.8, -0.2)``
#:   (``(0.8, 0.2)``), off the theta-panel's zero set, walks that level curve and brackets
#:   the zeros; the nearest one lies on the diagonal ``alpha_1 = alpha_2``, where the
#:   swap symmetry of the pair puts it.
#: * pace: inside the swing window the theta-panel of S23 and S14 vanishes on the
#:   diagonal ``alpha_i = alpha_j`` (parallel legs: a parallelogram linkage, which only
#:   translates).  That diagonal is the level ``F = 4`` through two saddles at the window's
#:   corners, an open arc of length ``pi * sqrt(2)``; the finder returns the origin on it.
#:   Each pace subgait then translates without turning, and ``u1 = (1, 1)`` paces
#:   *backward* (``u1 = (-1, -1)`` forward).
REFERENCE_NEAR = {
    "trot": (("zero_theta", (0.0, 0.0), None), ("zero_theta", (0.0, 0.0), None)),
    "bound": (("zero_theta", (-0.8, -0.2), (-0.5, -0.5)),
              ("zero_theta", (0.8, 0.2), (0.5, 0.5))),
    "pace": (("zero_theta", (0.0, 0.0), None), ("zero_theta", (0.0, 0.0), None)),
}


def default_reference(name: str, stances) -> list:
    """Default reference shapes ``[alpha*_a, alpha*_b]`` of gait ``name`` (:data:`REFERENCE_NEAR`).

    >>> import geogait as gg
    >>> q = gg.rigid_quadruped()
    >>> [a.round(12) + 0.0 for a in default_reference("trot", [q.stance(1, 3), q.stance(2, 4)])]
    [array([0., 0.]), array([0., 0.])]
    """
    _check_gait(name)
    stances = list(stances) if isinstance(stances, (list, tuple)) else [stances]
    if len(stances) != 2:
        raise ShapeInputError(f"a {name} has two stance pairs; got {len(stances)} stances")
    for st in stances:
        _check_stance(st)
    out = []
    for (_, start, level_of), st in zip(REFERENCE_NEAR[name], stances):
        level = None if level_of is None else float(st.F(np.asarray(level_of, float)))
        out.append(st.reference_point(F_level=level, near=start))
    return out


def check_inputs(name: str, value, lo: float = -1.0, hi: float = 1.0, allow: bool = False):
    """Return ``value`` as a finite float array inside ``[lo, hi]``.

    Raises :class:`~geogait.errors.ShapeInputError` on NaN or inf and
    :class:`~geogait.errors.InputRangeError` outside ``[lo, hi]`` (unless ``allow``).

    >>> check_inputs("u1", [0.5, -1.0])
    array([ 0.5, -1. ])
    """
    v = as_float(value, name)
    if not np.all(np.isfinite(v)):
        raise ShapeInputError(
            f"{name} must be finite; got {value!r}. Inputs are real numbers in [{lo:g}, {hi:g}]."
        )
    if not allow and (np.any(v < lo) or np.any(v > hi)):
        bad = v[(v < lo) | (v > hi)].flat[0]
        raise InputRangeError(
            f"{name} = {bad:g} is outside the allowed range [{lo:g}, {hi:g}]; choose a value "
            "inside it (or pass allow_out_of_range=True to explore beyond the paper's range)."
        )
    return v


def stance_arc(u1, u2, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    """Arc lengths ``(s0, spi)`` of the stance ends from ``alpha*`` (paper eq. 14, slide unit).

    ``s0 = u1 t0 + sigma u2`` and ``spi = -u1 tpi + sigma u2``; broadcasts over arrays.

    >>> stance_arc(1.0, 0.5)
    (1.0, -0.6000000000000001)
    """
    return u1 * t0 + sigma * u2, -u1 * tpi + sigma * u2


def stance_ends(stance, alpha_star, u1, u2, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    r"""Stance end shapes :math:`(\alpha_0, \alpha_\pi)` of many subgaits of one pair (paper eqs. 13-14).

    Evaluates the level curve through ``alpha_star`` (solved once, cached on the stance)
    at the end arc lengths :func:`stance_arc` of every subgait; no ODE solve per subgait.

    Parameters
    ----------
    stance : StancePair
    alpha_star : array, shape (2,)
    u1, u2 : array, broadcastable shapes ``(...)``
        Scaling and sliding inputs (not range-checked here; see :func:`check_inputs`).
    t0, tpi, sigma : float

    Returns
    -------
    alpha_0, alpha_pi : arrays, shape (..., 2)

    Raises
    ------
    ShapeInputError
        On NaN or inf inputs.
    SwingLimitError
        If a stance path leaves the swing limits.

    Examples
    --------
    >>> import geogait as gg
    >>> s13 = gg.rigid_quadruped().stance(1, 3)
    >>> a0, api = stance_ends(s13, [0.0, 0.0], [1.0, -1.0], 0.0)
    >>> a0.shape, bool(np.allclose(a0[0], api[1]))   # u1 -> -u1 swaps the ends
    ((2, 2), True)
    """
    _check_stance(stance)
    u1, u2 = _broadcast(finite(u1, "u1"), finite(u2, "u2"))
    t0, tpi, sigma = (as_scalar(v, n) for v, n in ((t0, "t0"), (tpi, "tpi"), (sigma, "sigma")))
    curve = stance.level_set(alpha_star)
    s0, spi = stance_arc(u1, u2, t0, tpi, sigma)
    curve.check_arc(s0, spi)
    return curve(s0), curve(spi)


def subgait_displacement(stance, alpha_star, u1, u2, t0=T0[0], tpi=T0[1], sigma=SIGMA):
    """Exact displacements ``z`` of many subgaits of one pair at once (the fast evaluator).

    The stance ends of :func:`stance_ends`, then the closed-form holonomy
    (:meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`).

    Parameters
    ----------
    stance : StancePair
    alpha_star : array, shape (2,)
    u1, u2 : array, broadcastable shapes ``(...)``
        Scaling and sliding inputs (not range-checked here; see :func:`check_inputs`).
    t0, tpi, sigma : float

    Returns
    -------
    z : array, shape (..., 3)
        ``(x, y, theta)`` per subgait, in the body frame at the start of its stance.

    Raises
    ------
    ShapeInputError, SwingLimitError

    Examples
    --------
    >>> import geogait as gg
    >>> s13 = gg.rigid_quadruped().stance(1, 3)
    >>> z = subgait_displacement(s13, [0.0, 0.0], [1.0, -1.0], 0.0)
    >>> np.allclose(z[1], gg.se2.inverse(z[0]), atol=1e-12)   # u1 -> -u1 reverses the stance
    True
    """
    a0, api = stance_ends(stance, alpha_star, u1, u2, t0, tpi, sigma)
    return stance.stance_displacement(a0, api, check=False)


def _broadcast(*arrays):
    """``np.broadcast_arrays`` raising :class:`ShapeInputError` when the shapes do not fit."""
    try:
        return np.broadcast_arrays(*arrays)
    except ValueError:
        raise ShapeInputError(
            f"the input arrays do not broadcast to one shape ({[np.shape(v) for v in arrays]}); "
            "pass arrays of one shape or scalars"
        ) from None


def _check_stance(stance) -> None:
    from geogait.mechanics.stance import StancePair

    if not isinstance(stance, StancePair):
        raise ShapeInputError(
            f"stance must be a StancePair (e.g. system.stance(1, 3)); got {type(stance).__name__}"
        )


def _check_gait(name) -> None:
    if not isinstance(name, str) or name not in GAIT_PAIRS:
        raise UnknownNameError(
            f"unknown gait {name!r}; choose one of {', '.join(sorted(GAIT_PAIRS))}"
        )


def _gait_stances(name, system, alpha_star):
    """The system, the two stance pairs and their reference shapes of gait ``name``."""
    from geogait.mechanics.systems import System

    _check_gait(name)
    system = rigid_quadruped() if system is None else system
    if not isinstance(system, System):
        raise ShapeInputError(
            f"system must be a geogait System (e.g. sprawled_quadruped(...)); got "
            f"{type(system).__name__}"
        )
    if system.n_legs < 4:
        raise InputRangeError(
            f"a {name} needs a quadruped (legs 1-4); {system.name} has {system.n_legs} legs"
        )
    stances = [system.stance(*p) for p in GAIT_PAIRS[name]]
    if alpha_star is None:
        alpha_star = default_reference(name, stances)
    else:
        alpha_star = as_last(alpha_star, 2, "alpha_star")
        if alpha_star.shape != (2, 2):
            raise ShapeInputError(
                f"alpha_star must be two reference shapes, one per stance pair, shape (2, 2); "
                f"got shape {alpha_star.shape}"
            )
    return system, stances, alpha_star


def turning_radius(z):
    r"""Signed turning radius of paper eq. 16, :math:`r = |z_{xy}| / (2 \sin(z_\theta / 2))`.

    ``inf`` when the gait does not rotate, i.e. ``|z_theta| < 1e-12`` (numerical zero:
    exact results carry rounding errors of about 1e-13).

    Parameters
    ----------
    z : array, shape (..., 3)

    Examples
    --------
    >>> float(turning_radius([0.0, 2.0, 0.0]))
    inf
    >>> round(float(turning_radius([1.0, 1.0, np.pi / 2])), 12)
    1.0
    """
    z = as_last(z, 3, "z")
    d = np.hypot(z[..., 0], z[..., 1])
    s = 2 * np.sin(z[..., 2] / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(z[..., 2]) < ROTATION_ZERO, np.inf, d / np.where(s == 0, 1.0, s))


@dataclass(frozen=True)
class Trajectory:
    """A sampled gait trajectory; every array's first axis is the sample.

    Attributes
    ----------
    tau : array, shape (n,)
        Gait phase, accumulated over cycles (cycle ``k`` covers ``[2 pi k, 2 pi (k + 1)]``).
    cycle : array of int, shape (n,)
    alpha : array, shape (n, n_legs)
        Full shape (every leg's swing angle).
    contact : array of bool, shape (n, n_legs)
    pose : array, shape (n, 3)
        World body pose ``(x, y, theta)``; ``theta`` is continuous (not wrapped).
    feet : array, shape (n, n_legs, 2)
        World foot positions.
    segment : array of int, shape (n,)
        Which gait of a composite run each sample belongs to (0 otherwise).
    system : System
    """

    tau: np.ndarray
    cycle: np.ndarray
    alpha: np.ndarray
    contact: np.ndarray
    pose: np.ndarray
    feet: np.ndarray
    segment: np.ndarray
    system: object

    def __len__(self) -> int:
        return len(self.tau)


class Subgait:
    """One subgait of a stance pair (paper eq. 6; its stance ends by paper eqs. 10, 13, 14).

    Parameters
    ----------
    stance : StancePair
    alpha_star : array, shape (2,), optional
        Reference shape; found on the theta-panel's zero contour near the origin if omitted.
    u1, u2 : float
        Scaling and sliding inputs in ``[-1, 1]``.
    t0, tpi : float
        Path lengths (fiducial 0.8, 0.8).
    sigma : float
        Slide unit (0.4).
    allow_out_of_range : bool
        Permit inputs outside ``[-1, 1]``.

    Raises
    ------
    ShapeInputError, InputRangeError, SwingLimitError, SingularShapeError

    Examples
    --------
    >>> import geogait as gg
    >>> sg = Subgait(gg.rigid_quadruped().stance(1, 3), u1=1.0)
    >>> sg.displacement().round(6) + 0.0
    array([-0.244297,  0.867142,  0.      ])
    """

    def __init__(self, stance, alpha_star=None, u1=1.0, u2=0.0, t0=T0[0], tpi=T0[1],
                 sigma=SIGMA, allow_out_of_range=False):
        _check_stance(stance)
        self.stance = stance
        self.u1, self.u2 = (check_inputs(n, v, allow=allow_out_of_range)
                            for n, v in (("u1", u1), ("u2", u2)))
        if self.u1.shape != () or self.u2.shape != ():
            raise ShapeInputError(
                f"a subgait has one scaling and one sliding input; got u1 = {u1!r}, u2 = {u2!r}"
            )
        self.u1, self.u2 = float(self.u1), float(self.u2)
        self.t0, self.tpi, self.sigma = (as_scalar(v, n)
                                         for v, n in ((t0, "t0"), (tpi, "tpi"), (sigma, "sigma")))
        self.alpha_star = (stance.reference_point() if alpha_star is None
                           else as_last(alpha_star, 2, "alpha_star"))
        self.curve = stance.level_set(self.alpha_star)
        self.s0, self.spi = stance_arc(self.u1, self.u2, self.t0, self.tpi, self.sigma)
        self.alpha_0, self.alpha_pi = stance_ends(stance, self.alpha_star, self.u1, self.u2,
                                                  self.t0, self.tpi, self.sigma)

    def __repr__(self):
        return f"Subgait({self.stance.name}, u1={self.u1:g}, u2={self.u2:g})"

    @property
    def path_length(self) -> float:
        """Signed stance arc length ``spi - s0`` (negative: against ``DeltaAlpha_F``)."""
        return self.spi - self.s0

    def displacement(self, method: str = "closed_form") -> np.ndarray:
        """Net displacement ``(x, y, theta)`` of one subgait cycle, shape ``(3,)``.

        ``method="closed_form"`` (default) uses the pinned-feet holonomy;
        ``method="ode"`` solves the flow from ``alpha_star`` and integrates the stance on
        SE(2) (the independent baseline).  Another method raises
        :class:`~geogait.errors.UnknownNameError`.
        """
        if not isinstance(method, str) or method not in ("closed_form", "ode"):
            raise UnknownNameError(f"unknown method {method!r}; choose one of closed_form, ode")
        if method == "closed_form":
            return self.stance.stance_displacement(self.alpha_0, self.alpha_pi, check=False)
        if method == "ode":
            a0 = flow(self.stance, self.alpha_star, self.s0) if self.s0 else self.alpha_star
            return integrate_stance(self.stance, a0, self.path_length)[1]
        raise UnknownNameError(f"unknown method {method!r}; choose one of closed_form, ode")

    def shape(self, tau) -> np.ndarray:
        """Reduced shape at gait phase ``tau (...)`` (any real; taken mod 2 pi): ``(..., 2)``."""
        tau = np.mod(finite(tau, "tau"), 2 * np.pi)
        frac = np.where(tau <= np.pi, tau / np.pi, (2 * np.pi - tau) / np.pi)
        return self.curve(self.s0 + frac * self.path_length)

    def in_stance(self, tau) -> np.ndarray:
        """Contact state at ``tau``: True on ``[0, pi)``, False on ``[pi, 2 pi)``."""
        return np.mod(finite(tau, "tau"), 2 * np.pi) < np.pi

    def stance_velocity(self, tau) -> np.ndarray:
        """Body velocity per unit gait phase during the stance, body frame, shape ``(..., 3)``.

        The panel along the stance path times the signed path speed:
        ``dz(alpha(tau)) * path_length / pi`` for ``tau`` in ``[0, pi]``.  Integrating its
        theta row over the stance gives the subgait's rotation exactly (rotations commute);
        the translation rows are body-frame rates and integrate to the displacement only
        when the body does not turn during the stance.
        """
        tau = finite(tau, "tau")
        return self.stance.panel(self.shape(np.clip(tau, 0.0, np.pi))) * (self.path_length / np.pi)

    def stance_pose(self, tau) -> np.ndarray:
        """Body displacement from the cycle start at phase ``tau (...)``, shape ``(..., 3)``."""
        tau = np.mod(finite(tau, "tau"), 2 * np.pi)
        s = self.s0 + np.minimum(tau, np.pi) / np.pi * self.path_length
        return self.stance.stance_displacement(self.alpha_0, self.curve(s), check=False)


class TwoBeatGait:
    """A two-beat gait: two subgaits with 50 % duty and half-cycle phasing.

    Parameters
    ----------
    name : {"trot", "bound", "pace"}
    u1, u2 : pairs of float
        Scaling and sliding inputs of the first and second subgait, e.g.
        ``u1 = (u1_13, u1_24)`` for a trot.  Each in ``[-1, 1]``.
    system : System, optional
        The rigid quadruped by default; any :func:`~geogait.mechanics.systems.sprawled_quadruped`.
    t0, tpi, sigma : float
    alpha_star : pair of arrays shaped (2,), optional
        Reference shapes; found automatically by default.
    allow_out_of_range : bool

    Raises
    ------
    UnknownNameError
        For a gait name other than trot, bound or pace.
    ShapeInputError, InputRangeError, SwingLimitError, SingularShapeError

    Examples
    --------
    >>> import geogait as gg
    >>> right = gg.TwoBeatGait("trot", u1=(-1, 1)).net_displacement()
    >>> bool(right[0] > 0.1 and abs(right[1]) < 1e-10 and abs(right[2]) < 1e-10)
    True
    """

    def __init__(self, name="trot", u1=(1.0, 1.0), u2=(0.0, 0.0), system=None, t0=T0[0], tpi=T0[1],
                 sigma=SIGMA, alpha_star=None, allow_out_of_range=False):
        self.name = name
        self.system, stances, alpha_star = _gait_stances(name, system, alpha_star)
        u1 = check_inputs("u1", u1, allow=allow_out_of_range)
        u2 = check_inputs("u2", u2, allow=allow_out_of_range)
        if u1.shape != (2,) or u2.shape != (2,):
            raise ShapeInputError(
                f"u1 and u2 must each be a pair (one per subgait); got {u1!r}, {u2!r}"
            )
        self.u1, self.u2 = tuple(u1), tuple(u2)
        self.pairs = GAIT_PAIRS[name]
        self.subgaits = tuple(
            Subgait(s, a, u1[k], u2[k], t0, tpi, sigma, allow_out_of_range)
            for k, (s, a) in enumerate(zip(stances, alpha_star))
        )

    def __repr__(self):
        return f"TwoBeatGait({self.name!r}, u1={self.u1}, u2={self.u2})"

    @property
    def label(self) -> str:
        a, b = (f"{p[0]}{p[1]}" for p in self.pairs)
        return f"{self.name} S{a}<->S{b}"

    def subgait_displacements(self, method="closed_form") -> np.ndarray:
        """Both subgaits' displacements ``[z_a, z_b]``, shape ``(2, 3)``.

        ``method`` is ``"closed_form"`` or ``"ode"``, as in :meth:`Subgait.displacement`.
        """
        return np.stack([sg.displacement(method) for sg in self.subgaits])

    def net_displacement(self, cycles: int = 1, method="closed_form") -> np.ndarray:
        """Exact net displacement ``(z_a * z_b)^cycles``, shape ``(3,)``.

        The group product of the subgaits' displacements, where paper eq. 11 writes their
        sum (:meth:`sum_approximation`; conventions C7).
        ``cycles`` is an int >= 0 (:class:`~geogait.errors.ShapeInputError` for ``2.5``:
        a cycle count is never rounded).
        """
        cycles = as_count(cycles, "cycles", lo=0)
        za, zb = self.subgait_displacements(method)
        return se2.power(se2.compose(za, zb), cycles)

    def sum_approximation(self) -> np.ndarray:
        """Paper eq. 11 read literally, ``z_a + z_b`` (exact only without rotation), ``(3,)``."""
        return self.subgait_displacements().sum(0)

    def two_beat_panel(self, tau):
        r"""The two-beat stratified panel of paper eq. 12 over the first half cycle.

        At phase ``tau`` in ``[0, pi]`` the first pair stands at ``alpha_a(tau)`` while the
        second pair's legs swing back and sit at ``alpha_b(pi - tau)`` of their own stance
        path (the mirrored phase, the paper's ":math:`-\tau`").  The panel is the sum of the
        two subpanels there.

        Parameters
        ----------
        tau : array, shape (n,)

        Returns
        -------
        dz_a, dz_b, dz : arrays, shape (n, 3)
            Subpanels of the first and second pair and their sum.
        alpha_a, alpha_b : arrays, shape (n, 2)
            Where the panels are evaluated.

        Examples
        --------
        >>> g = TwoBeatGait("trot")
        >>> dza, dzb, dz, aa, ab = g.two_beat_panel(np.linspace(0, np.pi, 5))
        >>> bool(np.allclose(dz, dza + dzb)) and dz.shape
        (5, 3)
        """
        tau = np.clip(finite(tau, "tau"), 0.0, np.pi)
        sa, sb = self.subgaits
        aa, ab = sa.shape(tau), sb.shape(np.pi - tau)
        dza, dzb = sa.stance.panel(aa), sb.stance.panel(ab)
        return dza, dzb, dza + dzb, aa, ab

    def turning_radius(self) -> float:
        """Signed turning radius of the per-cycle displacement (paper eq. 16)."""
        return float(turning_radius(self.net_displacement()))

    def trajectory(self, cycles: int = 1, n_per_cycle: int = 200, g0=None) -> Trajectory:
        """Sample the body, shapes and contacts over ``cycles`` cycles; see :class:`Trajectory`."""
        parts = [(sg, p, k * np.pi) for k, (sg, p) in enumerate(zip(self.subgaits, self.pairs))]
        return _sample(parts, self.system, cycles, n_per_cycle, g0)


def subgait_trajectory(subgait, cycles=1, n_per_cycle=200, g0=None) -> Trajectory:
    """Trajectory of a single subgait repeated (the four-bar gait of Sec. II-D, paper eq. 6)."""
    if not isinstance(subgait, Subgait):
        raise ShapeInputError(f"subgait must be a Subgait; got {type(subgait).__name__}")
    return _sample([(subgait, subgait.stance.pair, 0.0)], subgait.stance.system, cycles,
                   n_per_cycle, g0)


def _check_samples(cycles, n_per_cycle, used: int = 0):
    """Checked ``(cycles, n_per_cycle)`` of a trajectory that adds to ``used`` samples."""
    cycles = as_count(cycles, "cycles", lo=1)
    n = as_count(n_per_cycle, "n_per_cycle", lo=2)
    if used + cycles * n + 1 > MAX_SAMPLES:
        raise InputRangeError(
            f"{cycles} cycles of {n} samples ({used + cycles * n + 1} samples in all) exceed the "
            f"limit of {MAX_SAMPLES} samples per trajectory; ask for fewer cycles or samples"
        )
    return cycles, n


def _sample(parts, system, cycles, n_per_cycle, g0) -> Trajectory:
    cycles, n = _check_samples(cycles, n_per_cycle)
    g = np.zeros(3) if g0 is None else as_last(g0, 3, "g0")
    if g.shape != (3,):
        raise ShapeInputError(f"g0 must be one pose (x, y, theta), shape (3,); got {g.shape}")
    tau1 = np.arange(n) * (2 * np.pi / n)
    nl = system.n_legs
    alpha1 = np.zeros((n, nl))
    contact1 = np.zeros((n, nl), bool)
    rel = np.zeros((n, 3))  # body pose relative to the cycle start
    acc = np.zeros(3)  # displacement of the parts already finished in the cycle
    for sg, pair, phase in parts:
        local = tau1 - phase
        cols = [p - 1 for p in pair]
        alpha1[:, cols] = sg.shape(local)
        contact1[:, cols] = sg.in_stance(local)[:, None]
    for sg, pair, phase in parts:
        local = np.mod(tau1 - phase, 2 * np.pi)
        during = (tau1 >= phase) & (tau1 < phase + np.pi)
        after = tau1 >= phase + np.pi
        if np.any(during):
            rel[during] = se2.compose(np.broadcast_to(acc, (during.sum(), 3)),
                                      sg.stance_pose(local[during]))
        acc = se2.compose(acc, sg.displacement())
        rel[after] = acc
    z = acc
    taus, cyc, alphas, contacts, poses = [], [], [], [], []
    for k in range(cycles):
        taus.append(tau1 + 2 * np.pi * k)
        cyc.append(np.full(n, k))
        alphas.append(alpha1)
        contacts.append(contact1)
        poses.append(se2.compose(np.broadcast_to(g, rel.shape), rel))
        g = se2.compose(g, z)
    taus.append([2 * np.pi * cycles])
    cyc.append([cycles - 1])
    alphas.append(alpha1[:1])
    contacts.append(contact1[:1])
    poses.append(g[None])
    pose = np.concatenate(poses)
    pose[:, 2] = np.unwrap(pose[:, 2])
    alpha = np.concatenate(alphas)
    feet_body = system.foot_positions(alpha)
    feet = se2.act(pose[:, None, :], feet_body)
    return Trajectory(np.concatenate(taus), np.concatenate(cyc).astype(int), alpha,
                      np.concatenate(contacts), pose, feet, np.zeros(len(pose), int), system)


def composite(steps, n_per_cycle: int = 200, g0=None) -> Trajectory:
    """A run of several gaits in sequence, each for some cycles, each from where the last ended.

    Parameters
    ----------
    steps : list of (TwoBeatGait, int)
    n_per_cycle : int
    g0 : array, shape (3,), optional

    Returns
    -------
    Trajectory
        ``segment`` tells which step each sample belongs to; ``tau`` and ``cycle`` run on.

    Examples
    --------
    >>> import geogait as gg
    >>> fwd = gg.TwoBeatGait("trot")
    >>> tr = composite([(fwd, 2), (fwd, 1)], n_per_cycle=10)
    >>> np.allclose(tr.pose[-1], fwd.net_displacement(3))
    True
    """
    g = np.zeros(3) if g0 is None else as_last(g0, 3, "g0")
    if g.shape != (3,):
        raise ShapeInputError(f"g0 must be one pose (x, y, theta), shape (3,); got {g.shape}")
    try:
        steps = [tuple(step) for step in steps]
    except TypeError:
        raise ShapeInputError(
            f"steps must be a list of (TwoBeatGait, cycles) pairs; got {steps!r}") from None
    used = 0
    for step in steps:
        if len(step) != 2 or not isinstance(step[0], TwoBeatGait):
            raise ShapeInputError(
                f"each step must be a (TwoBeatGait, cycles) pair; got {step!r}")
        cycles, n = _check_samples(step[1], n_per_cycle, used)
        used += cycles * n
    parts, c0 = [], 0
    for k, (gait, cycles) in enumerate(steps):
        tr = gait.trajectory(cycles, n_per_cycle, g)
        keep = slice(None) if k == len(steps) - 1 else slice(0, -1)
        parts.append((tr, keep, c0, k))
        g = tr.pose[-1].copy()
        g[2] = se2.wrap(g[2])
        c0 += cycles
    if not parts:
        raise InputRangeError("composite needs at least one (gait, cycles) step")

    def cat(field):
        return np.concatenate([getattr(tr, field)[keep] for tr, keep, _, _ in parts])

    pose = cat("pose")
    pose[:, 2] = np.unwrap(pose[:, 2])
    return Trajectory(
        np.concatenate([tr.tau[keep] + 2 * np.pi * c for tr, keep, c, _ in parts]),
        np.concatenate([tr.cycle[keep] + c for tr, keep, c, _ in parts]),
        cat("alpha"), cat("contact"), pose, cat("feet"),
        np.concatenate([np.full(len(tr.tau[keep]), k) for tr, keep, _, k in parts]),
        parts[0][0].system,
    )


def subgait_pair(name="trot", u1a=1.0, u1b=1.0, u2a=0.0, u2b=0.0, system=None, t0=T0[0],
                  tpi=T0[1], sigma=SIGMA, alpha_star=None, allow_out_of_range=False):
    """Checked inputs -> the two subgaits' displacements ``(z_a, z_b)``, each ``(..., 3)``."""
    system, stances, alpha_star = _gait_stances(name, system, alpha_star)
    ins = [check_inputs(n, v, allow=allow_out_of_range)
           for n, v in (("u1", u1a), ("u1", u1b), ("u2", u2a), ("u2", u2b))]
    u1a, u1b, u2a, u2b = _broadcast(*ins)
    za = subgait_displacement(stances[0], alpha_star[0], u1a, u2a, t0, tpi, sigma)
    zb = subgait_displacement(stances[1], alpha_star[1], u1b, u2b, t0, tpi, sigma)
    return za, zb


def cycle_displacement(name="trot", u1a=1.0, u1b=1.0, u2a=0.0, u2b=0.0, system=None, t0=T0[0],
                       tpi=T0[1], sigma=SIGMA, alpha_star=None, allow_out_of_range=False):
    """Per-cycle displacements ``z = z_a * z_b`` of many two-beat gaits at once (fast evaluator).

    Vectorised and exact: :func:`subgait_displacement` for each pair, then the group
    product (conventions C7).  For the two factors call :func:`subgait_displacement`.

    Parameters
    ----------
    name : {"trot", "bound", "pace"}
    u1a, u1b, u2a, u2b : arrays, broadcastable shapes ``(...)``
        Scaling and sliding inputs of the first and second subgait, each in ``[-1, 1]``.
    system : System, optional
        The rigid quadruped by default.
    t0, tpi, sigma : float
    alpha_star : pair of arrays shaped (2,), optional
        Reference shapes; :func:`default_reference` by default.
    allow_out_of_range : bool

    Returns
    -------
    z : array, shape (..., 3)
        ``(x, y, theta)`` per cycle, in the body frame at the start of the cycle.

    Raises
    ------
    UnknownNameError, ShapeInputError, InputRangeError, SwingLimitError

    Examples
    --------
    >>> z = cycle_displacement("trot", [1.0, -1.0], 1.0)
    >>> z.shape, bool(np.allclose(z[0], TwoBeatGait("trot").net_displacement(), atol=1e-12))
    ((2, 3), True)
    """
    return se2.compose(*subgait_pair(name, u1a, u1b, u2a, u2b, system, t0, tpi, sigma,
                                      alpha_star, allow_out_of_range))


def gauss_legendre_phase(n: int):
    """Gauss-Legendre nodes and weights for integrals over the stance phase ``[0, pi]``.

    Parameters
    ----------
    n : int
        Number of points; exact for polynomials of degree ``2 n - 1`` in ``tau``.

    Returns
    -------
    tau, w : arrays, shape (n,)
        Nodes in ``(0, pi)`` and weights summing to ``pi``.

    Examples
    --------
    >>> tau, w = gauss_legendre_phase(3)
    >>> bool(np.isclose(w.sum(), np.pi)), bool(np.isclose((w * tau ** 2).sum(), np.pi ** 3 / 3))
    (True, True)
    """
    n = as_count(n, "n", lo=1, hi=MAX_QUADRATURE)
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1) * np.pi / 2, w * np.pi / 2


def panel_integral(gait, n_quad: int = 24, rotate: bool = False, per_subgait: bool = False):
    r"""Integral of the two-beat panel (paper eq. 12) over the half cycle, by Gauss-Legendre.

    The integrand is the body velocity per unit gait phase of both stances,
    :meth:`Subgait.stance_velocity`: the first pair at phase ``tau`` plus the second pair at
    its mirrored phase ``pi - tau`` (the two-beat panel times the path speeds), integrated
    over ``tau`` in ``[0, pi]``.

    * ``rotate=False``: the body-frame velocities are summed as they are.  This is the
      paper's first-order reading of the panel: its theta row is the net rotation exactly
      (planar rotations commute), its x and y rows differ from the net translation by how
      much the body turns during the stances.
    * ``rotate=True``: each (x, y) velocity is first rotated by the body's heading at that
      instant, measured in the frame at the start of the cycle (heading
      :math:`\theta_a(\tau)` during the first stance, :math:`z_a^\theta + \theta_b(\tau)`
      during the second).  The x and y rows then integrate the world-frame velocity and
      reproduce the net translation of :meth:`TwoBeatGait.net_displacement` up to the
      quadrature error; the theta row is unchanged.

    Parameters
    ----------
    gait : TwoBeatGait
    n_quad : int
        Gauss-Legendre points on ``[0, pi]`` (see :func:`gauss_legendre_phase`).
    rotate : bool
        Rotate the translation rates into the cycle-start frame before integrating.
    per_subgait : bool
        Return the two stances' contributions separately.

    Returns
    -------
    array, shape (3,) or (2, 3) with ``per_subgait``
        Rows ``(x, y, theta)``; with ``per_subgait`` the first and the second subgait.

    Notes
    -----
    With :math:`v_k(\tau) = dz_k(\alpha_k(\tau))\, \ell_k / \pi` (:math:`\ell_k` the signed
    stance path length) and :math:`(t_i, w_i)` the nodes and weights,

    .. math::
        I = \sum_i w_i \left[ R(\phi_a(t_i))\, v_a(t_i) + R(\phi_b(\pi - t_i))\, v_b(\pi - t_i)
        \right],

    with :math:`R` the identity (``rotate=False``) or the rotation by the heading
    :math:`\phi` (``rotate=True``) acting on the (x, y) rows.

    Examples
    --------
    >>> g = TwoBeatGait("trot", u1=(1, 1))
    >>> z = g.net_displacement()
    >>> bool(np.allclose(panel_integral(g, 32, rotate=True), z, atol=1e-10))
    True
    >>> bool(abs(panel_integral(g, 32)[1] - z[1]) > 1e-3)  # the plain panel misses the turning
    True
    """
    if not isinstance(gait, TwoBeatGait):
        raise ShapeInputError(f"gait must be a TwoBeatGait; got {type(gait).__name__}")
    t, w = gauss_legendre_phase(n_quad)
    sa, sb = gait.subgaits
    pa = sa.stance_velocity(t)
    pb = sb.stance_velocity(np.pi - t)
    if rotate:
        tha = sa.stance_pose(t)[:, 2]
        thb = sa.displacement()[2] + sb.stance_pose(np.pi - t)[:, 2]
        pa, pb = (np.stack([np.cos(th) * v[:, 0] - np.sin(th) * v[:, 1],
                            np.sin(th) * v[:, 0] + np.cos(th) * v[:, 1], v[:, 2]], -1)
                  for th, v in ((tha, pa), (thb, pb)))
    if per_subgait:
        return np.stack([(pa * w[:, None]).sum(0), (pb * w[:, None]).sum(0)])
    return ((pa + pb) * w[:, None]).sum(0)
