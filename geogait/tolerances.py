"""The numerical tolerances shared by the pure modules, one name each.

Every threshold the library compares a computed number against has a name: the shared
ones live here, documented with what they bound and why they have their value; the few
that only one routine uses (a Newton step cap, a root finder's ``xtol``) are named module
constants next to that routine.  Scales: F is a squared foot distance of order 1 to 20,
shapes and arc lengths are radians of order 1, displacements are of order 1.

>>> from geogait import tolerances as tol
>>> tol.ODE_RTOL, tol.LEVEL_TOL
(1e-12, 1e-08)
"""

from __future__ import annotations

__all__ = [
    "ODE_RTOL",
    "ODE_ATOL",
    "SINGULAR_TOL",
    "NEAR_SINGULAR",
    "LEVEL_TOL",
    "ON_LEVEL_TOL",
    "WINDOW_SLACK",
    "ROTATION_ZERO",
    "TRANSLATION_ZERO",
]

#: Relative tolerance of every DOP853 solve (flows, level curves, stance integration).
#: Near the double-precision floor on purpose: a flow's end point is then accurate to about
#: 1e-11 (before the Newton projection onto its level set), leaving two orders of margin
#: under the 1e-9 budget of the closed-form vs ODE cross-checks.
ODE_RTOL = 1e-12
#: Absolute tolerance of the same solves; the states (angles, positions) are of order 1, so
#: it matches :data:`ODE_RTOL`.
ODE_ATOL = 1e-12

#: ``|grad F|`` below which a shape is singular: the unit flow field ``DeltaAlpha_F`` (and
#: with it the panel) is undefined there.  Away from the critical points ``|grad F|`` is of
#: order 1; at the critical points found by Newton it is about 1e-15 (measured on the
#: rigid quadruped and the four-bar), so this separates the two with room on both sides.
SINGULAR_TOL = 1e-9

#: ``|grad F|`` at which a flow is declared to have run into a singular shape (the ODE's
#: terminal event) and below which a shape is too close to one to fix a level set.  Larger
#: than :data:`SINGULAR_TOL` because an adaptive solver must see the threshold before the
#: field turns undefined; the open level arcs then end within about 1e-6 of their saddles.
NEAR_SINGULAR = 1e-6

#: Largest relative mismatch ``|F_a - F_b| / max(1, |F_a|)`` of two shapes that share a
#: level set (a no-slip stance keeps F constant).  Shapes from :func:`geogait.mechanics.flows.flow`
#: are projected onto their level and agree to rounding (about 1e-16); the looser bound
#: admits end shapes a user rounded or computed independently (an ODE solution accurate to
#: 1e-9, say), while a shape off the level by a visible amount is still rejected.
LEVEL_TOL = 1e-8

#: Relative F error ``|F - F0| / max(1, |F0|)`` within which a *computed* shape (a saddle
#: from :meth:`~geogait.mechanics.pair.PairGeometry.critical_points`, a Newton projection onto a
#: requested level) counts as lying on the level ``F0``.  Both come out accurate to rounding
#: (about 1e-15).  Tighter than :data:`LEVEL_TOL`: a level slightly off a saddle's F is a
#: regular curve that passes the saddle by, and must not get the saddle's stopping events.
ON_LEVEL_TOL = 1e-9

#: Slack of every swing-window check, in radians (shapes) or arc length (stance arcs): a
#: value past a limit by no more than this counts as inside, so that a shape exactly on a
#: limit (``alpha = pi / 2`` after rounding) or an arc end found by a root finder passes.
WINDOW_SLACK = 1e-12

#: ``|z_theta|`` below which a displacement counts as not rotating (turning radius
#: infinite): exact displacements carry rounding errors of about 1e-13.
ROTATION_ZERO = 1e-12

#: ``|z_x|`` (or ``|z_y|``) below which a gait counts as not moving along that axis at all
#: (an anisotropy ratio over it is infinite; the pace's sideways motion is about 1e-15).
TRANSLATION_ZERO = 1e-12
