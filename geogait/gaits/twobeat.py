"""Two-beat gaits (trot, bound, pace): :class:`TwoBeatGait`, runs of them and their panels.

>>> import geogait as gg
>>> z = TwoBeatGait("trot", u1=(1, 1)).net_displacement()
>>> bool(abs(z[0]) < 1e-10 and abs(z[2]) < 1e-10 and z[1] > 1.7)
True
"""

from __future__ import annotations

import numpy as np

from geogait._arrays import as_count, as_last, finite
from geogait.errors import InputRangeError, ShapeInputError
from geogait.mechanics import se2
from geogait.gaits.pairs import GAIT_PAIRS, SIGMA, T0, check_inputs, resolve_gait
from geogait.gaits.subgaits import Subgait, turning_radius
from geogait.gaits.trajectory import Trajectory, check_samples, sample_trajectory

__all__ = [
    "TwoBeatGait", "composite", "gauss_legendre_phase", "panel_integral", "MAX_QUADRATURE"
]

#: Most Gauss-Legendre points of :func:`gauss_legendre_phase` (its companion matrix is
#: ``n x n``; 24-48 points already integrate the panels to 1e-10).
MAX_QUADRATURE = 1000


class TwoBeatGait:
    """A two-beat gait: two subgaits with 50 % duty and half-cycle phasing.

    Parameters
    ----------
    name : {"trot", "bound", "pace"}
    u1, u2 : pairs of float
        Scaling and sliding inputs of the first and second subgait, e.g.
        ``u1 = (u1_13, u1_24)`` for a trot.  Each in ``[-1, 1]``.
    system, t0, tpi, sigma, alpha_star, allow_out_of_range
        As for :func:`~geogait.gaits.evaluator.cycle_displacement`.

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
        _, self.system, stances, alpha_star = resolve_gait(name, system, alpha_star)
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
        """Sample the body, shapes and contacts over ``cycles`` cycles; see :class:`~geogait.gaits.trajectory.Trajectory`."""
        parts = [(sg, p, k * np.pi) for k, (sg, p) in enumerate(zip(self.subgaits, self.pairs))]
        return sample_trajectory(parts, self.system, cycles, n_per_cycle, g0)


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
        cycles, n = check_samples(step[1], n_per_cycle, used)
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
