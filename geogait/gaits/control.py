"""Old path of :mod:`geogait.gaits.fields` and :mod:`geogait.gaits.labelled` (issue 17)."""

from geogait.gaits import fields, labelled  # issue17-alias
from geogait.gaits.fields import *  # noqa: F401,F403  # issue17-alias
from geogait.gaits.labelled import *  # noqa: F401,F403  # issue17-alias

__all__ = [*fields.__all__, *labelled.__all__]  # issue17-alias
