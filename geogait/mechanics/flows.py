r"""Flows along the unit field ``DeltaAlpha_F`` and the integrated stance motion.

The flow :math:`\Phi^t` solves :math:`\dot\alpha = \Delta\alpha_F(\alpha)` with unit speed,
so ``t`` is arc length in shape space (conventions C4).  :func:`flow` is one DOP853 solve at
``rtol = atol = 1e-12`` projected back onto the level set (accurate to about ``1e-11``);
:func:`integrate_stance` integrates ``xi = -A alpha_dot`` on SE(2) with the shape, the
independent cross-check of the closed form
:meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`.

>>> import geogait as gg
>>> s = gg.rigid_quadruped().stance(1, 3)
>>> a1 = s.flow([0.0, 0.0], 0.8)
>>> float(abs(s.F(a1) - s.F([0.0, 0.0]))) < 1e-12
True
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from geogait.mechanics import se2
from geogait._arrays import as_count, as_last, as_scalar, finite
from geogait.errors import InputRangeError, ShapeInputError, SingularShapeError, SwingLimitError
from geogait.mechanics.levelcurve import (
    MAX_POINTS,
    SEPARATRIX_STEP,
    check_pair,
    project_to_level,
    saddle_events,
    singular_event,
)
from geogait.tolerances import ODE_ATOL, ODE_RTOL, WINDOW_SLACK

__all__ = ["flow", "integrate_stance", "MAX_FLOW"]

#: Longest flow :func:`flow` and :func:`integrate_stance` integrate (arc length): the bound
#: of a level curve's solve (every level curve here closes within 30); for longer times on a
#: closed curve use :meth:`geogait.mechanics.stance.StancePair.level_set`, which is periodic.
MAX_FLOW = 400.0


def _check_flow_time(t) -> None:
    if np.any(np.abs(t) > MAX_FLOW):
        raise InputRangeError(
            f"a flow time of {float(np.max(np.abs(t))):.6g} is beyond the limit of {MAX_FLOW:g} "
            "(arc length); for a closed level curve evaluate level_set(alpha0) at the time "
            "modulo its period"
        )


def _raise_singular(stance, alpha0, y):
    raise SingularShapeError(
        f"the flow of {stance.name} from {np.array2string(np.asarray(alpha0), precision=6)} runs "
        f"into the singular shape near {np.array2string(y[:2], precision=6)} (a critical point of F, "
        "where every limb motion slips). Shorten the flow time or start on another level set."
    )


def flow(stance, alpha0, t, project: bool = True) -> np.ndarray:
    r"""Flow ``alpha0`` along ``DeltaAlpha_F`` for signed arc length ``t``: :math:`\Phi^t(\alpha_0)`.

    Paper eq. 5 with unit pacing (flow time is arc length).

    Parameters
    ----------
    stance : StancePair
    alpha0 : array, shape (2,)
        Start shape (not singular).
    t : float or array, shape (n,)
        Signed flow times; negative flows against the field.

    Returns
    -------
    alpha : array, shape (2,) or (n, 2)

    Raises
    ------
    SingularShapeError
        If ``alpha0`` is singular or the flow runs into a singular shape.

    Examples
    --------
    >>> import geogait as gg
    >>> s = gg.rigid_quadruped().stance(1, 3)
    >>> a = s.flow([0.0, 0.0], [0.5, -0.5])
    >>> np.allclose(s.flow(a[0], -0.5), [0.0, 0.0], atol=1e-10)
    True
    """
    check_pair(stance)
    a0 = as_last(alpha0, 2, "alpha0")
    if a0.size == 0:
        return np.zeros(a0.shape[:-1] + np.shape(finite(t, "t")) + (2,))
    if a0.shape != (2,):
        return np.stack([flow(stance, a, t, project) for a in a0.reshape(-1, 2)]).reshape(
            a0.shape[:-1] + np.shape(t) + (2,)
        )
    stance.flow_field(a0)  # raises at a singular start
    ts = finite(t, "t")
    _check_flow_time(ts)
    scalar = ts.ndim == 0
    ts = np.atleast_1d(ts)
    out = np.empty(ts.shape + (2,))
    F0 = stance.F(a0)
    for sign in (1.0, -1.0):
        sel = (ts * sign) > 0
        if not np.any(sel):
            continue
        T = float(np.max(np.abs(ts[sel])))
        events_s, saddles = saddle_events(stance, F0, sign)
        sol = solve_ivp(
            lambda _s, y: sign * stance.flow_field_scalar(y),
            (0.0, T),
            a0,
            method="DOP853",
            rtol=ODE_RTOL,
            atol=ODE_ATOL,
            dense_output=True,
            events=[singular_event(stance)] + events_s,
            max_step=SEPARATRIX_STEP if saddles else np.inf,
        )
        if sol.status == 1:
            hit = next(k for k, te in enumerate(sol.t_events) if te.size)
            _raise_singular(stance, a0, sol.y_events[hit][0])
        out[sel] = sol.sol(np.abs(ts[sel])).T
    out[ts == 0] = a0
    if project:
        out = project_to_level(stance, out, F0)
    return out[0] if scalar else out


def integrate_stance(stance, alpha0, t, g0=None, n_eval: int | None = None, check_window: bool = True):
    r"""Integrate a stance: flow the shape for arc length ``t`` and reconstruct the body on SE(2).

    Solves :math:`\dot\alpha = \sigma\,\Delta\alpha_F`, :math:`\xi = -A\dot\alpha`,
    :math:`\dot g = g\,\hat\xi` (:math:`\sigma = \operatorname{sign} t`; paper eqs. 7-8) with
    DOP853 at ``rtol = atol = 1e-12``.  Independent of the closed form of
    :meth:`~geogait.mechanics.pair.PairGeometry.stance_displacement`; the two agree to 1e-9.

    Parameters
    ----------
    stance : StancePair
    alpha0 : array, shape (2,)
    t : float
        Signed arc length.
    g0 : array, shape (3,), optional
        Body pose at the start (identity by default).
    n_eval : int, optional
        Also return the path sampled at ``n_eval`` evenly spaced arc lengths.

    Returns
    -------
    alpha_end : array, shape (2,)
    g_end : array, shape (3,)
        Body pose at the end; with ``g0`` the identity this is the displacement.
    path : (s, alpha, g), only with ``n_eval``
        Arc lengths ``(n,)``, shapes ``(n, 2)`` and poses ``(n, 3)``.

    Raises
    ------
    SwingLimitError
        If ``check_window`` and the path leaves the swing limits.
    SingularShapeError
        If the path runs into a singular shape.

    Examples
    --------
    >>> import geogait as gg
    >>> s = gg.rigid_quadruped().stance(1, 3)
    >>> a1, z = integrate_stance(s, [0.0, 0.0], -0.8)
    >>> np.allclose(z, s.stance_displacement([0.0, 0.0], a1), atol=1e-10)
    True
    """
    check_pair(stance)
    a0 = as_last(alpha0, 2, "alpha0")
    t = as_scalar(t, "t")
    _check_flow_time(t)
    g0 = np.zeros(3) if g0 is None else as_last(g0, 3, "g0")
    if a0.shape != (2,) or g0.shape != (3,):
        raise ShapeInputError(
            f"integrate_stance needs one start shape (2,) and one pose (3,); got shapes "
            f"{a0.shape}, {g0.shape}"
        )
    if n_eval is not None:
        n_eval = as_count(n_eval, "n_eval", lo=2, hi=MAX_POINTS)
    if check_window:
        stance.check_window(a0, "start shape")
    sign = 1.0 if t >= 0 else -1.0
    lim = stance.limits()

    def rhs(_s, y):
        ad = sign * stance.flow_field(y[:2], on_singular="nan")
        xi = -stance.connection(y[:2]) @ ad
        c, sn = np.cos(y[4]), np.sin(y[4])
        return np.array([ad[0], ad[1], c * xi[0] - sn * xi[1], sn * xi[0] + c * xi[1], xi[2]])

    def leave(_s, y):
        return np.min(np.concatenate([y[:2] - lim[:, 0], lim[:, 1] - y[:2]])) + WINDOW_SLACK

    leave.terminal = True
    events = [singular_event(stance)] + ([leave] if check_window else [])
    T = abs(t)
    s_eval = np.linspace(0.0, T, n_eval) if n_eval else None
    events_s, saddles = saddle_events(stance, float(stance.F(a0)), sign)
    events = events + events_s
    sol = solve_ivp(rhs, (0.0, T), np.r_[a0, g0], method="DOP853", rtol=ODE_RTOL, atol=ODE_ATOL,
                    t_eval=s_eval, events=events, max_step=SEPARATRIX_STEP if saddles else np.inf)
    if sol.status == 1:
        for k in [0] + list(range(len(events) - len(events_s), len(events))):
            if sol.t_events[k].size:
                _raise_singular(stance, a0, sol.y_events[k][0])
        raise SwingLimitError(
            f"the stance of {stance.name} from {np.array2string(a0, precision=6)} over arc length "
            f"{t:.6g} leaves the swing limits at arc length {sol.t_events[1][0]:.6g}; use a "
            "shorter stance or another start shape."
        )
    yend = sol.y[:, -1]
    a_end, g_end = yend[:2], yend[2:].copy()
    g_end[2] = se2.wrap(g_end[2])
    if n_eval:
        return a_end, g_end, (sign * sol.t, sol.y[:2].T, sol.y[2:].T)
    return a_end, g_end
