"""The reproduction audit: the authors' bookkeeping of a subgait emulated beside the exact
values (:mod:`.emulation`), labelled gaits and runs under each bookkeeping (:mod:`.runs`),
and the published readings with their verdicts (:mod:`.published`).  Every public name of
the three is also ``geogait.audit.<name>``."""

from geogait.audit import emulation, published, runs
from geogait.audit.emulation import *  # noqa: F403
from geogait.audit.published import *  # noqa: F403
from geogait.audit.runs import *  # noqa: F403

__all__ = ["emulation", "runs", "published", *emulation.__all__, *runs.__all__,
           *published.__all__]
