"""The paper's claim on longer hind limbs (Sec. V), tested over a loaded sweep result."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hind_limb_claim"]


def hind_limb_claim(doc: dict, gait: str = "trot") -> dict:
    r"""Test the paper's claim on longer hind limbs over a loaded sweep result.

    The claim (Sec. V): the scaling input should scale ``(t0, tpi)`` by the front-to-hind
    limb-length ratio to keep a pure translation.  For each cell the needed ratio is
    ``pure_ratio`` of the first subgait (``t0 / tpi`` with zero rotation at ``u1 = 1``, for the
    trot S13: front-right and rear-left legs), and the claim's value is the pair's
    ``limb_ratio = L_hind / L_front``.

    Returns
    -------
    dict
        ``cells`` (cells with a needed ratio), ``max_abs_dev`` and ``max_rel_dev`` of the
        needed ratio from the limb ratio and where (``worst``: aspect, hind ratio, hip
        angle), ``equal_legs_max_dev`` (largest ``|needed - 1|`` at equal legs),
        ``exponent`` / ``exponent_half`` (least-squares ``beta`` of
        ``needed = limb_ratio^beta`` at full and half stride; the claim is ``beta = 1``),
        ``by_hind_ratio`` (per hind ratio: the range of the needed ratio over the other
        axes), ``theta_equal_max`` / ``theta_claim_max`` (largest subgait rotation per cycle
        with ``t0 = tpi`` and with the claim's ``tpi``).
    """
    g = doc["gaits"][gait]
    m = g["metrics"]
    need, half = m["pure_ratio"][..., 0], m["pure_ratio_half"][..., 0]
    limb = m["limb_ratio"][..., 0]
    ok = np.isfinite(need) & np.isfinite(limb)
    axes = [np.asarray(doc["grid"][k]) for k in ("aspect", "hind_ratio", "hip_angle")]
    out = {"gait": gait, "cells": int(ok.sum())}
    if not ok.any():
        return out
    dev = np.where(ok, np.abs(need - limb), -np.inf)
    w = np.unravel_index(int(np.argmax(dev)), dev.shape)
    out.update(
        max_abs_dev=float(dev[w]), max_rel_dev=float(np.max(np.where(ok, dev / limb, -np.inf))),
        worst={"aspect": float(axes[0][w[0]]), "hind_ratio": float(axes[1][w[1]]),
               "hip_angle": float(axes[2][w[2]]), "needed": float(need[w]),
               "limb_ratio": float(limb[w])},
    )
    eq = ok & np.isclose(limb, 1.0, rtol=0, atol=1e-12)
    out["equal_legs_max_dev"] = float(np.max(np.abs(need[eq] - 1))) if eq.any() else math.nan
    for name, r in (("exponent", need), ("exponent_half", half)):
        sel = ok & np.isfinite(r) & ~eq
        x, y = np.log(limb[sel]), np.log(r[sel])
        out[name] = float((x @ y) / (x @ x)) if sel.any() else math.nan
    rows = []
    for j, h in enumerate(axes[1]):
        v = need[:, j, :][ok[:, j, :]]
        if v.size:
            rows.append({"hind_ratio": float(h), "needed_min": float(v.min()),
                         "needed_max": float(v.max())})
    out["by_hind_ratio"] = rows
    for name in ("theta_equal", "theta_claim"):
        v = np.abs(m[name][..., 0])[ok]
        out[f"{name}_max"] = float(np.nanmax(v)) if v.size else math.nan
    return out
