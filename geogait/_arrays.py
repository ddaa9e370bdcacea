"""Input checking shared by the pure modules (private)."""

from __future__ import annotations

import numpy as np

from .errors import ShapeInputError


def as_last(x, n: int, name: str) -> np.ndarray:
    """Return ``x`` as a float array whose last axis has length ``n``.

    Raises :class:`ShapeInputError` when the last axis is wrong or when any
    entry is NaN or inf.
    """
    a = np.asarray(x, dtype=float)
    if a.ndim == 0 or a.shape[-1] != n:
        raise ShapeInputError(
            f"{name} must be an array shaped (..., {n}); got shape {a.shape}. "
            f"Put the {n} components on the last axis."
        )
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise ShapeInputError(
            f"{name} contains a non-finite value (NaN or inf) at index {tuple(bad)}; "
            "pass finite numbers only."
        )
    return a


def finite(x, name: str) -> np.ndarray:
    """Return ``x`` as a float array, raising :class:`ShapeInputError` on NaN/inf."""
    a = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ShapeInputError(f"{name} must be finite; got {x!r}. Pass finite numbers only.")
    return a
