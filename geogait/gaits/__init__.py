"""The gaits: stance pairs and the gait resolver (:mod:`.pairs`), subgaits (:mod:`.subgaits`),
trajectories (:mod:`.trajectory`), the exact per-cycle evaluator (:mod:`.evaluator`), two-beat
gaits (:mod:`.twobeat`), the exact gait model with its Jacobian (:mod:`.model`), displacement
fields (:mod:`.fields`) and the paper's labelled gaits (:mod:`.labelled`)."""

from . import control, evaluator, fields, labelled, model, pairs, subgaits, trajectory, twobeat
from .evaluator import *  # noqa: F401,F403
from .fields import *  # noqa: F401,F403
from .labelled import *  # noqa: F401,F403
from .model import *  # noqa: F401,F403
from .pairs import *  # noqa: F401,F403
from .subgaits import *  # noqa: F401,F403
from .trajectory import *  # noqa: F401,F403
from .twobeat import *  # noqa: F401,F403

_MODULES = (pairs, subgaits, trajectory, evaluator, twobeat, model, fields, labelled)
__all__ = ["control", *(m.__name__.rsplit(".", 1)[1] for m in _MODULES),
           *(n for m in _MODULES for n in m.__all__)]
