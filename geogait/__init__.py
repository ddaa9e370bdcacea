"""geogait: exact geometric gait design for sprawled quadrupeds.

A reference implementation of Prasad, Hatton and Jayaram, "Geometrically
modulable gait design for quadrupeds" (IEEE RA-L 2024, arXiv 2308.14357).

The subpackages, from the bottom layer up (a module imports only from its own layer
and those below; ``tests/test_layers.py`` holds the rule):

* ``geogait.mechanics`` -- SE(2), leg modules and systems, stance pairs, flows and
  level curves of F;
* ``geogait.gaits`` -- subgaits and two-beat gaits, displacement fields, labelled gaits;
* ``geogait.design``, ``geogait.mobility``, ``geogait.audit`` -- gain
  schedules, inverse design and path following; what a body can do; the published numbers;
* ``geogait.output`` -- scene geometry, scenarios and rerun recordings;
* ``geogait.plotting`` -- the book's figures; ``geogait.book`` -- the notebooks'
  helpers; ``geogait.cli`` -- ``python -m geogait``.

>>> import geogait as gg
>>> quad = gg.rigid_quadruped()
>>> quad.stance(1, 3).name
'S13'
"""

from . import errors, gaits, mechanics, tolerances
from ._version import __version__
from .errors import (
    DataFileError,
    GeogaitError,
    InputRangeError,
    LevelSetError,
    OutputPathError,
    RecordingError,
    ShapeInputError,
    SingularShapeError,
    SwingLimitError,
    UnknownLegError,
    UnknownNameError,
    UnreachableError,
)
from .gaits import (
    GAIT_PAIRS,
    Subgait,
    Trajectory,
    TwoBeatGait,
    composite,
    cycle_displacement,
    stance_ends,
    subgait_displacement,
    subgait_trajectory,
    turning_radius,
)
from .mechanics import se2
from .mechanics.contours import reference_point
from .mechanics.flows import flow, integrate_stance
from .mechanics.levelcurve import LevelCurve
from .mechanics.critical import CriticalPoint
from .mechanics.stance import StancePair
from .mechanics.systems import Leg, System, four_bar, rigid_quadruped, sprawled_quadruped

#: Subpackages that pull in matplotlib, rerun, Dask or scipy's solvers, imported on first
#: use so that ``import geogait`` stays light (``gg.plotting``, ``gg.output``, ...).
_LAZY = {"design", "mobility", "audit", "output", "plotting", "book", "cli"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "errors", "gaits", "mechanics", "se2", "tolerances",
    "GeogaitError", "ShapeInputError", "UnknownLegError", "UnknownNameError", "SwingLimitError",
    "SingularShapeError", "LevelSetError", "InputRangeError", "RecordingError", "DataFileError",
    "UnreachableError",
    "OutputPathError",
    "LevelCurve", "flow", "integrate_stance", "reference_point",
    "CriticalPoint", "StancePair",
    "GAIT_PAIRS", "Subgait", "Trajectory", "TwoBeatGait", "composite", "cycle_displacement",
    "stance_ends", "subgait_displacement", "subgait_trajectory", "turning_radius",
    "Leg", "System", "four_bar", "rigid_quadruped", "sprawled_quadruped",
    "__version__",
]
