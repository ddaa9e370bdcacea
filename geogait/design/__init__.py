"""Design: gain schedules (:mod:`.schedule`), the least-effort solver (:mod:`.solver`), gait
design (:mod:`.inverse`), the reachable set (:mod:`.reach`), reference paths (:mod:`.paths`)
and path following (:mod:`.following`)."""

from . import following, inverse, paths, planning, reach, schedule, solver
from .following import *  # noqa: F401,F403
from .inverse import *  # noqa: F401,F403
from .paths import *  # noqa: F401,F403
from .reach import *  # noqa: F401,F403
from .schedule import *  # noqa: F401,F403
from .solver import *  # noqa: F401,F403

_MODULES = (schedule, solver, inverse, reach, paths, following)
__all__ = ["planning", *(m.__name__.rsplit(".", 1)[1] for m in _MODULES),
           *(n for m in _MODULES for n in m.__all__)]
