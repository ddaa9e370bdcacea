"""Old path of the design modules :mod:`.inverse`, :mod:`.reach`, :mod:`.paths`, :mod:`.follow` (issue 17)."""

from geogait.design import following as _f, inverse as _i, paths as _p, reach as _r, solver as _s  # issue17-alias

__all__ = [*_s.__all__, *_i.__all__, *_r.__all__, *_p.__all__, *_f.__all__]  # issue17-alias

from geogait.design.following import *  # noqa: E402,F401,F403  # issue17-alias
from geogait.design.inverse import *  # noqa: E402,F401,F403  # issue17-alias
from geogait.design.paths import *  # noqa: E402,F401,F403  # issue17-alias
from geogait.design.reach import *  # noqa: E402,F401,F403  # issue17-alias
from geogait.design.solver import *  # noqa: E402,F401,F403  # issue17-alias
