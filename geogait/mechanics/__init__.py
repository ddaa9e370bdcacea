"""The mechanics: SE(2) (:mod:`.se2`), a stance pair's plain-float kernel (:mod:`.kernel`),
its critical shapes (:mod:`.critical`) and closed-form geometry (:mod:`.pair`), level
curves (:mod:`.levelcurve`), flows (:mod:`.flows`), contours and reference shapes
(:mod:`.contours`), the cached stance pair (:mod:`.stance`), leg modules and systems
(:mod:`.systems`), and the sweep's fast level-curve walk (:mod:`.walk`)."""

from . import contours, critical, flows, kernel, levelcurve, pair, se2, stance, systems

__all__ = ["contours", "critical", "flows", "kernel", "levelcurve", "pair", "se2", "stance",
           "systems"]
