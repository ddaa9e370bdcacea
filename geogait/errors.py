"""Named exceptions of geogait.

Every error the library raises on bad input derives from :class:`GeogaitError`, so a
caller can catch the whole family at once.  Each class has one meaning, and each message
says what was wrong and what to change:

* :class:`ShapeInputError` -- an argument has the wrong array shape or type, or holds NaN
  or inf (wherever it enters: shapes, control inputs, path lengths, poses, ...);
* :class:`UnknownLegError` -- a leg number the system does not have;
* :class:`UnknownNameError` -- an unknown gait, scenario, method or other catalogue name;
* :class:`SwingLimitError` -- a shape or a stance path outside the swing limits;
* :class:`SingularShapeError` -- a shape at (or a flow into) a critical point of F;
* :class:`LevelSetError` -- shapes that should share a level set of F do not;
* :class:`InputRangeError` -- a number outside its allowed range, or an invalid
  combination (a stance pair with ``i == j``);
* :class:`RecordingError` -- a recording file is missing, corrupt or of another version;
* :class:`DataFileError` -- a data or cache file is malformed;
* :class:`UnreachableError` -- a target displacement per cycle that no inputs reach;
* :class:`OutputPathError` -- a file cannot be written where asked (its folder is missing
  or not writable, or the path names a folder).

>>> import geogait as gg
>>> issubclass(gg.SwingLimitError, gg.GeogaitError)
True
>>> gg.TwoBeatGait("gallop")
Traceback (most recent call last):
...
geogait.errors.UnknownNameError: unknown gait 'gallop'; choose one of bound, pace, trot
"""

from __future__ import annotations

__all__ = [
    "GeogaitError",
    "ShapeInputError",
    "UnknownLegError",
    "UnknownNameError",
    "SwingLimitError",
    "SingularShapeError",
    "LevelSetError",
    "InputRangeError",
    "RecordingError",
    "DataFileError",
    "OutputPathError",
    "UnreachableError",
]


class GeogaitError(Exception):
    """Base class of every error raised by geogait on bad input."""


class ShapeInputError(GeogaitError, ValueError):
    """An argument has the wrong array shape or type, or contains NaN or inf."""


class UnknownLegError(GeogaitError, KeyError):
    """A leg number that the system does not have."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class UnknownNameError(GeogaitError, KeyError):
    """An unknown gait, scenario, method or other catalogue name; the message lists valid ones."""

    __str__ = UnknownLegError.__str__


class SwingLimitError(GeogaitError, ValueError):
    """A shape, or a stance path, lies outside a leg's swing limits."""


class SingularShapeError(GeogaitError, ValueError):
    """A shape is (or a flow runs into) a critical point of F, where every limb motion slips."""


class LevelSetError(GeogaitError, ValueError):
    """Two shapes that must share a level set of F do not."""


class InputRangeError(GeogaitError, ValueError):
    """A number is outside its allowed range, or parameters form an invalid combination."""


class RecordingError(GeogaitError, OSError):
    """A recording file is missing, truncated, or written by another rerun version."""


class DataFileError(GeogaitError, ValueError):
    """A data or cache file is malformed, or carries the wrong parameters or version."""


class UnreachableError(GeogaitError, ValueError):
    """A target displacement per cycle lies outside the reachable set of the gait.

    Attributes
    ----------
    nearest : array, shape (3,)
        The nearest reachable displacement ``(x, y, theta)``.
    distance : float
        Its distance from the target (the metric of :func:`geogait.design.inverse.nearest_reachable`).
    u : array, shape (4,)
        The inputs ``(u1_a, u1_b, u2_a, u2_b)`` that reach ``nearest``.
    """

    def __init__(self, message, nearest=None, distance=None, u=None):
        super().__init__(message)
        self.nearest, self.distance, self.u = nearest, distance, u


class OutputPathError(GeogaitError, OSError):
    """An output path whose folder is missing or not writable, or that names a folder.

    Raised before any work is done (``check_out_path`` in ``geogait._io``), so a bad
    destination costs nothing and never leaves a partial file.
    """
