"""Input checking shared by the pure modules (private).

Every public function that takes numbers passes them through one of these, so that a bad
argument (a string, None, a ragged list, NaN, a float where a count belongs, a count beyond
what a request may ask for) raises a named :mod:`geogait.errors` exception whose message
says what to change, never a bare ``ValueError``, ``TypeError`` or ``IndexError``.

>>> as_float([1, 2.5], "u1")
array([1. , 2.5])
>>> as_count(3, "cycles")
3
>>> as_count(2.5, "cycles")
Traceback (most recent call last):
...
geogait.errors.ShapeInputError: cycles must be a whole number (an int); got 2.5 (float)
"""

from __future__ import annotations

import numpy as np

from geogait.errors import InputRangeError, ShapeInputError

#: numpy dtype kinds accepted as real numbers: signed, unsigned ints and floats (not bool,
#: complex, str, bytes or object).
_REAL_KINDS = "iuf"


def as_float(x, name: str) -> np.ndarray:
    """Return ``x`` as a float array, raising :class:`ShapeInputError` unless it holds real numbers.

    Strings, bytes, None, booleans, complex numbers, dicts and ragged nested lists are
    rejected (``np.asarray`` would turn ``"1"`` into ``1.0`` and None into NaN).
    """
    if x is None or isinstance(x, (str, bytes, dict, set)):
        raise ShapeInputError(
            f"{name} must be a number or an array of numbers; got {_show(x)} "
            f"({type(x).__name__})."
        )
    try:
        a = np.asarray(x)
    except (ValueError, TypeError):  # ragged nesting
        raise ShapeInputError(
            f"{name} must be a rectangular array of numbers; got {_show(x)}. Give every row "
            "the same length."
        ) from None
    if a.dtype.kind == "O" and a.size and all(
            isinstance(v, (int, float, np.integer, np.floating))
            and not isinstance(v, (bool, np.bool_)) for v in a.flat):
        try:  # Python ints beyond int64 (10**20): real numbers numpy keeps as objects
            a = np.array([float(v) for v in a.flat]).reshape(a.shape)
        except OverflowError:
            raise ShapeInputError(
                f"{name} holds a number too large for floating point; got {_show(x)}"
            ) from None
    if a.dtype.kind not in _REAL_KINDS:
        raise ShapeInputError(
            f"{name} must hold real numbers; got {_show(x)} (dtype {a.dtype}). Pass ints or floats."
        )
    return a.astype(float, copy=False)


def as_last(x, n: int, name: str) -> np.ndarray:
    """Return ``x`` as a float array whose last axis has length ``n``.

    Raises :class:`ShapeInputError` when ``x`` is not numbers, when the last axis is wrong
    or when any entry is NaN or inf.
    """
    a = as_float(x, name)
    if a.ndim == 0 or a.shape[-1] != n:
        raise ShapeInputError(
            f"{name} must be an array shaped (..., {n}); got shape {a.shape}. "
            f"Put the {n} components on the last axis."
        )
    if not np.all(np.isfinite(a)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(a))[0])
        raise ShapeInputError(
            f"{name} contains a non-finite value (NaN or inf) at index {bad}; "
            "pass finite numbers only."
        )
    return a


def finite(x, name: str) -> np.ndarray:
    """Return ``x`` as a float array, raising :class:`ShapeInputError` on non-numbers or NaN/inf."""
    a = as_float(x, name)
    if not np.all(np.isfinite(a)):
        raise ShapeInputError(f"{name} must be finite; got {_show(x)}. Pass finite numbers only.")
    return a


def as_scalar(x, name: str) -> float:
    """Return ``x`` as one finite Python float (:class:`ShapeInputError` for an array or NaN)."""
    a = finite(x, name)
    if a.shape != ():
        raise ShapeInputError(f"{name} must be one number; got shape {a.shape} ({_show(x)}).")
    return float(a)


def as_pair(x, name: str) -> np.ndarray:
    """Return ``x`` as a finite float array shaped ``(2,)`` (one value per subgait)."""
    a = finite(x, name)
    if a.shape != (2,):
        raise ShapeInputError(
            f"{name} must be a pair of numbers, one per subgait; got shape {a.shape} "
            f"({_show(x)})."
        )
    return a


def as_count(x, name: str, lo: int | None = 1, hi: int | None = None) -> int:
    """Return ``x`` as a Python int in ``[lo, hi]`` (``lo`` None: no lower bound).

    Raises :class:`ShapeInputError` unless ``x`` is an int (a NumPy integer counts; a bool
    or a float, even ``2.0``, does not: a count is never rounded silently), and
    :class:`InputRangeError` outside ``[lo, hi]``; the message states the bound.
    """
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)):
        raise ShapeInputError(
            f"{name} must be a whole number (an int); got {_show(x)} ({type(x).__name__})"
        )
    v = int(x)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        span = (f"at least {lo}" if hi is None else f"at most {hi}" if lo is None
                else f"between {lo} and {hi}")
        raise InputRangeError(f"{name} must be {span}; got {v}")
    return v


def _show(x, width: int = 60) -> str:
    """A short ``repr`` of ``x`` for an error message."""
    r = repr(x)
    return r if len(r) <= width else r[: width - 3] + "..."
