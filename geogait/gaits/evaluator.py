"""The exact per-cycle evaluator of two-beat gaits: :class:`CycleEvaluator`, :func:`cycle_displacement`.

>>> cycle_displacement("trot", [1.0, -1.0], 1.0).shape
(2, 3)
"""

from __future__ import annotations

import numpy as np

from geogait.mechanics import se2
from geogait.gaits.pairs import SIGMA, T0, broadcast_inputs, check_inputs, resolve_gait
from geogait.gaits.subgaits import subgait_displacement

__all__ = [
    "CycleEvaluator", "cycle_displacement", "subgait_pair"
]

class CycleEvaluator:
    """The exact per-cycle displacement of one resolved two-beat gait (the fast evaluator).

    Resolves the gait once (:func:`~geogait.gaits.pairs.resolve_gait`); :meth:`subgait` is
    :func:`~geogait.gaits.subgaits.subgait_displacement` of pair ``k`` and :meth:`cycle` the
    group product of both (conventions C7).  Parameters as :func:`cycle_displacement`.

    >>> ev = CycleEvaluator("trot")
    >>> ev.cycle(1.0, 1.0, 0.0, 0.0).round(6) + 0.0
    array([0.      , 1.734284, 0.      ])
    """

    def __init__(self, gait="trot", system=None, t0=T0[0], tpi=T0[1], sigma=SIGMA, alpha_star=None):
        self.parts = resolve_gait(gait, system, alpha_star)
        self.gait = gait
        self.system, self.stances, self.alpha_star = self.parts[1:]
        self.t0, self.tpi, self.sigma = t0, tpi, sigma

    def subgait(self, k: int, u1, u2) -> np.ndarray:
        """Displacements ``(..., 3)`` of subgait ``k`` (0 or 1) at ``(u1, u2)`` (not range-checked)."""
        return subgait_displacement(self.stances[k], self.alpha_star[k], u1, u2, self.t0,
                                    self.tpi, self.sigma)

    def pair(self, u1a=1.0, u1b=1.0, u2a=0.0, u2b=0.0, allow_out_of_range=False):
        """Checked inputs -> the two subgaits' displacements ``(z_a, z_b)``, each ``(..., 3)``."""
        ins = [check_inputs(n, v, allow=allow_out_of_range)
               for n, v in (("u1", u1a), ("u1", u1b), ("u2", u2a), ("u2", u2b))]
        u1a, u1b, u2a, u2b = broadcast_inputs(*ins)
        return self.subgait(0, u1a, u2a), self.subgait(1, u1b, u2b)

    def cycle(self, u1a=1.0, u1b=1.0, u2a=0.0, u2b=0.0, allow_out_of_range=False) -> np.ndarray:
        """Per-cycle displacements ``z_a * z_b``, shape ``(..., 3)`` (checked inputs)."""
        return se2.compose(*self.pair(u1a, u1b, u2a, u2b, allow_out_of_range))


def subgait_pair(name="trot", u1a=1.0, u1b=1.0, u2a=0.0, u2b=0.0, system=None, t0=T0[0],
                 tpi=T0[1], sigma=SIGMA, alpha_star=None, allow_out_of_range=False):
    """Checked inputs -> the two subgaits' displacements ``(z_a, z_b)``, each ``(..., 3)``."""
    return CycleEvaluator(name, system, t0, tpi, sigma, alpha_star).pair(
        u1a, u1b, u2a, u2b, allow_out_of_range)


def cycle_displacement(name="trot", u1a=1.0, u1b=1.0, u2a=0.0, u2b=0.0, system=None, t0=T0[0],
                       tpi=T0[1], sigma=SIGMA, alpha_star=None, allow_out_of_range=False):
    """Per-cycle displacements ``z = z_a * z_b`` of many two-beat gaits at once (fast evaluator).

    Vectorised and exact: :func:`~geogait.gaits.subgaits.subgait_displacement` for each pair, then the group
    product (conventions C7).  For the two factors call :func:`~geogait.gaits.subgaits.subgait_displacement`.

    Parameters
    ----------
    name : {"trot", "bound", "pace"}
    u1a, u1b, u2a, u2b : arrays, broadcastable shapes ``(...)``
        Scaling and sliding inputs of the first and second subgait, each in ``[-1, 1]``.
    system : System, optional
        The rigid quadruped by default.
    t0, tpi, sigma : float
    alpha_star : pair of arrays shaped (2,), optional
        Reference shapes; :func:`~geogait.gaits.pairs.default_reference` by default.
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
    >>> import geogait as gg
    >>> z = cycle_displacement("trot", [1.0, -1.0], 1.0)
    >>> z.shape, bool(np.allclose(z[0], gg.TwoBeatGait("trot").net_displacement(), atol=1e-12))
    ((2, 3), True)
    """
    return CycleEvaluator(name, system, t0, tpi, sigma, alpha_star).cycle(
        u1a, u1b, u2a, u2b, allow_out_of_range)


