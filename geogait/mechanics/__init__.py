"""The mechanics: SE(2) (:mod:`.se2`), leg modules and systems (:mod:`.systems`), stance
pairs with their connection, F and panels (:mod:`.stance`), flows, level curves and
contours of F (:mod:`.flows`), and the sweep's fast level-curve walk (:mod:`.walk`)."""

from . import flows, se2, stance, systems

__all__ = ["flows", "se2", "stance", "systems"]
